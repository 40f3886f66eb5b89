//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong in `rl`: bad parameters, bad indices, bad files.
///
/// Library code never panics on user input; it returns one of these instead.
#[derive(Debug, thiserror::Error)]
pub enum RlError {
    /// A table was asked for with zero states or zero actions, or a shape too large to allocate.
    #[error("invalid table shape {states} states x {actions} actions: {reason}")]
    InvalidShape {
        /// Requested number of states.
        states: usize,
        /// Requested number of actions.
        actions: usize,
        /// Why the shape is rejected.
        reason: &'static str,
    },
    /// A state index is outside the table.
    #[error("state index {index} out of range (table has {states} states)")]
    StateOutOfRange {
        /// The offending index.
        index: usize,
        /// Number of states in the table.
        states: usize,
    },
    /// An action index is outside the table.
    #[error("action index {index} out of range (table has {actions} actions)")]
    ActionOutOfRange {
        /// The offending index.
        index: usize,
        /// Number of actions in the table.
        actions: usize,
    },
    /// A fuzzy activation is malformed (empty, negative or non-finite weight, weights not summing to 1,
    /// duplicate state index).
    #[error("invalid activation: {0}")]
    InvalidActivation(String),
    /// The action does not fit the algorithm or the activation (e.g. a crisp algorithm was given local
    /// actions, or the number of local actions differs from the number of active states).
    #[error("action does not match: {0}")]
    ActionMismatch(String),
    /// A numeric parameter or input is NaN, infinite or outside its allowed range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range or the rule broken.
        reason: &'static str,
    },
    /// An update would have produced a NaN or infinite value; the table was left unchanged.
    #[error("non-finite TD error {td_error} (table left unchanged)")]
    NonFiniteUpdate {
        /// The rejected TD error.
        td_error: f64,
    },
    /// A SARSA transition that does not end the episode carries no next action.
    #[error("SARSA needs the next action for a non-terminal transition")]
    MissingNextAction,
    /// The file to load does not exist.
    #[error("file not found: {}", path.display())]
    FileMissing {
        /// The missing path.
        path: PathBuf,
    },
    /// The file ends before the header or the payload it announces.
    #[error("file truncated: {found} bytes, expected {expected}")]
    Truncated {
        /// Bytes needed.
        expected: u64,
        /// Bytes present.
        found: u64,
    },
    /// The file was written by an incompatible format version.
    #[error("unsupported file format version {found} (this build reads version {expected})")]
    WrongVersion {
        /// Version stored in the file.
        found: u32,
        /// Version this build understands.
        expected: u32,
    },
    /// The file holds a learner of another shape than the caller expects.
    #[error(
        "wrong table shape: file has {found_states} x {found_actions}, expected {expected_states} x {expected_actions}"
    )]
    WrongShape {
        /// States in the file.
        found_states: u64,
        /// Actions in the file.
        found_actions: u64,
        /// States expected.
        expected_states: u64,
        /// Actions expected.
        expected_actions: u64,
    },
    /// The file is damaged: bad magic, checksum mismatch, undecodable or inconsistent payload.
    #[error("corrupt file: {0}")]
    Corrupt(String),
    /// An operating-system I/O error while reading or writing a file.
    #[error("I/O error on {}: {source}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Encoding the learner failed (should not happen for valid learners).
    #[error("encoding failed: {0}")]
    Encode(String),
    /// A file is larger than its kind allows: refused before it is read in full.
    #[error("{what} file larger than {limit} bytes")]
    TooLarge {
        /// What the file holds.
        what: &'static str,
        /// The largest size accepted (bytes).
        limit: u64,
    },
    /// A list has another length than the one it must match (scores per candidate, features per
    /// dimension, ...).
    #[error("{what}: {found} given, {expected} expected")]
    LengthMismatch {
        /// What the list holds.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A set that must hold at least one element is empty (no dimensions, no candidates, no samples).
    #[error("{0}: at least one is needed")]
    Empty(&'static str),
    /// A box dimension with a non-finite bound or `lo > hi`.
    #[error("invalid bounds [{lo}, {hi}] in dimension {dimension}: need finite lo <= hi")]
    InvalidBounds {
        /// The offending dimension.
        dimension: usize,
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
    /// An optimiser was asked for candidates after its budget of trial-equivalents was spent.
    #[error("budget of {limit} trial-equivalents spent")]
    BudgetSpent {
        /// The budget's limit (trial-equivalents).
        limit: f64,
    },
    /// Scores were told to an optimiser that has no candidates waiting for them (`tell` without `ask`).
    #[error("no candidates are waiting for scores: call ask() first")]
    NothingAsked,
    /// An error about the contents of a file, with the file's path.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file concerned.
        path: PathBuf,
        /// What is wrong with it.
        #[source]
        source: Box<RlError>,
    },
}

impl RlError {
    /// This error attributed to the file at `path` (errors that already name their path are kept).
    pub fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            e @ (RlError::Io { .. } | RlError::FileMissing { .. } | RlError::InFile { .. }) => e,
            e => RlError::InFile {
                path: path.to_path_buf(),
                source: Box::new(e),
            },
        }
    }

    /// The error itself, without the [`RlError::InFile`] wrappers that name its file.
    pub fn root(&self) -> &RlError {
        match self {
            RlError::InFile { source, .. } => source.root(),
            e => e,
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = RlError> = std::result::Result<T, E>;

/// Checks that `value` is finite and within `[min, max]`.
pub(crate) fn check_range(
    name: &'static str,
    value: f64,
    min: f64,
    max: f64,
    reason: &'static str,
) -> Result<()> {
    if !value.is_finite() {
        return Err(RlError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        });
    }
    if value < min || value > max {
        return Err(RlError::InvalidParameter {
            name,
            value,
            reason,
        });
    }
    Ok(())
}
