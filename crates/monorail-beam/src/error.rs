//! Errors of the beam model.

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

/// `Ok(value)` when `value` is finite and > 0, else an error naming `field`.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(BeamError::invalid(field, "finite and > 0", value))
    }
}

/// `Ok(value)` when `value` is finite and >= 0, else an error naming `field`.
pub(crate) fn non_negative(field: &str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(BeamError::invalid(field, "finite and >= 0", value))
    }
}
