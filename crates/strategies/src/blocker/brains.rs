//! The blocker brains that do not learn: the learned controller (a policy's Mamdani controller), the
//! baselines (none, random, hand-coded interceptor) and the controls (FORWARD everywhere and a shuffled
//! table, both through the same controller), plus [`RewardMeter`], which scores any brain's trial.

use std::str::FromStr;

use polo_sim::{FishCommand, Observation};
use rand::RngExt;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::actions::{ActionConfig, swim_to};
use crate::blocker::blocking_point::{STEERING_BLOCK_AHEAD, blocking_point, toward_disk_side};
use crate::blocker::controller::BlockerController;
use crate::blocker::heading::{
    ActionReference, BLOCKER_ACTIONS, HeadingAction, HeadingActionConfig,
};
use crate::blocker::policy::Policy;
use crate::blocker::state::{STATE_INPUTS, StateEncoder};
use crate::blocker::support::Supporter;
use crate::error::StrategyError;
use crate::frame::{DiskFrame, Vec2};
use crate::player::{BLOCKER, BlockerBrain, DEFENDER, StepFeedback};
use crate::reward::{RewardConfig, RewardTerms, RewardTracker};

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
    /// Control: FORWARD in every state, through the same controller and settings as the policy.
    Forward,
    /// Control: the policy's rules with their actions shuffled among them (seeded), same controller.
    Shuffled,
}

impl BlockerKind {
    /// All kinds, baselines first.
    pub const ALL: [BlockerKind; 6] = [
        Self::None,
        Self::Random,
        Self::HandCoded,
        Self::Forward,
        Self::Shuffled,
        Self::Learned,
    ];

    /// Whether this kind plays through a policy's controller (and so needs a policy).
    pub fn needs_policy(self) -> bool {
        matches!(self, Self::Learned | Self::Forward | Self::Shuffled)
    }

    /// Lower-case name, as parsed by `FromStr`.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Random => "random",
            Self::HandCoded => "handcoded",
            Self::Learned => "learned",
            Self::Forward => "forward",
            Self::Shuffled => "shuffled",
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
            "forward" => Ok(Self::Forward),
            "shuffled" => Ok(Self::Shuffled),
            other => Err(StrategyError::UnknownChoice {
                what: "blocker",
                given: other.to_owned(),
                expected: "none, random, handcoded, forward, shuffled or learned",
            }),
        }
    }
}

/// Seed of the shuffled control's permutation (fixed, so the control is the same in every evaluation).
pub const SHUFFLE_SEED: u64 = 0x5EED_5111_FF1E_0001;

/// A fresh brain of `kind`; the kinds that play through a controller ([`BlockerKind::needs_policy`])
/// are built from `policy`.
pub fn make_brain(
    kind: BlockerKind,
    policy: Option<&Policy>,
) -> Result<Box<dyn BlockerBrain>, StrategyError> {
    let policy_of = |name: &'static str| policy.ok_or(StrategyError::PolicyMissing { kind: name });
    Ok(match kind {
        BlockerKind::None => Box::new(IdleBlocker),
        BlockerKind::Random => Box::new(RandomBlocker::new(HeadingActionConfig::default())?),
        BlockerKind::HandCoded => Box::new(InterceptorBlocker::new(InterceptorConfig::default())?),
        BlockerKind::Learned => Box::new(ControllerBlocker::new(policy_of("learned")?)?),
        BlockerKind::Forward => Box::new(ControllerBlocker::new(
            &policy_of("forward")?.forward_everywhere(),
        )?),
        BlockerKind::Shuffled => Box::new(ControllerBlocker::new(
            &policy_of("shuffled")?.shuffled(SHUFFLE_SEED),
        )?),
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
        Err(StrategyError::non_finite("blocker inputs", inputs))
    }
}

/// Baseline "none": the blocker keeps still (tail at rest) where it starts.
#[derive(Clone, Copy, Debug, Default)]
pub struct IdleBlocker;

impl BlockerBrain for IdleBlocker {
    fn boxed_clone(&self) -> Option<Box<dyn BlockerBrain + Send>> {
        Some(Box::new(*self))
    }

    fn act(
        &mut self,
        _obs: &Observation,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        Ok(FishCommand::STOP)
    }
}

/// Baseline "random": a uniformly random heading action every control step (0.1 s), from the game's
/// per-trial blocker stream.
#[derive(Clone, Debug)]
pub struct RandomBlocker {
    heading: HeadingActionConfig,
    held: Hold<f64>,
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

/// A decision held for a number of control steps: every brain that decides less often than it acts
/// (random, learned controller, learning) holds its decision here.
#[derive(Clone, Debug)]
pub(crate) struct Hold<T> {
    decision: Option<T>,
    steps: u32,
}

impl<T> Default for Hold<T> {
    fn default() -> Self {
        Self {
            decision: None,
            steps: 0,
        }
    }
}

impl<T> Hold<T> {
    /// True when no decision is held (the next act decides).
    pub(crate) fn is_empty(&self) -> bool {
        self.decision.is_none()
    }

    /// Holds a new decision, its step count at 0.
    pub(crate) fn start(&mut self, decision: T) {
        self.decision = Some(decision);
        self.steps = 0;
    }

    /// The held decision.
    pub(crate) fn current(&self) -> Option<&T> {
        self.decision.as_ref()
    }

    /// The held decision, to update it.
    pub(crate) fn current_mut(&mut self) -> Option<&mut T> {
        self.decision.as_mut()
    }

    /// Control steps the held decision has run.
    pub(crate) fn steps(&self) -> u32 {
        self.steps
    }

    /// Counts one control step; returns the decision when it has run `hold_steps` steps, or when
    /// `release` is set (the trial ended), and holds nothing after that.
    pub(crate) fn count_step(&mut self, hold_steps: u32, release: bool) -> Option<T> {
        self.decision.as_ref()?;
        self.steps += 1;
        if self.steps >= hold_steps || release {
            self.steps = 0;
            self.decision.take()
        } else {
            None
        }
    }

    /// The held decision, or a fresh one from `decide` when none is held; counts one step.
    pub(crate) fn next_copy(
        &mut self,
        hold_steps: u32,
        decide: impl FnOnce() -> Result<T, StrategyError>,
    ) -> Result<T, StrategyError>
    where
        T: Copy,
    {
        let decision = match self.decision {
            Some(d) => d,
            None => {
                let d = decide()?;
                self.start(d);
                d
            }
        };
        self.count_step(hold_steps, false);
        Ok(decision)
    }
}

impl BlockerBrain for RandomBlocker {
    fn boxed_clone(&self) -> Option<Box<dyn BlockerBrain + Send>> {
        Some(Box::new(self.clone()))
    }

    fn act(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        let heading = &self.heading;
        let change = self.held.next_copy(heading.hold_steps, || {
            Ok(HeadingAction::ALL[rng.random_range(0..BLOCKER_ACTIONS)].heading_change())
        })?;
        Ok(command_toward(heading, obs, change))
    }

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
            return Err(StrategyError::parameter(
                "interceptor standoff",
                config.standoff,
                "finite and >= 0 m",
            ));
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
    fn boxed_clone(&self) -> Option<Box<dyn BlockerBrain + Send>> {
        Some(Box::new(self.clone()))
    }

    fn act(
        &mut self,
        obs: &Observation,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        Ok(swim_to(
            &obs.fish[BLOCKER],
            self.target(obs),
            &self.config.swim,
        ))
    }
}

/// The gait command of a heading change (rad, left positive).
///
/// This is the literal mapping ([`ActionReference::OwnHeading`]); [`command_toward`] applies the
/// configured reference.
pub fn command_for(heading: &HeadingActionConfig, heading_change: f64) -> FishCommand {
    FishCommand::new(heading.speed_level, heading.turn_level(heading_change))
}

/// The gait command of a heading change (rad, left positive) in the observed situation, by the configured
/// [`ActionReference`]: from the blocker's own heading ([`command_for`]), or point-to-point swimming to
/// the defender's blocking point rotated about the blocker by the heading change.
pub fn command_toward(
    heading: &HeadingActionConfig,
    obs: &Observation,
    heading_change: f64,
) -> FishCommand {
    command_toward_shifted(heading, obs, heading_change, 0.0)
}

/// [`command_toward`] with the blocking point shifted `block_lateral` metres toward the side of the
/// defender's heading line the disk is on ([`Policy::block_lateral`]); 0 is [`command_toward`].
pub fn command_toward_shifted(
    heading: &HeadingActionConfig,
    obs: &Observation,
    heading_change: f64,
    block_lateral: f64,
) -> FishCommand {
    match heading.reference {
        ActionReference::OwnHeading => command_for(heading, heading_change),
        ActionReference::BlockingPoint => {
            let blocker = &obs.fish[BLOCKER];
            let defender = &obs.fish[DEFENDER];
            let mut point =
                blocking_point(defender.position, defender.heading, heading.block_ahead);
            if block_lateral != 0.0 {
                point += toward_disk_side(defender, obs.disk, block_lateral);
            }
            // The offset rotates the blocking point about the blocker, and point-to-point swimming
            // (action 0) goes there: FORWARD (offset 0) is then exactly the hand-coded interceptor,
            // including its turn through the tank centre when the point is nearly behind.
            let aim = if heading_change == 0.0 {
                point
            } else {
                blocker.position + Vec2::from_angle(heading_change).rotate(point - blocker.position)
            };
            swim_to(blocker, aim, &heading.steering)
        }
    }
}

/// The learned blocker after learning: the Mamdani controller of a policy, greedy and deterministic,
/// and the policy's support mode when it has one (checked every control step, before the controller).
#[derive(Clone, Debug)]
pub struct ControllerBlocker {
    controller: BlockerController,
    encoder: StateEncoder,
    heading: HeadingActionConfig,
    gate: Vec2,
    held: Hold<f64>,
    support: Option<Supporter>,
    block_lateral: f64,
}

impl ControllerBlocker {
    /// Builds the controller of `policy`.
    pub fn new(policy: &Policy) -> Result<Self, StrategyError> {
        policy.validate()?;
        let encoder = StateEncoder::new(policy.state.clone())?;
        let controller = BlockerController::new(&encoder, &policy.greedy)?;
        let support = policy
            .support
            .as_ref()
            .map(|mode| Supporter::new(mode, policy.gate))
            .transpose()?;
        Ok(Self {
            controller,
            encoder,
            heading: policy.heading.clone(),
            gate: policy.gate,
            held: Hold::default(),
            support,
            block_lateral: policy.block_lateral,
        })
    }

    /// The heading change (rad) the controller commands for an observation.
    pub fn heading_change(&self, obs: &Observation) -> Result<f64, StrategyError> {
        self.controller
            .heading_change(&observation_inputs(&self.encoder, obs, self.gate)?)
    }
}

impl BlockerBrain for ControllerBlocker {
    fn boxed_clone(&self) -> Option<Box<dyn BlockerBrain + Send>> {
        Some(Box::new(self.clone()))
    }

    fn act(
        &mut self,
        obs: &Observation,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        if let Some(push) = Supporter::push_of(&mut self.support, obs)? {
            // A decision held from before the push would be stale when blocking resumes.
            self.held = Hold::default();
            return Ok(push);
        }
        let Self {
            controller,
            encoder,
            heading,
            gate,
            held,
            block_lateral,
            ..
        } = self;
        let change = held.next_copy(heading.hold_steps, || {
            controller.heading_change(&observation_inputs(encoder, obs, *gate)?)
        })?;
        Ok(command_toward_shifted(heading, obs, change, *block_lateral))
    }

    fn end_trial(&mut self) {
        self.held = Hold::default();
        if let Some(support) = &mut self.support {
            support.reset();
        }
    }
}

/// Scores any brain's trial with the reward (the terms, debounced; shaping is the learner's own and not
/// counted): wraps the brain and passes every call through.
pub struct RewardMeter<'b> {
    brain: &'b mut dyn BlockerBrain,
    tracker: RewardTracker,
    total: f64,
    paper: f64,
    terms: RewardTerms,
    steps: Vec<f64>,
}

impl<'b> RewardMeter<'b> {
    /// Wraps `brain`, scoring with `reward`.
    pub fn new(brain: &'b mut dyn BlockerBrain, reward: RewardConfig) -> Self {
        Self {
            brain,
            tracker: RewardTracker::new(reward),
            total: 0.0,
            paper: 0.0,
            terms: RewardTerms::default(),
            steps: Vec::new(),
        }
    }

    /// Each reward term summed over the steps so far.
    pub fn term_totals(&self) -> RewardTerms {
        self.terms
    }

    /// The reward of every control step so far (the sum of its terms).
    pub fn step_rewards(&self) -> &[f64] {
        &self.steps
    }

    /// Sum of the reward terms so far.
    pub fn total(&self) -> f64 {
        self.total
    }

    /// Sum of the paper's four terms so far.
    pub fn paper_total(&self) -> f64 {
        self.paper
    }
}

impl BlockerBrain for RewardMeter<'_> {
    fn act(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        self.brain.act(obs, rng)
    }

    fn feedback(&mut self, step: &StepFeedback<'_>) -> Result<(), StrategyError> {
        let terms = self.tracker.step(step.before, step.after, step.outcome);
        self.total += terms.total();
        self.paper += terms.paper_total();
        self.terms += terms;
        self.steps.push(terms.total());
        self.brain.feedback(step)
    }

    fn end_trial(&mut self) {
        self.brain.end_trial();
    }
}
