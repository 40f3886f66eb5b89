//! Situation-based action selection (paper section V) and the attacker built on it.
//!
//! [`Pusher`] picks one of the primitive actions from the fish's working region relative to the
//! disk and a target; the attacker aims it at the gate, the defender at its clearing target.

use std::f64::consts::{FRAC_PI_2, PI};

use polo_sim::{FishCommand, Pose};
use serde::{Deserialize, Serialize};

use crate::actions::{
    ActionConfig, PushPhase, push_along, pushing_point, shake_head, should_shake_head, swim_to,
    tail_pat, tail_pat_helps,
};
use crate::error::{StrategyError, check_each};
use crate::frame::{DiskFrame, Vec2};
use crate::regions::{Region, RegionConfig};

/// The primitive action a player chose this control step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ActionKind {
    /// Action 0: point-to-point swim (detour around the disk, or a guard position).
    SwimTo,
    /// Action 1 while approaching G through temporary goals.
    Approach,
    /// Action 1 while lined up and driving the disk along l1.
    Push,
    /// Action 2: shake head near G.
    ShakeHead,
    /// Action 3: tail pat from an assistant region.
    TailPat,
    /// Facing the disk in place (defender on guard).
    Face,
    /// Holding still, out of play.
    Idle,
    /// Turning sharply away from another fish ahead (defender).
    Avoid,
}

/// Parameters of situation-based selection.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PusherConfig {
    /// Primitive action parameters.
    pub actions: ActionConfig,
    /// Working regions.
    pub regions: RegionConfig,
    /// Factor (>= 1) by which the lined-up tolerances of action 1 widen once the fish is pushing,
    /// so vision noise (about +/-30 mm, +/-5 deg) does not toggle it back to the approach.
    /// Default 1.5 (with the default capture, up to 0.3 m and 69 degrees off while pushing).
    pub push_slack: f64,
    /// Radius of the circle around the disk on which a fish that is not behind the disk swims
    /// round it, m. Default 0.35 m: the fish's half-width, the disk radius and the head's sweep in
    /// a tight turn, so the body clears the disk.
    pub orbit_radius: f64,
    /// How far ahead along the orbit (angle about the disk) the orbit waypoint is placed, rad.
    /// Default 0.9 rad (about 50 degrees): far enough to be reachable for a fish with a 0.2 m turning
    /// radius, close enough to keep it on the circle.
    pub orbit_step: f64,
    /// A fish counts as behind the disk (and uses action 1) when its angle about the disk, measured
    /// from the disk-to-target direction, is at least this, rad; or when it is farther behind the
    /// disk than the pushing point G. Default 2.2 rad (about 126 degrees).
    pub behind_angle: f64,
    /// Smallest distance kept between a waypoint and the tank walls, m. Default 0.15 m: the nose
    /// (0.11 m ahead of the pose centre) stays off the wall.
    pub wall_margin: f64,
}

impl Default for PusherConfig {
    fn default() -> Self {
        Self {
            actions: ActionConfig::default(),
            regions: RegionConfig::default(),
            push_slack: 1.5,
            orbit_radius: 0.35,
            orbit_step: 0.9,
            behind_angle: 2.2,
            wall_margin: 0.15,
        }
    }
}

impl PusherConfig {
    /// Checks the nested configurations and the selection parameters.
    pub fn validate(&self) -> Result<(), StrategyError> {
        self.actions.validate()?;
        self.regions.validate()?;
        check_each(
            &[("push_slack", self.push_slack)],
            |v| v >= 1.0,
            "finite and >= 1",
        )?;
        let lengths = [
            ("orbit_radius", self.orbit_radius),
            ("orbit_step", self.orbit_step),
            ("wall_margin", self.wall_margin),
        ];
        check_each(&lengths, |v| v > 0.0, "finite and > 0 m")?;
        check_each(
            &[("behind_angle", self.behind_angle)],
            |v| v > FRAC_PI_2 && v <= PI,
            "in (pi/2, pi] rad",
        )
    }
}

/// One control decision: the command, the action and the region it came from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// Gait command for the fish.
    pub command: FishCommand,
    /// The primitive action chosen.
    pub action: ActionKind,
    /// The fish's working region relative to the disk and its target.
    pub region: Region,
}

/// Axis-aligned box that waypoints are kept inside (world frame, m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Lower-left corner, m.
    pub min: Vec2,
    /// Upper-right corner, m.
    pub max: Vec2,
}

impl Bounds {
    /// The tank of `length` x `width` (m) centred on the origin, shrunk by `margin` (m) on every side.
    pub fn tank(length: f64, width: f64, margin: f64) -> Self {
        let half = Vec2::new(
            (0.5 * length - margin).max(0.0),
            (0.5 * width - margin).max(0.0),
        );
        Self {
            min: -half,
            max: half,
        }
    }

    /// `p` moved to the nearest point inside the box.
    pub fn clamp(&self, p: Vec2) -> Vec2 {
        p.clamp(self.min, self.max)
    }
}

/// Situation-based selection over the working regions and actions 0-3, with the little memory it
/// needs (whether the fish is already pushing, and which way round the disk it is swimming).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pusher {
    cfg: PusherConfig,
    bounds: Option<Bounds>,
    engaged: bool,
    orbit_side: Option<f64>,
}

impl Pusher {
    /// A pusher with a validated configuration and no walls.
    pub fn new(cfg: PusherConfig) -> Result<Self, StrategyError> {
        cfg.validate()?;
        Ok(Self {
            cfg,
            bounds: None,
            engaged: false,
            orbit_side: None,
        })
    }

    /// The pusher of a player aiming at or guarding `gate_mouth` (must be finite), kept inside a tank of
    /// `(length, width)` (m) when one is given: the shared construction of the attacker and the defender.
    pub fn for_player(
        cfg: PusherConfig,
        gate_mouth: Vec2,
        tank: Option<(f64, f64)>,
    ) -> Result<Self, StrategyError> {
        if !gate_mouth.is_finite() {
            return Err(StrategyError::non_finite("gate mouth", gate_mouth));
        }
        let pusher = Self::new(cfg)?;
        match tank {
            Some((length, width)) => pusher.with_tank(length, width),
            None => Ok(pusher),
        }
    }

    /// The same pusher keeping its orbit waypoints inside a tank of `length` x `width` (m, centred
    /// on the origin), `wall_margin` off the walls.
    pub fn with_tank(mut self, length: f64, width: f64) -> Result<Self, StrategyError> {
        check_each(
            &[("tank length", length), ("tank width", width)],
            |v| v > 0.0,
            "finite and > 0 m",
        )?;
        self.bounds = Some(Bounds::tank(length, width, self.cfg.wall_margin));
        Ok(self)
    }

    /// The configuration.
    pub fn config(&self) -> &PusherConfig {
        &self.cfg
    }

    /// Forgets the pushing and orbiting state (start of a trial, or after the player did something
    /// else).
    pub fn reset(&mut self) {
        self.engaged = false;
        self.orbit_side = None;
    }

    /// Chooses this step's action for a fish at `pose` to bring the disk at `disk` to `target`
    /// (world frame, m).
    ///
    /// - Already pushing and still behind the disk centre: action 1 (keeps driving while lined up).
    /// - Assistant region with the disk where the tail can knock it toward the target: action 3.
    /// - Not behind the disk (angle about the disk below `behind_angle` and not beyond G):
    ///   action 0 round the disk on the orbit circle, on the side the fish started on.
    /// - Within delta of G with a heading error of at least zeta (eq. 9): action 2.
    /// - Otherwise: action 1 (temporary goals of eq. 8, then the push).
    pub fn decide(
        &mut self,
        pose: &Pose,
        disk: Vec2,
        target: Vec2,
    ) -> Result<Decision, StrategyError> {
        let a = self.cfg.actions;
        let frame = DiskFrame::new(disk, target)?;
        let local = frame.to_local(pose.position);
        let region = self.cfg.regions.classify_local(local);
        let decision = |command, action| Decision {
            command,
            action,
            region,
        };

        if self.engaged && local.x < 0.0 {
            return self.push(pose, disk, target, region);
        }
        self.engaged = false;
        if matches!(region, Region::LeftAssistant | Region::RightAssistant)
            && tail_pat_helps(pose, disk, target, &a)
        {
            return Ok(decision(tail_pat(pose, disk, &a), ActionKind::TailPat));
        }
        if !self.is_behind_local(local) {
            let side = *self
                .orbit_side
                .get_or_insert(if local.y >= 0.0 { 1.0 } else { -1.0 });
            let waypoint = self.orbit_waypoint(&frame, local, side);
            return Ok(decision(swim_to(pose, waypoint, &a), ActionKind::SwimTo));
        }
        self.orbit_side = None;
        let g = pushing_point(disk, target, &a)?;
        if should_shake_head(pose, g, frame.beta(), &a) {
            return Ok(decision(shake_head(pose, disk, &a), ActionKind::ShakeHead));
        }
        self.push(pose, disk, target, region)
    }

    /// Whether a fish at `position` counts as behind the disk at `disk` for `target` (world frame,
    /// m): its angle about the disk from the disk-to-target direction is at least `behind_angle`,
    /// or it is farther behind the disk than G. Such a fish uses action 1; others swim round.
    pub fn is_behind(
        &self,
        position: Vec2,
        disk: Vec2,
        target: Vec2,
    ) -> Result<bool, StrategyError> {
        let frame = DiskFrame::new(disk, target)?;
        Ok(self.is_behind_local(frame.to_local(position)))
    }

    fn is_behind_local(&self, local: Vec2) -> bool {
        let angle = local.y.abs().atan2(local.x);
        angle >= self.cfg.behind_angle || local.x <= -self.cfg.actions.push_distance
    }

    fn push(
        &mut self,
        pose: &Pose,
        disk: Vec2,
        target: Vec2,
        region: Region,
    ) -> Result<Decision, StrategyError> {
        let (mut command, phase) = push_along(
            pose,
            disk,
            target,
            &self.cfg.actions,
            self.engaged,
            self.cfg.push_slack,
        )?;
        if let (PushPhase::Approach(goal), Some(bounds)) = (phase, self.bounds) {
            command = swim_to(pose, bounds.clamp(goal), &self.cfg.actions);
        }
        self.engaged = phase == PushPhase::Drive;
        let action = if self.engaged {
            ActionKind::Push
        } else {
            ActionKind::Approach
        };
        Ok(Decision {
            command,
            action,
            region,
        })
    }

    /// Waypoint (world frame) `orbit_step` further round the orbit circle than the fish, toward the
    /// back of the disk on `side` (+1 left, -1 right of the disk-to-target line), inside the tank.
    fn orbit_waypoint(&self, frame: &DiskFrame, local: Vec2, side: f64) -> Vec2 {
        let angle = local.y.abs().atan2(local.x);
        // Angle measured on the chosen side: a fish that has drifted across the line counts as
        // still at the front.
        let on_side = if local.y * side >= 0.0 { angle } else { 0.0 };
        let next = (on_side + self.cfg.orbit_step).min(PI);
        let waypoint_local = Vec2::new(next.cos(), side * next.sin()) * self.cfg.orbit_radius;
        let waypoint = frame.to_world(waypoint_local);
        self.bounds.map_or(waypoint, |b| b.clamp(waypoint))
    }
}

/// Parameters of the attacker.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AttackerConfig {
    /// Situation-based selection parameters.
    pub pusher: PusherConfig,
    /// How far beyond the gate mouth centre, into the pocket, the attacker aims, m. Default
    /// 0.1 m: aiming inside the pocket keeps l1 through the mouth as the disk arrives.
    pub aim_depth: f64,
}

/// Speed level of the attacker's push by default (about 1.47 Hz of the 2 Hz tail).
pub const ATTACKER_PUSH_SPEED_LEVEL: u8 = 11;
/// Speed level of the attacker's travel by default.
pub const ATTACKER_CRUISE_SPEED_LEVEL: u8 = 13;

impl Default for AttackerConfig {
    /// The attacker dribbles below full speed: push at level 11, travel at level 13, while the
    /// defender keeps full speed. This is the game's balance (see `docs/strategies.md`): at full
    /// speed a lone attacker beat the defender in about 55 % of trials, leaving little room for a
    /// blocker to matter; at 11 / 13 it wins about 35 % against the defender and still scores alone
    /// in over 90 % of trials.
    fn default() -> Self {
        let mut pusher = PusherConfig::default();
        pusher.actions.push_speed_level = ATTACKER_PUSH_SPEED_LEVEL;
        pusher.actions.cruise_speed_level = ATTACKER_CRUISE_SPEED_LEVEL;
        Self {
            pusher,
            aim_depth: 0.1,
        }
    }
}

impl AttackerConfig {
    /// Checks the configuration.
    pub fn validate(&self) -> Result<(), StrategyError> {
        self.pusher.validate()?;
        check_each(
            &[("aim_depth", self.aim_depth)],
            |v| v >= 0.0,
            "finite and >= 0 m",
        )
    }
}

/// The attacker: situation-based selection with the gate as target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Attacker {
    pusher: Pusher,
    target: Vec2,
}

impl Attacker {
    /// An attacker aiming at a gate whose mouth centre is `gate_mouth` (world frame, m; the gate is
    /// on the +x wall, so the aim point is `aim_depth` further along +x).
    pub fn new(cfg: &AttackerConfig, gate_mouth: Vec2) -> Result<Self, StrategyError> {
        Self::build(cfg, gate_mouth, None)
    }

    /// As [`Attacker::new`], keeping waypoints inside a tank of `length` x `width` (m) centred on
    /// the origin.
    pub fn in_tank(
        cfg: &AttackerConfig,
        gate_mouth: Vec2,
        length: f64,
        width: f64,
    ) -> Result<Self, StrategyError> {
        Self::build(cfg, gate_mouth, Some((length, width)))
    }

    fn build(
        cfg: &AttackerConfig,
        gate_mouth: Vec2,
        tank: Option<(f64, f64)>,
    ) -> Result<Self, StrategyError> {
        cfg.validate()?;
        let pusher = Pusher::for_player(cfg.pusher, gate_mouth, tank)?;
        Ok(Self {
            pusher,
            target: gate_mouth + Vec2::new(cfg.aim_depth, 0.0),
        })
    }

    /// The point the attacker pushes the disk toward (world frame, m).
    pub fn target(&self) -> Vec2 {
        self.target
    }

    /// This step's decision from the attacker's observed pose and the observed disk.
    pub fn act(&mut self, pose: &Pose, disk: Vec2) -> Result<Decision, StrategyError> {
        self.pusher.decide(pose, disk, self.target)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GATE: Vec2 = Vec2::new(1.5, 0.0);

    fn pose(x: f64, y: f64, heading: f64) -> Pose {
        Pose {
            position: Vec2::new(x, y),
            heading,
        }
    }

    fn pusher() -> Pusher {
        Pusher::new(PusherConfig::default()).unwrap()
    }

    #[test]
    fn a_lined_up_fish_behind_the_disk_pushes_and_keeps_pushing() {
        let mut p = pusher();
        let d = p.decide(&pose(-0.4, 0.0, 0.0), Vec2::ZERO, GATE).unwrap();
        assert_eq!(d.action, ActionKind::Push);
        assert_eq!(d.region, Region::Pushing);
        assert_eq!(d.command.turn_level, 7);
        // Engaged: a heading error beyond the entry tolerance (0.8 rad) but within the slack keeps it.
        let d = p.decide(&pose(-0.3, 0.05, 0.9), Vec2::ZERO, GATE).unwrap();
        assert_eq!(d.action, ActionKind::Push);
        // A fresh pusher in the same pose approaches instead.
        let d = pusher()
            .decide(&pose(-0.3, 0.05, 0.9), Vec2::ZERO, GATE)
            .unwrap();
        assert_eq!(d.action, ActionKind::Approach);
    }

    #[test]
    fn a_fish_ahead_of_the_disk_swims_round_it_on_its_own_side() {
        let mut p = pusher();
        let d = p.decide(&pose(0.3, 0.05, PI), Vec2::ZERO, GATE).unwrap();
        assert_eq!(d.region, Region::Overshot);
        assert_eq!(d.action, ActionKind::SwimTo);
        // Heading -x with the disk ahead and slightly right: the orbit goes round the left (+y)
        // side, i.e. a right turn for a fish facing -x.
        assert!(d.command.turn_level > 7);
        // Drifting across the line does not switch the side.
        let d = p.decide(&pose(0.3, -0.02, PI), Vec2::ZERO, GATE).unwrap();
        assert!(d.command.turn_level > 7);
    }

    #[test]
    fn eq9_near_g_with_a_heading_error_shakes_the_head() {
        let mut p = pusher();
        let rho = p.config().actions.push_distance;
        let d = p
            .decide(&pose(-rho + 0.02, 0.01, 1.2), Vec2::ZERO, GATE)
            .unwrap();
        assert_eq!(d.action, ActionKind::ShakeHead);
        // Turns toward the disk (to the right of a fish heading 1.2 rad).
        assert_eq!(d.command.turn_level, 14);
    }

    #[test]
    fn a_tail_pat_is_chosen_beside_the_disk_when_it_knocks_toward_the_gate() {
        let mut p = pusher();
        // Fish left of the disk heading -y: its right is -x... choose heading +y so its right is +x
        // (toward the gate) and the disk (at the origin) lies behind-right of it.
        let d = p
            .decide(&pose(-0.1, 0.2, PI / 2.0), Vec2::ZERO, GATE)
            .unwrap();
        assert_eq!(d.region, Region::LeftAssistant);
        assert_eq!(d.action, ActionKind::TailPat);
        // Turning left swings the tail right, into the disk.
        assert_eq!(d.command.turn_level, 0);
    }

    #[test]
    fn waypoints_stay_inside_the_tank() {
        let mut p = pusher().with_tank(3.0, 2.0).unwrap();
        // Disk against the left wall: the orbit waypoint behind it would lie outside.
        let disk = Vec2::new(-1.4, 0.0);
        let frame = DiskFrame::new(disk, GATE).unwrap();
        let w = p.orbit_waypoint(&frame, Vec2::new(0.3, 0.1), 1.0);
        assert!(w.x >= -1.35 && w.y.abs() <= 0.85);
        assert!(p.decide(&pose(-1.0, 0.1, PI), disk, GATE).is_ok());
        assert!(pusher().with_tank(f64::NAN, 2.0).is_err());
    }

    #[test]
    fn bad_configs_and_inputs_are_errors() {
        let cfg = PusherConfig {
            push_slack: 0.5,
            ..PusherConfig::default()
        };
        assert!(Pusher::new(cfg).is_err());
        let cfg = AttackerConfig {
            aim_depth: f64::NAN,
            ..AttackerConfig::default()
        };
        assert!(Attacker::new(&cfg, GATE).is_err());
        assert!(Attacker::new(&AttackerConfig::default(), Vec2::NAN).is_err());
        // Disk on the target.
        assert!(pusher().decide(&pose(0.0, 0.0, 0.0), GATE, GATE).is_err());
    }
}
