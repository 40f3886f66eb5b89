//! Rust errors as Python exceptions.

use polo_lab::LabError;
use pyo3::PyErr;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyTypeError, PyValueError};
use strategies::StrategyError;

/// The Python exception class an error is raised as.
enum Exception {
    FileNotFound,
    Os,
    Type,
    Value,
}

/// An error of the game (`strategies`) or of the experiment machinery (`polo-lab`) that Python
/// raises as an exception.
pub trait PythonException: std::fmt::Display {
    /// The exception class of this error.
    #[doc(hidden)]
    fn exception(&self) -> ExceptionClass;
}

/// Opaque exception class of a [`PythonException`].
#[doc(hidden)]
pub struct ExceptionClass(Exception);

fn rl_exception(error: &rl::RlError) -> Exception {
    match error {
        rl::RlError::FileMissing { .. } => Exception::FileNotFound,
        rl::RlError::Io { .. } => Exception::Os,
        _ => Exception::Value,
    }
}

fn strategy_exception(error: &StrategyError) -> Exception {
    match error.root() {
        StrategyError::Rl(e) => rl_exception(e),
        StrategyError::NotCopyable { .. } => Exception::Type,
        _ => Exception::Value,
    }
}

impl PythonException for StrategyError {
    fn exception(&self) -> ExceptionClass {
        ExceptionClass(strategy_exception(self))
    }
}

impl PythonException for LabError {
    fn exception(&self) -> ExceptionClass {
        ExceptionClass(match self.root() {
            LabError::Strategy(e) => strategy_exception(e),
            LabError::Rl(e) => rl_exception(e),
            LabError::Io { .. } => Exception::Os,
            _ => Exception::Value,
        })
    }
}

/// A `strategies` or `polo-lab` error as a Python exception, with the Rust message (which names the
/// file when there is one): a missing file as `FileNotFoundError`, other I/O errors as `OSError`, an
/// object that cannot be copied as `TypeError` (as Python's own copies of uncopyable objects),
/// everything else (bad configuration, bad action, corrupt or wrong-version file) as `ValueError`.
pub fn to_py(error: impl PythonException) -> PyErr {
    let message = error.to_string();
    match error.exception().0 {
        Exception::FileNotFound => PyFileNotFoundError::new_err(message),
        Exception::Os => PyOSError::new_err(message),
        Exception::Type => PyTypeError::new_err(message),
        Exception::Value => PyValueError::new_err(message),
    }
}

/// A `ValueError` with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
