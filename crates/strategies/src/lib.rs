//! `strategies`: the team behaviours of water polo 2 vs 1 (paper sections III-V) on top of `polo-sim`,
//! `fuzzy` and `rl`, and the game loop they play in. Training, selection, evaluation and studies are
//! the experiment machinery of `polo-lab`, a crate above this one.
//!
//! See the workspace `docs/ARCHITECTURE.md` and `docs/strategies.md`.
#![warn(missing_docs)]

pub mod error;

pub mod actions;
pub mod attacker;
pub mod defender;
pub mod env;
pub mod frame;
pub mod game;
pub mod gate;
pub mod player;
pub mod regions;
pub mod reward;

pub mod blocker;

pub use actions::{
    ActionConfig, PushPhase, push_along, shake_head, steer, swim_to, tail_pat, temporary_goal,
};
pub use attacker::{ActionKind, Attacker, AttackerConfig, Bounds, Decision, Pusher, PusherConfig};
pub use defender::{Defender, DefenderConfig};
pub use env::{Control, Match, MatchStep, StepRewards, TeamRewardConfig};
pub use error::StrategyError;
pub use frame::{DiskFrame, Vec2, wrap_angle};
pub use game::{DEFAULT_MAX_STEPS, GameConfig, Outcome, TrialReport, run_trial};
pub use gate::gate_centre;
pub use player::{ATTACKER, BLOCKER, BlockerBrain, DEFENDER, StepFeedback, TrialEnd};
pub use regions::{Region, RegionConfig};
