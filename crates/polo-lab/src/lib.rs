//! `polo-lab`: the experiment machinery of fishpolo, above the game of `strategies`: training the
//! fuzzy-Q blocker (paper "Cooperation of Multiple Fish-like Microrobots Based on Reinforcement
//! Learning", section IV), replicas and their run folders, the end-of-training policy selection,
//! evaluation on held-out seeds with paired comparisons, studies and probes, and the thread pool they
//! share.
//!
//! The dependency rule: `polo-lab` uses `strategies`, never the reverse, so the game reads on its own
//! and new learners grow here. See the workspace `docs/ARCHITECTURE.md`.
#![warn(missing_docs)]

pub mod error;

pub mod evaluation;
pub mod learner;
pub mod option_td;
mod parallel;
mod played;
pub mod replicas;
pub mod run_folder;
pub mod schedules;
pub mod selection;
pub mod shipped;
pub mod study;
pub mod training;
pub mod trend;

// The policy-search learners, the paper-Q learner's wrapper, the ladder and the learning curves.
pub mod curves;
pub mod ladder;
pub mod paper_q_learner;
pub mod policy_search_learner;

pub use error::{LabError, RunFolderProblem};
pub use evaluation::{EvalRow, PairedComparison, TrialResult, evaluate, play, play_brains};
pub use learner::{BlockerLearner, STEPS_PER_TRIAL_EQUIVALENT, check_budget, trial_equivalents};
pub use option_td::{
    FinalPick, OptionSarsa, SarsaChooser, SarsaOptionsConfig, SarsaOptionsLearner, TdFeatures,
};
pub use replicas::train_replicas;
pub use run_folder::RunFolder;
pub use selection::{Candidate, Confirmation, PolicySearch, PolicySelection, select_policy};
pub use shipped::shipped_train_config;
pub use training::{Preset, TrainConfig, Trainer, TrialSummary};
pub use trend::TrendLine;

/// The workspace README's Rust example (using `fuzzy` and `rl` alone), compiled and run as a doc test.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct WorkspaceReadme;
