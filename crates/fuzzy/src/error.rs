//! The crate's error type.

use serde::{Deserialize, Serialize};

/// Everything that can go wrong when building or evaluating a fuzzy system.
///
/// Constructors validate their parameters and return one of these instead of panicking or producing NaN.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[non_exhaustive]
pub enum FuzzyError {
    /// A parameter is NaN or infinite where a finite number is needed.
    #[error("{what}: parameter `{name}` must be finite, got {value}")]
    NotFinite {
        /// The object being built, e.g. "triangle".
        what: String,
        /// The parameter's name.
        name: String,
        /// The offending value.
        value: f64,
    },
    /// Parameters are individually valid but inconsistent (unordered, degenerate, out of range).
    #[error("{what}: {reason}")]
    InvalidParameters {
        /// The object being built.
        what: String,
        /// What is wrong, in words.
        reason: String,
    },
    /// A collection is too small (e.g. a partition with one term).
    #[error("{what} needs at least {min} elements, got {got}")]
    TooFew {
        /// The collection.
        what: String,
        /// The smallest accepted size.
        min: usize,
        /// The size given.
        got: usize,
    },
    /// An index (term, variable, cell) points past the end of its collection.
    #[error("{what} index {index} is out of range (length {len})")]
    IndexOutOfRange {
        /// What the index refers to.
        what: String,
        /// The index given.
        index: usize,
        /// The collection's length.
        len: usize,
    },
    /// The number of inputs (or of per-cell entries) does not match what the system expects.
    #[error("{what}: expected {expected} values, got {got}")]
    LengthMismatch {
        /// What was counted.
        what: String,
        /// The expected count.
        expected: usize,
        /// The count given.
        got: usize,
    },
    /// An input value is NaN.
    #[error("input {index} is NaN")]
    NanInput {
        /// Position of the input.
        index: usize,
    },
    /// Two terms or variables share a name.
    #[error("duplicate name `{name}` in {what}")]
    DuplicateName {
        /// Where the clash is.
        what: String,
        /// The repeated name.
        name: String,
    },
    /// A name (variable or term) was not found.
    #[error("unknown {what} `{name}`")]
    UnknownName {
        /// The kind of thing looked up.
        what: String,
        /// The name looked up.
        name: String,
    },
    /// A FuzzyLite Language (FLL) text could not be read.
    #[error("FLL line {line}, column {column}: {message}")]
    Fll {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A MATLAB Fuzzy Logic Toolbox `.fis` text could not be read ([`fis`](crate::fis)).
    #[error("FIS line {line}, column {column}: {message}")]
    Fis {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// An IEC 61131-7 Fuzzy Control Language `.fcl` text could not be read ([`fcl`](crate::fcl)).
    #[error("FCL line {line}, column {column}: {message}")]
    Fcl {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
}

impl FuzzyError {
    /// An [`Fll`](Self::Fll) error (the shared parts of every importer give those) as a FIS error.
    pub(crate) fn into_fis(self) -> Self {
        match self {
            Self::Fll {
                line,
                column,
                message,
            } => Self::Fis {
                line,
                column,
                message,
            },
            other => other,
        }
    }

    /// An [`Fll`](Self::Fll) error as an FCL error.
    pub(crate) fn into_fcl(self) -> Self {
        match self {
            Self::Fll {
                line,
                column,
                message,
            } => Self::Fcl {
                line,
                column,
                message,
            },
            other => other,
        }
    }

    pub(crate) fn invalid(what: &str, reason: impl Into<String>) -> Self {
        Self::InvalidParameters {
            what: what.to_owned(),
            reason: reason.into(),
        }
    }

    pub(crate) fn too_few(what: &str, min: usize, got: usize) -> Self {
        Self::TooFew {
            what: what.to_owned(),
            min,
            got,
        }
    }

    pub(crate) fn out_of_range(what: &str, index: usize, len: usize) -> Self {
        Self::IndexOutOfRange {
            what: what.to_owned(),
            index,
            len,
        }
    }

    pub(crate) fn length(what: &str, expected: usize, got: usize) -> Self {
        Self::LengthMismatch {
            what: what.to_owned(),
            expected,
            got,
        }
    }
}

/// Returns `Err(NotFinite)` unless `value` is finite.
pub(crate) fn finite(what: &str, name: &str, value: f64) -> Result<f64, FuzzyError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FuzzyError::NotFinite {
            what: what.to_owned(),
            name: name.to_owned(),
            value,
        })
    }
}

/// Largest accepted magnitude of a range bound: sums of `x mu(x)` over a range (sampled centroids add up to
/// 10^6 such products) stay far from overflow.
pub const MAX_RANGE_MAGNITUDE: f64 = 1e300;

/// Validates a `[min, max]` range with `min < max`, both finite and within [`MAX_RANGE_MAGNITUDE`].
pub(crate) fn check_range(what: &str, min: f64, max: f64) -> Result<(), FuzzyError> {
    finite(what, "min", min)?;
    finite(what, "max", max)?;
    if min.abs().max(max.abs()) > MAX_RANGE_MAGNITUDE {
        return Err(FuzzyError::invalid(
            what,
            format!("range [{min}, {max}] exceeds +-{MAX_RANGE_MAGNITUDE:e}"),
        ));
    }
    if min < max {
        Ok(())
    } else {
        Err(FuzzyError::invalid(
            what,
            format!("range needs min < max, got [{min}, {max}]"),
        ))
    }
}
