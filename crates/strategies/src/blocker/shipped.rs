//! The learned blocker shipped with the crate, so the main job plays a learned blocker on a fresh
//! clone without training first.
//!
//! The file is exactly what `cargo xtask train` writes with its defaults (`polo-lab`'s
//! `shipped_train_config`: the default preset, [`SHIPPED_TRIALS`] trials, seed [`SHIPPED_SEED`], the
//! default game), and `polo-lab`'s `tests/shipped_policy.rs` re-trains it and compares the bytes. How
//! to re-train it belongs to the experiment machinery; the bytes and their loader belong here, so the
//! game plays the shipped blocker without the lab.

use crate::blocker::Policy;
use crate::error::StrategyError;

/// The shipped policy file (`crates/strategies/policies/default-blocker.bin`, about 10 kB).
pub const SHIPPED_POLICY_BYTES: &[u8] = include_bytes!("../../policies/default-blocker.bin");
/// Training seed of the shipped policy.
pub const SHIPPED_SEED: u64 = 1;
/// Trials of the shipped policy's training run (the paper's scale).
pub const SHIPPED_TRIALS: usize = 1000;

/// The shipped policy, checked.
///
/// # Errors
/// Only if the shipped file were damaged (tests guard against it).
pub fn shipped_policy() -> Result<Policy, StrategyError> {
    Policy::from_bytes(SHIPPED_POLICY_BYTES)
}
