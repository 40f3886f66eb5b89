//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong in `strategies`: bad configuration, bad input, failures of the
/// crates it stands on, and file I/O.
///
/// Library code never panics on user input; it returns one of these instead.
#[derive(Debug, thiserror::Error)]
pub enum StrategyError {
    /// The simulator rejected a configuration or failed.
    #[error(transparent)]
    Sim(#[from] polo_sim::SimError),
    /// A fuzzy partition, variable or controller was rejected.
    #[error(transparent)]
    Fuzzy(#[from] fuzzy::FuzzyError),
    /// A learner, table or learner file was rejected.
    #[error(transparent)]
    Rl(#[from] rl::RlError),
    /// A configuration value is NaN, infinite or outside its allowed range.
    #[error("invalid configuration: {0}")]
    InvalidConfig(String),
    /// A named configuration or command-line value is outside its allowed range.
    #[error("invalid {name} {value}: {reason}")]
    InvalidValue {
        /// The value's name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The rule broken.
        reason: String,
    },
    /// An input (pose, point, observation) is non-finite or geometrically degenerate.
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// An operating-system I/O error while reading or writing a file.
    #[error("I/O error on {}: {source}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// An error about the contents of a file (a policy, a checkpoint, a run folder's manifest), with
    /// the file's path.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file concerned.
        path: PathBuf,
        /// What is wrong with it.
        #[source]
        source: Box<StrategyError>,
    },
    /// A training run folder cannot be used as asked (another run's files, checkpoints that do not
    /// belong together, a lock held by another process); the message names the file or value.
    #[error("run folder {}: {reason}", folder.display())]
    RunFolder {
        /// The run folder.
        folder: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

impl StrategyError {
    /// This error attributed to the file at `path` (errors that already name a path are kept).
    pub fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            e @ (StrategyError::Io { .. }
            | StrategyError::InFile { .. }
            | StrategyError::RunFolder { .. }
            | StrategyError::Rl(
                rl::RlError::InFile { .. }
                | rl::RlError::Io { .. }
                | rl::RlError::FileMissing { .. },
            )) => e,
            e => StrategyError::InFile {
                path: path.to_path_buf(),
                source: Box::new(e),
            },
        }
    }

    /// The error itself, without the wrappers that name its file.
    pub fn root(&self) -> &StrategyError {
        match self {
            StrategyError::InFile { source, .. } => source.root(),
            e => e,
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = StrategyError> = std::result::Result<T, E>;
