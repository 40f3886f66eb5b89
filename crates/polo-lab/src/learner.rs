//! The one interface every learner of the blocker is measured through: a budget in trial-equivalents
//! (every simulated control step counts: training trials, candidate evaluations, branched rollouts,
//! confirmations), and the policy it would ship at any point of that budget.
//!
//! The learning-curve and ladder studies (issue "The learner finds the blocker") put every learner on
//! this one axis, so a learner that evaluates candidates pays for their trials as a TD learner pays for
//! its training trials.

use strategies::BlockerBrain;
use strategies::game::GameConfig;

use crate::error::LabError;

/// Control steps that count as one trial-equivalent: a trial of the default game lasts about this long
/// (a goal after about 1800 of the 3000 allowed steps), so `10^5` trial-equivalents is about `10^5`
/// trials whatever the learner plays.
pub const STEPS_PER_TRIAL_EQUIVALENT: f64 = 1800.0;

/// Trial-equivalents of `steps` simulated control steps.
pub fn trial_equivalents(steps: u64) -> f64 {
    steps as f64 / STEPS_PER_TRIAL_EQUIVALENT
}

/// Checks a budget given to [`BlockerLearner::advance_to`]: finite and not negative.
///
/// # Errors
/// [`LabError::InvalidParameter`] naming the budget.
pub fn check_budget(budget: f64) -> Result<(), LabError> {
    if budget.is_finite() && budget >= 0.0 {
        Ok(())
    } else {
        Err(LabError::parameter(
            "budget",
            budget,
            "finite and >= 0 trial-equivalents",
        ))
    }
}

/// A learner of the blocker, advanced by budget and asked for its current policy.
///
/// Implementations are deterministic: the same configuration and seed give the same policy at the same
/// budget, bit for bit, whatever the thread count.
pub trait BlockerLearner: Send {
    /// A short name for tables, logs and curves (`sarsa-options`, `cem-ts`, `random-ts`, `paper-q`).
    fn name(&self) -> String;

    /// Trial-equivalents used so far (see [`trial_equivalents`]).
    fn used(&self) -> f64;

    /// Learns until at least `budget` trial-equivalents are used; returns at once when already past.
    ///
    /// # Errors
    /// Any error of the game or of the learner.
    fn advance_to(&mut self, budget: f64) -> Result<(), LabError>;

    /// The policy the learner would ship now, as a fresh brain for `game` (no exploration, no
    /// learning while it plays).
    ///
    /// # Errors
    /// A policy that does not fit `game`.
    fn brain(&self, game: &GameConfig) -> Result<Box<dyn BlockerBrain>, LabError>;

    /// One line saying what the current policy is (for the run log and the main job's first line).
    fn describe(&self) -> String;
}
