//! A game stepped from outside, one control step at a time: the environment form of
//! [`run_trial`](crate::game::run_trial) for reinforcement-learning libraries (the Python binding's
//! Gymnasium and PettingZoo environments stand on it).
//!
//! [`Match`] owns the world, the hand-coded attacker and defender and the blocker's random stream,
//! exactly as `run_trial` builds them. Each [`Match::step`] takes one [`Control`] per fish: the fish's
//! hand-coded strategy, a raw gait command, a blocker heading change (the paper's five fuzzy actions are
//! [`HeadingAction`]s), a blocker push (the attacker's strategy as a second pusher) or one of the
//! primitive actions 0-3 of paper section V for the attacker or the defender. With every fish on its
//! strategy (and the blocker's brain given to [`Match::with_brain`]) a match plays the very trial
//! `run_trial` plays from the same seed, bit for bit (tested).
//!
//! Observations for learning agents come from [`observation`]: a fixed-length vector in the offence's
//! disk frame ([`OBSERVATION_LEN`] values, named by [`OBSERVATION_NAMES`], SI units).

use polo_sim::{Event, FishCommand, Pose, Recording, Snapshot, StepOutcome, World};
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::actions::{ActionConfig, PushPhase, push_along, pushing_point, shake_head, tail_pat};
use crate::attacker::Attacker;
use crate::blocker::{BLOCKER_ACTIONS, HeadingAction, HeadingActionConfig, command_toward};
use crate::error::StrategyError;
use crate::frame::{DiskFrame, Vec2};
use crate::game::check_observation;
use crate::game::{ATTACKER, BLOCKER, BlockerBrain, DEFENDER, GameConfig, TrialState};
use crate::gate::gate_centre;
use crate::player::TrialEnd;
use crate::reward::RewardTracker;

/// Number of primitive actions a learning attacker or defender chooses from (paper section V,
/// actions 0-3): see [`Control::Primitive`].
pub const PRIMITIVE_ACTIONS: usize = 4;

/// How one fish is driven during a control step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Control {
    /// The fish's hand-coded strategy: the attacker's situation-based selection, the defender's
    /// guard-and-clear strategy (or its parking when the game disables it), and for the blocker the
    /// brain given to [`Match::with_brain`] (an idle blocker without one).
    Strategy,
    /// A raw gait command (speed level 0..=15, turn level 0..=14), checked.
    Command(FishCommand),
    /// Blocker only: a heading change (rad, left positive) applied through
    /// [`command_toward`] with the match's [`HeadingActionConfig`], as the game's blocker brains do.
    /// The paper's five actions are [`HeadingAction::heading_change`]; it must lie in the universe
    /// `[-3 pi / 4, 3 pi / 4]`.
    Heading(f64),
    /// Attacker or defender: primitive action 0-3 of paper section V, aimed at the player's own
    /// target (the attacker's aim point in the gate; the defender's clearing target): 0 swims to the
    /// pushing point G, 1 pushes along the disk-to-target line (temporary goals, then the push),
    /// 2 shakes the head toward the disk, 3 pats the disk with the tail.
    Primitive(u8),
    /// Blocker only: push the disk as a second attacker this step, with the game's attacker strategy
    /// (the learned blocker's support mode, chosen step by step). The strategy's waypoints carry over
    /// between a trial's pushing steps and start afresh with each trial.
    Push,
}

/// Per-role rewards of one control step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepRewards {
    /// The attacker's reward ([`TeamRewardConfig`]).
    pub attacker: f64,
    /// The blocker's reward: the step's reward terms with the game's
    /// [`RewardConfig`](crate::reward::RewardConfig), crossings debounced ([`RewardTracker`]); the
    /// approach shaping is a learner's own (add `gamma Phi(s') - Phi(s)` with
    /// [`approach_potential`](crate::reward::approach_potential) and your discount).
    pub blocker: f64,
    /// The defender's reward: the negative of the attacker's (zero-sum duel over the disk).
    pub defender: f64,
}

/// The attacker's and defender's rewards, for learning those roles (not in the paper, which learns
/// only the blocker).
///
/// The attacker earns `goal` when it scores and `disk_progress` per metre the disk comes closer to the
/// gate mouth during the step (a potential-based shaping term: its sum over a trial is
/// `disk_progress * (initial - final distance)`); the defender earns the negative.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TeamRewardConfig {
    /// Reward for a goal. Default 5.0, as the blocker's goal term.
    pub goal: f64,
    /// Reward per metre (1/m) by which the disk approaches the gate mouth centre. Default 1.0.
    pub disk_progress: f64,
}

impl Default for TeamRewardConfig {
    fn default() -> Self {
        Self {
            goal: 5.0,
            disk_progress: 1.0,
        }
    }
}

impl TeamRewardConfig {
    /// Checks that both values are finite.
    pub fn validate(&self) -> Result<(), StrategyError> {
        for (name, value) in [
            ("team reward goal", self.goal),
            ("team reward disk_progress", self.disk_progress),
        ] {
            if !value.is_finite() {
                return Err(StrategyError::parameter(name, value, "finite"));
            }
        }
        Ok(())
    }
}

/// What one [`Match::step`] produced.
#[derive(Clone, Debug, PartialEq)]
pub struct MatchStep {
    /// The world's outcome of the step (events, step count).
    pub outcome: StepOutcome,
    /// The gait commands the three fish were given (0 attacker, 1 blocker, 2 defender).
    pub commands: [FishCommand; 3],
    /// Per-role rewards.
    pub rewards: StepRewards,
    /// The offence scored during the step: the trial is over (Gymnasium's `terminated`).
    pub terminated: bool,
    /// The step limit was reached without a goal (Gymnasium's `truncated`).
    pub truncated: bool,
}

/// One game stepped from outside (see the module documentation).
pub struct Match {
    cfg: GameConfig,
    team: TeamRewardConfig,
    heading: HeadingActionConfig,
    /// The world and the players: the game's own step (`run_trial`'s).
    trial: TrialState,
    gate: Vec2,
    brain: Option<Box<dyn BlockerBrain + Send>>,
    seed: u64,
    /// Whether the attacker / defender is in the drive phase of a [`Control::Primitive`] push.
    engaged: [bool; 2],
    rewards: RewardTracker,
    /// The blocker's [`Control::Push`] strategy as it starts each trial, and as it plays now.
    pusher_start: Attacker,
    pusher: Attacker,
}

impl std::fmt::Debug for Match {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Match")
            .field("seed", &self.seed)
            .field("steps", &self.trial.steps)
            .field("done", &self.is_done())
            .finish_non_exhaustive()
    }
}

impl Clone for Match {
    /// A copy that continues bit-identically, its blocker brain copied by
    /// [`BlockerBrain::boxed_clone`]. A brain that cannot be copied is left out (the copy's blocker
    /// strategy is then idle until [`Match::set_brain`]); [`Match::try_clone`] refuses instead.
    fn clone(&self) -> Self {
        Self {
            cfg: self.cfg.clone(),
            team: self.team,
            heading: self.heading.clone(),
            trial: self.trial.clone(),
            gate: self.gate,
            brain: self.brain.as_ref().and_then(|b| b.boxed_clone()),
            seed: self.seed,
            engaged: self.engaged,
            rewards: self.rewards.clone(),
            pusher_start: self.pusher_start.clone(),
            pusher: self.pusher.clone(),
        }
    }
}

impl Match {
    /// A match of `cfg` reset with seed 0. Building the world calibrates the fish model (milliseconds);
    /// [`Match::reset`] is cheap, so reuse a match across trials.
    pub fn new(cfg: GameConfig) -> Result<Self, StrategyError> {
        cfg.validate()?;
        let trial = TrialState::new(&cfg, 0, false)?;
        let gate = gate_centre(&cfg);
        // As the support mode of a learned policy plays it (`SupportMode::for_game`).
        let tank = cfg.world.tank;
        let pusher = Attacker::in_tank(&cfg.attacker, gate, tank.length, tank.width)?;
        let mut m = Self {
            pusher_start: pusher.clone(),
            pusher,
            team: TeamRewardConfig::default(),
            heading: HeadingActionConfig::default(),
            trial,
            gate,
            brain: None,
            seed: 0,
            engaged: [false; 2],
            rewards: RewardTracker::new(cfg.reward.clone()),
            cfg,
        };
        m.reset(0, false)?;
        Ok(m)
    }

    /// The same match with `brain` as the blocker's strategy ([`Control::Strategy`]).
    pub fn with_brain(mut self, brain: Box<dyn BlockerBrain + Send>) -> Self {
        self.brain = Some(brain);
        self
    }

    /// A copy that continues bit-identically, blocker brain included: a planner's look-ahead.
    ///
    /// # Errors
    /// [`StrategyError::NotCopyable`] if the blocker brain cannot be copied
    /// ([`BlockerBrain::boxed_clone`] gives `None`).
    pub fn try_clone(&self) -> Result<Self, StrategyError> {
        let copy = self.clone();
        if self.brain.is_some() && copy.brain.is_none() {
            return Err(StrategyError::NotCopyable {
                what: "the blocker's strategy brain",
            });
        }
        Ok(copy)
    }

    /// Replaces (or, with `None`, removes) the blocker's strategy brain.
    pub fn set_brain(&mut self, brain: Option<Box<dyn BlockerBrain + Send>>) {
        self.brain = brain;
    }

    /// The same match with the attacker's and defender's rewards set by `team`.
    pub fn with_team_reward(mut self, team: TeamRewardConfig) -> Result<Self, StrategyError> {
        team.validate()?;
        self.team = team;
        Ok(self)
    }

    /// The same match mapping [`Control::Heading`] to gait commands with `heading` (default
    /// [`HeadingActionConfig::default`], the learned blocker's; its `hold_steps` is not used here:
    /// the caller decides every step).
    pub fn with_heading(mut self, heading: HeadingActionConfig) -> Result<Self, StrategyError> {
        heading.validate()?;
        self.heading = heading;
        Ok(self)
    }

    /// Starts a new trial from `seed`, as `run_trial` does: the world is reset with `seed`, the
    /// attacker and defender start afresh and the blocker's stream is
    /// `Xoshiro256PlusPlus::seed_from_u64(seed ^ BLOCKER_STREAM)`. A trial still running is ended for the
    /// brain first (`end_trial`). With `record`, the trial's frames are kept for a replay
    /// ([`Match::recording`]).
    pub fn reset(&mut self, seed: u64, record: bool) -> Result<(), StrategyError> {
        if !self.is_done()
            && self.trial.steps > 0
            && let Some(brain) = self.brain.as_mut()
        {
            brain.end_trial();
        }
        self.trial.reset(&self.cfg, seed, record)?;
        self.seed = seed;
        self.engaged = [false; 2];
        self.pusher = self.pusher_start.clone();
        self.rewards = RewardTracker::new(self.cfg.reward.clone());
        Ok(())
    }

    /// Plays one control step with one control per fish (0 attacker, 1 blocker, 2 defender).
    ///
    /// The order of decisions is `run_trial`'s: attacker, blocker, defender, all from the observation
    /// at the start of the step. Errors (the world is unchanged): the trial is over; a command level out
    /// of range; a heading change that is not finite or outside `[-3 pi / 4, 3 pi / 4]`; a heading
    /// or push control for a fish other than the blocker; a primitive action for the blocker or
    /// beyond 3; a non-finite observation.
    pub fn step(&mut self, controls: [Control; 3]) -> Result<MatchStep, StrategyError> {
        if self.is_done() {
            return Err(StrategyError::MatchOver);
        }
        for (fish, control) in controls.iter().enumerate() {
            check_control(fish, control)?;
        }
        check_observation(&self.trial.before.observed)?;
        let attack = match controls[ATTACKER] {
            Control::Strategy => self.trial.attacker_command()?,
            other => self.scripted(ATTACKER, other)?,
        };
        let block = match controls[BLOCKER] {
            Control::Strategy => match self.brain.as_mut() {
                Some(brain) => self.trial.blocker_command(brain.as_mut())?,
                None => FishCommand::STOP,
            },
            other => self.scripted(BLOCKER, other)?,
        };
        let defend = match controls[DEFENDER] {
            Control::Strategy => self.trial.defender_command(&self.cfg)?,
            other => self.scripted(DEFENDER, other)?,
        };
        let commands = [attack, block, defend];
        let before = self.trial.before;
        let brain = self
            .brain
            .as_deref_mut()
            .map(|b| b as &mut dyn BlockerBrain);
        let stepped = self.trial.advance(&self.cfg, commands, brain);
        if (self.is_done() || stepped.is_err())
            && let Some(brain) = self.brain.as_mut()
        {
            brain.end_trial();
        }
        let outcome = stepped?;
        let after = self.trial.before;
        let blocker = self.rewards.step(&before, &after, &outcome).total();
        let goal = outcome.events.iter().any(|e| matches!(e, Event::Goal));
        let terminated = self.trial.end == Some(TrialEnd::Goal);
        let truncated = self.trial.end == Some(TrialEnd::TimeLimit);
        let gate_mouth = self.trial.gate_mouth;
        let closed =
            before.disk.position.distance(gate_mouth) - after.disk.position.distance(gate_mouth);
        let attacker = self.team.disk_progress * closed + if goal { self.team.goal } else { 0.0 };
        Ok(MatchStep {
            outcome,
            commands,
            rewards: StepRewards {
                attacker,
                blocker,
                defender: -attacker,
            },
            terminated,
            truncated,
        })
    }

    /// The command of a scripted (non-strategy) control.
    fn scripted(&mut self, fish: usize, control: Control) -> Result<FishCommand, StrategyError> {
        let obs = &self.trial.before.observed;
        Ok(match control {
            Control::Strategy => unreachable_strategy()?,
            Control::Command(command) => command,
            Control::Heading(change) => command_toward(&self.heading, obs, change),
            Control::Push => self.pusher.act(&obs.fish[BLOCKER], obs.disk)?.command,
            Control::Primitive(action) => {
                let (target, actions, slack, slot) = if fish == ATTACKER {
                    let p = &self.cfg.attacker.pusher;
                    (self.trial.attacker.target(), p.actions, p.push_slack, 0)
                } else {
                    let p = &self.cfg.defender.pusher;
                    (
                        self.trial.defender.clear_target(obs.disk),
                        p.actions,
                        p.push_slack,
                        1,
                    )
                };
                let pose = obs.fish[fish];
                let (command, engaged) = primitive(
                    action,
                    &pose,
                    obs.disk,
                    target,
                    &actions,
                    self.engaged[slot],
                    slack,
                )?;
                self.engaged[slot] = engaged;
                command
            }
        })
    }

    /// The game's configuration.
    pub fn config(&self) -> &GameConfig {
        &self.cfg
    }

    /// The heading-action settings used by [`Control::Heading`].
    pub fn heading(&self) -> &HeadingActionConfig {
        &self.heading
    }

    /// The world (read only).
    pub fn world(&self) -> &World {
        &self.trial.world
    }

    /// The state at the start of the next step (true and observed).
    pub fn snapshot(&self) -> &Snapshot {
        &self.trial.before
    }

    /// Centre of the gate the offence attacks (m, world frame): the disk frame's x axis points at it.
    pub fn gate(&self) -> Vec2 {
        self.gate
    }

    /// Control steps played in this trial.
    pub fn steps(&self) -> u32 {
        self.trial.steps
    }

    /// Whether the trial is over (goal or step limit).
    pub fn is_done(&self) -> bool {
        self.trial.end.is_some()
    }

    /// The seed of the current trial.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The trial's replay frames, when [`Match::reset`] was asked to record.
    pub fn recording(&self) -> Option<&Recording> {
        self.trial.recording.as_ref()
    }

    /// The observation of `order` (fish indices, the observer first) at the start of the next step,
    /// see [`observation`].
    pub fn observe(&self, order: [usize; 3], out: &mut [f64]) -> Result<(), StrategyError> {
        observation(
            &self.trial.before,
            self.gate,
            order,
            self.trial.steps,
            self.cfg.max_steps,
            out,
        )
    }
}

/// Never called with [`Control::Strategy`]; an error rather than a panic if it were.
fn unreachable_strategy() -> Result<FishCommand, StrategyError> {
    Err(StrategyError::Internal(
        "a strategy control has no scripted command",
    ))
}

/// The command of primitive action `action` (0-3) for a fish at `pose` bringing the disk to `target`,
/// and whether the fish is now driving the disk (action 1's drive phase).
fn primitive(
    action: u8,
    pose: &Pose,
    disk: Vec2,
    target: Vec2,
    cfg: &ActionConfig,
    engaged: bool,
    slack: f64,
) -> Result<(FishCommand, bool), StrategyError> {
    Ok(match action {
        0 => (
            crate::actions::swim_to(pose, pushing_point(disk, target, cfg)?, cfg),
            false,
        ),
        1 => {
            let (command, phase) = push_along(pose, disk, target, cfg, engaged, slack)?;
            (command, matches!(phase, PushPhase::Drive))
        }
        2 => (shake_head(pose, disk, cfg), false),
        3 => (tail_pat(pose, disk, cfg), false),
        other => {
            return Err(StrategyError::ActionOutOfRange {
                what: "primitive action",
                action: usize::from(other),
                count: PRIMITIVE_ACTIONS,
            });
        }
    })
}

/// A blocker heading change (rad): finite and within the sharpest turn.
fn check_heading_change(change: f64) -> Result<(), StrategyError> {
    let (low, high) = crate::blocker::heading::HEADING_CHANGE_RANGE;
    if change.is_finite() && (low..=high).contains(&change) {
        Ok(())
    } else {
        Err(StrategyError::HeadingChangeOutOfRange { change, low, high })
    }
}

/// Checks one control before anything moves.
fn check_control(fish: usize, control: &Control) -> Result<(), StrategyError> {
    match *control {
        Control::Strategy => Ok(()),
        Control::Command(c) => {
            if c.speed_level > FishCommand::MAX_SPEED || c.turn_level > FishCommand::SHARPEST_RIGHT
            {
                Err(StrategyError::CommandOutOfRange {
                    fish,
                    speed_level: c.speed_level,
                    turn_level: c.turn_level,
                })
            } else {
                Ok(())
            }
        }
        Control::Heading(change) => {
            if fish != BLOCKER {
                Err(StrategyError::WrongControl {
                    fish,
                    reason: "a heading-change control is for the blocker (fish 1) only",
                })
            } else {
                check_heading_change(change)
            }
        }
        Control::Primitive(action) => {
            if fish == BLOCKER {
                Err(StrategyError::WrongControl {
                    fish,
                    reason: "the blocker has no primitive actions: use a heading change or a command",
                })
            } else if usize::from(action) >= PRIMITIVE_ACTIONS {
                Err(StrategyError::ActionOutOfRange {
                    what: "primitive action",
                    action: usize::from(action),
                    count: PRIMITIVE_ACTIONS,
                })
            } else {
                Ok(())
            }
        }
        Control::Push if fish != BLOCKER => Err(StrategyError::WrongControl {
            fish,
            reason: "a push control is for the blocker (fish 1) only: the attacker pushes by its strategy",
        }),
        Control::Push => Ok(()),
    }
}

/// Values per fish in an [`observation`]: x, y, cos, sin of the heading, vx, vy, yaw rate.
pub const FISH_OBSERVATION_LEN: usize = 7;
/// Length of an [`observation`]: three fish, seven disk values, the time fraction.
pub const OBSERVATION_LEN: usize = 3 * FISH_OBSERVATION_LEN + 7 + 1;

/// Names (with units) of the observation's values for the blocker's order (blocker, defender,
/// attacker). For another order the three fish blocks follow that order.
pub const OBSERVATION_NAMES: [&str; OBSERVATION_LEN] = [
    "blocker_x_m",
    "blocker_y_m",
    "blocker_cos_heading",
    "blocker_sin_heading",
    "blocker_vx_m_per_s",
    "blocker_vy_m_per_s",
    "blocker_yaw_rate_rad_per_s",
    "defender_x_m",
    "defender_y_m",
    "defender_cos_heading",
    "defender_sin_heading",
    "defender_vx_m_per_s",
    "defender_vy_m_per_s",
    "defender_yaw_rate_rad_per_s",
    "attacker_x_m",
    "attacker_y_m",
    "attacker_cos_heading",
    "attacker_sin_heading",
    "attacker_vx_m_per_s",
    "attacker_vy_m_per_s",
    "attacker_yaw_rate_rad_per_s",
    "disk_vx_m_per_s",
    "disk_vy_m_per_s",
    "disk_to_gate_m",
    "cos_beta",
    "sin_beta",
    "disk_world_x_m",
    "disk_world_y_m",
    "time_fraction",
];

/// Bound of the observation's disk-frame positions (m): larger than the tank's diagonal plus the
/// pocket and the vision noise, so every reachable value lies inside.
pub const OBSERVATION_POSITION_BOUND: f64 = 4.0;
/// Bound of the observation's velocities (m/s): above the world's 1.5 m/s safety cap.
pub const OBSERVATION_SPEED_BOUND: f64 = 2.0;
/// Bound of the observation's yaw rates (rad/s): above the world's 10 rad/s cap.
pub const OBSERVATION_YAW_RATE_BOUND: f64 = 12.0;

/// Lower and upper bounds of each observation value (positions, velocities, rates and trigonometric
/// values by their documented bounds; the time fraction in [0, 1]; the disk-to-gate distance in
/// [0, position bound]).
pub fn observation_bounds() -> ([f64; OBSERVATION_LEN], [f64; OBSERVATION_LEN]) {
    let p = OBSERVATION_POSITION_BOUND;
    let v = OBSERVATION_SPEED_BOUND;
    let w = OBSERVATION_YAW_RATE_BOUND;
    let fish = [p, p, 1.0, 1.0, v, v, w];
    let mut high = [0.0; OBSERVATION_LEN];
    for block in high[..3 * FISH_OBSERVATION_LEN].chunks_mut(FISH_OBSERVATION_LEN) {
        block.copy_from_slice(&fish);
    }
    high[21..].copy_from_slice(&[v, v, p, 1.0, 1.0, p, p, 1.0]);
    let mut low = high.map(|h| -h);
    low[23] = 0.0;
    low[28] = 0.0;
    (low, high)
}

/// The observation of a learning agent, written to `out` (length [`OBSERVATION_LEN`]).
///
/// Frame: the offence's disk frame of the *observed* disk (origin at the disk centre, +x toward `gate`,
/// +y to its left; paper Fig. 5). For each fish of `order` (the observer first; the blocker uses
/// blocker, defender, attacker): its observed position (m) and heading (as cos, sin) in that frame, its
/// true velocity (m/s) rotated into the frame and its true yaw rate (rad/s). Then the disk's true
/// velocity in the frame (m/s), the observed disk's distance to `gate` (m), the frame's direction in the
/// world (cos, sin of the paper's beta), the observed disk's world position (m, so walls can be
/// inferred) and `steps / max_steps` (the time fraction, so the step limit is part of the state).
///
/// Poses are what the players see (with vision noise when the world has it); velocities come from the
/// simulator (a camera estimate would be noisier). Errors for a non-finite observation or a disk on
/// the gate centre, or when `out` has the wrong length or `order` is not a permutation of 0, 1, 2.
pub fn observation(
    snapshot: &Snapshot,
    gate: Vec2,
    order: [usize; 3],
    steps: u32,
    max_steps: u32,
    out: &mut [f64],
) -> Result<(), StrategyError> {
    if out.len() != OBSERVATION_LEN {
        return Err(StrategyError::WrongLength {
            what: "the observation buffer",
            got: out.len(),
            expected: OBSERVATION_LEN,
        });
    }
    let mut sorted = order;
    sorted.sort_unstable();
    if sorted != [0, 1, 2] {
        return Err(StrategyError::ObservationOrder { order });
    }
    let obs = &snapshot.observed;
    check_observation(obs)?;
    let frame = DiskFrame::new(obs.disk, gate)?;
    let rotate = |v: Vec2| Vec2::new(v.dot(frame.axis), v.dot(frame.normal()));
    for (slot, &fish) in order.iter().enumerate() {
        let pose = obs.fish[fish];
        let state = &snapshot.fish[fish];
        let local = frame.to_local(pose.position);
        let (sin, cos) = frame.heading_to_local(pose.heading).sin_cos();
        let velocity = rotate(state.velocity);
        out[slot * FISH_OBSERVATION_LEN..(slot + 1) * FISH_OBSERVATION_LEN].copy_from_slice(&[
            local.x,
            local.y,
            cos,
            sin,
            velocity.x,
            velocity.y,
            state.yaw_rate,
        ]);
    }
    let disk_velocity = rotate(snapshot.disk.velocity);
    let time = if max_steps == 0 {
        1.0
    } else {
        (f64::from(steps) / f64::from(max_steps)).min(1.0)
    };
    out[3 * FISH_OBSERVATION_LEN..].copy_from_slice(&[
        disk_velocity.x,
        disk_velocity.y,
        obs.disk.distance(gate),
        frame.axis.x,
        frame.axis.y,
        obs.disk.x,
        obs.disk.y,
        time,
    ]);
    Ok(())
}

/// The blocker's observation order: blocker, defender, attacker.
pub const BLOCKER_ORDER: [usize; 3] = [BLOCKER, DEFENDER, ATTACKER];
/// The attacker's observation order: attacker, blocker (its teammate), defender.
pub const ATTACKER_ORDER: [usize; 3] = [ATTACKER, BLOCKER, DEFENDER];
/// The defender's observation order: defender, attacker, blocker.
pub const DEFENDER_ORDER: [usize; 3] = [DEFENDER, ATTACKER, BLOCKER];

/// A blocker brain that plays a fixed list of heading changes (rad), one per control step, through
/// [`command_toward`], and keeps every observation it was shown: the Rust side of the binding's
/// "same trial as the Rust game" tests. Past the end of the list it keeps its heading (0 rad).
#[derive(Clone, Debug, Default)]
pub struct ScriptedBlocker {
    heading: HeadingActionConfig,
    changes: Vec<f64>,
    next: usize,
    /// Every observation passed to `act`, in order.
    pub seen: Vec<polo_sim::Observation>,
}

impl ScriptedBlocker {
    /// A brain playing `changes` (rad) with `heading`'s mapping.
    ///
    /// # Errors
    /// An invalid `heading`; [`StrategyError::HeadingChangeOutOfRange`] for a change that is not
    /// finite or beyond the sharpest turn (the range a [`Control::Heading`] accepts).
    pub fn new(heading: HeadingActionConfig, changes: Vec<f64>) -> Result<Self, StrategyError> {
        heading.validate()?;
        for &change in &changes {
            check_heading_change(change)?;
        }
        Ok(Self {
            heading,
            changes,
            next: 0,
            seen: Vec::new(),
        })
    }

    /// A brain playing the paper's actions (indices 0..5 of [`HeadingAction::ALL`]).
    pub fn from_actions(
        heading: HeadingActionConfig,
        actions: &[usize],
    ) -> Result<Self, StrategyError> {
        let changes = actions
            .iter()
            .map(|&a| {
                HeadingAction::from_index(a)
                    .map(HeadingAction::heading_change)
                    .ok_or(StrategyError::ActionOutOfRange {
                        what: "blocker action",
                        action: a,
                        count: BLOCKER_ACTIONS,
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(heading, changes)
    }
}

impl BlockerBrain for ScriptedBlocker {
    fn boxed_clone(&self) -> Option<Box<dyn BlockerBrain + Send>> {
        Some(Box::new(self.clone()))
    }

    fn act(
        &mut self,
        obs: &polo_sim::Observation,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        self.seen.push(*obs);
        let change = self.changes.get(self.next).copied().unwrap_or(0.0);
        self.next += 1;
        Ok(command_toward(&self.heading, obs, change))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blocker::{InterceptorBlocker, InterceptorConfig, RandomBlocker};
    use crate::game::run_trial;

    fn short_game() -> GameConfig {
        GameConfig {
            max_steps: 400,
            ..GameConfig::default()
        }
    }

    /// Plays a match to its end with every fish on its strategy; returns (rewards, steps, goal).
    fn play(m: &mut Match, seed: u64) -> (Vec<f64>, u32, bool) {
        m.reset(seed, false).unwrap();
        let mut rewards = Vec::new();
        loop {
            let s = m.step([Control::Strategy; 3]).unwrap();
            rewards.push(s.rewards.blocker);
            if s.terminated || s.truncated {
                return (rewards, m.steps(), s.terminated);
            }
        }
    }

    /// `run_trial` with the blocker's reward of every step, as `RewardMeter` scores it.
    fn metered(
        cfg: &GameConfig,
        brain: &mut dyn BlockerBrain,
        seed: u64,
    ) -> (crate::game::TrialReport, Vec<f64>) {
        let mut meter = crate::blocker::RewardMeter::new(brain, cfg.reward.clone());
        let report = run_trial(cfg, &mut meter, seed, false).unwrap();
        let rewards = meter.step_rewards().to_vec();
        (report, rewards)
    }

    #[test]
    fn strategy_match_is_run_trial_bit_for_bit() {
        let cfg = short_game();
        let mut m = Match::new(cfg.clone()).unwrap().with_brain(Box::new(
            InterceptorBlocker::new(InterceptorConfig::default()).unwrap(),
        ));
        for seed in [1_000_000, 1_000_001, 7, 42] {
            let mut brain = InterceptorBlocker::new(InterceptorConfig::default()).unwrap();
            let (report, expected) = metered(&cfg, &mut brain, seed);
            let (rewards, steps, goal) = play(&mut m, seed);
            assert_eq!(steps, report.steps, "seed {seed}");
            assert_eq!(goal, report.outcome.is_goal(), "seed {seed}");
            let bits = |v: &[f64]| v.iter().map(|r| r.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&rewards), bits(&expected), "seed {seed}");
        }
    }

    /// Steps `m` with every fish on its strategy until its trial ends; the blocker's rewards and the
    /// final snapshot.
    fn finish(m: &mut Match) -> (Vec<u64>, Snapshot) {
        let mut rewards = Vec::new();
        while !m.is_done() {
            rewards.push(
                m.step([Control::Strategy; 3])
                    .unwrap()
                    .rewards
                    .blocker
                    .to_bits(),
            );
        }
        (rewards, *m.snapshot())
    }

    #[test]
    fn a_copy_mid_trial_continues_exactly_brain_included() {
        let policy = crate::blocker::shipped::shipped_policy().unwrap();
        let brains: Vec<Box<dyn BlockerBrain + Send>> = vec![
            Box::new(InterceptorBlocker::new(InterceptorConfig::default()).unwrap()),
            Box::new(RandomBlocker::new(HeadingActionConfig::default()).unwrap()),
            Box::new(crate::blocker::ControllerBlocker::new(&policy).unwrap()),
        ];
        for brain in brains {
            let mut m = Match::new(short_game()).unwrap().with_brain(brain);
            m.reset(1_000_004, false).unwrap();
            for _ in 0..150 {
                m.step([Control::Strategy; 3]).unwrap();
            }
            let mut copy = m.try_clone().unwrap();
            let mut plain_copy = m.clone();
            let original = finish(&mut m);
            assert!(!original.0.is_empty());
            assert_eq!(finish(&mut copy), original);
            assert_eq!(finish(&mut plain_copy), original);
        }
    }

    /// A brain that cannot be copied (the default `boxed_clone`).
    struct Uncopyable;

    impl BlockerBrain for Uncopyable {
        fn act(
            &mut self,
            _obs: &polo_sim::Observation,
            _rng: &mut Xoshiro256PlusPlus,
        ) -> Result<FishCommand, StrategyError> {
            Ok(FishCommand::straight(15))
        }
    }

    #[test]
    fn a_brain_that_cannot_be_copied_is_refused_by_try_clone_and_left_out_by_clone() {
        let mut m = Match::new(short_game())
            .unwrap()
            .with_brain(Box::new(Uncopyable));
        m.reset(5, false).unwrap();
        assert!(matches!(
            m.try_clone(),
            Err(StrategyError::NotCopyable { .. })
        ));
        let mut copy = m.clone();
        // The copy's blocker is idle: it stays where it starts while the original's swims.
        for _ in 0..30 {
            m.step([Control::Strategy; 3]).unwrap();
            copy.step([Control::Strategy; 3]).unwrap();
        }
        let start = Match::new(short_game()).map(|mut s| {
            s.reset(5, false).unwrap();
            s.snapshot().fish[BLOCKER].pose.position
        });
        let start = start.unwrap();
        assert!(m.snapshot().fish[BLOCKER].pose.position.distance(start) > 0.05);
        assert!(copy.snapshot().fish[BLOCKER].pose.position.distance(start) < 0.05);
        // Without a brain there is nothing to refuse.
        let mut bare = Match::new(short_game()).unwrap();
        bare.reset(5, false).unwrap();
        assert!(bare.try_clone().is_ok());
    }

    #[test]
    fn random_brain_uses_the_games_blocker_stream() {
        let cfg = short_game();
        let heading = HeadingActionConfig::default();
        let mut m = Match::new(cfg.clone())
            .unwrap()
            .with_brain(Box::new(RandomBlocker::new(heading.clone()).unwrap()));
        let mut brain = RandomBlocker::new(heading).unwrap();
        let (_, expected) = metered(&cfg, &mut brain, 99);
        let (rewards, _, _) = play(&mut m, 99);
        assert_eq!(rewards, expected);
    }

    #[test]
    fn heading_controls_match_a_scripted_brain_in_run_trial() {
        let cfg = short_game();
        let actions: Vec<usize> = (0..cfg.max_steps as usize).map(|i| (i / 7) % 5).collect();
        let mut brain =
            ScriptedBlocker::from_actions(HeadingActionConfig::default(), &actions).unwrap();
        let (report, expected) = metered(&cfg, &mut brain, 1_000_003);
        let mut m = Match::new(cfg).unwrap();
        m.reset(1_000_003, false).unwrap();
        for (i, &a) in actions.iter().enumerate() {
            assert_eq!(m.snapshot().observed, brain.seen[i]);
            let change = HeadingAction::ALL[a].heading_change();
            let s = m
                .step([
                    Control::Strategy,
                    Control::Heading(change),
                    Control::Strategy,
                ])
                .unwrap();
            assert_eq!(s.rewards.blocker.to_bits(), expected[i].to_bits());
            if s.terminated || s.truncated {
                break;
            }
        }
        assert_eq!(m.steps(), report.steps);
        assert!(
            m.step([Control::Strategy; 3]).is_err(),
            "stepping a finished trial"
        );
    }

    #[test]
    fn scripted_changes_are_checked_like_heading_controls() {
        let (low, high) = crate::blocker::heading::HEADING_CHANGE_RANGE;
        for bad in [f64::NAN, f64::INFINITY, high + 1e-9, low - 1e-9] {
            let err = ScriptedBlocker::new(HeadingActionConfig::default(), vec![0.0, bad]);
            assert!(
                matches!(err, Err(StrategyError::HeadingChangeOutOfRange { .. })),
                "{bad}"
            );
        }
        assert!(ScriptedBlocker::new(HeadingActionConfig::default(), vec![low, 0.0, high]).is_ok());
    }

    #[test]
    fn push_controls_play_the_support_mode_that_always_pushes() {
        use crate::blocker::{InterceptorVariant, VariantBlocker};
        let cfg = short_game();
        // Beyond a micrometre: every defender is farther than that from the disk, so it always pushes.
        let always = InterceptorVariant {
            support_beyond: Some(1e-6),
            ..InterceptorVariant::default()
        };
        let mut m = Match::new(cfg.clone()).unwrap();
        for seed in [1_000_005, 1_000_006, 1_000_005] {
            let mut brain = VariantBlocker::new(always, &cfg).unwrap();
            let (report, expected) = metered(&cfg, &mut brain, seed);
            m.reset(seed, false).unwrap();
            let mut rewards = Vec::new();
            while !m.is_done() {
                let pushed = [Control::Strategy, Control::Push, Control::Strategy];
                rewards.push(m.step(pushed).unwrap().rewards.blocker.to_bits());
            }
            assert_eq!(m.steps(), report.steps, "seed {seed}");
            let bits: Vec<u64> = expected.iter().map(|r| r.to_bits()).collect();
            assert_eq!(rewards, bits, "seed {seed}");
        }
    }

    #[test]
    fn bad_controls_are_errors_and_change_nothing() {
        let mut m = Match::new(short_game()).unwrap();
        m.reset(3, false).unwrap();
        let before = *m.snapshot();
        let bad = [
            [
                Control::Command(FishCommand::new(16, 7)),
                Control::Strategy,
                Control::Strategy,
            ],
            [
                Control::Strategy,
                Control::Command(FishCommand::new(3, 15)),
                Control::Strategy,
            ],
            [
                Control::Strategy,
                Control::Heading(f64::NAN),
                Control::Strategy,
            ],
            [Control::Strategy, Control::Heading(3.0), Control::Strategy],
            [Control::Heading(0.0), Control::Strategy, Control::Strategy],
            [Control::Strategy, Control::Primitive(0), Control::Strategy],
            [Control::Strategy, Control::Strategy, Control::Primitive(4)],
            [Control::Push, Control::Strategy, Control::Strategy],
            [Control::Strategy, Control::Strategy, Control::Push],
        ];
        for controls in bad {
            assert!(m.step(controls).is_err(), "{controls:?}");
        }
        assert_eq!(*m.snapshot(), before);
        assert_eq!(m.steps(), 0);
    }

    #[test]
    fn primitive_and_command_controls_play() {
        let mut m = Match::new(short_game()).unwrap();
        m.reset(5, true).unwrap();
        for i in 0..50u8 {
            let s = m
                .step([
                    Control::Primitive(i % 4),
                    Control::Command(FishCommand::straight(15)),
                    Control::Primitive(1),
                ])
                .unwrap();
            assert_eq!(s.rewards.defender, -s.rewards.attacker);
            assert_eq!(s.commands[BLOCKER], FishCommand::straight(15));
        }
        assert_eq!(m.recording().unwrap().len(), 51);
    }

    #[test]
    fn observation_is_in_bounds_and_in_the_disk_frame() {
        let mut m = Match::new(short_game()).unwrap();
        m.reset(11, false).unwrap();
        let (low, high) = observation_bounds();
        let mut out = [0.0; OBSERVATION_LEN];
        for _ in 0..100 {
            m.observe(BLOCKER_ORDER, &mut out).unwrap();
            for i in 0..OBSERVATION_LEN {
                assert!(
                    low[i] <= out[i] && out[i] <= high[i],
                    "{}",
                    OBSERVATION_NAMES[i]
                );
            }
            let s = m.snapshot().observed;
            let frame = DiskFrame::new(s.disk, m.gate()).unwrap();
            let local = frame.to_local(s.fish[BLOCKER].position);
            assert_eq!((out[0], out[1]), (local.x, local.y));
            if m.step([Control::Strategy; 3]).unwrap().terminated {
                break;
            }
        }
        assert!(m.observe([0, 0, 1], &mut out).is_err());
        assert!(m.observe(BLOCKER_ORDER, &mut [0.0; 3]).is_err());
    }
}
