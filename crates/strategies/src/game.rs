//! One trial of water polo 2 vs 1: the attacker, the blocker and the defender in a `polo_sim::World`.
//!
//! Each control step every player decides from the *observed* (noisy) poses, the world advances one
//! control period, and the blocker's brain is told what happened ([`StepFeedback`]: the true states
//! before and after the step, its events, and whether the trial ended). A trial ends at a goal or after
//! `max_steps`. Rewards are the learning brain's business (`crate::blocker::reward`).

use polo_sim::{
    Event, FishCommand, Observation, Recording, Snapshot, StepOutcome, World, WorldConfig,
};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::attacker::{Attacker, AttackerConfig};
use crate::defender::{Defender, DefenderConfig};
use crate::error::StrategyError;
use crate::frame::Vec2;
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
    let mut trial = TrialState::new(cfg, seed, record)?;
    let mut events = Vec::new();
    // One control step; `Some(end)` on the last. Errors end the trial, after `end_trial` below.
    let mut step = || -> Result<Option<TrialEnd>, StrategyError> {
        check_observation(&trial.before.observed)?;
        let commands = [
            trial.attacker_command()?,
            trial.blocker_command(&mut *blocker)?,
            trial.defender_command(cfg)?,
        ];
        let outcome = trial.advance(cfg, commands, Some(&mut *blocker))?;
        events.extend(outcome.events.iter().map(|e| (trial.steps, *e)));
        Ok(trial.end)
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
    let outcome = match trial.end {
        Some(TrialEnd::Goal) => Outcome::Goal { step: trial.steps },
        _ => Outcome::Defended,
    };
    Ok(TrialReport {
        seed,
        outcome,
        steps: trial.steps,
        events,
        recording: trial.recording,
    })
}

/// The world and the scripted players of one trial, played one control step at a time: the one body
/// of the game loop, shared by [`run_trial`] and [`crate::Match`] (which lets outside controls replace
/// the players' own decisions).
#[derive(Clone)]
pub(crate) struct TrialState {
    /// The tank, the bodies and the physics, with the game's step limit.
    pub(crate) world: World,
    /// Centre of the gate mouth the offence attacks (m, world frame).
    pub(crate) gate_mouth: Vec2,
    /// The attacker's strategy.
    pub(crate) attacker: Attacker,
    /// The defender's strategy.
    pub(crate) defender: Defender,
    /// The blocker's own random stream.
    pub(crate) rng: Xoshiro256PlusPlus,
    /// The state at the start of the next step (true and observed).
    pub(crate) before: Snapshot,
    /// Control steps played.
    pub(crate) steps: u32,
    /// How the trial ended, once it has.
    pub(crate) end: Option<TrialEnd>,
    /// The replay, when asked for.
    pub(crate) recording: Option<Recording>,
}

impl TrialState {
    /// The trial of `cfg` from `seed` (`cfg` already validated).
    pub(crate) fn new(cfg: &GameConfig, seed: u64, record: bool) -> Result<Self, StrategyError> {
        // The game's step limit rules: the world is told the same limit, so it truncates exactly there.
        let mut world_config = cfg.world.clone();
        world_config.physics.max_steps = cfg.max_steps;
        let world = World::new(world_config)?;
        let gate_mouth = world.gate_mouth_center();
        let (attacker, defender) = players(cfg, &world, gate_mouth)?;
        let mut trial = Self {
            before: world.snapshot(),
            world,
            gate_mouth,
            attacker,
            defender,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed ^ BLOCKER_STREAM),
            steps: 0,
            end: None,
            recording: None,
        };
        trial.reset(cfg, seed, record)?;
        Ok(trial)
    }

    /// Starts the trial afresh from `seed`: the world reset, new players, the blocker's stream
    /// `Xoshiro256PlusPlus::seed_from_u64(seed ^ BLOCKER_STREAM)`.
    pub(crate) fn reset(
        &mut self,
        cfg: &GameConfig,
        seed: u64,
        record: bool,
    ) -> Result<(), StrategyError> {
        self.world.reset(seed);
        (self.attacker, self.defender) = players(cfg, &self.world, self.gate_mouth)?;
        self.rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ BLOCKER_STREAM);
        self.before = self.world.snapshot();
        self.steps = 0;
        self.end = None;
        self.recording = record.then(|| Recording::new(&self.world));
        Ok(())
    }

    /// The attacker's own decision, from the observation at the start of the step.
    pub(crate) fn attacker_command(&mut self) -> Result<FishCommand, StrategyError> {
        let obs = self.before.observed;
        Ok(self.attacker.act(&obs.fish[ATTACKER], obs.disk)?.command)
    }

    /// `brain`'s decision for the blocker, from the observation at the start of the step.
    pub(crate) fn blocker_command(
        &mut self,
        brain: &mut dyn BlockerBrain,
    ) -> Result<FishCommand, StrategyError> {
        brain.act(&self.before.observed, &mut self.rng)
    }

    /// The defender's own decision (or its parking, when `cfg` leaves it out of play).
    pub(crate) fn defender_command(
        &mut self,
        cfg: &GameConfig,
    ) -> Result<FishCommand, StrategyError> {
        let obs = self.before.observed;
        if cfg.defender_enabled {
            let others = [obs.fish[ATTACKER], obs.fish[BLOCKER]];
            Ok(self
                .defender
                .act_among(&obs.fish[DEFENDER], obs.disk, &others)?
                .command)
        } else {
            Ok(self.defender.park(&obs.fish[DEFENDER]))
        }
    }

    /// Advances the world one control step with `commands` (0 attacker, 1 blocker, 2 defender),
    /// records it, decides whether the trial ended ([`TrialState::end`]) and tells `brain` what
    /// happened. The trial moves on even when the brain's feedback fails; that error is returned.
    pub(crate) fn advance(
        &mut self,
        cfg: &GameConfig,
        commands: [FishCommand; 3],
        brain: Option<&mut dyn BlockerBrain>,
    ) -> Result<StepOutcome, StrategyError> {
        let outcome = self.world.step(&commands);
        self.steps += 1;
        let after = self.world.snapshot();
        if let Some(r) = self.recording.as_mut() {
            r.record(&self.world, &outcome);
        }
        let goal = outcome.terminated || outcome.events.iter().any(|e| matches!(e, Event::Goal));
        // The game's step limit is the world's too (set in `new`), so one limit decides a time cut-off.
        self.end = if goal {
            Some(TrialEnd::Goal)
        } else if outcome.truncated || self.steps >= cfg.max_steps {
            Some(TrialEnd::TimeLimit)
        } else {
            None
        };
        let before = std::mem::replace(&mut self.before, after);
        if let Some(brain) = brain {
            brain.feedback(&StepFeedback {
                before: &before,
                after: &after,
                outcome: &outcome,
                end: self.end,
            })?;
        }
        Ok(outcome)
    }
}

/// The attacker and the defender of `cfg`, fresh, in `world`'s tank.
fn players(
    cfg: &GameConfig,
    world: &World,
    gate_mouth: Vec2,
) -> Result<(Attacker, Defender), StrategyError> {
    let tank = world.config().tank;
    Ok((
        Attacker::in_tank(&cfg.attacker, gate_mouth, tank.length, tank.width)?,
        Defender::in_tank(&cfg.defender, gate_mouth, tank.length, tank.width)?,
    ))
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
