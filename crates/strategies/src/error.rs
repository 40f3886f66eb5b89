//! The crate's error type.
//!
//! Every variant carries the values a caller needs to react to it (the parameter's name and value, the
//! fish, the seed, the file), so the message is built once, here, by `Display`, and callers match on
//! the variant instead of parsing text.

use std::path::PathBuf;

use polo_sim::FishCommand;

use crate::frame::Vec2;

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

    // --- configuration -------------------------------------------------------------------------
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
    /// A gait level is above its maximum.
    #[error("invalid {name} {value}: expected a level of at most {max}")]
    LevelTooHigh {
        /// The setting's name.
        name: &'static str,
        /// The rejected level.
        value: u8,
        /// The largest allowed level.
        max: u8,
    },
    /// Two settings that must be ordered are not (`lower` must not exceed `upper`).
    #[error("{lower} {lower_value} exceeds {upper} {upper_value}")]
    Misordered {
        /// The setting that must be the smaller.
        lower: &'static str,
        /// Its value.
        lower_value: f64,
        /// The setting that must be the larger.
        upper: &'static str,
        /// Its value.
        upper_value: f64,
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

    // --- input ----------------------------------------------------------------------------------
    /// An input (pose, point, observation, reward setting) holds NaN or an infinity.
    #[error("non-finite {what}: {value}")]
    NonFinite {
        /// What the input is.
        what: &'static str,
        /// The input as printed (`{:?}`), since inputs are of many types.
        value: String,
    },
    /// The disk lies on its target, so the disk frame has no direction.
    #[error("disk {disk} coincides with its target {target}")]
    CoincidentPoints {
        /// The disk centre (m).
        disk: Vec2,
        /// The target point (m).
        target: Vec2,
    },
    /// A list or buffer has the wrong number of entries.
    #[error("{what} has {got} entries, expected {expected}")]
    WrongLength {
        /// What the list is.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The required length.
        expected: usize,
    },
    /// An action index is outside its action set.
    #[error("{what} {action} is not one of 0..{count}")]
    ActionOutOfRange {
        /// Whose action (`blocker action`, `fish 0: primitive action`, ...).
        what: &'static str,
        /// The rejected index.
        action: usize,
        /// The number of actions.
        count: usize,
    },
    /// A scripted gait command is outside the gait table.
    #[error(
        "fish {fish}: command speed level {speed_level} / turn level {turn_level} outside 0..={} / 0..={}",
        FishCommand::MAX_SPEED,
        FishCommand::SHARPEST_RIGHT
    )]
    CommandOutOfRange {
        /// The fish index.
        fish: usize,
        /// The speed level given.
        speed_level: u8,
        /// The turn level given.
        turn_level: u8,
    },
    /// A control of a kind the fish does not take.
    #[error("fish {fish}: {reason}")]
    WrongControl {
        /// The fish index.
        fish: usize,
        /// Which controls the fish takes instead.
        reason: &'static str,
    },
    /// A blocker heading change outside the sharpest turn.
    #[error("blocker heading change {change} rad is not finite or outside [{low}, {high}]")]
    HeadingChangeOutOfRange {
        /// The change given (rad).
        change: f64,
        /// The smallest allowed change (rad).
        low: f64,
        /// The largest allowed change (rad).
        high: f64,
    },
    /// An observation order that is not a permutation of the three fish.
    #[error("observation order {order:?} is not a permutation of 0, 1, 2")]
    ObservationOrder {
        /// The order given.
        order: [usize; 3],
    },
    /// Something that a copy needs cannot be copied.
    #[error("{what} cannot be copied")]
    NotCopyable {
        /// What cannot be copied.
        what: &'static str,
    },
    /// A [`crate::Match`] was stepped after its trial ended.
    #[error("the trial is over: reset the match before stepping it again")]
    MatchOver,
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

    // --- policies and brains ---------------------------------------------------------------------
    /// A blocker kind that plays a policy was asked for without one.
    #[error("the {kind} blocker needs a policy")]
    PolicyMissing {
        /// The blocker kind.
        kind: &'static str,
    },
    /// A policy learned for another gate position.
    #[error(
        "policy was learned for the gate at {policy}, but this game's gate is at {game} (another tank \
         length or a mirrored gate)"
    )]
    GateMismatch {
        /// The policy's gate (m).
        policy: Vec2,
        /// The game's gate (m).
        game: Vec2,
    },
    /// A Q table of the wrong shape for a blocker policy.
    #[error(
        "a policy needs a {expected_states} x {expected_actions} table, got {states} x {actions}"
    )]
    TableShape {
        /// The table's states.
        states: usize,
        /// The table's actions.
        actions: usize,
        /// The required states.
        expected_states: usize,
        /// The required actions.
        expected_actions: usize,
    },

    // --- files ------------------------------------------------------------------------------------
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
        source: Box<StrategyError>,
    },
    /// A training run folder (or one of its checkpoints) cannot be used as asked.
    #[error("run folder {}: {problem}", folder.display())]
    RunFolder {
        /// The run folder, or the checkpoint file for the problems of one checkpoint.
        folder: PathBuf,
        /// What is wrong.
        problem: RunFolderProblem,
    },

    // --- threads and invariants -------------------------------------------------------------------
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

    /// A [`StrategyError::InvalidParameter`].
    pub(crate) fn parameter(name: &'static str, value: f64, expected: &'static str) -> Self {
        StrategyError::InvalidParameter {
            name,
            value,
            expected,
        }
    }

    /// A [`StrategyError::NonFinite`] showing `value` with `{:?}`.
    pub(crate) fn non_finite(what: &'static str, value: impl std::fmt::Debug) -> Self {
        StrategyError::NonFinite {
            what,
            value: format!("{value:?}"),
        }
    }

    /// A [`StrategyError::RunFolder`].
    pub(crate) fn run_folder(folder: &std::path::Path, problem: RunFolderProblem) -> Self {
        StrategyError::RunFolder {
            folder: folder.to_path_buf(),
            problem,
        }
    }

    /// A [`StrategyError::Io`].
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        StrategyError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Refuses, as [`StrategyError::InvalidParameter`] with `expected`, the first of the named `values`
/// that is not finite or for which `ok` is false: the one range check of the configurations.
pub(crate) fn check_each(
    values: &[(&'static str, f64)],
    ok: impl Fn(f64) -> bool,
    expected: &'static str,
) -> Result<(), StrategyError> {
    match values.iter().find(|(_, v)| !(v.is_finite() && ok(*v))) {
        Some(&(name, value)) => Err(StrategyError::parameter(name, value, expected)),
        None => Ok(()),
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = StrategyError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_value_and_the_rule() {
        let e = StrategyError::parameter("orbit_radius", -1.0, "finite and > 0 m");
        assert_eq!(
            e.to_string(),
            "invalid orbit_radius -1: expected finite and > 0 m"
        );
        let e = StrategyError::run_folder(
            std::path::Path::new("runs/a"),
            RunFolderProblem::NotAReplica { seed: 7 },
        );
        assert_eq!(
            e.to_string(),
            "run folder runs/a: seed 7 is not a replica of this run"
        );
    }

    #[test]
    fn check_each_names_the_first_bad_value_nan_included() {
        let positive = |v: f64| v > 0.0;
        assert!(check_each(&[("a", 1.0), ("b", 2.0)], positive, "> 0").is_ok());
        for bad in [f64::NAN, f64::INFINITY, -1.0] {
            let err =
                check_each(&[("a", 1.0), ("b", bad), ("c", -2.0)], positive, "> 0").unwrap_err();
            assert!(
                matches!(err, StrategyError::InvalidParameter { name: "b", .. }),
                "{err}"
            );
        }
    }

    #[test]
    fn in_file_wraps_once_and_root_unwraps() {
        let path = std::path::Path::new("x.bin");
        let e = StrategyError::Corrupt {
            what: "checkpoint",
            reason: "history out of order",
        }
        .in_file(path)
        .in_file(path);
        assert_eq!(
            e.to_string(),
            "x.bin: corrupt checkpoint: history out of order"
        );
        assert!(matches!(e.root(), StrategyError::Corrupt { .. }));
    }
}
