//! Errors of the evaluation layer.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum EvalError {
    /// An input outside its range, with its name.
    #[error("{field}: must be {allowed}, got {got}")]
    InvalidParameter {
        field: String,
        allowed: String,
        got: String,
    },
}

impl EvalError {
    /// An input outside its range: `field: must be {allowed}, got {got}`.
    pub fn invalid(field: &str, allowed: &str, got: impl std::fmt::Display) -> Self {
        Self::InvalidParameter {
            field: field.to_owned(),
            allowed: allowed.to_owned(),
            got: got.to_string(),
        }
    }
}

/// Check a sample rate and a signal: finite values, at least `min_len` samples.
pub(crate) fn check_signal(
    signal: &[f64],
    sample_rate: f64,
    min_len: usize,
) -> Result<(), EvalError> {
    if !(sample_rate.is_finite() && sample_rate > 0.0) {
        return Err(EvalError::invalid(
            "sample_rate",
            "finite and > 0 (Hz)",
            sample_rate,
        ));
    }
    if signal.len() < min_len {
        return Err(EvalError::invalid(
            "signal",
            &format!("at least {min_len} samples"),
            signal.len(),
        ));
    }
    if let Some(i) = signal.iter().position(|x| !x.is_finite()) {
        return Err(EvalError::invalid(
            "signal",
            "finite everywhere",
            format!("{} at sample {i}", signal[i]),
        ));
    }
    Ok(())
}
