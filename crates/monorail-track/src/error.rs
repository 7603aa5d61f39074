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

/// Farthest station an alignment is evaluated at (m): a hundred times the longest element
/// ([`MAX_LENGTH`]). A station has a meaning only on the line; NaN has none.
pub const MAX_STATION: f64 = 1e7;

/// `Ok(())` when every station of `s` (m) is finite and within [`MAX_STATION`] of the
/// line's start; else an error naming `field`, the first offending value and its index.
pub fn check_stations(field: &str, s: &[f64]) -> Result<(), TrackError> {
    let inside = |x: f64| x.is_finite() && x.abs() <= MAX_STATION;
    match s.iter().position(|&x| !inside(x)) {
        None => Ok(()),
        Some(i) => {
            let got = monorail_format::repr(s[i]);
            let (allowed, got) = if s.len() == 1 {
                ("finite, in [-1e7, 1e7] (m)", got)
            } else {
                (
                    "finite, in [-1e7, 1e7] (m) everywhere",
                    format!("{got} at index {i}"),
                )
            };
            Err(TrackError::invalid(field, allowed, got))
        }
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
