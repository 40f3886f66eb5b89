//! The option chooser an [`OptionsBlocker`](strategies::blocker::options::OptionsBlocker) plays with
//! while the TD learner trains it, or with its frozen greedy copy.

use std::sync::{Arc, Mutex, MutexGuard};

use fuzzy::SparseActivation;
use rand::rngs::Xoshiro256PlusPlus;
use strategies::blocker::options::{
    Choice, DecisionRecord, OptionChooser, OptionFeatures, OptionSet,
};
use strategies::{StepFeedback, StrategyError, TrialEnd};

use crate::option_td::option_sarsa::OptionSarsa;

/// The reward of one control step: 1 on the step the offence scores, 0 otherwise (the goal is the
/// blocker's team's win; the cap ends with no reward).
pub fn win_reward(end: Option<TrialEnd>) -> f64 {
    if end == Some(TrialEnd::Goal) {
        1.0
    } else {
        0.0
    }
}

/// An [`OptionChooser`] over shared [`OptionSarsa`] values: the learner keeps the other handle, so it
/// can take its values back after the trial (the blocker owns its chooser as a trait object).
#[derive(Clone, Debug)]
pub struct SarsaChooser {
    values: Arc<Mutex<OptionSarsa>>,
}

impl SarsaChooser {
    /// A chooser playing `values` (learning or frozen, as they are).
    pub fn new(values: Arc<Mutex<OptionSarsa>>) -> Self {
        Self { values }
    }

    /// A chooser owning `values` alone (for a frozen greedy brain).
    pub fn owning(values: OptionSarsa) -> Self {
        Self::new(Arc::new(Mutex::new(values)))
    }

    fn lock(&self) -> Result<MutexGuard<'_, OptionSarsa>, StrategyError> {
        self.values
            .lock()
            .map_err(|_| StrategyError::Internal("TD learner values poisoned by a panicked trial"))
    }
}

impl OptionChooser for SarsaChooser {
    fn check_fit(&self, _rules: usize, options: usize) -> Result<(), StrategyError> {
        let actions = self.lock()?.sarsa().config().actions;
        if actions == options {
            Ok(())
        } else {
            Err(StrategyError::InvalidParameter {
                name: "TD learner options",
                value: actions as f64,
                expected: "one value per option of the blocker's set",
            })
        }
    }

    fn choose(
        &mut self,
        features: &OptionFeatures,
        _activation: &SparseActivation,
        options: &OptionSet,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<Choice, StrategyError> {
        let option = self.lock()?.decide(features, rng)?;
        Ok(Choice {
            option,
            play: options.get(option)?,
        })
    }

    fn step_feedback(&mut self, step: &StepFeedback<'_>) -> Result<(), StrategyError> {
        self.lock()?.reward(win_reward(step.end))
    }

    fn decision_ended(
        &mut self,
        record: &DecisionRecord,
        next: &OptionFeatures,
        end: Option<TrialEnd>,
    ) -> Result<(), StrategyError> {
        self.lock()?.end_decision(record.duration, next, end)
    }

    fn end_trial(&mut self) {
        // A poisoned lock means a trial panicked; the learner reports that when it takes the values back.
        if let Ok(mut values) = self.values.lock() {
            values.end_trial();
        }
    }

    fn boxed_clone(&self) -> Option<Box<dyn OptionChooser + Send>> {
        let copy = self.values.lock().ok()?.clone();
        Some(Box::new(Self::owning(copy)))
    }
}
