//! Errors of the track geometry.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrackError {
    /// A value outside its range, with its field path.
    #[error("{field}: must be {allowed}, got {got}")]
    InvalidParameter {
        field: String,
        allowed: String,
        got: String,
    },
}

impl TrackError {
    pub(crate) fn invalid(field: &str, allowed: &str, got: impl std::fmt::Display) -> Self {
        Self::InvalidParameter {
            field: field.to_owned(),
            allowed: allowed.to_owned(),
            got: echo(&got.to_string()),
        }
    }

    /// The same error with its field placed under `prefix` (`dx` -> `irregularity.guide.dx`).
    pub fn within(self, prefix: &str) -> Self {
        match self {
            Self::InvalidParameter {
                field,
                allowed,
                got,
            } => Self::InvalidParameter {
                field: format!("{prefix}.{field}"),
                allowed,
                got,
            },
        }
    }
}

/// Longest alignment element (m): 100 km.
pub const MAX_LENGTH: f64 = 1e5;

/// `Ok(v)` for a length in [1 cm, 100 km] (m).
pub(crate) fn length_m(field: &str, v: f64) -> Result<f64, TrackError> {
    if v.is_finite() && (0.01..=MAX_LENGTH).contains(&v) {
        Ok(v)
    } else {
        Err(TrackError::invalid(field, "in [0.01, 1e5] (m)", v))
    }
}

pub(crate) fn positive(field: &str, v: f64) -> Result<f64, TrackError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(TrackError::invalid(field, "finite and > 0", v))
    }
}

/// Longest echo of a user's value in a message (characters).
pub const MAX_ECHO: usize = 80;

/// `text` on one line and at most [`MAX_ECHO`] characters (cut with "...").
pub fn echo(text: &str) -> String {
    // A number with many digits (1e300 and 1e-12 print all of them) in scientific notation
    // when that is shorter.
    if text.len() > 12
        && let Ok(x) = text.parse::<f64>()
    {
        let sci = format!("{x:e}");
        if sci.len() < text.len() {
            return sci;
        }
    }
    let one_line: String = text
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    if one_line.chars().count() <= MAX_ECHO {
        one_line
    } else {
        let cut: String = one_line.chars().take(MAX_ECHO - 3).collect();
        format!("{cut}...")
    }
}
