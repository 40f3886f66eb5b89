//! The blocker brains: the learned one (learning and, after learning, the Mamdani controller) and the
//! three baselines (none, random, hand-coded interceptor).

use std::str::FromStr;

use fuzzy::SparseActivation;
use polo_sim::{FishCommand, Observation};
use rand::RngExt;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{Action, Activation, Learner, Transition};
use serde::{Deserialize, Serialize};

use crate::actions::{ActionConfig, steer, swim_to};
use crate::blocker::blocking_point::{STEERING_BLOCK_AHEAD, blocking_point};
use crate::blocker::controller::BlockerController;
use crate::blocker::heading::{
    ActionReference, BLOCKER_ACTIONS, HeadingAction, HeadingActionConfig,
};
use crate::blocker::policy::Policy;
use crate::blocker::state::{STATE_INPUTS, StateEncoder};
use crate::error::StrategyError;
use crate::frame::{DiskFrame, Vec2};
use crate::game::{BLOCKER, BlockerBrain, DEFENDER};

/// Which blocker plays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BlockerKind {
    /// No blocker: the blocker stays still where it starts, out of play.
    None,
    /// A random blocker: one of the five heading actions, uniformly, every control step.
    Random,
    /// The hand-coded interceptor: swims to the point between the defender and the disk.
    HandCoded,
    /// The learned blocker, driven by the Mamdani controller of a [`Policy`].
    Learned,
}

impl BlockerKind {
    /// All kinds, baselines first.
    pub const ALL: [BlockerKind; 4] = [Self::None, Self::Random, Self::HandCoded, Self::Learned];

    /// Lower-case name, as parsed by `FromStr`.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Random => "random",
            Self::HandCoded => "handcoded",
            Self::Learned => "learned",
        }
    }
}

impl std::fmt::Display for BlockerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for BlockerKind {
    type Err = StrategyError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "none" => Ok(Self::None),
            "random" => Ok(Self::Random),
            "handcoded" | "hand-coded" => Ok(Self::HandCoded),
            "learned" => Ok(Self::Learned),
            other => Err(StrategyError::InvalidConfig(format!(
                "unknown blocker `{other}` (expected none, random, handcoded or learned)"
            ))),
        }
    }
}

/// A fresh brain of `kind`; [`BlockerKind::Learned`] needs a policy (its controller is built from it).
pub fn make_brain(
    kind: BlockerKind,
    policy: Option<&Policy>,
) -> Result<Box<dyn BlockerBrain>, StrategyError> {
    Ok(match kind {
        BlockerKind::None => Box::new(IdleBlocker),
        BlockerKind::Random => Box::new(RandomBlocker::new(HeadingActionConfig::default())?),
        BlockerKind::HandCoded => Box::new(InterceptorBlocker::new(InterceptorConfig::default())?),
        BlockerKind::Learned => {
            let policy = policy.ok_or_else(|| {
                StrategyError::InvalidConfig("the learned blocker needs a policy".into())
            })?;
            Box::new(ControllerBlocker::new(policy)?)
        }
    })
}

/// The six inputs of `encoder` from an observation, for an offence attacking `gate`.
pub fn observation_inputs(
    encoder: &StateEncoder,
    obs: &Observation,
    gate: Vec2,
) -> Result<[f64; STATE_INPUTS], StrategyError> {
    let frame = DiskFrame::new(obs.disk, gate)?;
    let inputs = encoder.inputs_in_frame(&frame, obs.fish[BLOCKER], obs.fish[DEFENDER]);
    if inputs.iter().all(|v| v.is_finite()) {
        Ok(inputs)
    } else {
        Err(StrategyError::InvalidInput(format!(
            "observation gives non-finite blocker inputs {inputs:?}"
        )))
    }
}

/// Baseline "none": the blocker keeps still (tail at rest) where it starts.
#[derive(Clone, Copy, Debug, Default)]
pub struct IdleBlocker;

impl BlockerBrain for IdleBlocker {
    fn act(&mut self, _obs: &Observation, _rng: &mut Xoshiro256PlusPlus) -> FishCommand {
        FishCommand::STOP
    }

    fn feedback(&mut self, _reward: f64, _next: &Observation, _done: bool) {}
}

/// Baseline "random": a uniformly random heading action every control step (0.1 s), from the game's
/// per-trial blocker stream.
#[derive(Clone, Debug)]
pub struct RandomBlocker {
    heading: HeadingActionConfig,
    held: Hold,
}

impl RandomBlocker {
    /// A random blocker mapping actions to gaits with `heading`.
    pub fn new(heading: HeadingActionConfig) -> Result<Self, StrategyError> {
        heading.validate()?;
        Ok(Self {
            heading,
            held: Hold::default(),
        })
    }
}

/// A decision (a heading change, rad) held for `hold_steps` control steps.
#[derive(Clone, Copy, Debug, Default)]
struct Hold {
    change: f64,
    left: u32,
}

impl Hold {
    /// The held heading change, or a fresh one from `decide` when the hold has run out.
    fn next(&mut self, hold_steps: u32, decide: impl FnOnce() -> f64) -> f64 {
        if self.left == 0 {
            self.change = decide();
            self.left = hold_steps;
        }
        self.left -= 1;
        self.change
    }
}

impl BlockerBrain for RandomBlocker {
    fn act(&mut self, obs: &Observation, rng: &mut Xoshiro256PlusPlus) -> FishCommand {
        let heading = &self.heading;
        let change = self.held.next(heading.hold_steps, || {
            HeadingAction::ALL[rng.random_range(0..BLOCKER_ACTIONS)].heading_change()
        });
        command_toward(heading, obs, change)
    }

    fn feedback(&mut self, _reward: f64, _next: &Observation, _done: bool) {}

    fn end_trial(&mut self) {
        self.held = Hold::default();
    }
}

/// Settings of the hand-coded interceptor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InterceptorConfig {
    /// How far ahead of the defender, along its heading, the interceptor aims (m). Default 0.45 m: just
    /// beyond the defender's nose (half a body length, 0.2 m, plus a body width of margin). The defender
    /// guards facing the disk and charges straight at it, so this point is between the defender and the
    /// disk whenever it matters, and it is where the defender is about to be. (Aiming at a point on the
    /// segment defender -> disk instead, or at its midpoint, won less: 0.40-0.46 against 0.67 on 300
    /// held-out seeds, because a defender turning away from the disk is not headed there.)
    pub standoff: f64,
    /// Point-to-point swimming (action 0) settings.
    pub swim: ActionConfig,
}

impl Default for InterceptorConfig {
    fn default() -> Self {
        Self {
            standoff: STEERING_BLOCK_AHEAD,
            swim: ActionConfig::default(),
        }
    }
}

/// Baseline "hand-coded": swims (action 0) to the point just ahead of the defender's nose, between the
/// defender and the disk when the defender heads for the disk.
#[derive(Clone, Debug)]
pub struct InterceptorBlocker {
    config: InterceptorConfig,
}

impl InterceptorBlocker {
    /// An interceptor; errors if `standoff` is negative or not finite or the swim settings are invalid.
    pub fn new(config: InterceptorConfig) -> Result<Self, StrategyError> {
        if !(config.standoff.is_finite() && config.standoff >= 0.0) {
            return Err(StrategyError::InvalidConfig(format!(
                "interceptor standoff {} m must be finite and >= 0",
                config.standoff
            )));
        }
        config.swim.validate()?;
        Ok(Self { config })
    }

    /// The point the interceptor swims to (m, world frame).
    pub fn target(&self, obs: &Observation) -> Vec2 {
        let defender = obs.fish[DEFENDER];
        blocking_point(defender.position, defender.heading, self.config.standoff)
    }
}

impl BlockerBrain for InterceptorBlocker {
    fn act(&mut self, obs: &Observation, _rng: &mut Xoshiro256PlusPlus) -> FishCommand {
        swim_to(&obs.fish[BLOCKER], self.target(obs), &self.config.swim)
    }

    fn feedback(&mut self, _reward: f64, _next: &Observation, _done: bool) {}
}

/// The gait command of a heading change (rad, left positive).
///
/// This is the literal mapping ([`ActionReference::OwnHeading`]); [`command_toward`] applies the
/// configured reference.
pub fn command_for(heading: &HeadingActionConfig, heading_change: f64) -> FishCommand {
    FishCommand::new(heading.speed_level, heading.turn_level(heading_change))
}

/// The gait command of a heading change (rad, left positive) in the observed situation, by the configured
/// [`ActionReference`]: from the blocker's own heading ([`command_for`]), or from the bearing of the
/// defender's blocking point, tracked by the heading controller at the point-to-point speed.
pub fn command_toward(
    heading: &HeadingActionConfig,
    obs: &Observation,
    heading_change: f64,
) -> FishCommand {
    match heading.reference {
        ActionReference::OwnHeading => command_for(heading, heading_change),
        ActionReference::BlockingPoint => {
            let blocker = &obs.fish[BLOCKER];
            let defender = &obs.fish[DEFENDER];
            let point = blocking_point(defender.position, defender.heading, heading.block_ahead);
            let to_point = point - blocker.position;
            let speed = swim_to(blocker, point, &heading.steering).speed_level;
            let bearing = if to_point.length_squared() > 0.0 {
                to_point.y.atan2(to_point.x)
            } else {
                blocker.heading
            };
            steer(blocker, bearing + heading_change, speed, &heading.steering)
        }
    }
}

/// The learned blocker after learning: the Mamdani controller of a policy, greedy and deterministic.
#[derive(Clone, Debug)]
pub struct ControllerBlocker {
    controller: BlockerController,
    encoder: StateEncoder,
    heading: HeadingActionConfig,
    gate: Vec2,
    held: Hold,
    error: Option<String>,
}

impl ControllerBlocker {
    /// Builds the controller of `policy`.
    pub fn new(policy: &Policy) -> Result<Self, StrategyError> {
        policy.validate()?;
        let encoder = StateEncoder::new(policy.state.clone())?;
        let controller = BlockerController::new(&encoder, &policy.greedy)?;
        Ok(Self {
            controller,
            encoder,
            heading: policy.heading.clone(),
            gate: policy.gate,
            held: Hold::default(),
            error: None,
        })
    }

    /// The heading change (rad) the controller commands for an observation.
    pub fn heading_change(&self, obs: &Observation) -> Result<f64, StrategyError> {
        self.controller
            .heading_change(&observation_inputs(&self.encoder, obs, self.gate)?)
    }

    /// The first error met while acting, if any (the brain then keeps its heading).
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }
}

impl BlockerBrain for ControllerBlocker {
    fn act(&mut self, obs: &Observation, _rng: &mut Xoshiro256PlusPlus) -> FishCommand {
        let Self {
            controller,
            encoder,
            heading,
            gate,
            held,
            error,
        } = self;
        let change = held.next(heading.hold_steps, || {
            observation_inputs(encoder, obs, *gate)
                .and_then(|inputs| controller.heading_change(&inputs))
                .unwrap_or_else(|e| {
                    error.get_or_insert_with(|| e.to_string());
                    0.0
                })
        });
        command_toward(heading, obs, change)
    }

    fn feedback(&mut self, _reward: f64, _next: &Observation, _done: bool) {}

    fn end_trial(&mut self) {
        self.held = Hold::default();
    }
}

/// Which learning rule the learning blocker uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Variant {
    /// The paper's variant: crisp Q-learning (eq. 6) on the most-activated joint state; the executed
    /// heading change is the chosen action's.
    #[default]
    Paper,
    /// Fuzzy Q-learning over all active joint states (Glorennec & Jouffe): each active state picks a local
    /// action; the executed heading change is their activation-weighted mean.
    FuzzyQ,
}

impl Variant {
    /// Lower-case name: `"paper"` or `"fuzzyq"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::FuzzyQ => "fuzzyq",
        }
    }
}

impl FromStr for Variant {
    type Err = StrategyError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "paper" | "crisp" => Ok(Self::Paper),
            "fuzzyq" | "fuzzy-q" | "fuzzy" => Ok(Self::FuzzyQ),
            other => Err(StrategyError::InvalidConfig(format!(
                "unknown learning variant `{other}` (expected paper or fuzzyq)"
            ))),
        }
    }
}

/// The learning blocker: encodes each observation, lets the learner choose (Boltzmann, eq. 7) and learns
/// from every step's reward. It borrows the learner for one trial.
pub struct LearningBlocker<'a> {
    learner: &'a mut Learner,
    encoder: &'a StateEncoder,
    heading: HeadingActionConfig,
    gate: Vec2,
    variant: Variant,
    step_limit: u32,
    steps: u32,
    scratch: SparseActivation,
    /// The decision being held: its state, action and command, the steps it has run and their reward.
    pending: Option<Pending>,
    error: Option<StrategyError>,
}

/// A decision of the learning blocker that has not been learned from yet.
struct Pending {
    state: Activation,
    action: Action,
    change: f64,
    steps: u32,
    reward: f64,
}

impl<'a> LearningBlocker<'a> {
    /// A learning blocker for one trial whose step limit is `step_limit` control steps: a trial that
    /// ends before it ended in a goal (terminal, no bootstrap); one that reaches it was cut off by time
    /// (not terminal).
    pub fn new(
        learner: &'a mut Learner,
        encoder: &'a StateEncoder,
        heading: HeadingActionConfig,
        gate: Vec2,
        variant: Variant,
        step_limit: u32,
    ) -> Self {
        Self {
            learner,
            encoder,
            heading,
            gate,
            variant,
            step_limit,
            steps: 0,
            scratch: SparseActivation::new(),
            pending: None,
            error: None,
        }
    }

    /// The first error met during the trial (the trainer reports it after the trial).
    pub fn take_error(&mut self) -> Option<StrategyError> {
        self.error.take()
    }

    fn activation(&mut self, obs: &Observation) -> Result<Activation, StrategyError> {
        let inputs = observation_inputs(self.encoder, obs, self.gate)?;
        self.encoder.activate_into(&inputs, &mut self.scratch);
        let pairs: Vec<(usize, f64)> = self.scratch.iter().collect();
        match self.variant {
            Variant::Paper => {
                let (state, _) = self.scratch.argmax().ok_or_else(|| {
                    StrategyError::InvalidInput("blocker state activates no cell".into())
                })?;
                Ok(Activation::crisp(state))
            }
            Variant::FuzzyQ => Ok(Activation::fuzzy(pairs)?),
        }
    }

    fn try_act(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        if let Some(pending) = &self.pending {
            return Ok(command_toward(&self.heading, obs, pending.change));
        }
        let state = self.activation(obs)?;
        let action = self.learner.act(&state, rng)?;
        let weights = action.action_weights(&state, BLOCKER_ACTIONS)?;
        let change: f64 = HeadingAction::ALL
            .iter()
            .zip(&weights)
            .map(|(a, w)| w * a.heading_change())
            .sum();
        let command = command_toward(&self.heading, obs, change);
        self.pending = Some(Pending {
            state,
            action,
            change,
            steps: 0,
            reward: 0.0,
        });
        Ok(command)
    }

    /// Adds a step's reward to the held decision and learns from it once the hold or the trial ends:
    /// the transition's reward is the sum over the hold, and gamma discounts once per decision.
    fn try_learn(
        &mut self,
        reward: f64,
        next: &Observation,
        done: bool,
    ) -> Result<(), StrategyError> {
        self.steps += 1;
        let hold_steps = self.heading.hold_steps;
        let Some(pending) = self.pending.as_mut() else {
            return Ok(());
        };
        pending.steps += 1;
        pending.reward += reward;
        if pending.steps < hold_steps && !done {
            return Ok(());
        }
        let Some(Pending {
            state,
            action,
            reward,
            ..
        }) = self.pending.take()
        else {
            return Ok(());
        };
        let terminal = done && self.steps < self.step_limit;
        let next_state = self.activation(next)?;
        self.learner.learn(&Transition::new(
            state, action, reward, next_state, terminal,
        ))?;
        Ok(())
    }

    fn record(&mut self, result: Result<(), StrategyError>) {
        if let Err(e) = result
            && self.error.is_none()
        {
            self.error = Some(e);
        }
    }
}

impl BlockerBrain for LearningBlocker<'_> {
    fn act(&mut self, obs: &Observation, rng: &mut Xoshiro256PlusPlus) -> FishCommand {
        if self.error.is_some() {
            return command_toward(&self.heading, obs, 0.0);
        }
        match self.try_act(obs, rng) {
            Ok(command) => command,
            Err(e) => {
                self.record(Err(e));
                command_toward(&self.heading, obs, 0.0)
            }
        }
    }

    fn feedback(&mut self, reward: f64, next: &Observation, done: bool) {
        if self.error.is_some() {
            return;
        }
        let result = self.try_learn(reward, next, done);
        self.record(result);
    }

    fn end_trial(&mut self) {
        self.pending = None;
        self.steps = 0;
        self.learner.end_episode();
    }
}
