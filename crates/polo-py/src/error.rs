//! Rust errors as Python exceptions.

use pyo3::PyErr;
use pyo3::exceptions::{PyOSError, PyValueError};
use strategies::StrategyError;

/// A `strategies` error as a Python exception: I/O errors as `OSError`, everything else (bad
/// configuration, bad action, corrupt file) as `ValueError`, with the Rust message.
pub fn to_py(error: StrategyError) -> PyErr {
    match error {
        StrategyError::Io { .. } => PyOSError::new_err(error.to_string()),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// A `ValueError` with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
