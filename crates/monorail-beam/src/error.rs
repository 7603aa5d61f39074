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

/// A bound as the documentation writes it: `0.1`, `200`, `1e4`, `1e-4`, `2.5e-5`; six
/// significant digits at most (`0.0277778`).
pub fn bound(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-3..1e4).contains(&a) {
        if x.fract() == 0.0 {
            return format!("{}", x as i64);
        }
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let fixed = format!("{x:.decimals$}");
        fixed.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        let sci = format!("{x:.5e}");
        let (mantissa, exponent) = sci.split_once('e').unwrap_or((&sci, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    }
}

/// A value given by the user, echoed as Python prints a float (`1e+308`, `5e-324`, `0.5`,
/// `nan`): the messages reach Python users, who wrote the value that way.
pub fn repr(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    // Rust's Debug form switches to exponents at the same magnitudes as Python's repr
    // (below 1e-4 and from 1e16); only the exponent's sign and width differ.
    let text = format!("{x:?}");
    match text.split_once('e') {
        Some((mantissa, exponent)) => {
            let (sign, digits) = match exponent.strip_prefix('-') {
                Some(d) => ('-', d),
                None => ('+', exponent),
            };
            format!("{mantissa}e{sign}{digits:0>2}")
        }
        None => text,
    }
}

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
    fn bounds_are_written_as_the_documentation_writes_them() {
        // Hand-written expectations: the forms docs/ and the Python messages use.
        for (x, text) in [
            (0.0, "0"),
            (0.1, "0.1"),
            (200.0, "200"),
            (1e4, "1e4"),
            (1e-4, "1e-4"),
            (2.5e-5, "2.5e-5"),
            (1e12, "1e12"),
            (-100.0, "-100"),
            (0.1 / 3.6, "0.0277778"),
        ] {
            assert_eq!(bound(x), text, "{x}");
        }
    }

    #[test]
    fn values_are_echoed_as_python_prints_them() {
        // Python's repr of each, typed by hand.
        for (x, text) in [
            (1e308, "1e+308"),
            (5e-324, "5e-324"),
            (1e-5, "1e-05"),
            (1.5e-7, "1.5e-07"),
            (0.5, "0.5"),
            (100.0, "100.0"),
            (-20.0, "-20.0"),
            (f64::NAN, "nan"),
            (f64::INFINITY, "inf"),
            (1e16, "1e+16"),
            (1e15, "1000000000000000.0"),
        ] {
            assert_eq!(repr(x), text, "{x}");
        }
    }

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
