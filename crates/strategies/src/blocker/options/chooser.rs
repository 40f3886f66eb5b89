//! The interface of whatever chooses the blocker's option at each decision: a fixed option, a fuzzy
//! rule table, or a learner.

use fuzzy::SparseActivation;
use rand::rngs::Xoshiro256PlusPlus;

use crate::blocker::options::decision::{Choice, DecisionRecord};
use crate::blocker::options::features::OptionFeatures;
use crate::blocker::options::option_set::OptionSet;
use crate::error::StrategyError;
use crate::player::{StepFeedback, TrialEnd};

/// Chooses the option an [`OptionsBlocker`](super::OptionsBlocker) plays for its next decision.
pub trait OptionChooser {
    /// Checks that the chooser fits a partition of `rules` rules and a set of `options` options, before
    /// any trial.
    ///
    /// # Errors
    /// [`StrategyError::WrongLength`] or similar when it was built for another shape.
    fn check_fit(&self, _rules: usize, _options: usize) -> Result<(), StrategyError> {
        Ok(())
    }

    /// The option for the next decision, from the `features` of the observation, the partition's active
    /// rules `activation` (rule index, firing strength) and the set `options`. `rng` is the trial's
    /// blocker stream, for choosers that explore.
    ///
    /// # Errors
    /// Any error of the chooser.
    fn choose(
        &mut self,
        features: &OptionFeatures,
        activation: &SparseActivation,
        options: &OptionSet,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<Choice, StrategyError>;

    /// Called after every control step with what the game tells the blocker (a learner accumulates its
    /// reward here).
    ///
    /// # Errors
    /// A learner's error; the game stops the trial.
    fn step_feedback(&mut self, _step: &StepFeedback<'_>) -> Result<(), StrategyError> {
        Ok(())
    }

    /// Called when a decision has run its course, before anything else happens: at the next decision,
    /// just before [`choose`](Self::choose) (`end` `None`), or on the trial's last step (`end`
    /// `Some`: a goal is terminal, the time limit a truncation). `next` are the features of the
    /// observation it ended at (the next decision's, or the trial's last): what an SMDP learner
    /// bootstraps from.
    ///
    /// # Errors
    /// A learner's error; the game stops the trial.
    fn decision_ended(
        &mut self,
        _record: &DecisionRecord,
        _next: &OptionFeatures,
        _end: Option<TrialEnd>,
    ) -> Result<(), StrategyError> {
        Ok(())
    }

    /// Called once when the trial ends.
    fn end_trial(&mut self) {}

    /// A copy that continues exactly as this one would, or `None` (the default) for a chooser that
    /// cannot be copied.
    fn boxed_clone(&self) -> Option<Box<dyn OptionChooser + Send>> {
        None
    }
}

/// The chooser that always picks one option of the set: the fixed-option probes, and with
/// [`INTERCEPTOR_OPTION`](super::INTERCEPTOR_OPTION) the interceptor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FixedOption(pub usize);

impl OptionChooser for FixedOption {
    fn check_fit(&self, _rules: usize, options: usize) -> Result<(), StrategyError> {
        if self.0 < options {
            Ok(())
        } else {
            Err(StrategyError::ActionOutOfRange {
                what: "fixed blocker option",
                action: self.0,
                count: options,
            })
        }
    }

    fn choose(
        &mut self,
        _features: &OptionFeatures,
        _activation: &SparseActivation,
        options: &OptionSet,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<Choice, StrategyError> {
        Ok(Choice {
            option: self.0,
            play: options.get(self.0)?,
        })
    }

    fn boxed_clone(&self) -> Option<Box<dyn OptionChooser + Send>> {
        Some(Box::new(*self))
    }
}
