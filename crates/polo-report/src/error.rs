//! Errors of the report writers.

use std::path::PathBuf;

/// What can go wrong while building or writing a report (figure, table, replay).
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Reading or writing a file failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The game rejected the data (an invalid policy, ...).
    #[error(transparent)]
    Strategy(#[from] strategies::StrategyError),
    /// The experiment machinery rejected the data (a degenerate trend line, ...).
    #[error(transparent)]
    Lab(#[from] polo_lab::LabError),
    /// The data to report is unusable (empty, NaN, mismatched lengths, ...).
    #[error("invalid report input: {0}")]
    InvalidInput(String),
}

impl ReportError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}
