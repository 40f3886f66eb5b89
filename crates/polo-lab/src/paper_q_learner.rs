//! Today's fuzzy-Q blocker [`Trainer`] (paper "Cooperation of Multiple Fish-like Microrobots Based on
//! Reinforcement Learning", section IV, and the project's presets) as a [`BlockerLearner`], so the
//! ladder and the learning curves have the paper's learner on the same budget axis.
//!
//! A training trial costs its simulated steps. The trainer's schedules (temperature, learning rate)
//! are set by the run's length, so the learner at budget `B` is a run of `B` trials from the replica
//! seed: asking a larger budget starts a new run, and [`BlockerLearner::used`] is that run's cost.
//! With the end-of-training selection enabled, its trials count too, one trial-equivalent each (the
//! selection does not record its steps; a trial lasts about one trial-equivalent).

use strategies::BlockerBrain;
use strategies::blocker::{BlockerKind, Policy, make_brain};
use strategies::game::GameConfig;

use crate::error::LabError;
use crate::learner::{BlockerLearner, trial_equivalents};
use crate::selection::PolicySelection;
use crate::training::{Preset, TrainConfig, Trainer};

/// The paper's Q-learning blocker, trained by [`Trainer`] under a preset.
pub struct PaperQLearner {
    name: String,
    preset: Preset,
    with_selection: bool,
    game: GameConfig,
    seed: u64,
    threads: usize,
    trainer: Option<Trainer>,
    used: f64,
}

impl PaperQLearner {
    /// A learner named `name` training `preset` in `game` from the replica `seed`; `with_selection`
    /// keeps the preset's end-of-training selection (whose result is *selected*, not learned), false
    /// ships the learned rules alone. The selection plays on `threads` threads.
    ///
    /// # Errors
    /// An invalid game or preset configuration.
    pub fn new(
        name: &str,
        preset: Preset,
        with_selection: bool,
        game: &GameConfig,
        seed: u64,
        threads: usize,
    ) -> Result<Self, LabError> {
        let learner = Self {
            name: name.to_owned(),
            preset,
            with_selection,
            game: game.clone(),
            seed,
            threads: threads.max(1),
            trainer: None,
            used: 0.0,
        };
        learner.config(1).validate()?;
        Ok(learner)
    }

    /// The run configuration of `trials` trials.
    fn config(&self, trials: usize) -> TrainConfig {
        let mut config = TrainConfig::preset(self.preset, self.game.clone(), trials, self.seed);
        if !self.with_selection {
            config.search = None;
        }
        config
    }

    /// The current run's policy (`None` before any budget).
    ///
    /// # Errors
    /// As [`Trainer::policy`].
    pub fn policy(&self) -> Result<Option<Policy>, LabError> {
        self.trainer.as_ref().map(Trainer::policy).transpose()
    }

    /// The current run's trainer (`None` before any budget).
    pub fn trainer(&self) -> Option<&Trainer> {
        self.trainer.as_ref()
    }
}

/// Trials a finished selection played: every candidate and the reference on its scenarios, then
/// the finalists and the reference on the fresh ones.
fn selection_trials(selection: &PolicySelection) -> usize {
    let first = selection.scenarios * (selection.candidates.len() + 1);
    let second = selection
        .confirmation
        .as_ref()
        .map_or(0, |c| c.scenarios * (c.finalists.len() + 1));
    first + second
}

impl BlockerLearner for PaperQLearner {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn used(&self) -> f64 {
        self.used
    }

    fn advance_to(&mut self, budget: f64) -> Result<(), LabError> {
        crate::learner::check_budget(budget)?;
        if self.used >= budget {
            return Ok(());
        }
        let trials = (budget.ceil() as usize).max(1);
        let mut trainer = Trainer::new(self.config(trials))?;
        trainer.set_search_threads(self.threads);
        let mut steps = 0_u64;
        let cost = |steps: u64, trainer: &Trainer| {
            trial_equivalents(steps) + trainer.selection().map_or(0, selection_trials) as f64
        };
        // Trials shorter than a trial-equivalent leave budget after the planned run; the trainer plays
        // on at its final schedule values until the budget is used.
        while !trainer.finished() || cost(steps, &trainer) < budget {
            steps += u64::from(trainer.run_trial()?.steps);
        }
        self.used = cost(steps, &trainer);
        self.trainer = Some(trainer);
        Ok(())
    }

    fn brain(&self, game: &GameConfig) -> Result<Box<dyn BlockerBrain>, LabError> {
        game.validate()?;
        Ok(match self.policy()? {
            Some(policy) => make_brain(BlockerKind::Learned, Some(&policy))?,
            None => make_brain(BlockerKind::HandCoded, None)?,
        })
    }

    fn describe(&self) -> String {
        let kind = if self.with_selection {
            "selected among hand-listed candidates after fuzzy-Q training"
        } else {
            "learned rules of fuzzy-Q training, no selection"
        };
        match &self.trainer {
            None => format!("{}: the interceptor (nothing trained yet)", self.name),
            Some(trainer) => {
                let adopted = trainer
                    .selection()
                    .map(|s| format!("; the selection adopted {:?}", s.adopted()))
                    .unwrap_or_default();
                format!(
                    "{} ({kind}, preset {}, {} trials, {:.0} trial-equivalents){adopted}",
                    self.name,
                    self.preset.name(),
                    trainer.history().len(),
                    self.used
                )
            }
        }
    }
}
