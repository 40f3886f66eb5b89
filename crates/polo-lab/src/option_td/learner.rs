//! [`SarsaOptionsLearner`]: the TD learner over the blocker's options, on the lab's budget axis.

use std::path::Path;
use std::sync::{Arc, Mutex};

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rl::checked::{self, FileKind};
use rl::{LinearSarsa, choose_final};
use serde::{Deserialize, Serialize};
use strategies::blocker::options::{FixedOption, INTERCEPTOR_OPTION, OptionsBlocker};
use strategies::game::GameConfig;
use strategies::{BlockerBrain, run_trial};

use crate::error::LabError;
use crate::evaluation::{TrialResult, play_brains};
use crate::learner::{BlockerLearner, trial_equivalents};
use crate::option_td::chooser::SarsaChooser;
use crate::option_td::config::SarsaOptionsConfig;
use crate::option_td::feature_map::{FeatureMap, TdFeatures};
use crate::option_td::option_sarsa::OptionSarsa;

/// Training seeds a learner may use: from its base (drawn from its seed in `0..TRAINING_SEED_SPAN`)
/// on, so every one stays below `TRAINING_SEED_SPAN * 2 = 1 000 000`, under the held-out ranges.
pub const TRAINING_SEED_SPAN: u64 = 500_000;

/// The kind of a saved [`SarsaOptionsLearner`] for `rl`'s checked files.
pub const SARSA_OPTIONS_FILE: FileKind = FileKind {
    magic: *b"FPOPTTD\0",
    version: 1,
    max_len: 1 << 30,
    what: "TD options learner",
};

/// The outcome of [`SarsaOptionsLearner::finalize`]: which policy is shipped and why.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FinalPick {
    /// Whether the learned greedy policy was kept (false: the interceptor).
    pub learned_kept: bool,
    /// The learned policy's paired gain in the offence's win rate over the interceptor on the fresh
    /// training seeds.
    pub gain: f64,
    /// Standard error of that gain.
    pub standard_error: f64,
    /// Fresh training seeds played by each of the two.
    pub scenarios: u64,
}

/// SMDP Sarsa(lambda) over the blocker's options (issue "The learner finds the blocker", item 2),
/// trained on sequential trials and measured in trial-equivalents.
///
/// Each training trial plays an [`OptionsBlocker`] whose chooser explores and learns
/// ([`SarsaChooser`] over [`OptionSarsa`]): reward 1 on the step the offence scores, 0 otherwise, the
/// goal terminal, the step cap a truncation. Training seeds are consecutive from a base drawn from the
/// learner's seed, each used once (training trials and the final choice's scenarios alike), all below
/// 1 000 000. Every control step played counts toward [`used`](BlockerLearner::used).
///
/// At budget 0 the greedy policy is the interceptor: the interceptor option starts with a margin
/// over the others.
#[derive(Clone, Debug)]
pub struct SarsaOptionsLearner {
    config: SarsaOptionsConfig,
    seed: u64,
    game: GameConfig,
    threads: usize,
    values: OptionSarsa,
    steps: u64,
    trials: u64,
    seed_base: u64,
    seeds_used: u64,
    final_pick: Option<FinalPick>,
}

/// What a saved learner holds; the features are rebuilt from the configuration.
#[derive(Serialize, Deserialize)]
struct LearnerFile {
    config: SarsaOptionsConfig,
    seed: u64,
    game: GameConfig,
    sarsa: LinearSarsa,
    steps: u64,
    trials: u64,
    seeds_used: u64,
    final_pick: Option<FinalPick>,
}

impl SarsaOptionsLearner {
    /// A learner with the default settings ([`SarsaOptionsConfig::default`]).
    ///
    /// # Errors
    /// As [`with_config`](Self::with_config).
    pub fn new(seed: u64, game: &GameConfig, threads: usize) -> Result<Self, LabError> {
        Self::with_config(SarsaOptionsConfig::default(), seed, game, threads)
    }

    /// A learner of `config` from `seed` for `game`; `threads` (at least 1) play the final choice's
    /// evaluations (training is sequential).
    ///
    /// # Errors
    /// [`LabError::ZeroCount`] for no thread, an invalid configuration or game.
    pub fn with_config(
        config: SarsaOptionsConfig,
        seed: u64,
        game: &GameConfig,
        threads: usize,
    ) -> Result<Self, LabError> {
        if threads == 0 {
            return Err(LabError::ZeroCount { name: "threads" });
        }
        config.validate()?;
        game.validate()?;
        let features = FeatureMap::new(config.features)?;
        let sarsa = LinearSarsa::new(config.sarsa_config(features.len()))?;
        let seed_base = Xoshiro256PlusPlus::seed_from_u64(seed).random_range(0..TRAINING_SEED_SPAN);
        Ok(Self {
            values: OptionSarsa::new(sarsa, features, true)?,
            config,
            seed,
            game: game.clone(),
            threads,
            steps: 0,
            trials: 0,
            seed_base,
            seeds_used: 0,
            final_pick: None,
        })
    }

    /// The settings.
    pub fn config(&self) -> &SarsaOptionsConfig {
        &self.config
    }

    /// The learner's seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The learned values.
    pub fn values(&self) -> &OptionSarsa {
        &self.values
    }

    /// Training trials played.
    pub fn trials(&self) -> u64 {
        self.trials
    }

    /// Control steps simulated so far (training trials and final-choice evaluations).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The last final choice, or `None` before [`finalize`](Self::finalize) or after more training.
    pub fn final_pick(&self) -> Option<FinalPick> {
        self.final_pick
    }

    /// The training seed of use number `index` from the base.
    ///
    /// # Errors
    /// [`LabError::TooManyTrials`] once [`TRAINING_SEED_SPAN`] seeds are used.
    pub fn training_seed(&self, index: u64) -> Result<u64, LabError> {
        if index >= TRAINING_SEED_SPAN {
            return Err(LabError::TooManyTrials {
                what: "TD options learner training seeds",
                trials: index.saturating_add(1),
                max: TRAINING_SEED_SPAN,
            });
        }
        Ok(self.seed_base + index)
    }

    /// Plays one training trial on the next training seed, learning as it goes; returns its control
    /// steps. On error the values stay as they were before the trial and nothing is counted.
    ///
    /// # Errors
    /// No training seed left, or any error of the game or the learner.
    pub fn play_training_trial(&mut self) -> Result<u32, LabError> {
        let seed = self.training_seed(self.seeds_used)?;
        let shared = Arc::new(Mutex::new(self.values.clone()));
        let mut blocker = OptionsBlocker::new(
            self.config.options.clone(),
            Box::new(SarsaChooser::new(Arc::clone(&shared))),
            &self.game,
        )?;
        let report = run_trial(&self.game, &mut blocker, seed, false)?;
        drop(blocker);
        let values = Arc::try_unwrap(shared)
            .map_err(|_| LabError::Internal("TD learner values still shared after a trial"))?
            .into_inner()
            .map_err(|_| LabError::Internal("TD learner values poisoned by a panicked trial"))?;
        self.values = values;
        self.seeds_used += 1;
        self.trials += 1;
        self.steps += u64::from(report.steps);
        self.final_pick = None;
        Ok(report.steps)
    }

    /// The current greedy policy for `game`, frozen: a copy of the values, no exploration, no learning.
    ///
    /// # Errors
    /// A game the options blocker cannot play.
    pub fn greedy_brain(&self, game: &GameConfig) -> Result<OptionsBlocker, LabError> {
        let chooser = SarsaChooser::owning(self.values.frozen());
        Ok(OptionsBlocker::new(
            self.config.options.clone(),
            Box::new(chooser),
            game,
        )?)
    }

    /// The interceptor, as the option blocker always playing the interceptor option.
    ///
    /// # Errors
    /// A game the options blocker cannot play.
    pub fn interceptor_brain(&self, game: &GameConfig) -> Result<OptionsBlocker, LabError> {
        Ok(OptionsBlocker::new(
            self.config.options.clone(),
            Box::new(FixedOption(INTERCEPTOR_OPTION)),
            game,
        )?)
    }

    /// The final choice between the greedy policy and the interceptor: both play the next `scenarios`
    /// fresh training seeds (their steps counted in the budget), and the learned policy is kept only if
    /// its paired gain in the offence's win rate exceeds [`SarsaOptionsConfig::final_z`] standard
    /// errors (`rl::choose_final`). [`brain`](BlockerLearner::brain) then plays the policy kept, until
    /// more training.
    ///
    /// # Errors
    /// [`LabError::ZeroCount`] for no scenario, no training seeds left, errors of the game.
    pub fn finalize(&mut self, scenarios: u64) -> Result<FinalPick, LabError> {
        if scenarios == 0 {
            return Err(LabError::ZeroCount { name: "scenarios" });
        }
        let first = self.training_seed(self.seeds_used)?;
        self.training_seed(self.seeds_used.saturating_add(scenarios - 1))?;
        let seeds = first..first + scenarios;
        let game = &self.game;
        let learned = play_brains(game, seeds.clone(), self.threads, &|| {
            Ok(Box::new(self.greedy_brain(game)?))
        })?;
        let interceptor = play_brains(game, seeds, self.threads, &|| {
            Ok(Box::new(self.interceptor_brain(game)?))
        })?;
        let score = |r: &TrialResult| if r.won() { 1.0 } else { 0.0 };
        let learned_scores: Vec<f64> = learned.iter().map(score).collect();
        let interceptor_scores: Vec<f64> = interceptor.iter().map(score).collect();
        let choice = choose_final(
            &[0.0],
            &[1.0],
            &interceptor_scores,
            &learned_scores,
            self.config.final_z,
        )?;
        let steps_of = |results: &[TrialResult]| -> u64 {
            results
                .iter()
                .map(|r| u64::from(r.goal_step.unwrap_or(game.max_steps)))
                .sum()
        };
        self.steps += steps_of(&learned) + steps_of(&interceptor);
        self.seeds_used += scenarios;
        let pick = FinalPick {
            learned_kept: choice.adopted,
            gain: choice.gain.mean,
            standard_error: choice.gain.standard_error,
            scenarios,
        };
        self.final_pick = Some(pick);
        Ok(pick)
    }

    /// Writes the learner to `path` atomically, in `rl`'s checked format ([`SARSA_OPTIONS_FILE`]).
    ///
    /// # Errors
    /// A learner in the middle of a trial (never, between calls), or any write error.
    pub fn save(&self, path: &Path) -> Result<(), LabError> {
        if !self.values.is_idle() {
            return Err(LabError::Internal(
                "TD learner saved in the middle of a trial",
            ));
        }
        let file = LearnerFile {
            config: self.config.clone(),
            seed: self.seed,
            game: self.game.clone(),
            sarsa: self.values.sarsa().clone(),
            steps: self.steps,
            trials: self.trials,
            seeds_used: self.seeds_used,
            final_pick: self.final_pick,
        };
        Ok(checked::write(path, &SARSA_OPTIONS_FILE, &file)?)
    }

    /// Reads a learner written by [`save`](Self::save); it continues exactly as the saved one would.
    ///
    /// # Errors
    /// A missing, truncated, corrupt or foreign file, or one whose settings or weights do not fit
    /// together ([`LabError::Corrupt`]-like errors of `rl`, or the errors of
    /// [`with_config`](Self::with_config)).
    pub fn load(path: &Path, threads: usize) -> Result<Self, LabError> {
        let file: LearnerFile = checked::read(path, &SARSA_OPTIONS_FILE)?;
        let mut learner = Self::with_config(file.config, file.seed, &file.game, threads)?;
        if file.sarsa.config() != learner.values.sarsa().config() {
            return Err(rl::RlError::Corrupt(format!(
                "{}: the linear learner's settings differ from the learner's own",
                path.display()
            ))
            .into());
        }
        learner.values = OptionSarsa::new(file.sarsa, learner.values.features().clone(), true)?;
        learner.steps = file.steps;
        learner.trials = file.trials;
        learner.seeds_used = file.seeds_used;
        learner.final_pick = file.final_pick;
        Ok(learner)
    }

    fn feature_words(&self) -> String {
        match self.config.features {
            TdFeatures::Tiles { tilings, intervals } => {
                format!("tile coding of 7 features x {tilings} tilings x {intervals} intervals")
            }
            TdFeatures::Fuzzy(_) => {
                format!(
                    "a uniform fuzzy partition of {} rules",
                    self.values.features().len()
                )
            }
        }
    }
}

impl BlockerLearner for SarsaOptionsLearner {
    fn name(&self) -> String {
        "sarsa-options".to_owned()
    }

    fn used(&self) -> f64 {
        trial_equivalents(self.steps)
    }

    fn advance_to(&mut self, budget: f64) -> Result<(), LabError> {
        crate::learner::check_budget(budget)?;
        while self.used() < budget {
            self.play_training_trial()?;
        }
        Ok(())
    }

    fn brain(&self, game: &GameConfig) -> Result<Box<dyn BlockerBrain>, LabError> {
        match self.final_pick {
            Some(pick) if !pick.learned_kept => Ok(Box::new(self.interceptor_brain(game)?)),
            _ => Ok(Box::new(self.greedy_brain(game)?)),
        }
    }

    fn describe(&self) -> String {
        let policy = match self.final_pick {
            None => "the greedy learned policy (no final choice made)".to_owned(),
            Some(p) => format!(
                "the {} kept by the final choice (learned minus interceptor {:+.3} +- {:.3} on {} \
                 fresh training seeds, z {})",
                if p.learned_kept {
                    "learned policy"
                } else {
                    "interceptor"
                },
                p.gain,
                p.standard_error,
                p.scenarios,
                self.config.final_z
            ),
        };
        format!(
            "sarsa-options: SMDP Sarsa(lambda) over {} options with {}, after {} training trials \
             ({:.1} trial-equivalents): {policy}",
            self.config.options.options.len(),
            self.feature_words(),
            self.trials,
            self.used(),
        )
    }
}
