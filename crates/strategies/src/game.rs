//! One trial of water polo 2 vs 1: the attacker, the blocker and the defender in a `polo_sim::World`.
//!
//! Each control step every player decides from the *observed* (noisy) poses, the world advances one
//! control period, the blocker's reward is computed from the true states before and after
//! ([`crate::blocker::step_reward`]) and fed back. A trial ends at a goal or after `max_steps`.

use polo_sim::{Event, FishCommand, Observation, Recording, World, WorldConfig};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::attacker::{Attacker, AttackerConfig};
use crate::blocker::{RewardConfig, step_reward};
use crate::defender::{Defender, DefenderConfig};
use crate::error::StrategyError;

/// Index of the attacker in the world.
pub const ATTACKER: usize = 0;
/// Index of the blocker in the world.
pub const BLOCKER: usize = 1;
/// Index of the defender in the world.
pub const DEFENDER: usize = 2;

/// Mixed into the trial seed to derive the blocker's own random stream, so the blocker's
/// exploration never shares numbers with the world's start positions or noise.
pub const BLOCKER_STREAM: u64 = 0xB10C_4E55_D1CE_0001;

/// The paper's trial length: 3000 control steps of 0.1 s.
pub const DEFAULT_MAX_STEPS: u32 = 3000;

/// Everything that defines a game.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GameConfig {
    /// The tank, the bodies and the physics.
    pub world: WorldConfig,
    /// The attacker's strategy.
    pub attacker: AttackerConfig,
    /// The defender's strategy.
    pub defender: DefenderConfig,
    /// Whether the defender plays; when false it parks out of play beside the gate.
    pub defender_enabled: bool,
    /// The blocker's reward.
    pub reward: RewardConfig,
    /// Control steps after which the trial ends as defended. Default 3000. The one step limit of a
    /// game: it overrides `world.physics.max_steps`, and the learner's terminal / cut-off labelling
    /// uses it too.
    pub max_steps: u32,
}

impl Default for GameConfig {
    fn default() -> Self {
        Self {
            world: WorldConfig::default(),
            attacker: AttackerConfig::default(),
            defender: DefenderConfig::default(),
            defender_enabled: true,
            reward: RewardConfig::default(),
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

impl GameConfig {
    /// Checks the strategies' configurations, the reward and the step limit (the world checks its own).
    pub fn validate(&self) -> Result<(), StrategyError> {
        self.attacker.validate()?;
        self.defender.validate()?;
        self.reward
            .validate()
            .map_err(StrategyError::InvalidConfig)?;
        if self.max_steps == 0 {
            return Err(StrategyError::InvalidConfig(
                "max_steps must be at least 1".into(),
            ));
        }
        Ok(())
    }
}

/// What a blocker sees and does each control step (the game owns the World).
pub trait BlockerBrain {
    /// Command for the blocker this control step, from what players observe.
    fn act(&mut self, obs: &Observation, rng: &mut Xoshiro256PlusPlus) -> FishCommand;
    /// Called after every step with the reward the game computed ([`crate::blocker::step_reward`])
    /// and the new observation; `done` is true on the trial's last step.
    fn feedback(&mut self, reward: f64, next: &Observation, done: bool);
    /// Called once when the trial ends.
    fn end_trial(&mut self) {}
}

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Outcome {
    /// The offence scored at this control step (1-based: the number of steps played).
    Goal {
        /// Control steps played when the goal counted.
        step: u32,
    },
    /// The step limit was reached without a goal.
    Defended,
}

impl Outcome {
    /// Whether the offence won.
    pub fn is_goal(&self) -> bool {
        matches!(self, Outcome::Goal { .. })
    }
}

/// Everything a trial produced.
#[derive(Clone, Debug)]
pub struct TrialReport {
    /// The seed the world was reset with.
    pub seed: u64,
    /// How the trial ended.
    pub outcome: Outcome,
    /// Control steps played.
    pub steps: u32,
    /// The blocker's reward at every step.
    pub rewards: Vec<f64>,
    /// Sum of `rewards`.
    pub total_reward: f64,
    /// Every world event, with the control step (1-based) at whose end it happened.
    pub events: Vec<(u32, Event)>,
    /// The world's replay recording, when asked for.
    pub recording: Option<Recording>,
}

/// Plays one trial from `seed` with `blocker` driving fish 1, optionally recording a replay.
///
/// A trial is a pure function of the configuration, the brain's state and the seed: the world is
/// reset with `seed` and the blocker's random stream is `Xoshiro256PlusPlus::seed_from_u64(seed ^
/// BLOCKER_STREAM)`.
pub fn run_trial(
    cfg: &GameConfig,
    blocker: &mut dyn BlockerBrain,
    seed: u64,
    record: bool,
) -> Result<TrialReport, StrategyError> {
    cfg.validate()?;
    // The game's step limit rules: the world is told the same limit, so it truncates exactly there.
    let mut world_config = cfg.world.clone();
    world_config.physics.max_steps = cfg.max_steps;
    let mut world = World::new(world_config)?;
    world.reset(seed);
    let gate = world.gate_mouth_center();
    let tank = world.config().tank;
    let mut attacker = Attacker::in_tank(&cfg.attacker, gate, tank.length, tank.width)?;
    let mut defender = Defender::in_tank(&cfg.defender, gate, tank.length, tank.width)?;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ BLOCKER_STREAM);
    let mut recording = record.then(|| Recording::new(&world));

    let mut before = world.snapshot();
    let mut rewards = Vec::with_capacity(cfg.max_steps as usize);
    let mut events = Vec::new();
    let mut outcome = Outcome::Defended;
    let mut steps = 0;
    while steps < cfg.max_steps {
        let obs = before.observed;
        check_observation(&obs)?;
        let attack = attacker.act(&obs.fish[ATTACKER], obs.disk)?.command;
        let block = blocker.act(&obs, &mut rng);
        let defend = if cfg.defender_enabled {
            let others = [obs.fish[ATTACKER], obs.fish[BLOCKER]];
            defender
                .act_among(&obs.fish[DEFENDER], obs.disk, &others)?
                .command
        } else {
            defender.park(&obs.fish[DEFENDER])
        };
        let result = world.step(&[attack, block, defend]);
        steps += 1;
        let after = world.snapshot();
        if let Some(r) = recording.as_mut() {
            r.record(&world, &result);
        }
        let reward = step_reward(&cfg.reward, &before, &after, &result);
        rewards.push(reward);
        let goal = result.events.iter().any(|e| matches!(e, Event::Goal));
        events.extend(result.events.iter().map(|e| (steps, *e)));
        let done = goal || result.terminated || result.truncated || steps >= cfg.max_steps;
        blocker.feedback(reward, &after.observed, done);
        before = after;
        if goal || result.terminated {
            outcome = Outcome::Goal { step: steps };
            break;
        }
        if result.truncated {
            break;
        }
    }
    blocker.end_trial();
    let total_reward = rewards.iter().sum();
    Ok(TrialReport {
        seed,
        outcome,
        steps,
        rewards,
        total_reward,
        events,
        recording,
    })
}

fn check_observation(obs: &Observation) -> Result<(), StrategyError> {
    let finite = obs.disk.is_finite()
        && obs
            .fish
            .iter()
            .all(|p| p.position.is_finite() && p.heading.is_finite());
    if finite {
        Ok(())
    } else {
        Err(StrategyError::InvalidInput(format!(
            "non-finite observation {obs:?}"
        )))
    }
}
