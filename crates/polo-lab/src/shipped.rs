//! How the shipped blocker policy (`strategies::blocker::SHIPPED_POLICY_BYTES`) is re-trained:
//! `tests/shipped_policy.rs` runs this configuration and compares the bytes.

use strategies::GameConfig;
use strategies::blocker::{SHIPPED_SEED, SHIPPED_TRIALS};

use crate::training::{Preset, TrainConfig};

/// The training configuration that reproduces the shipped policy bit for bit: [`Preset::Default`],
/// [`SHIPPED_TRIALS`] trials, seed [`SHIPPED_SEED`], the default game (what `cargo xtask train` runs
/// with its defaults).
pub fn shipped_train_config() -> TrainConfig {
    TrainConfig::preset(
        Preset::Default,
        GameConfig::default(),
        SHIPPED_TRIALS,
        SHIPPED_SEED,
    )
}
