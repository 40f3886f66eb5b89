//! The options blocker: a decision every k control steps, the chosen option's behaviour in between.

use polo_sim::{FishCommand, Observation};
use rand::rngs::Xoshiro256PlusPlus;

use crate::blocker::options::behaviour::OptionPlayer;
use crate::blocker::options::chooser::OptionChooser;
use crate::blocker::options::config::OptionsConfig;
use crate::blocker::options::decision::DecisionRecord;
use crate::blocker::options::features::OptionFeatures;
use crate::blocker::options::partition::RulePartition;
use crate::error::StrategyError;
use crate::game::GameConfig;
use crate::player::{BlockerBrain, StepFeedback, TrialEnd};

/// A blocker that, every [`OptionsConfig::decision_steps`] control steps, computes the
/// [`OptionFeatures`] of what it sees, asks its [`OptionChooser`] for an option, and plays that option's
/// behaviour each control step until the next decision (the behaviour reacts to every observation).
/// It keeps the log of its decisions ([`DecisionRecord`]) for an SMDP learner.
pub struct OptionsBlocker {
    config: OptionsConfig,
    partition: RulePartition,
    chooser: Box<dyn OptionChooser + Send>,
    player: OptionPlayer,
    current: Option<DecisionRecord>,
    steps: u32,
    log: Vec<DecisionRecord>,
    last_trial: Vec<DecisionRecord>,
}

impl OptionsBlocker {
    /// A blocker for `game` choosing with `chooser` under `config`.
    ///
    /// # Errors
    /// An invalid `config` or game, or a chooser that does not fit the partition's rules and the set's
    /// options ([`OptionChooser::check_fit`]).
    pub fn new(
        config: OptionsConfig,
        chooser: Box<dyn OptionChooser + Send>,
        game: &GameConfig,
    ) -> Result<Self, StrategyError> {
        config.validate()?;
        let partition = RulePartition::new(config.partition)?;
        chooser.check_fit(partition.rules(), config.options.len())?;
        Ok(Self {
            player: OptionPlayer::for_game(game)?,
            config,
            partition,
            chooser,
            current: None,
            steps: 0,
            log: Vec::new(),
            last_trial: Vec::new(),
        })
    }

    /// The settings.
    pub fn config(&self) -> &OptionsConfig {
        &self.config
    }

    /// The rule partition its features are fuzzified with.
    pub fn partition(&self) -> &RulePartition {
        &self.partition
    }

    /// The decisions of the trial being played, finished ones only.
    pub fn decisions(&self) -> &[DecisionRecord] {
        &self.log
    }

    /// The decisions of the last finished trial, in order; their durations sum to its steps.
    pub fn last_trial_decisions(&self) -> &[DecisionRecord] {
        &self.last_trial
    }

    /// A copy that continues exactly as this one would, when its chooser can be copied.
    pub fn try_clone(&self) -> Option<Self> {
        Some(Self {
            config: self.config.clone(),
            partition: self.partition.clone(),
            chooser: self.chooser.boxed_clone()?,
            player: self.player.clone(),
            current: self.current,
            steps: self.steps,
            log: self.log.clone(),
            last_trial: self.last_trial.clone(),
        })
    }

    /// Ends the running decision at `features` and takes the next one from them.
    fn decide(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<(), StrategyError> {
        let features = OptionFeatures::from_observation(obs, self.player.gate())?;
        self.close(&features, None)?;
        let activation = self.partition.activate(&features)?;
        let choice = self
            .chooser
            .choose(&features, &activation, &self.config.options, rng)?;
        choice.play.validate()?;
        self.current = Some(DecisionRecord {
            step: self.steps,
            features,
            choice,
            duration: 0,
        });
        Ok(())
    }

    /// Ends the running decision, if any, at `next`, telling the chooser.
    fn close(&mut self, next: &OptionFeatures, end: Option<TrialEnd>) -> Result<(), StrategyError> {
        match self.current.take() {
            Some(record) => {
                self.log.push(record);
                self.chooser.decision_ended(&record, next, end)
            }
            None => Ok(()),
        }
    }
}

impl BlockerBrain for OptionsBlocker {
    fn act(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        let due = self
            .current
            .is_none_or(|d| d.duration >= self.config.decision_steps);
        if due {
            self.decide(obs, rng)?;
        }
        let Some(record) = self.current.as_mut() else {
            return Err(StrategyError::Internal(
                "options blocker without a decision",
            ));
        };
        record.duration += 1;
        self.steps += 1;
        let play = record.choice.play;
        self.player.command(&play, obs)
    }

    fn feedback(&mut self, step: &StepFeedback<'_>) -> Result<(), StrategyError> {
        self.chooser.step_feedback(step)?;
        match step.end {
            Some(end) => {
                let last =
                    OptionFeatures::from_observation(&step.after.observed, self.player.gate())?;
                self.close(&last, Some(end))
            }
            None => Ok(()),
        }
    }

    fn end_trial(&mut self) {
        // After an error the running decision is logged but not reported: the trial did not finish it.
        if let Some(record) = self.current.take() {
            self.log.push(record);
        }
        self.last_trial = std::mem::take(&mut self.log);
        self.steps = 0;
        self.player.reset();
        self.chooser.end_trial();
    }

    fn boxed_clone(&self) -> Option<Box<dyn BlockerBrain + Send>> {
        Some(Box::new(self.try_clone()?))
    }
}

impl std::fmt::Debug for OptionsBlocker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OptionsBlocker")
            .field("config", &self.config)
            .field("current", &self.current)
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}
