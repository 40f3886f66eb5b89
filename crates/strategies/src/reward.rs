//! The blocker's reinforcement signal (paper section IV-B, item 4).
//!
//! The paper names four situations and only their signs:
//! 1. the blocker moves across between the defender and the disk: positive;
//! 2. the defender is forced to turn away from the disk: positive;
//! 3. the defender holds the disk: negative;
//! 4. the attacker pushes the disk into the gate: positive.
//!
//! [`RewardConfig`] makes each situation precise and gives it a magnitude. The raw terms of one control
//! step are a pure function of the scene before and after the step and of what happened during it
//! ([`scene_reward_terms`] on hand-built scenes, [`step_reward`] on snapshots). A [`RewardTracker`]
//! adds what needs memory: a crossing is credited at most once per `cross_cooldown` steps and at most
//! `max_crossings` times per trial, so swimming back and forth across the defender-disk segment cannot
//! be farmed.
//!
//! The approach term is potential-based shaping (Ng, Harada & Russell 1999): the potential
//! [`approach_potential`] is `-approach_defender x distance to the blocking point`, and the learner adds
//! `gamma^k Phi(s') - Phi(s)` to each transition of `k` steps with its own discount
//! (`rl::potential_shaping`), which is what keeps the optimal policy unchanged. It is not a per-step term.
//!
//! Only learning brains compute rewards; the game only reports what happened.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::blocker::blocking_point::{REWARD_BLOCK_AHEAD, blocking_point};
use crate::error::{StrategyError, check_each};
use crate::frame::wrap_angle;

/// Largest magnitude of a reward weight (reward units, or reward per metre for the approach
/// shaping): a trial's total reward is of order 10 with the defaults, so this is already absolute;
/// weights near `f64::MAX` would overflow a trial's sum and the Q updates mid-run.
pub const MAX_REWARD: f64 = 1e6;

/// Magnitudes and geometric thresholds of the blocker's reward.
///
/// Defaults are chosen so that a goal outweighs any single shaping term, while the shaping terms are
/// frequent enough (several per trial) to give Q-learning a signal long before the first goal:
/// - a goal (+5) is the purpose of the whole team;
/// - a crossing (+0.5) or a forced turn (+0.5) is a completed blocking manoeuvre, worth a tenth of a goal;
/// - holding the disk costs the offence -0.05 per control step (0.1 s), so one second of defender
///   contact cancels a blocking manoeuvre.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RewardConfig {
    /// Reward when the blocker crosses the segment from the defender to the disk during the step.
    pub cross_between: f64,
    /// Reward when the defender's heading turns from facing the disk (bearing error below
    /// `turn_away_angle`) to facing away from it, while the blocker is within `force_radius` of the
    /// defender (the blocker forced the turn).
    pub defender_turned_away: f64,
    /// Bearing error (rad) between the defender's heading and the direction to the disk beyond which
    /// the defender "faces away". Default pi/2: the disk is behind the defender's beam.
    pub turn_away_angle: f64,
    /// Distance (m) between blocker and defender centres within which a turn away is credited to the
    /// blocker. Default 0.45 m: a little more than one body length (0.40 m, paper Table I).
    pub force_radius: f64,
    /// Reward for every control step during which the defender holds the disk (negative).
    pub defender_holds_disk: f64,
    /// Distance (m) between the defender's centre and the disk's centre under which the defender is
    /// taken to hold the disk even without a reported contact. Default 0.28 m: half a body length
    /// (0.20 m) plus the disk radius (0.058 m) plus a 2 cm margin, i.e. the disk is at the defender's nose.
    pub hold_distance: f64,
    /// Reward when the attacker scores during the step.
    pub goal: f64,
    /// Weight (reward per metre) of the approach shaping: the potential is `-approach_defender x` the
    /// blocker's distance to the defender's blocking point ([`approach_potential`]), and the learner adds
    /// `gamma^k Phi(s') - Phi(s)` per transition. Not one of the paper's items; potential-based (Ng, Harada
    /// & Russell 1999), so it cannot be farmed and leaves the best policy unchanged, while telling the
    /// blocker early where blocking happens. 0 switches it off.
    pub approach_defender: f64,
    /// Distance (m) of the blocking point ahead of the defender's centre along its heading. Default
    /// 0.4 m: a body length, just outside the defender's nose, where a fish in the way makes it turn.
    pub block_ahead: f64,
    /// Reward for every control step during which the blocker touches the disk (negative). Not one of
    /// the paper's items: the blocker's job is the defender, and a blocker playing the disk knocks it off
    /// the attacker's pushing line (the paper forbids touching the disk from the wrong side, section V,
    /// Overshot Region). 0 switches it off.
    pub blocker_touches_disk: f64,
    /// Control steps after a credited crossing during which further crossings earn nothing. Default 20
    /// (2 s): a real blocking manoeuvre takes longer than that, a back-and-forth wiggle does not.
    #[serde(default = "default_cross_cooldown")]
    pub cross_cooldown: u32,
    /// Crossings credited per trial at most. Default 3: enough for the blocking manoeuvres of a trial,
    /// and it bounds what crossing can earn (1.5) below the goal (5).
    #[serde(default = "default_max_crossings")]
    pub max_crossings: u32,
}

fn default_cross_cooldown() -> u32 {
    20
}

fn default_max_crossings() -> u32 {
    3
}

impl Default for RewardConfig {
    fn default() -> Self {
        Self {
            cross_between: 0.5,
            defender_turned_away: 0.5,
            turn_away_angle: std::f64::consts::FRAC_PI_2,
            force_radius: 0.45,
            defender_holds_disk: -0.05,
            hold_distance: 0.28,
            goal: 5.0,
            approach_defender: 0.5,
            block_ahead: REWARD_BLOCK_AHEAD,
            blocker_touches_disk: -0.05,
            cross_cooldown: default_cross_cooldown(),
            max_crossings: default_max_crossings(),
        }
    }
}

impl RewardConfig {
    /// The goal term only: the return is the (discounted) indicator of a win.
    pub fn goal_only() -> Self {
        Self {
            cross_between: 0.0,
            defender_turned_away: 0.0,
            defender_holds_disk: 0.0,
            ..Self::paper()
        }
    }

    /// The paper's four terms only (section IV-B item 4): crossing, forced turn, defender holding, goal;
    /// no shaping, no disk-touch penalty, crossings undebounced.
    pub fn paper() -> Self {
        Self {
            approach_defender: 0.0,
            blocker_touches_disk: 0.0,
            cross_cooldown: 0,
            max_crossings: u32::MAX,
            ..Self::default()
        }
    }
}

impl RewardConfig {
    /// Checks that every field is finite, that the signs follow the paper (positive, positive, negative,
    /// positive; zero switches a term off), that no weight exceeds [`MAX_REWARD`] in magnitude and that
    /// the thresholds are positive.
    pub fn validate(&self) -> Result<(), StrategyError> {
        let rewards = [
            ("reward.cross_between", self.cross_between),
            ("reward.defender_turned_away", self.defender_turned_away),
            ("reward.goal", self.goal),
            ("reward.approach_defender", self.approach_defender),
        ];
        check_each(&rewards, |v| v >= 0.0, "finite and >= 0")?;
        let penalties = [
            ("reward.defender_holds_disk", self.defender_holds_disk),
            ("reward.blocker_touches_disk", self.blocker_touches_disk),
        ];
        check_each(&penalties, |v| v <= 0.0, "finite and <= 0")?;
        if let Some(&(name, value)) = rewards
            .iter()
            .chain(&penalties)
            .find(|(_, v)| v.abs() > MAX_REWARD)
        {
            return Err(StrategyError::TooLarge {
                name,
                value,
                max: MAX_REWARD,
            });
        }
        let distances = [
            ("reward.force_radius", self.force_radius),
            ("reward.hold_distance", self.hold_distance),
        ];
        check_each(&distances, |v| v > 0.0, "finite and > 0 m")?;
        check_each(
            &[("reward.block_ahead", self.block_ahead)],
            |v| v >= 0.0,
            "finite and >= 0 m",
        )?;
        check_each(
            &[("reward.turn_away_angle", self.turn_away_angle)],
            |v| v > 0.0 && v < std::f64::consts::PI,
            "in (0, pi) rad",
        )
    }
}

/// The part of a scene the reward looks at: world-frame positions (m) and headings (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RewardScene {
    /// Blocker centre (m).
    pub blocker: DVec2,
    /// Defender centre (m).
    pub defender: DVec2,
    /// Defender heading (rad, counter-clockwise from +x).
    pub defender_heading: f64,
    /// Disk centre (m).
    pub disk: DVec2,
}

/// What happened during the step, as reported by the simulator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RewardEvents {
    /// The defender touched the disk during the step.
    pub defender_touched_disk: bool,
    /// The attacker side scored during the step.
    pub goal: bool,
    /// The blocker touched the disk during the step.
    pub blocker_touched_disk: bool,
}

/// The reward terms of one step, before they are summed (useful for logs and tests).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardTerms {
    /// Term 1: the blocker crossed between the defender and the disk.
    pub crossed_between: f64,
    /// Term 2: the defender was forced to turn away from the disk.
    pub defender_turned_away: f64,
    /// Term 3: the defender held the disk.
    pub defender_holds_disk: f64,
    /// Term 4: the attacker scored.
    pub goal: f64,
    /// The blocker touched the disk (not one of the paper's terms).
    pub blocker_touches_disk: f64,
}

impl RewardTerms {
    /// Sum of the terms: the reward of the step (shaping aside, see [`approach_potential`]).
    pub fn total(&self) -> f64 {
        self.paper_total() + self.blocker_touches_disk
    }

    /// Sum of the paper's four terms only: the reward Fig. 14 plots.
    pub fn paper_total(&self) -> f64 {
        self.crossed_between + self.defender_turned_away + self.defender_holds_disk + self.goal
    }
}

impl std::ops::AddAssign for RewardTerms {
    /// Term by term: the terms of several steps or trials summed.
    fn add_assign(&mut self, other: Self) {
        self.crossed_between += other.crossed_between;
        self.defender_turned_away += other.defender_turned_away;
        self.defender_holds_disk += other.defender_holds_disk;
        self.goal += other.goal;
        self.blocker_touches_disk += other.blocker_touches_disk;
    }
}

impl RewardTerms {
    /// Every term multiplied by `k` (a sum scaled to a mean, for example).
    pub fn scaled(&self, k: f64) -> Self {
        Self {
            crossed_between: self.crossed_between * k,
            defender_turned_away: self.defender_turned_away * k,
            defender_holds_disk: self.defender_holds_disk * k,
            goal: self.goal * k,
            blocker_touches_disk: self.blocker_touches_disk * k,
        }
    }
}

/// The reward terms of one step from the scene before it, the scene after it and its events.
pub fn scene_reward_terms(
    cfg: &RewardConfig,
    before: &RewardScene,
    after: &RewardScene,
    events: &RewardEvents,
) -> RewardTerms {
    let mut terms = RewardTerms::default();
    if crossed_between(before, after) {
        terms.crossed_between = cfg.cross_between;
    }
    if turned_away(cfg, before, after) {
        terms.defender_turned_away = cfg.defender_turned_away;
    }
    let holds =
        events.defender_touched_disk || after.defender.distance(after.disk) < cfg.hold_distance;
    if holds {
        terms.defender_holds_disk = cfg.defender_holds_disk;
    }
    if events.goal {
        terms.goal = cfg.goal;
    }
    if events.blocker_touched_disk {
        terms.blocker_touches_disk = cfg.blocker_touches_disk;
    }
    terms
}

/// The reward of one step from hand-built scenes: the sum of [`scene_reward_terms`].
pub fn scene_reward(
    cfg: &RewardConfig,
    before: &RewardScene,
    after: &RewardScene,
    events: &RewardEvents,
) -> f64 {
    scene_reward_terms(cfg, before, after, events).total()
}

/// The shaping potential of a scene: `-approach_defender x` the blocker's distance (m) to the
/// defender's blocking point. Highest (0) on the point; the learner's shaping reward is
/// `gamma^k Phi(s') - Phi(s)` per transition.
pub fn approach_potential(cfg: &RewardConfig, scene: &RewardScene) -> f64 {
    -cfg.approach_defender * scene.blocker.distance(scene_blocking_point(cfg, scene))
}

/// The scene's [`blocking_point`] at the reward's distance `block_ahead` (m, world frame).
pub fn scene_blocking_point(cfg: &RewardConfig, scene: &RewardScene) -> DVec2 {
    blocking_point(scene.defender, scene.defender_heading, cfg.block_ahead)
}

/// True when the blocker's path during the step crosses the segment from the defender to the disk.
///
/// The segment is taken at the end of the step (the defender and the disk move little in 0.1 s); the
/// blocker's path is the straight line between its two positions. Touching the segment counts as
/// crossing only when the blocker ends strictly on the other side, so standing on it is not rewarded
/// every step.
fn crossed_between(before: &RewardScene, after: &RewardScene) -> bool {
    let a = after.defender;
    let b = after.disk;
    let ab = b - a;
    if ab.length_squared() == 0.0 {
        return false;
    }
    let side_before = ab.perp_dot(before.blocker - a);
    let side_after = ab.perp_dot(after.blocker - a);
    let changed_side =
        (side_before > 0.0 && side_after < 0.0) || (side_before < 0.0 && side_after > 0.0);
    if !changed_side {
        return false;
    }
    // Where the blocker's path meets the defender-disk line, as a fraction along the segment.
    let t = side_before / (side_before - side_after);
    let meet = before.blocker + (after.blocker - before.blocker) * t;
    let along = (meet - a).dot(ab) / ab.length_squared();
    along > 0.0 && along < 1.0
}

/// True when the defender turned from facing the disk to facing away from it with the blocker close.
fn turned_away(cfg: &RewardConfig, before: &RewardScene, after: &RewardScene) -> bool {
    let close = after.blocker.distance(after.defender) < cfg.force_radius;
    close
        && bearing_error(before) < cfg.turn_away_angle
        && bearing_error(after) >= cfg.turn_away_angle
}

/// Absolute angle (rad, in [0, pi]) between the defender's heading and the direction to the disk.
fn bearing_error(scene: &RewardScene) -> f64 {
    let to_disk = scene.disk - scene.defender;
    if to_disk.length_squared() == 0.0 {
        return 0.0;
    }
    let bearing = to_disk.y.atan2(to_disk.x);
    wrap_angle(bearing - scene.defender_heading).abs()
}

/// The reward scene of a snapshot: true positions and headings (the reward is computed by the game from
/// the true state, not from the players' noisy observation).
pub fn snapshot_scene(snapshot: &polo_sim::Snapshot) -> RewardScene {
    use crate::player::{BLOCKER, DEFENDER};
    RewardScene {
        blocker: snapshot.fish[BLOCKER].pose.position,
        defender: snapshot.fish[DEFENDER].pose.position,
        defender_heading: snapshot.fish[DEFENDER].pose.heading,
        disk: snapshot.disk.position,
    }
}

/// The events of a step that matter to the reward.
pub fn outcome_events(outcome: &polo_sim::StepOutcome) -> RewardEvents {
    use polo_sim::Event;
    let mut events = RewardEvents::default();
    for event in &outcome.events {
        match *event {
            Event::DiskTouch { fish, .. } if fish == crate::player::DEFENDER => {
                events.defender_touched_disk = true
            }
            Event::DiskTouch { fish, .. } if fish == crate::player::BLOCKER => {
                events.blocker_touched_disk = true
            }
            Event::Goal => events.goal = true,
            _ => {}
        }
    }
    events
}

/// The raw reward terms of one control step (crossings not debounced), from the true snapshots before
/// and after it and the step's outcome (its events).
pub fn step_reward_terms(
    cfg: &RewardConfig,
    before: &polo_sim::Snapshot,
    after: &polo_sim::Snapshot,
    outcome: &polo_sim::StepOutcome,
) -> RewardTerms {
    scene_reward_terms(
        cfg,
        &snapshot_scene(before),
        &snapshot_scene(after),
        &outcome_events(outcome),
    )
}

/// The memory of the debounced crossing reward: a crossing is credited only more than `cooldown`
/// steps after the last credited one, and at most `max` times per trial.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CrossingDebounce {
    cooldown: u32,
    max: u32,
    last: Option<u32>,
    credited: u32,
}

impl CrossingDebounce {
    /// A fresh trial's debounce.
    pub fn new(cooldown: u32, max: u32) -> Self {
        Self {
            cooldown,
            max,
            last: None,
            credited: 0,
        }
    }

    /// Whether a crossing at control step `step` (1-based, increasing) earns its reward.
    pub fn credit(&mut self, step: u32, crossed: bool) -> bool {
        if !crossed || self.credited >= self.max {
            return false;
        }
        let cooled = self
            .last
            .is_none_or(|last| step.saturating_sub(last) > self.cooldown);
        if cooled {
            self.last = Some(step);
            self.credited += 1;
        }
        cooled
    }

    /// Crossings credited so far this trial.
    pub fn credited(&self) -> u32 {
        self.credited
    }
}

/// The rewards of a trial, step by step, with the memory the debounced crossing needs.
#[derive(Clone, Debug)]
pub struct RewardTracker {
    config: RewardConfig,
    steps: u32,
    crossings: CrossingDebounce,
}

impl RewardTracker {
    /// A tracker at the start of a trial.
    pub fn new(config: RewardConfig) -> Self {
        Self {
            crossings: CrossingDebounce::new(config.cross_cooldown, config.max_crossings),
            config,
            steps: 0,
        }
    }

    /// The settings.
    pub fn config(&self) -> &RewardConfig {
        &self.config
    }

    /// The terms of the next control step, with the crossing credited only outside the cooldown of the
    /// last credited one and while fewer than `max_crossings` were credited this trial.
    pub fn step(
        &mut self,
        before: &polo_sim::Snapshot,
        after: &polo_sim::Snapshot,
        outcome: &polo_sim::StepOutcome,
    ) -> RewardTerms {
        self.steps = self.steps.saturating_add(1);
        let mut terms = step_reward_terms(&self.config, before, after, outcome);
        let crossed = terms.crossed_between != 0.0;
        if !self.crossings.credit(self.steps, crossed) {
            terms.crossed_between = 0.0;
        }
        terms
    }

    /// The shaping potential of a snapshot ([`approach_potential`]).
    pub fn potential(&self, snapshot: &polo_sim::Snapshot) -> f64 {
        approach_potential(&self.config, &snapshot_scene(snapshot))
    }

    /// Back to the start of a trial.
    pub fn reset(&mut self) {
        *self = Self::new(self.config.clone());
    }
}

/// The blocker's raw reward for one control step (the sum of [`step_reward_terms`], shaping aside).
pub fn step_reward(
    cfg: &RewardConfig,
    before: &polo_sim::Snapshot,
    after: &polo_sim::Snapshot,
    outcome: &polo_sim::StepOutcome,
) -> f64 {
    scene_reward(
        cfg,
        &snapshot_scene(before),
        &snapshot_scene(after),
        &outcome_events(outcome),
    )
}
