//! `strategies`: the team behaviours of water polo 2 vs 1 (paper sections III-V) on top of `polo-sim`,
//! `fuzzy` and `rl`, and the game loop that trains and evaluates them.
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
pub mod player;
pub mod regions;
pub mod reward;

pub mod blocker;
pub mod evaluation;
mod parallel;
pub mod replicas;
pub mod run_folder;
pub mod schedules;
pub mod study;
pub mod training;
pub mod trend;

pub use actions::{
    ActionConfig, PushPhase, push_along, shake_head, steer, swim_to, tail_pat, temporary_goal,
};
pub use attacker::{ActionKind, Attacker, AttackerConfig, Bounds, Decision, Pusher, PusherConfig};
pub use defender::{Defender, DefenderConfig};
pub use env::{Control, Match, MatchStep, StepRewards, TeamRewardConfig};
pub use error::{RunFolderProblem, StrategyError};
pub use frame::{DiskFrame, Vec2, wrap_angle};
pub use game::{DEFAULT_MAX_STEPS, GameConfig, Outcome, TrialReport, run_trial};
pub use player::{ATTACKER, BLOCKER, BlockerBrain, DEFENDER, StepFeedback, TrialEnd};
pub use regions::{Region, RegionConfig};
pub use trend::TrendLine;
