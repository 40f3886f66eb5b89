//! The TD learner over the blocker's options (issue "The learner finds the blocker", item 2): SMDP
//! Sarsa(lambda) with linear features choosing one of the options every k control steps, rewarded
//! only by the offence's goal, started from the interceptor. Design and measurements in
//! `docs/blocker.md`, "The TD learner over the options".

mod chooser;
mod config;
mod feature_map;
mod learner;
mod option_sarsa;

pub use chooser::{SarsaChooser, win_reward};
pub use config::{MAX_FINAL_Z, SarsaOptionsConfig};
pub use feature_map::{FeatureMap, MAX_TILE_RESOLUTION, TdFeatures};
pub use learner::{FinalPick, SARSA_OPTIONS_FILE, SarsaOptionsLearner, TRAINING_SEED_SPAN};
pub use option_sarsa::OptionSarsa;
