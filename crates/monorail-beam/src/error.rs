//! Errors of the beam model, and the physical ranges its inputs are checked against.

use thiserror::Error;

/// Errors raised while building a beam model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BeamError {
    /// A parameter outside its allowed range; `field` names it as the user wrote it.
    #[error("{field}: must be {allowed}, got {got}")]
    InvalidParameter {
        field: String,
        allowed: String,
        got: String,
    },
}

impl BeamError {
    pub(crate) fn invalid(field: &str, allowed: &str, got: impl std::fmt::Display) -> Self {
        Self::InvalidParameter {
            field: field.to_owned(),
            allowed: allowed.to_owned(),
            got: got.to_string(),
        }
    }
}

/// The physical range of a scalar input: finite and in `[low, high]` (`[low, high)` when
/// `high_open`), in `unit`. Each range is a constant beside the thing it bounds, with the
/// reason for each bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub low: f64,
    pub high: f64,
    pub high_open: bool,
    /// The unit as the message shows it (`""`: dimensionless).
    pub unit: &'static str,
}

impl Range {
    /// `[low, high]` in `unit`.
    pub const fn closed(low: f64, high: f64, unit: &'static str) -> Self {
        Self {
            low,
            high,
            high_open: false,
            unit,
        }
    }

    /// `[low, high)` in `unit`.
    pub const fn half_open(low: f64, high: f64, unit: &'static str) -> Self {
        Self {
            low,
            high,
            high_open: true,
            unit,
        }
    }

    /// Whether `x` is finite and inside the range.
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite()
            && x >= self.low
            && if self.high_open {
                x < self.high
            } else {
                x <= self.high
            }
    }

    /// The range as the messages word it: `finite and > 0, in [0.1, 1000] (m)`. The sign
    /// comes first (`> 0` for a positive range, `>= 0` for one from 0), so that a message
    /// says at once whether zero or a negative value is meant.
    pub fn allowed(&self) -> String {
        let sign = if self.low > 0.0 {
            " and > 0"
        } else if self.low == 0.0 {
            " and >= 0"
        } else {
            ""
        };
        let close = if self.high_open { ')' } else { ']' };
        let text = format!(
            "finite{sign}, in [{}, {}{close}",
            bound(self.low),
            bound(self.high)
        );
        if self.unit.is_empty() {
            text
        } else {
            format!("{text} ({})", self.unit)
        }
    }

    /// `Ok(x)` inside the range, else an error naming `field`, the range and `x`.
    pub fn check(&self, field: &str, x: f64) -> Result<f64, BeamError> {
        if self.contains(x) {
            Ok(x)
        } else {
            Err(BeamError::invalid(field, &self.allowed(), repr(x)))
        }
    }
}

pub use monorail_format::{bound, repr};

/// `Ok(value)` when `value` is finite and > 0, else an error naming `field`.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(BeamError::invalid(field, "finite and > 0", value))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_words_its_sign_interval_and_unit() {
        let r = Range::closed(0.1, 1000.0, "m");
        assert_eq!(r.allowed(), "finite and > 0, in [0.1, 1000] (m)");
        assert_eq!(
            Range::half_open(0.0, 1.0, "").allowed(),
            "finite and >= 0, in [0, 1)"
        );
        assert_eq!(
            Range::closed(-100.0, 100.0, "m").allowed(),
            "finite, in [-100, 100] (m)"
        );
        assert!(r.contains(0.1) && r.contains(1000.0));
        assert!(!r.contains(f64::NAN) && !r.contains(f64::INFINITY));
        assert!(Range::half_open(0.0, 1.0, "").contains(0.0));
        assert!(!Range::half_open(0.0, 1.0, "").contains(1.0));
        let e = r.check("length", 1e308).unwrap_err().to_string();
        assert_eq!(
            e,
            "length: must be finite and > 0, in [0.1, 1000] (m), got 1e+308"
        );
    }
}
