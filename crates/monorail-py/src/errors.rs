//! The one conversion from core errors to Python exceptions: input errors become
//! `ValueError`, numerical failures `monorail.SimulationError`, every message on one line.
//! Every binding raises a core error through [`OrRaise::or_raise`]; the bindings' own checks
//! of their arguments go through [`invalid`] and [`malformed`], so they read as the core's.

use monorail_sim::SimError;
use monorail_sim::beam::BeamError;
use monorail_sim::eval::EvalError;
use monorail_sim::integrate::IntegrateError;
use monorail_sim::track::TrackError;
use monorail_sim::vehicle::VehicleError;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    monorail,
    SimulationError,
    PyRuntimeError,
    "A simulation failed numerically (diverged, or an implicit step did not converge)."
);

/// A core error on its way to Python.
pub(crate) struct PySimError(SimError);

impl From<SimError> for PySimError {
    fn from(e: SimError) -> Self {
        Self(e)
    }
}

macro_rules! through_sim_error {
    ($($error:ty),*) => {$(
        impl From<$error> for PySimError {
            fn from(e: $error) -> Self {
                Self(e.into())
            }
        }
    )*};
}
through_sim_error!(BeamError, IntegrateError, VehicleError, EvalError);

impl From<TrackError> for PySimError {
    /// A track error is an input error with its field path, as the simulation reports it.
    fn from(e: TrackError) -> Self {
        let TrackError::InvalidParameter {
            field,
            allowed,
            got,
        } = e;
        Self(SimError::InvalidParameter {
            field,
            allowed,
            got,
        })
    }
}

impl From<PySimError> for PyErr {
    fn from(e: PySimError) -> PyErr {
        let message = one_line(&e.0.to_string());
        if e.0.is_input_error() {
            PyValueError::new_err(message)
        } else {
            SimulationError::new_err(message)
        }
    }
}

/// A core result as a Python result.
pub(crate) trait OrRaise<T> {
    fn or_raise(self) -> PyResult<T>;
}

impl<T, E: Into<PySimError>> OrRaise<T> for Result<T, E> {
    fn or_raise(self) -> PyResult<T> {
        self.map_err(|e| PyErr::from(e.into()))
    }
}

/// A core enum from its name by the core's parser, with the core's message for a name that
/// is none of its names.
pub(crate) fn parse<T>(name: &str) -> PyResult<T>
where
    T: std::str::FromStr,
    T::Err: Into<PySimError>,
{
    name.parse::<T>().or_raise()
}

/// An argument outside its range: "`field`: must be `allowed`, got `got`".
pub(crate) fn invalid(field: &str, allowed: &str, got: impl std::fmt::Display) -> PyErr {
    PySimError(SimError::InvalidParameter {
        field: field.to_owned(),
        allowed: allowed.to_owned(),
        got: got.to_string(),
    })
    .into()
}

/// A count from a Python int, a negative one refused as outside `allowed` (not wrapped or
/// clamped into range).
pub(crate) fn count(field: &str, value: i64, allowed: &str) -> PyResult<usize> {
    usize::try_from(value).map_err(|_| invalid(field, allowed, value))
}

/// An argument of the wrong shape or layout: "`field`: `reason`".
pub(crate) fn malformed(field: &str, reason: impl Into<String>) -> PyErr {
    PySimError(SimError::Schema {
        field: field.to_owned(),
        reason: reason.into(),
    })
    .into()
}

/// A message on one line of at most 1000 characters, long numbers (1e-300 prints 300
/// digits) in scientific notation.
pub(crate) fn one_line(message: &str) -> String {
    let mut line = String::with_capacity(message.len().min(1200));
    let mut token = String::new();
    let flush = |token: &mut String, line: &mut String| {
        match token.parse::<f64>() {
            Ok(x) if token.len() > 12 && format!("{x:e}").len() < token.len() => {
                line.push_str(&format!("{x:e}"));
            }
            _ => line.push_str(token),
        }
        token.clear();
    };
    for c in message.chars() {
        if c.is_ascii_digit() || c == '.' || c == '-' || (c == 'e' && !token.is_empty()) {
            token.push(c);
        } else {
            flush(&mut token, &mut line);
            line.push(if c.is_control() { ' ' } else { c });
        }
    }
    flush(&mut token, &mut line);
    if line.chars().count() <= 1000 {
        line
    } else {
        format!("{}...", line.chars().take(997).collect::<String>())
    }
}

/// Run `f`, turning a panic of the core into `monorail.SimulationError` (a bug, reported in
/// one line) instead of letting it cross into Python.
pub(crate) fn no_panic<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let what = monorail_sim::error::panic_message(payload.as_ref());
        Err(SimulationError::new_err(one_line(&format!(
            "internal error (please report it with the scenario): {what}"
        ))))
    })
}

/// A cancel hook for the core's long loops: checks for Ctrl-C (and other signals) with the
/// GIL re-attached; the first exception is kept in `pending` and every later call cancels.
pub(crate) fn signal_hook(pending: &mut Option<PyErr>) -> impl FnMut() -> bool + '_ {
    move || {
        if pending.is_some() {
            return true;
        }
        Python::attach(|py| match py.check_signals() {
            Ok(()) => false,
            Err(e) => {
                *pending = Some(e);
                true
            }
        })
    }
}
