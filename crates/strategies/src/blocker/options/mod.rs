//! The blocker's options, their features and the fuzzy option controller (issue 28, items 1 and 3,
//! game side): a decision every k control steps among hand-written behaviours, taken from a few
//! continuous features of what the blocker sees, by a chooser that a learner can fill in.
//!
//! - [`features`]: the features and their fixed ranges.
//! - [`option`], [`option_set`]: the behaviours (BLOCK, PUSH, SHADOW, SCREEN, HOLD) and the menu.
//! - [`behaviour`]: how each option steers, every control step.
//! - [`partition`]: the uniform fuzzy partition of the features, one rule per cell.
//! - [`chooser`], [`decision`]: the chooser interface, the fixed chooser and the decision log.
//! - [`ts_controller`], [`parameter_box`]: the zero-order Takagi-Sugeno controller and its search box.
//! - [`config`], [`options_brain`]: the options blocker.
//! - [`options_policy`], [`options_kind`]: the options policy file, and naming an options blocker
//!   to play.
//!
//! The option set's first option is the interceptor, so a blocker that always chooses it, and each
//! controller's starting point, play the hand-coded interceptor trial for trial (tested). See
//! `docs/blocker.md`, "Options and the fuzzy option controller".
//!
//! ```
//! use strategies::blocker::options::{OptionsConfig, OptionsPolicy, TsMode, TsOptionController};
//! use strategies::game::{GameConfig, run_trial};
//!
//! let game = GameConfig::default();
//! // The continuous controller's starting point: every rule blocks at 0.45 m, no shift.
//! let policy = OptionsPolicy::interceptor(OptionsConfig::default(), TsMode::BlockPoint, &game)?;
//! let bounds = TsOptionController::parameter_box(TsMode::BlockPoint, 64, 10)?;
//! assert!(bounds.contains(policy.controller.params()));
//! let mut brain = policy.brain(&game)?;
//! let report = run_trial(&game, &mut brain, 1, false)?;
//! let decisions = brain.last_trial_decisions();
//! assert_eq!(decisions.iter().map(|d| d.duration).sum::<u32>(), report.steps);
//! # Ok::<(), strategies::StrategyError>(())
//! ```

pub mod behaviour;
pub mod chooser;
pub mod config;
pub mod decision;
pub mod features;
pub mod option;
pub mod option_set;
pub mod options_brain;
pub mod options_kind;
pub mod options_policy;
pub mod parameter_box;
pub mod partition;
pub mod ts_controller;

pub use behaviour::OptionPlayer;
pub use chooser::{FixedOption, OptionChooser};
pub use config::{DEFAULT_DECISION_STEPS, MAX_DECISION_STEPS, OptionsConfig};
pub use decision::{Choice, DecisionRecord};
pub use features::{
    FEATURE_COUNT, FEATURE_NAMES, FEATURE_RANGES, HEADING_FEATURE, OptionFeatures, TANK_DIAGONAL,
};
pub use option::{BlockerOption, MAX_LATERAL, MAX_SCREEN_OFFSET, MAX_STANDOFF, ShadowLine};
pub use option_set::{INTERCEPTOR_OPTION, MAX_OPTIONS, OptionSet};
pub use options_brain::OptionsBlocker;
pub use options_kind::OptionsKind;
pub use options_policy::{OPTIONS_POLICY_FILE_KIND, OptionsPolicy};
pub use parameter_box::ParameterBox;
pub use partition::{MAX_TERMS, PartitionConfig, RulePartition};
pub use ts_controller::{
    LATERAL_RANGE, PREFERENCE_RANGE, STANDOFF_RANGE, TsMode, TsOptionController,
};
