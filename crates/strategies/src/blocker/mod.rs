//! The blocker, the learned role of the offence (paper section IV).
//!
//! - [`state`]: blocker and defender in the disk frame, fuzzified into 72 x 72 = 5184 joint states.
//! - [`blocking_point`](mod@blocking_point): the defender's blocking point, which the reward, the heading actions and the
//!   interceptor aim at, and its shift toward the disk's side.
//! - [`heading`]: the five fuzzy heading changes SHARP-LEFT .. SHARP-RIGHT and their gait commands.
//! - [`learning`]: the learning blocker (crisp or fuzzy Q-learning, held decisions, shaping, n-step).
//! - the reinforcement signal of section IV-B item 4 lives in [`crate::reward`] (re-exported here).
//! - [`controller`]: the Mamdani min + centroid controller built from the learned greedy actions.
//! - [`policy`]: the learned greedy table and its settings, saved and loaded as a checked file.
//! - [`variants`]: a parametric family of hand-written blockers around the interceptor (`cargo xtask
//!   probe`).
//! - [`support`]: the support mode (push the disk while the defender is far from it).
//! - [`options`]: options (BLOCK, PUSH, SHADOW, SCREEN, HOLD) chosen every k control steps from a few
//!   continuous features, by a fixed option or a Takagi-Sugeno rule table; the options policy file.
//! - [`brains`]: the learning blocker, the controller blocker and the baselines (none, random, hand-coded).
//!
//! How the blocker is trained and how the end of training selects its policy is `polo-lab`'s.
//!
//! See `docs/blocker.md` for the choices the paper leaves open.

pub mod blocking_point;
pub mod brains;
pub mod controller;
pub mod heading;
pub mod learning;
pub mod options;
pub mod policy;
pub mod shipped;
pub mod state;
pub mod support;
pub mod variants;

pub use crate::reward::{
    CrossingDebounce, RewardConfig, RewardEvents, RewardScene, RewardTerms, RewardTracker,
    approach_potential, scene_reward, scene_reward_terms, step_reward, step_reward_terms,
};
pub use blocking_point::{
    REWARD_BLOCK_AHEAD, STEERING_BLOCK_AHEAD, blocking_point, toward_disk_side,
};
pub use brains::{
    BlockerKind, ControllerBlocker, IdleBlocker, InterceptorBlocker, InterceptorConfig,
    RandomBlocker, RewardMeter, SHUFFLE_SEED, command_for, command_toward, command_toward_shifted,
    make_brain, observation_inputs,
};
pub use controller::{BlockerController, heading_change_variable};
pub use heading::{ActionReference, BLOCKER_ACTIONS, HeadingAction, HeadingActionConfig};
pub use learning::{Credit, LearningBlocker, LearningSetup, TrialRewards, Variant};
pub use options::{
    BlockerOption, Choice, DecisionRecord, FixedOption, OptionChooser, OptionFeatures, OptionSet,
    OptionsBlocker, OptionsConfig, OptionsPolicy, ParameterBox, PartitionConfig, RulePartition,
    TsMode, TsOptionController,
};
pub use policy::{POLICY_FILE_KIND, Policy, RuleBuilding};
pub use shipped::{SHIPPED_POLICY_BYTES, SHIPPED_SEED, SHIPPED_TRIALS, shipped_policy};
pub use state::{
    BlockerFrame, JOINT_STATES, ORIENTATION_STATES, POSITION_STATES, ROBOT_STATES, StateConfig,
    StateEncoder,
};
pub use support::SupportMode;
pub use variants::{InterceptorVariant, VariantBlocker};
