//! The three players' roles and the interface a blocker brain plays through. Both [`crate::game`] (which
//! runs a trial) and [`crate::blocker`] (which implements brains) use this module; neither imports the
//! other.

use polo_sim::{FishCommand, Observation, Snapshot, StepOutcome};
use rand::rngs::Xoshiro256PlusPlus;

use crate::error::StrategyError;

/// Index of the attacker in the world.
pub const ATTACKER: usize = 0;
/// Index of the blocker in the world.
pub const BLOCKER: usize = 1;
/// Index of the defender in the world.
pub const DEFENDER: usize = 2;

/// How a trial ended, as seen by the brain on the last step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrialEnd {
    /// The offence scored: the step reached a terminal state (no value beyond it).
    Goal,
    /// The step limit cut the trial off: not a terminal state of the task (a learner bootstraps).
    TimeLimit,
}

/// What a brain is told after every control step: the true states before and after it (the reward is
/// computed from these, never from the noisy observations), what happened, and whether the trial ended.
#[derive(Clone, Copy, Debug)]
pub struct StepFeedback<'a> {
    /// The world before the step.
    pub before: &'a Snapshot,
    /// The world after the step; `after.observed` is what players see next.
    pub after: &'a Snapshot,
    /// The step's events.
    pub outcome: &'a StepOutcome,
    /// `Some` on the trial's last step.
    pub end: Option<TrialEnd>,
}

/// What a blocker sees and does each control step (the game owns the World).
pub trait BlockerBrain {
    /// Command for the blocker this control step, from what players observe.
    ///
    /// # Errors
    /// Any error of the brain (for example a learned controller whose inputs are not finite); the game
    /// stops the trial and returns it.
    fn act(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError>;

    /// Called after every step. Only learning brains do anything here.
    ///
    /// # Errors
    /// A learning brain's update error; the game stops the trial and returns it.
    fn feedback(&mut self, _step: &StepFeedback<'_>) -> Result<(), StrategyError> {
        Ok(())
    }

    /// Called once when the trial ends (also after an error), so the brain is ready for the next trial.
    fn end_trial(&mut self) {}

    /// A copy of the brain that continues exactly as it would, or `None` if it cannot be copied (the
    /// default: a learning brain borrows its learner). [`crate::Match`]'s copies use it.
    fn boxed_clone(&self) -> Option<Box<dyn BlockerBrain + Send>> {
        None
    }
}
