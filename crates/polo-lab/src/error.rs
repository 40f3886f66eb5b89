//! The lab's error type.
//!
//! Every variant carries the values a caller needs to react to it (the parameter's name and value, the
//! seed, the file, the run folder), so the message is built once, here, by `Display`, and callers
//! match on the variant instead of parsing text. Errors of the game itself arrive wrapped, unchanged,
//! as [`LabError::Strategy`]; a setting the lab checks (a schedule, a selection, a count of trials)
//! is refused with the lab's own variant of the same name.

use std::path::PathBuf;

use strategies::StrategyError;

/// Everything that can go wrong in the experiment machinery: the game's errors, bad training,
/// selection and evaluation settings, damaged checkpoints and run folders, lost worker threads.
///
/// Library code never panics on user input; it returns one of these instead.
#[derive(Debug, thiserror::Error)]
pub enum LabError {
    /// The game (a brain, a policy, a trial) refused its input or failed.
    #[error(transparent)]
    Strategy(#[from] StrategyError),
    /// A learner, table or learner file was rejected.
    #[error(transparent)]
    Rl(#[from] rl::RlError),

    /// A numeric setting is NaN, infinite or outside its allowed range.
    #[error("invalid {name} {value}: expected {expected}")]
    InvalidParameter {
        /// The setting's name (`reward.goal`, `orbit_radius`, ...).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words (`finite and > 0 m`).
        expected: &'static str,
    },
    /// A numeric setting exceeds a bound that is itself a named constant.
    #[error("invalid {name} {value}: expected finite and at most {max:e} in magnitude")]
    TooLarge {
        /// The setting's name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The largest allowed magnitude.
        max: f64,
    },
    /// A decaying schedule's `START:END` range rises (it would silently stay at START).
    #[error("invalid {name} {end}: END must be at most START {start} (the schedule decays)")]
    RisingDecay {
        /// The schedule's name (`alpha`, `temperature`).
        name: &'static str,
        /// The range's start.
        start: f64,
        /// The range's end.
        end: f64,
    },
    /// A count that must be at least 1 (steps, trials, threads) is zero.
    #[error("{name} must be at least 1")]
    ZeroCount {
        /// The count's name.
        name: &'static str,
    },
    /// A textual choice (preset, blocker kind, rule extraction, schedule range) is not one of the
    /// accepted forms.
    #[error("unknown {what} `{given}` (expected {expected})")]
    UnknownChoice {
        /// What was being chosen (`preset`, `blocker`, ...).
        what: &'static str,
        /// The text given.
        given: String,
        /// The accepted forms, in words.
        expected: &'static str,
    },
    /// A value that must be a number is not one.
    #[error("{name} `{text}` is not a number: {source}")]
    NotANumber {
        /// The value's name.
        name: &'static str,
        /// The text given.
        text: String,
        /// Why it does not parse.
        #[source]
        source: std::num::ParseFloatError,
    },

    /// An input (pose, point, observation, reward setting) holds NaN or an infinity.
    #[error("non-finite {what}: {value}")]
    NonFinite {
        /// What the input is.
        what: &'static str,
        /// The input as printed (`{:?}`), since inputs are of many types.
        value: String,
    },
    /// A collection that needs at least one element is empty.
    #[error("{what} is empty")]
    Empty {
        /// What the collection is.
        what: &'static str,
    },
    /// A seed range holds no seed.
    #[error("empty seed range {start}..{end}")]
    SeedRange {
        /// First seed.
        start: u64,
        /// One past the last seed.
        end: u64,
    },
    /// More trials than one evaluation or selection plays ([`crate::evaluation::MAX_TRIALS`]): a
    /// mistyped count fails here instead of exhausting memory on the per-trial results.
    #[error("{what}: {trials} trials, at most {max}")]
    TooManyTrials {
        /// What would have played them.
        what: &'static str,
        /// Trials asked for.
        trials: u64,
        /// The limit.
        max: u64,
    },
    /// A seed is listed twice.
    #[error("seed {seed} is given more than once")]
    DuplicateSeed {
        /// The repeated seed.
        seed: u64,
    },
    /// Two result lists to be paired have different lengths (or are empty).
    #[error("a paired comparison needs the same non-empty seeds ({first} vs {second} trials)")]
    Unpaired {
        /// Trials of the first blocker.
        first: usize,
        /// Trials of the second blocker.
        second: usize,
    },
    /// Two paired trials were played on different seeds.
    #[error("paired trials must share seeds: {first} vs {second}")]
    SeedMismatch {
        /// Seed of the first blocker's trial.
        first: u64,
        /// Seed of the second blocker's trial.
        second: u64,
    },
    /// A trend line through points that all share one x value.
    #[error("trend line needs at least two distinct x values")]
    NoSpread,
    /// A computation on finite inputs left the range of `f64` (values near `f64::MAX`), so its result
    /// would be infinite or NaN.
    #[error("{what} overflows: the values are too large for f64 arithmetic")]
    Overflow {
        /// What was being computed (`trend line fit`, ...).
        what: &'static str,
    },

    /// A file's contents are well-formed but inconsistent (a checkpoint whose learner does not fit
    /// its configuration, a history out of order).
    #[error("corrupt {what}: {reason}")]
    Corrupt {
        /// The kind of file.
        what: &'static str,
        /// What is inconsistent.
        reason: &'static str,
    },
    /// A file written in a format this build does not read.
    #[error("{what} format {found} (this build reads {expected}{hint})")]
    Version {
        /// The kind of file.
        what: &'static str,
        /// The format in the file.
        found: u32,
        /// The format this build reads.
        expected: u32,
        /// Advice on what to do instead (empty or starting with `; `).
        hint: &'static str,
    },
    /// A text file (the run manifest) does not parse.
    #[error("not a {what}: {source}")]
    Decode {
        /// The kind of file.
        what: &'static str,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A value could not be encoded.
    #[error("cannot encode the {what}: {source}")]
    Encode {
        /// What was being encoded.
        what: &'static str,
        /// The encoder's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The run manifest's replica records do not list its seeds.
    #[error("replica records {recorded:?} do not match the seeds {seeds:?}")]
    ReplicaRecords {
        /// The seeds of the records.
        recorded: Vec<u64>,
        /// The run's seeds.
        seeds: Vec<u64>,
    },
    /// A replica's configuration no longer hashes to its recorded digest.
    #[error(
        "the configuration of seed {seed} does not match its recorded digest (edited config.json?)"
    )]
    DigestMismatch {
        /// The replica's seed.
        seed: u64,
    },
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
        source: Box<LabError>,
    },
    /// A training run folder (or one of its checkpoints) cannot be used as asked.
    #[error("run folder {}: {problem}", folder.display())]
    RunFolder {
        /// The run folder, or the checkpoint file for the problems of one checkpoint.
        folder: PathBuf,
        /// What is wrong.
        problem: RunFolderProblem,
    },

    /// A worker thread panicked; its results are lost.
    #[error("a {task} thread panicked")]
    WorkerPanicked {
        /// What the thread was doing (`training`, `evaluation`).
        task: &'static str,
    },
    /// An internal invariant does not hold (a bug, not bad input).
    #[error("internal error: {0}")]
    Internal(&'static str),
}

/// Why a training run folder cannot be used; the `Display` text is the reason shown to the user.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RunFolderProblem {
    /// The path exists and is a file.
    #[error("exists and is not a folder")]
    NotAFolder,
    /// Resume was asked for a path that is no folder.
    #[error("is not a folder: nothing to resume")]
    NothingToResume,
    /// A new run was asked for in a folder that holds another run.
    #[error(
        "holds another run's files ({}): pass --resume to continue that run, --overwrite to replace \
         it, or another --out",
        files.join(", ")
    )]
    ForeignFiles {
        /// The run files found.
        files: Vec<String>,
    },
    /// The run is finished.
    #[error("the run has finished: nothing to resume")]
    Finished,
    /// Some replicas have no checkpoint.
    #[error(
        "cannot resume: missing {} (the run was stopped before every replica had a checkpoint)",
        files.join(", ")
    )]
    MissingCheckpoints {
        /// The missing checkpoint files.
        files: Vec<String>,
    },
    /// A seed that is not one of the run's replicas.
    #[error("seed {seed} is not a replica of this run")]
    NotAReplica {
        /// The seed.
        seed: u64,
    },
    /// A replica was asked to finish before its last trial.
    #[error("replica {seed} has not finished")]
    Unfinished {
        /// The replica's seed.
        seed: u64,
    },
    /// Another process holds the folder's lock.
    #[error("in use by another training process (it holds {})", lock.display())]
    Busy {
        /// The lock file.
        lock: PathBuf,
    },
    /// A checkpoint file of no replica of the run.
    #[error(
        "{name} is not a checkpoint of this run (seeds {seeds:?}): remove it or resume its own run"
    )]
    StrayCheckpoint {
        /// The file name.
        name: String,
        /// The run's seeds.
        seeds: Vec<u64>,
    },
    /// A checkpoint written by another run.
    #[error(
        "belongs to run {found}, not to this folder's run {expected} (a stale checkpoint of an earlier \
         run?)"
    )]
    ForeignCheckpoint {
        /// The checkpoint's run id.
        found: String,
        /// The folder's run id.
        expected: String,
    },
    /// A checkpoint holding another replica than its name says.
    #[error("holds the replica of seed {found}, not of seed {named} as its name says")]
    RenamedCheckpoint {
        /// The seed inside.
        found: u64,
        /// The seed of the name.
        named: u64,
    },
    /// A checkpoint trained with another configuration than the manifest's.
    #[error("was trained with another configuration than config.json's for seed {seed}")]
    ReconfiguredCheckpoint {
        /// The replica's seed.
        seed: u64,
    },
}

impl LabError {
    /// This error attributed to the file at `path` (errors that already name a path are kept; a game
    /// error is attributed inside its own type, so its message reads the same).
    pub fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            LabError::Strategy(e) => LabError::Strategy(e.in_file(path)),
            e @ (LabError::Io { .. }
            | LabError::InFile { .. }
            | LabError::RunFolder { .. }
            | LabError::Rl(
                rl::RlError::InFile { .. }
                | rl::RlError::Io { .. }
                | rl::RlError::FileMissing { .. },
            )) => e,
            e => LabError::InFile {
                path: path.to_path_buf(),
                source: Box::new(e),
            },
        }
    }

    /// The error itself, without the wrappers that name its file.
    pub fn root(&self) -> &LabError {
        match self {
            LabError::InFile { source, .. } => source.root(),
            e => e,
        }
    }

    /// A [`LabError::InvalidParameter`].
    pub(crate) fn parameter(name: &'static str, value: f64, expected: &'static str) -> Self {
        LabError::InvalidParameter {
            name,
            value,
            expected,
        }
    }

    /// A [`LabError::NonFinite`] showing `value` with `{:?}`.
    pub(crate) fn non_finite(what: &'static str, value: impl std::fmt::Debug) -> Self {
        LabError::NonFinite {
            what,
            value: format!("{value:?}"),
        }
    }

    /// A [`LabError::RunFolder`].
    pub(crate) fn run_folder(folder: &std::path::Path, problem: RunFolderProblem) -> Self {
        LabError::RunFolder {
            folder: folder.to_path_buf(),
            problem,
        }
    }

    /// A [`LabError::Io`].
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        LabError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Refuses, as [`LabError::InvalidParameter`] with `expected`, the first of the named `values` that
/// is not finite or for which `ok` is false.
pub(crate) fn check_each(
    values: &[(&'static str, f64)],
    ok: impl Fn(f64) -> bool,
    expected: &'static str,
) -> Result<(), LabError> {
    match values.iter().find(|(_, v)| !(v.is_finite() && ok(*v))) {
        Some(&(name, value)) => Err(LabError::parameter(name, value, expected)),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_folder_messages_name_the_folder_and_the_problem() {
        let e = LabError::run_folder(
            std::path::Path::new("runs/a"),
            RunFolderProblem::NotAReplica { seed: 7 },
        );
        assert_eq!(
            e.to_string(),
            "run folder runs/a: seed 7 is not a replica of this run"
        );
    }

    #[test]
    fn in_file_wraps_once_and_root_unwraps() {
        let path = std::path::Path::new("x.bin");
        let e = LabError::Corrupt {
            what: "checkpoint",
            reason: "history out of order",
        }
        .in_file(path)
        .in_file(path);
        assert_eq!(
            e.to_string(),
            "x.bin: corrupt checkpoint: history out of order"
        );
        assert!(matches!(e.root(), LabError::Corrupt { .. }));
    }

    #[test]
    fn game_errors_keep_their_message_and_their_file() {
        let path = std::path::Path::new("p.bin");
        let e = LabError::from(StrategyError::ZeroCount { name: "steps" }).in_file(path);
        assert_eq!(e.to_string(), "p.bin: steps must be at least 1");
        match e.root() {
            LabError::Strategy(inner) => {
                assert!(matches!(inner.root(), StrategyError::ZeroCount { .. }))
            }
            other => panic!("expected a game error, got {other:?}"),
        }
    }

    #[test]
    fn check_each_names_the_first_bad_value_nan_included() {
        let positive = |v: f64| v > 0.0;
        assert!(check_each(&[("a", 1.0), ("b", 2.0)], positive, "> 0").is_ok());
        for bad in [f64::NAN, f64::INFINITY, -1.0] {
            let err =
                check_each(&[("a", 1.0), ("b", bad), ("c", -2.0)], positive, "> 0").unwrap_err();
            assert!(
                matches!(err, LabError::InvalidParameter { name: "b", .. }),
                "{err}"
            );
        }
    }
}
