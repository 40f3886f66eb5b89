//! One trial of water polo 2 vs 1: the attacker, the blocker and the defender in a `polo_sim::World`.
//!
//! Each control step every player decides from the *observed* (noisy) poses, the world advances one
//! control period, and the blocker's brain is told what happened ([`StepFeedback`]: the true states
//! before and after the step, its events, and whether the trial ended). A trial ends at a goal or after
//! `max_steps`. Rewards are the learning brain's business (`crate::blocker::reward`).

use polo_sim::{Event, Observation, Recording, World, WorldConfig};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::attacker::{Attacker, AttackerConfig};
use crate::defender::{Defender, DefenderConfig};
use crate::error::StrategyError;
pub use crate::player::{ATTACKER, BLOCKER, BlockerBrain, DEFENDER, StepFeedback, TrialEnd};
use crate::reward::RewardConfig;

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
        self.reward.validate()?;
        if self.max_steps == 0 {
            return Err(StrategyError::ZeroCount { name: "max_steps" });
        }
        Ok(())
    }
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
    let mut events = Vec::new();
    let mut outcome = Outcome::Defended;
    let mut steps = 0;
    // One control step; `Some(end)` on the last. Errors end the trial, after `end_trial` below.
    let mut step = || -> Result<Option<TrialEnd>, StrategyError> {
        let obs = before.observed;
        check_observation(&obs)?;
        let attack = attacker.act(&obs.fish[ATTACKER], obs.disk)?.command;
        let block = blocker.act(&obs, &mut rng)?;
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
        let goal = result.terminated || result.events.iter().any(|e| matches!(e, Event::Goal));
        events.extend(result.events.iter().map(|e| (steps, *e)));
        // The game's step limit is the world's too (set above), so one limit decides a time cut-off.
        let end = if goal {
            outcome = Outcome::Goal { step: steps };
            Some(TrialEnd::Goal)
        } else if result.truncated || steps >= cfg.max_steps {
            Some(TrialEnd::TimeLimit)
        } else {
            None
        };
        blocker.feedback(&StepFeedback {
            before: &before,
            after: &after,
            outcome: &result,
            end,
        })?;
        before = after;
        Ok(end)
    };
    let played = loop {
        match step() {
            Ok(None) => {}
            Ok(Some(_)) => break Ok(()),
            Err(e) => break Err(e),
        }
    };
    blocker.end_trial();
    played?;
    Ok(TrialReport {
        seed,
        outcome,
        steps,
        events,
        recording,
    })
}

/// Refuses an observation with a non-finite pose or disk position.
pub(crate) fn check_observation(obs: &Observation) -> Result<(), StrategyError> {
    let finite = obs.disk.is_finite()
        && obs
            .fish
            .iter()
            .all(|p| p.position.is_finite() && p.heading.is_finite());
    if finite {
        Ok(())
    } else {
        Err(StrategyError::non_finite("observation", obs))
    }
}
