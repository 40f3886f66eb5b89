//! Rust errors as Python exceptions.

use pyo3::PyErr;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyTypeError, PyValueError};
use strategies::StrategyError;

/// A `strategies` error as a Python exception, with the Rust message (which names the file when there
/// is one): a missing file as `FileNotFoundError`, other I/O errors as `OSError`, an object that cannot
/// be copied as `TypeError` (as Python's own copies of uncopyable objects), everything else (bad
/// configuration, bad action, corrupt or wrong-version file) as `ValueError`.
pub fn to_py(error: StrategyError) -> PyErr {
    let message = error.to_string();
    match error.root() {
        StrategyError::Rl(rl::RlError::FileMissing { .. }) => PyFileNotFoundError::new_err(message),
        StrategyError::Io { .. } | StrategyError::Rl(rl::RlError::Io { .. }) => {
            PyOSError::new_err(message)
        }
        StrategyError::NotCopyable { .. } => PyTypeError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// A `ValueError` with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
