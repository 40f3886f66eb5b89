//! Training the blocker: a run of trials with one learner, deterministic per seed, checkpointable, and
//! replicas of runs over several seeds in parallel.
//!
//! Trial `i` of a run seeded `s` plays game seed [`training_trial_seed`]`(s, i)`, always below
//! [`HELD_OUT_SEED_BASE`], so evaluation starts are never trained
//! on. The game derives the blocker's exploration stream from the trial seed, so a trial is a pure
//! function of (configuration, learner state, trial seed) and a run is a pure function of its
//! configuration: same seed, same history and policy, bit for bit, whatever the thread count.

use std::path::Path;

use rl::checked::{self, FileKind};
use rl::{Algorithm, Exploration, Learner, LearnerConfig, Schedule, Traces};
use serde::{Deserialize, Serialize};

use crate::error::LabError;
use crate::evaluation::HELD_OUT_SEED_BASE;
use crate::selection::{Candidate, PolicySearch, PolicySelection};
use crate::selection::{SelectionCache, select_policy_cached};
use strategies::blocker::{
    BLOCKER_ACTIONS, Credit, HeadingActionConfig, JOINT_STATES, LearningBlocker, LearningSetup,
    Policy, RuleBuilding, StateConfig, StateEncoder, SupportMode,
};
use strategies::frame::Vec2;
use strategies::game::{GameConfig, Outcome, run_trial};
use strategies::gate_centre;

pub use crate::replicas::train_replicas;
pub use strategies::blocker::Variant;

/// The kind of a trainer checkpoint file: the run id, the configuration as one value, the learner,
/// the schedules' clocks, the history and the midway selection. Version 7 (the second look's rounds,
/// `PolicySearch::confirm_max`); checkpoints of other versions are refused with a typed error.
pub const CHECKPOINT_FILE_KIND: FileKind = FileKind {
    magic: *b"FPBLKTRN",
    version: 7,
    max_len: 1 << 30,
    what: "trainer checkpoint",
};

/// Most trials one training run plays: a hundred million, years of play on two cores and gigabytes
/// of history, far beyond the 2000 of the paper. Beyond it [`TrainConfig::validate`] fails with
/// [`LabError::TooManyTrials`], so a mistyped count (a `-1` become `usize::MAX`) fails at once
/// instead of overflowing the trial numbering of the policy selection's scenarios.
pub const MAX_TRAINING_TRIALS: usize = 100_000_000;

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
    /// True: while learning, a decision that exploits (the learner picked its greedy action) in a
    /// visited state plays the action `rules` would give the state instead, so training plays the
    /// controller it builds. Default false (the paper's: the table's greedy action).
    #[serde(default)]
    pub act_through_rules: bool,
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
        Self {
            exploration: Exploration::Boltzmann {
                temperature: crate::schedules::default_temperature(trials),
            },
            alpha: Schedule::VisitPower {
                initial: 1.0,
                exponent: 0.7,
                floor: 0.02,
            },
            gamma: crate::schedules::default_gamma(trials),
            initial_q: 0.0,
            forward_prior: 0.0,
            credit: Credit::Decision,
            n_step: 1,
            traces: Traces::None,
            rules: RuleBuilding::Greedy,
            act_through_rules: false,
        }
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
    /// The policy selection run once the last trial is learned (`None`: the policy is the learned
    /// rules, never pushing). Its scenarios are the trial seeds that follow the run's last trial.
    #[serde(default)]
    pub search: Option<PolicySearch>,
}

/// Named training configurations (see `docs/blocker.md` for what each is and how it was chosen).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Preset {
    /// The project's default, chosen by measurement on the tuning seeds: heading offsets from the
    /// defender's blocking point, semi-Markov credit with gamma per control step, Watkins's Q(lambda),
    /// conservative rules that training also acts through, a hotter start of the Boltzmann temperature
    /// ([`DEFAULT_PRESET_TEMPERATURE`](crate::schedules::DEFAULT_PRESET_TEMPERATURE)), the paper's
    /// reward with potential-based approach shaping, and the policy selection at the end.
    #[default]
    Default,
    /// The paper as written: offsets from the blocker's own heading, the paper's four reward terms
    /// only, one-step Q-learning per decision, every visited state's greedy action as its rule.
    Faithful,
    /// The paper's learner (one-step, per decision, greedy rules) with the blocking-point actions and
    /// the shaped reward: the configuration before the semi-Markov, trace and rule options existed.
    BlockingPoint,
}

impl Preset {
    /// Lower-case name, as parsed by `FromStr`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Default => "default",
            Self::Faithful => "faithful",
            Self::BlockingPoint => "blocking-point",
        }
    }
}

impl std::str::FromStr for Preset {
    type Err = LabError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "default" => Ok(Self::Default),
            "faithful" | "paper" => Ok(Self::Faithful),
            "blocking-point" => Ok(Self::BlockingPoint),
            other => Err(LabError::UnknownChoice {
                what: "preset",
                given: other.to_owned(),
                expected: "default, faithful or blocking-point",
            }),
        }
    }
}

/// Per-step discount of [`Preset::Default`]: 0.99 per 0.1 s control step, a horizon of about 10 s
/// (0.99^100 = 0.37), several held decisions, where the per-decision 0.6 looked 3 s ahead.
pub const DEFAULT_STEP_GAMMA: f64 = 0.99;
/// Trace decay of [`Preset::Default`].
pub const DEFAULT_LAMBDA: f64 = 0.8;
/// Conservative rules of [`Preset::Default`]: 20 visits of both actions and a 0.5 value gap (a tenth
/// of a goal). Looser thresholds (10 visits, 0.2) let 30-90 departures through per run, and on the
/// tuning seeds every such set lost win rate against FORWARD (docs/blocker.md).
pub const DEFAULT_RULES: RuleBuilding = RuleBuilding::Conservative {
    min_visits: 20,
    margin: 0.5,
};

impl TrainConfig {
    /// A run of `trials` trials of `game` with the [`Preset::Default`] learner and `variant` (fuzzy
    /// Q-learning without the preset's eligibility traces, which need crisp Q-learning).
    pub fn new(game: GameConfig, trials: usize, seed: u64, variant: Variant) -> Self {
        let mut config = Self::preset(Preset::Default, game, trials, seed);
        config.variant = variant;
        if variant == Variant::FuzzyQ {
            config.learner.traces = Traces::None;
        }
        config
    }

    /// A run of `trials` trials of `game` in the configuration `preset`.
    pub fn preset(preset: Preset, game: GameConfig, trials: usize, seed: u64) -> Self {
        let mut config = Self {
            game,
            trials,
            seed,
            variant: Variant::Paper,
            learner: LearnerSettings::for_trials(trials),
            state: StateConfig::default(),
            heading: HeadingActionConfig::default(),
            search: None,
        };
        match preset {
            Preset::Default => {
                config.search = Some(PolicySearch::default());
                config.learner.credit = Credit::SemiMarkov;
                config.learner.gamma = Schedule::constant(DEFAULT_STEP_GAMMA);
                config.learner.traces = Traces::Watkins {
                    lambda: DEFAULT_LAMBDA,
                };
                config.learner.rules = DEFAULT_RULES;
                config.learner.act_through_rules = true;
                config.learner.exploration = Exploration::Boltzmann {
                    temperature: crate::schedules::temperature_schedule(
                        crate::schedules::DEFAULT_PRESET_TEMPERATURE,
                        trials,
                    ),
                };
            }
            Preset::Faithful => {
                config.heading.reference = strategies::blocker::ActionReference::OwnHeading;
                config.game.reward = strategies::reward::RewardConfig::paper();
            }
            Preset::BlockingPoint => {}
        }
        config
    }

    /// Checks every part of the configuration: the game (with its reward), the trial count (1 to
    /// [`MAX_TRAINING_TRIALS`]), the schedules and prior, the state encoding and the heading actions.
    pub fn validate(&self) -> Result<(), LabError> {
        self.game.validate()?;
        if self.trials == 0 {
            return Err(LabError::ZeroCount { name: "trials" });
        }
        if self.trials > MAX_TRAINING_TRIALS {
            return Err(LabError::TooManyTrials {
                what: "training run",
                trials: self.trials as u64,
                max: MAX_TRAINING_TRIALS as u64,
            });
        }
        self.learner.validate()?;
        self.learner_config().validate()?;
        self.heading.validate()?;
        StateEncoder::new(self.state.clone())?;
        if let Some(search) = &self.search {
            search.validate()?;
            if let Some(f) = search.midway
                && search.midway_trial(self.trials).is_none()
            {
                return Err(LabError::parameter(
                    "search midway",
                    f,
                    "a fraction that falls on a trial strictly inside the run (more trials)",
                ));
            }
        }
        Ok(())
    }

    /// The seeds of the policy selection's scenarios: the trial seeds that follow the run's last
    /// trial, so no scenario was learned from; like every training seed they are below
    /// [`HELD_OUT_SEED_BASE`], outside the evaluation ranges.
    pub fn search_scenarios(&self) -> Vec<u64> {
        let count = self.search.as_ref().map_or(0, |s| s.scenarios);
        self.trial_seeds_after_run(0, count)
    }

    /// The seeds the selection's second look may play ([`PolicySearch::second_look_limit`], in
    /// rounds of [`PolicySearch::confirm`]): the trial seeds that follow [`Self::search_scenarios`].
    pub fn confirm_scenarios(&self) -> Vec<u64> {
        let (first, count) = self
            .search
            .as_ref()
            .map_or((0, 0), |s| (s.scenarios, s.second_look_limit()));
        self.trial_seeds_after_run(first, count)
    }

    /// The seeds of `count` trials numbered from `skip` past the run's last trial.
    fn trial_seeds_after_run(&self, skip: usize, count: usize) -> Vec<u64> {
        // Saturating: an unvalidated trial count near `usize::MAX` must not overflow here.
        let start = self.trials.saturating_add(skip);
        (start..start.saturating_add(count))
            .map(|trial| training_trial_seed(self.seed, trial))
            .collect()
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
    /// The policy selection's result, once the last trial is learned.
    selection: Option<PolicySelection>,
    /// The midway selection's result ([`PolicySearch::midway`]), once its trial is learned.
    midway: Option<PolicySelection>,
    /// Policies the selections of this run played, with their wins (a resumed run replays them).
    played: SelectionCache,
    /// Threads the policy selection plays on (results do not depend on it).
    search_threads: usize,
}

/// The serialised form of a trainer checkpoint (the learner through `rl`'s own checked format).
#[derive(Serialize, Deserialize)]
struct CheckpointFile {
    run_id: String,
    config: TrainConfig,
    history: Vec<TrialSummary>,
    learner: Vec<u8>,
    midway: Option<PolicySelection>,
}

/// A trainer read back from a checkpoint, with the id of the run that wrote it.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// Id of the run the checkpoint belongs to (see `crate::run_folder::RunManifest`).
    pub run_id: String,
    /// The trainer, ready to continue.
    pub trainer: Trainer,
}

impl Trainer {
    /// A fresh run; errors on an invalid configuration.
    pub fn new(config: TrainConfig) -> Result<Self, LabError> {
        config.validate()?;
        let encoder = StateEncoder::new(config.state.clone())?;
        let mut learner = Learner::new(config.learner_config())?;
        let prior = config.learner.forward_prior;
        if prior != 0.0 {
            let forward = strategies::blocker::HeadingAction::Forward.index();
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
            selection: None,
            midway: None,
            played: SelectionCache::default(),
            search_threads: 1,
        })
    }

    /// Lets the policy selection play on `threads` threads (at least 1; the result is the same).
    pub fn set_search_threads(&mut self, threads: usize) {
        self.search_threads = threads.max(1);
    }

    /// What the policy selection measured and adopted, once the run is finished (`None` before, or
    /// when the run has no selection).
    pub fn selection(&self) -> Option<&PolicySelection> {
        self.selection.as_ref()
    }

    /// What the midway selection measured and adopted, once its trial is learned (`None` before, or
    /// when the run has none).
    pub fn midway_selection(&self) -> Option<&PolicySelection> {
        self.midway.as_ref()
    }

    /// The trials after which the midway selection runs, if the run has one.
    fn midway_trial(&self) -> Option<usize> {
        self.config
            .search
            .as_ref()
            .and_then(|s| s.midway_trial(self.config.trials))
    }

    /// Runs the configured policy selection on the rules learned so far.
    fn run_selection(&mut self) -> Result<Option<PolicySelection>, LabError> {
        let Some(search) = &self.config.search else {
            return Ok(None);
        };
        let rules = self.rules()?;
        let scenarios = self.config.search_scenarios();
        let fresh = self.config.confirm_scenarios();
        select_policy_cached(
            search,
            &self.config.game,
            &rules,
            [&scenarios, &fresh],
            self.search_threads,
            &mut self.played,
        )
        .map(Some)
    }

    /// The end-of-training selection.
    fn select(&mut self) -> Result<(), LabError> {
        self.selection = self.run_selection()?;
        Ok(())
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
    pub fn run_trial(&mut self) -> Result<TrialSummary, LabError> {
        let trial = self.history.len();
        let seed = training_trial_seed(self.config.seed, trial);
        let setup = self.learning_setup()?;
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
        if Some(self.history.len()) == self.midway_trial() {
            self.midway = self.run_selection()?;
        }
        if self.history.len() == self.config.trials {
            self.select()?;
        }
        Ok(summary)
    }

    /// What the learning brain of this run needs: after the midway selection, its adopted support
    /// distance and lateral shift.
    fn learning_setup(&self) -> Result<LearningSetup, LabError> {
        let adopted = self
            .midway
            .as_ref()
            .map_or(Candidate::INTERCEPTOR, PolicySelection::adopted);
        let support = adopted
            .push_beyond
            .map(|r| SupportMode::for_game(r, &self.config.game))
            .transpose()?;
        Ok(LearningSetup {
            heading: self.config.heading.clone(),
            gate: self.config.gate(),
            variant: self.config.variant,
            credit: self.config.learner.credit,
            n_step: self.config.learner.n_step,
            reward: self.config.game.reward.clone(),
            act_through: self
                .config
                .learner
                .act_through_rules
                .then_some(self.config.learner.rules),
            support,
            block_lateral: adopted.block_lateral,
        })
    }

    /// Plays the remaining trials, calling `on_trial` after each.
    pub fn run_to_end(&mut self, on_trial: &mut dyn FnMut(&TrialSummary)) -> Result<(), LabError> {
        while !self.finished() {
            let summary = self.run_trial()?;
            on_trial(&summary);
        }
        Ok(())
    }

    /// The learned policy: one rule per state visited at least once, built by the run's
    /// [`RuleBuilding`], then, when the run has a policy selection and is finished, the candidate
    /// the selection adopted (FORWARD everywhere, the interceptor, when it adopted none).
    pub fn policy(&self) -> Result<Policy, LabError> {
        let rules = self.rules()?;
        match &self.selection {
            Some(selection) => selection.adopted().apply(&rules, &self.config.game),
            None => Ok(rules),
        }
    }

    /// The learned rules without a support mode.
    fn rules(&self) -> Result<Policy, LabError> {
        Ok(Policy::from_table(
            self.learner.q_table(),
            self.config.learner.rules,
            self.config.state.clone(),
            self.config.heading.clone(),
            self.config.gate(),
        )?)
    }

    /// Saves a checkpoint of the run `run_id` atomically (temp file + rename).
    pub fn save_checkpoint(&self, path: &Path, run_id: &str) -> Result<(), LabError> {
        let file = CheckpointFile {
            run_id: run_id.to_owned(),
            config: self.config.clone(),
            history: self.history.clone(),
            learner: rl::persist::to_bytes(&self.learner)?,
            midway: self.midway.clone(),
        };
        Ok(checked::write(path, &CHECKPOINT_FILE_KIND, &file)?)
    }

    /// Loads a checkpoint written by [`Trainer::save_checkpoint`]; resuming from it gives bit-identical
    /// trials and policy to an uninterrupted run. Errors name the file.
    pub fn load_checkpoint(path: &Path) -> Result<Checkpoint, LabError> {
        let file: CheckpointFile = checked::read(path, &CHECKPOINT_FILE_KIND)?;
        Self::from_file(file).map_err(|e| e.in_file(path))
    }

    fn from_file(file: CheckpointFile) -> Result<Checkpoint, LabError> {
        let learner = rl::persist::from_bytes(&file.learner)?;
        let mut trainer = Self::new(file.config)?;
        if learner.config() != trainer.learner.config() {
            return Err(LabError::Corrupt {
                what: "checkpoint",
                reason: "its learner does not match its training configuration",
            });
        }
        if file.history.len() > trainer.config.trials
            || file.history.iter().enumerate().any(|(i, s)| s.trial != i)
        {
            return Err(LabError::Corrupt {
                what: "checkpoint",
                reason: "its history is not the run's first trials in order",
            });
        }
        let midway_due = trainer
            .midway_trial()
            .is_some_and(|k| file.history.len() >= k);
        if midway_due != file.midway.is_some() {
            return Err(LabError::Corrupt {
                what: "checkpoint",
                reason: "its midway selection does not match its history",
            });
        }
        trainer.learner = learner;
        trainer.history = file.history;
        trainer.midway = file.midway;
        if trainer.finished() {
            trainer.select()?;
        }
        Ok(Checkpoint {
            run_id: file.run_id,
            trainer,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trial count near `usize::MAX` (a `-1` cast) is refused by `validate`, and the scenario seeds
    /// of an unvalidated configuration no longer overflow the trial numbering.
    #[test]
    fn absurd_trial_counts_are_refused() {
        let config = TrainConfig::new(GameConfig::default(), usize::MAX, 1, Variant::Paper);
        assert!(matches!(
            config.validate(),
            Err(LabError::TooManyTrials {
                what: "training run",
                max,
                ..
            }) if max == MAX_TRAINING_TRIALS as u64
        ));
        assert!(matches!(
            Trainer::new(config.clone()),
            Err(LabError::TooManyTrials { .. })
        ));
        assert!(config.search_scenarios().is_empty());
        let largest = TrainConfig::new(
            GameConfig::default(),
            MAX_TRAINING_TRIALS,
            1,
            Variant::Paper,
        );
        assert!(largest.validate().is_ok());
        assert_eq!(
            largest.search_scenarios().len(),
            PolicySearch::default().scenarios
        );
    }

    /// A checkpoint that passes the file checks but whose history is out of order is refused as
    /// `Corrupt`, naming the file (a resumed run would otherwise renumber its trials).
    #[test]
    fn an_inconsistent_checkpoint_is_corrupt() {
        let game = GameConfig {
            max_steps: 50,
            ..GameConfig::default()
        };
        let mut trainer = Trainer::new(TrainConfig::new(game, 3, 5, Variant::Paper)).unwrap();
        trainer.run_trial().unwrap();
        let mut history = trainer.history().to_vec();
        history[0].trial = 1;
        let file = CheckpointFile {
            run_id: "run".into(),
            config: trainer.config().clone(),
            history,
            learner: rl::persist::to_bytes(trainer.learner()).unwrap(),
            midway: None,
        };
        let path =
            std::env::temp_dir().join(format!("fishpolo-corrupt-{}.ckpt", std::process::id()));
        checked::write(&path, &CHECKPOINT_FILE_KIND, &file).unwrap();
        let err = Trainer::load_checkpoint(&path).unwrap_err();
        std::fs::remove_file(&path).unwrap();
        assert!(
            matches!(
                err.root(),
                LabError::Corrupt {
                    what: "checkpoint",
                    ..
                }
            ),
            "{err:?}"
        );
        assert!(err.to_string().contains(&*path.to_string_lossy()), "{err}");
    }
}
