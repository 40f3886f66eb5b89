//! The crate's error type.
//!
//! Every variant carries the values a caller needs to react to it (the parameter's name and value, the
//! fish, the seed, the file), so the message is built once, here, by `Display`, and callers match on
//! the variant instead of parsing text.

use std::path::PathBuf;

use polo_sim::FishCommand;

// `glam::DVec2` directly, not `crate::frame::Vec2`: `frame` returns this error, so importing from it would
// make `error` and `frame` a cycle.
use glam::DVec2 as Vec2;

/// Everything that can go wrong in the game: bad configuration, bad input, failures of the crates
/// it stands on, and damaged policy files. The experiment machinery (`polo-lab`) has its own error
/// type above this one.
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
    /// A collection that needs at least one element is empty.
    #[error("{what} is empty")]
    Empty {
        /// What the collection is.
        what: &'static str,
    },
    /// Two lists that go together have different lengths.
    #[error("{what}: {first} against {second} entries")]
    LengthMismatch {
        /// What the two lists are.
        what: &'static str,
        /// Entries of the first.
        first: usize,
        /// Entries of the second.
        second: usize,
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
    /// An error about the contents of a file (a policy), with the file's path.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file concerned.
        path: PathBuf,
        /// What is wrong with it.
        #[source]
        source: Box<StrategyError>,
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

impl StrategyError {
    /// This error attributed to the file at `path` (errors that already name a path are kept).
    pub fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            e @ (StrategyError::InFile { .. }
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
        let e = StrategyError::ZeroCount { name: "steps" }
            .in_file(path)
            .in_file(path);
        assert_eq!(e.to_string(), "x.bin: steps must be at least 1");
        assert!(matches!(e.root(), StrategyError::ZeroCount { .. }));
    }
}
