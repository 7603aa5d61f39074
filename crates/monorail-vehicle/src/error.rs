//! Errors of the vehicle model.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum VehicleError {
    /// A parameter outside its range, with its field path.
    #[error("{field}: must be {allowed}, got {got}")]
    InvalidParameter {
        field: String,
        allowed: String,
        got: String,
    },
    /// A preset that does not exist or does not parse.
    #[error("preset {name:?}: {message}")]
    Preset { name: String, message: String },
}

impl VehicleError {
    pub(crate) fn invalid(field: &str, allowed: &str, got: impl std::fmt::Display) -> Self {
        Self::InvalidParameter {
            field: field.to_owned(),
            allowed: allowed.to_owned(),
            got: got.to_string(),
        }
    }
}
