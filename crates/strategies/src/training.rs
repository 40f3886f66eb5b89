//! Training the blocker: a run of trials with one learner, deterministic per seed, checkpointable, and
//! replicas of runs over several seeds in parallel.
//!
//! Trial `i` of a run seeded `s` plays game seed [`training_trial_seed`]`(s, i)`, always below
//! [`HELD_OUT_SEED_BASE`], so evaluation starts are never trained
//! on. The game derives the blocker's exploration stream from the trial seed, so a trial is a pure
//! function of (configuration, learner state, trial seed) and a run is a pure function of its
//! configuration: same seed, same history and policy, bit for bit, whatever the thread count.

use std::path::Path;

use rl::{Algorithm, Clock, Exploration, Learner, LearnerConfig, Schedule, Traces};
use serde::{Deserialize, Serialize};

use crate::blocker::storage::{decode, encode, read_checked, write_checked};
use crate::blocker::{
    BLOCKER_ACTIONS, Credit, HeadingActionConfig, JOINT_STATES, LearningBlocker, LearningSetup,
    Policy, RuleBuilding, StateConfig, StateEncoder,
};
use crate::error::StrategyError;
use crate::evaluation::{HELD_OUT_SEED_BASE, parallel_map};
use crate::frame::Vec2;
use crate::game::{GameConfig, Outcome, run_trial};

pub use crate::blocker::Variant;

/// File magic of a trainer checkpoint.
const CHECKPOINT_MAGIC: [u8; 8] = *b"FPBLKTRN";
/// Format version of a trainer checkpoint.
const CHECKPOINT_VERSION: u32 = 1;

/// The learner's schedules and exploration (paper section IV-B items 1-3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnerSettings {
    /// Action selection while learning: Boltzmann (eq. 7) with an annealed temperature.
    pub exploration: Exploration,
    /// Learning rate alpha: large at first, then smaller (item 1).
    pub alpha: Schedule,
    /// Discount gamma: small at first, then larger (item 2).
    pub gamma: Schedule,
    /// Initial Q value of every entry (reward units). 0: no state-action is preferred before learning.
    pub initial_q: f64,
    /// Extra initial Q value (reward units) of FORWARD in every state: prior knowledge that the reference
    /// behaviour (with `ActionReference::BlockingPoint`, the hand-coded interceptor) is a good default,
    /// so unvisited and rarely visited states keep it until learning shows better. 0 (default) = off.
    #[serde(default)]
    pub forward_prior: f64,
    /// How a held decision is credited. Default [`Credit::Decision`].
    #[serde(default)]
    pub credit: Credit,
    /// Decisions per return (n-step Q-learning), >= 1. Default 1.
    #[serde(default = "one")]
    pub n_step: usize,
    /// Eligibility traces (Watkins's Q(lambda), paper variant only). Default none.
    #[serde(default)]
    pub traces: Traces,
    /// How the learned table becomes the controller's rules. Default [`RuleBuilding::Greedy`] (the
    /// paper's).
    #[serde(default)]
    pub rules: RuleBuilding,
}

fn one() -> usize {
    1
}

impl LearnerSettings {
    /// Schedules scaled to a run of `trials` trials (episodes):
    /// - temperature 0.5 -> 0.005, exponential over the first 80% of the run (Q gaps between actions are of
    ///   order 0.05-0.5 reward units, so 0.5 starts near-uniform and 0.005 ends near-greedy);
    /// - alpha by visit count, `1 / (1 + n)^0.7` with floor 0.02: large for a new entry, shrinking as the
    ///   entry is sampled (a per-episode decay left rarely visited entries noisy; measured 0.59 -> 0.66
    ///   held-out win rate, docs/blocker.md);
    /// - gamma 0.3 -> 0.6, linear ramp over the first half of the run (per 1.5 s decision, so 0.6 still
    ///   looks several seconds ahead; larger values let bootstrap noise swamp the action gaps).
    pub fn for_trials(trials: usize) -> Self {
        let t = trials.max(1) as f64;
        Self {
            exploration: Exploration::Boltzmann {
                temperature: Schedule::ExponentialDecay {
                    initial: 0.5,
                    decay: (0.005f64 / 0.5).powf(1.0 / (0.8 * t).max(1.0)),
                    floor: 0.005,
                    clock: Clock::Episode,
                },
            },
            alpha: Schedule::VisitPower {
                initial: 1.0,
                exponent: 0.7,
                floor: 0.02,
            },
            gamma: Schedule::LinearRamp {
                initial: 0.3,
                target: 0.6,
                duration: (0.5 * t).max(1.0),
                clock: Clock::Episode,
            },
            initial_q: 0.0,
            forward_prior: 0.0,
            credit: Credit::Decision,
            n_step: 1,
            traces: Traces::None,
            rules: RuleBuilding::Greedy,
        }
    }

    /// Checks what `rl` does not: the n-step count, the prior and the rule thresholds.
    pub fn validate(&self) -> Result<(), StrategyError> {
        if self.n_step == 0 {
            return Err(StrategyError::InvalidConfig("n_step must be >= 1".into()));
        }
        if !(self.forward_prior.is_finite() && self.forward_prior.abs() <= 1e6) {
            return Err(StrategyError::InvalidConfig(format!(
                "forward_prior {} must be finite and within +/- 1e6 reward units",
                self.forward_prior
            )));
        }
        self.rules.validate()
    }
}

/// Everything that defines a training run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// The game played each trial (its reward settings give the blocker's reinforcement).
    pub game: GameConfig,
    /// Number of trials of the run.
    pub trials: usize,
    /// Seed of the run: trial seeds derive from it.
    pub seed: u64,
    /// The paper's crisp Q-learning or fuzzy Q-learning.
    pub variant: Variant,
    /// Exploration and schedules.
    pub learner: LearnerSettings,
    /// State encoding (Figs. 6-7).
    pub state: StateConfig,
    /// Action to gait mapping (Fig. 9).
    pub heading: HeadingActionConfig,
}

impl TrainConfig {
    /// A run of `trials` trials of `game` with default encoding and schedules scaled to the run.
    pub fn new(game: GameConfig, trials: usize, seed: u64, variant: Variant) -> Self {
        Self {
            game,
            trials,
            seed,
            variant,
            learner: LearnerSettings::for_trials(trials),
            state: StateConfig::default(),
            heading: HeadingActionConfig::default(),
        }
    }

    /// The `rl` learner configuration of this run.
    pub fn learner_config(&self) -> LearnerConfig {
        LearnerConfig {
            states: JOINT_STATES,
            actions: BLOCKER_ACTIONS,
            algorithm: match self.variant {
                Variant::Paper => Algorithm::QLearning,
                Variant::FuzzyQ => Algorithm::FuzzyQ,
            },
            exploration: self.learner.exploration,
            alpha: self.learner.alpha,
            gamma: self.learner.gamma,
            initial_q: self.learner.initial_q,
            traces: self.learner.traces,
            seed: self.seed,
        }
    }

    /// Centre of the gate the offence attacks (m, world frame): the middle of the right wall.
    pub fn gate(&self) -> Vec2 {
        gate_centre(&self.game)
    }
}

/// Centre of the defender's gate in a game (m, world frame).
pub fn gate_centre(game: &GameConfig) -> Vec2 {
    Vec2::new(0.5 * game.world.tank.length, 0.0)
}

/// Game seed of trial `trial` of a run seeded `run_seed`: a SplitMix64 mix of both, reduced below
/// [`HELD_OUT_SEED_BASE`] so that training never plays an evaluation start.
pub fn training_trial_seed(run_seed: u64, trial: usize) -> u64 {
    splitmix64(run_seed ^ splitmix64(trial as u64).rotate_left(17)) % HELD_OUT_SEED_BASE
}

fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// What one training trial gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialSummary {
    /// Index of the trial in its run (0-based).
    pub trial: usize,
    /// Game seed the trial was played with.
    pub seed: u64,
    /// Sum of everything the learner received over the trial (reward terms and approach shaping).
    pub total_reward: f64,
    /// Sum of the paper's four reward terms only (Fig. 14 without shaping, which can rise by itself).
    #[serde(default)]
    pub paper_reward: f64,
    /// Control steps played.
    pub steps: u32,
    /// Goal or defended.
    pub outcome: Outcome,
}

impl TrialSummary {
    /// Steps to win as the paper plots them (Fig. 15): the goal step, or the step limit when the offence
    /// did not score.
    pub fn steps_to_win(&self, max_steps: u32) -> u32 {
        match self.outcome {
            Outcome::Goal { step } => step,
            Outcome::Defended => max_steps,
        }
    }
}

/// A training run in progress: the learner, the finished trials and the next trial to play.
#[derive(Clone, Debug)]
pub struct Trainer {
    config: TrainConfig,
    encoder: StateEncoder,
    learner: Learner,
    history: Vec<TrialSummary>,
}

/// The serialised form of a trainer (the learner through `rl`'s own checked format).
#[derive(Serialize, Deserialize)]
struct TrainerFile {
    game: GameConfigFile,
    trials: usize,
    seed: u64,
    variant: Variant,
    learner_settings: LearnerSettings,
    state: StateConfig,
    heading: HeadingActionConfig,
    history: Vec<TrialSummary>,
    learner: Vec<u8>,
}

/// The fields of a [`GameConfig`], for checkpoints. Built by exhaustive destructuring, so a field added
/// to `GameConfig` fails to compile here instead of being silently dropped from checkpoints.
#[derive(Serialize, Deserialize)]
struct GameConfigFile {
    world: polo_sim::WorldConfig,
    attacker: crate::attacker::AttackerConfig,
    defender: crate::defender::DefenderConfig,
    defender_enabled: bool,
    reward: crate::blocker::RewardConfig,
    max_steps: u32,
}

impl From<&GameConfig> for GameConfigFile {
    fn from(game: &GameConfig) -> Self {
        let GameConfig {
            world,
            attacker,
            defender,
            defender_enabled,
            reward,
            max_steps,
        } = game.clone();
        Self {
            world,
            attacker,
            defender,
            defender_enabled,
            reward,
            max_steps,
        }
    }
}

impl From<GameConfigFile> for GameConfig {
    fn from(f: GameConfigFile) -> Self {
        Self {
            world: f.world,
            attacker: f.attacker,
            defender: f.defender,
            defender_enabled: f.defender_enabled,
            reward: f.reward,
            max_steps: f.max_steps,
        }
    }
}

impl TrainerFile {
    fn new(trainer: &Trainer) -> Result<Self, StrategyError> {
        let c = &trainer.config;
        Ok(Self {
            game: GameConfigFile::from(&c.game),
            trials: c.trials,
            seed: c.seed,
            variant: c.variant,
            learner_settings: c.learner,
            state: c.state.clone(),
            heading: c.heading.clone(),
            history: trainer.history.clone(),
            learner: rl::persist::to_bytes(&trainer.learner)?,
        })
    }
}

impl Trainer {
    /// A fresh run; errors on an invalid configuration.
    pub fn new(config: TrainConfig) -> Result<Self, StrategyError> {
        config
            .game
            .reward
            .validate()
            .map_err(StrategyError::InvalidConfig)?;
        config.heading.validate()?;
        config.learner.validate()?;
        let encoder = StateEncoder::new(config.state.clone())?;
        let mut learner = Learner::new(config.learner_config())?;
        let prior = config.learner.forward_prior;
        if prior != 0.0 {
            let forward = crate::blocker::HeadingAction::Forward.index();
            let value = config.learner.initial_q + prior;
            for state in 0..JOINT_STATES {
                learner.q_table_mut().set(state, forward, value)?;
            }
        }
        Ok(Self {
            config,
            encoder,
            learner,
            history: Vec::new(),
        })
    }

    /// The run's configuration.
    pub fn config(&self) -> &TrainConfig {
        &self.config
    }

    /// The learner (table, statistics).
    pub fn learner(&self) -> &Learner {
        &self.learner
    }

    /// The finished trials, in order.
    pub fn history(&self) -> &[TrialSummary] {
        &self.history
    }

    /// True when every trial of the run has been played.
    pub fn finished(&self) -> bool {
        self.history.len() >= self.config.trials
    }

    /// Plays and learns from the next trial. Playing past the configured number of trials is allowed
    /// (the schedules stay at their final values).
    pub fn run_trial(&mut self) -> Result<TrialSummary, StrategyError> {
        let trial = self.history.len();
        let seed = training_trial_seed(self.config.seed, trial);
        let setup = self.learning_setup();
        let mut brain = LearningBlocker::new(&mut self.learner, &self.encoder, &setup)?;
        let report = run_trial(&self.config.game, &mut brain, seed, false)?;
        let rewards = brain.last_trial_rewards();
        let summary = TrialSummary {
            trial,
            seed,
            total_reward: rewards.total,
            paper_reward: rewards.paper,
            steps: report.steps,
            outcome: report.outcome,
        };
        self.history.push(summary.clone());
        Ok(summary)
    }

    /// What the learning brain of this run needs.
    fn learning_setup(&self) -> LearningSetup {
        LearningSetup {
            heading: self.config.heading.clone(),
            gate: self.config.gate(),
            variant: self.config.variant,
            credit: self.config.learner.credit,
            n_step: self.config.learner.n_step,
            reward: self.config.game.reward.clone(),
        }
    }

    /// Plays the remaining trials, calling `on_trial` after each.
    pub fn run_to_end(
        &mut self,
        on_trial: &mut dyn FnMut(&TrialSummary),
    ) -> Result<(), StrategyError> {
        while !self.finished() {
            let summary = self.run_trial()?;
            on_trial(&summary);
        }
        Ok(())
    }

    /// The learned policy: one rule per state visited at least once, built by the run's
    /// [`RuleBuilding`].
    pub fn policy(&self) -> Result<Policy, StrategyError> {
        Policy::from_table(
            self.learner.q_table(),
            self.config.learner.rules,
            self.config.state.clone(),
            self.config.heading.clone(),
            self.config.gate(),
        )
    }

    /// The trainer as bytes (checksummed header, then the configuration, history and learner).
    pub fn to_bytes(&self) -> Result<Vec<u8>, StrategyError> {
        encode(
            CHECKPOINT_MAGIC,
            CHECKPOINT_VERSION,
            &TrainerFile::new(self)?,
        )
    }

    /// A trainer from [`Trainer::to_bytes`]; it continues exactly as the saved one would have.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, StrategyError> {
        let file: TrainerFile = decode(
            Path::new("<checkpoint bytes>"),
            CHECKPOINT_MAGIC,
            CHECKPOINT_VERSION,
            bytes,
        )?;
        Self::from_file(file)
    }

    fn from_file(file: TrainerFile) -> Result<Self, StrategyError> {
        let learner = rl::persist::from_bytes(&file.learner)?;
        let config = TrainConfig {
            game: file.game.into(),
            trials: file.trials,
            seed: file.seed,
            variant: file.variant,
            learner: file.learner_settings,
            state: file.state,
            heading: file.heading,
        };
        let mut trainer = Self::new(config)?;
        if learner.config() != trainer.learner.config() {
            return Err(StrategyError::InvalidInput(
                "checkpoint learner does not match its training configuration".into(),
            ));
        }
        trainer.learner = learner;
        trainer.history = file.history;
        Ok(trainer)
    }

    /// Saves a checkpoint atomically (temp file + rename).
    pub fn save_checkpoint(&self, path: &Path) -> Result<(), StrategyError> {
        write_checked(
            path,
            CHECKPOINT_MAGIC,
            CHECKPOINT_VERSION,
            &TrainerFile::new(self)?,
        )
    }

    /// Loads a checkpoint written by [`Trainer::save_checkpoint`]; resuming from it gives bit-identical
    /// trials and policy to an uninterrupted run.
    pub fn load_checkpoint(path: &Path) -> Result<Self, StrategyError> {
        Self::from_file(read_checked(path, CHECKPOINT_MAGIC, CHECKPOINT_VERSION)?)
    }
}

/// Trains one replica per seed in `seeds` (the configuration's seed replaced by each), on `threads`
/// threads, calling `on_trial(replica index, summary)` after every trial (from the worker threads, so in
/// no particular order across replicas). Results come back in seed order and are identical to training
/// the replicas one after the other.
pub fn train_replicas(
    cfg: &TrainConfig,
    seeds: &[u64],
    threads: usize,
    on_trial: &(dyn Fn(usize, &TrialSummary) + Sync),
) -> Result<Vec<(Policy, Vec<TrialSummary>)>, StrategyError> {
    let indexed: Vec<(usize, u64)> = seeds.iter().copied().enumerate().collect();
    parallel_map(&indexed, threads, |(replica, seed)| {
        let mut trainer = Trainer::new(TrainConfig {
            seed,
            ..cfg.clone()
        })?;
        trainer.run_to_end(&mut |summary| on_trial(replica, summary))?;
        Ok((trainer.policy()?, trainer.history.clone()))
    })
}
