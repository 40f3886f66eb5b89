//! The defender's fixed reactive strategy (paper section V, Fig. 13 b-c).
//!
//! On guard it holds a point in front of the gate mouth on the line to the disk, facing the disk.
//! When the disk threatens (comes within `threat_radius` of the mouth) it clears it: the same
//! situation-based selection as the attacker, aimed at a target straight away from the gate.

use std::f64::consts::{FRAC_PI_2, PI};

use polo_sim::{FishCommand, Pose};
use serde::{Deserialize, Serialize};

use crate::actions::{steer, swim_to};
use crate::attacker::{ActionKind, Decision, Pusher, PusherConfig};
use crate::error::{StrategyError, check_each};
use crate::frame::{DiskFrame, Vec2, wrap_angle};
use crate::regions::Region;

/// Heading error to the disk below which a defender on station counts as facing it, rad (20
/// degrees, about four times the vision noise on headings).
const FACE_TOLERANCE: f64 = 0.35;

/// A defender on station leaves it only beyond this multiple of `guard_tolerance`.
const STATION_RELEASE: f64 = 2.0;

/// Parameters of the defender.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DefenderConfig {
    /// Situation-based selection used to clear the disk.
    pub pusher: PusherConfig,
    /// Distance of the guard point from the gate mouth centre toward the disk, m. Default 0.5 m:
    /// a body length out, so the defender meets the disk before it reaches the mouth and has room
    /// to turn; the guard point moves closer to the mouth (down to half this) when the disk does.
    pub guard_distance: f64,
    /// Largest angle between the guard direction and the -x axis, rad. Default 1.2 rad (about
    /// 70 degrees): keeps the guard point off the gate wall when the disk is close beside the gate.
    pub max_guard_angle: f64,
    /// Distance from the guard point within which the defender stops travelling and turns to face
    /// the disk, m; it leaves its station again only beyond twice this. Default 0.12 m: a fish
    /// cannot hover, so on station it only turns to face the disk and rests its tail; a looser
    /// station (0.25 m, left at 0.5 m) let it watch from far off the guard line.
    pub guard_tolerance: f64,
    /// Speed level while turning on station to face the disk, 0..=15. Default 6: slower tail beats
    /// give too little yaw moment to turn at all (the defender stayed facing the gate).
    pub face_speed_level: u8,
    /// The disk threatens when its distance to the gate mouth centre falls below this, m. Default
    /// 2.0 m (everywhere but the offence's third of the tank): a defender that waited for the disk
    /// within 1 m of the gate was beaten by a pushed disk it could not turn to meet (attacker won
    /// about 80 % instead of 55 %).
    pub threat_radius: f64,
    /// A threat ends when the disk is farther than `threat_radius * threat_release` from the mouth.
    /// Default 1.3 (hysteresis, so a disk on the boundary does not toggle the mode every step).
    pub threat_release: f64,
    /// Distance of the clearing target upfield (toward -x) of the gate mouth, m. Default 1.5 m
    /// (half the tank length): only the direction matters, straight back upfield.
    pub clear_distance: f64,
    /// Speed levels above this are capped while clearing and guarding, 0..=15. Default 15 (no cap);
    /// lowering it is the simplest way to weaken the defender.
    pub max_speed_level: u8,
    /// Distance from the disk, toward the gate mouth, of the cover point a threatened defender
    /// returns to when it is not on the gate side of the disk, m. Default 0.5 m: more than a body
    /// length, room to turn and charge.
    pub cover_distance: f64,
    /// Depth of the band along the gate wall in which the disk is cleared along the wall instead
    /// of upfield, m. Default 0.3 m (the pushing distance: no room for the defender on the gate
    /// side of such a disk).
    pub wall_band: f64,
    /// Farthest the defender follows the disk from the gate mouth centre while clearing, m.
    /// Default 2.0 m: beyond it the defender returns to its guard line rather than leave the gate
    /// open for an attacker that gets behind the disk.
    pub max_chase: f64,
    /// When true (default) a threatened defender that is on the gate side of the disk (so that
    /// a knock along defender -> disk points within 60 degrees of the clearing direction) charges
    /// it straight at its centre, without first lining up at G through the temporary goals. A
    /// defender has no time for the attacker's careful approach: with the full action 1 it circled
    /// behind the disk while the attacker scored.
    pub charge: bool,
    /// Another fish whose centre is closer than this, within `avoid_half_angle` of the defender's
    /// heading, makes the defender turn sharply away from it, m. Default 0.35 m (a body length
    /// between centres less a margin); 0 switches avoidance off. Real robots avoid collisions, and
    /// the blocker's reward "the defender is forced to turn away" presupposes a defender that does.
    pub avoid_radius: f64,
    /// Half-angle of the cone ahead of the defender in which other fish are avoided, rad. Default
    /// pi/4.
    pub avoid_half_angle: f64,
    /// Where a disabled defender parks out of play, relative to the gate mouth centre (the y
    /// component's sign follows the side the defender is on), m. Default (-0.3, 0.8).
    pub park_offset: Vec2,
}

impl Default for DefenderConfig {
    fn default() -> Self {
        Self {
            pusher: PusherConfig::default(),
            guard_distance: 0.5,
            max_guard_angle: 1.2,
            guard_tolerance: 0.12,
            face_speed_level: 6,
            threat_radius: 2.0,
            threat_release: 1.3,
            clear_distance: 1.5,
            max_speed_level: 15,
            park_offset: Vec2::new(-0.3, 0.8),
            charge: true,
            avoid_radius: 0.35,
            avoid_half_angle: PI / 4.0,
            max_chase: 2.0,
            wall_band: 0.3,
            cover_distance: 0.5,
        }
    }
}

impl DefenderConfig {
    /// Checks the configuration.
    pub fn validate(&self) -> Result<(), StrategyError> {
        self.pusher.validate()?;
        let positive = [
            ("guard_distance", self.guard_distance),
            ("guard_tolerance", self.guard_tolerance),
            ("threat_radius", self.threat_radius),
            ("clear_distance", self.clear_distance),
            ("max_chase", self.max_chase),
            ("wall_band", self.wall_band),
            ("cover_distance", self.cover_distance),
        ];
        check_each(&positive, |v| v > 0.0, "finite and > 0 m")?;
        check_each(
            &[("max_guard_angle", self.max_guard_angle)],
            |v| (0.0..=PI / 2.0).contains(&v),
            "in [0, pi/2] rad",
        )?;
        check_each(
            &[("threat_release", self.threat_release)],
            |v| v >= 1.0,
            "finite and >= 1",
        )?;
        for (name, value) in [
            ("face_speed_level", self.face_speed_level),
            ("max_speed_level", self.max_speed_level),
        ] {
            if value > FishCommand::MAX_SPEED {
                return Err(StrategyError::LevelTooHigh {
                    name,
                    value,
                    max: FishCommand::MAX_SPEED,
                });
            }
        }
        check_each(
            &[("avoid_radius", self.avoid_radius)],
            |v| v >= 0.0,
            "finite and >= 0 m",
        )?;
        check_each(
            &[("avoid_half_angle", self.avoid_half_angle)],
            |v| (0.0..=PI).contains(&v),
            "in [0, pi] rad",
        )?;
        if !self.park_offset.is_finite() {
            return Err(StrategyError::non_finite("park_offset", self.park_offset));
        }
        Ok(())
    }
}

/// The defender: guard, and clear the disk when it threatens.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Defender {
    cfg: DefenderConfig,
    pusher: Pusher,
    gate_mouth: Vec2,
    threatened: bool,
    on_station: bool,
}

impl Defender {
    /// A defender guarding the gate whose mouth centre is `gate_mouth` (world frame, m).
    pub fn new(cfg: &DefenderConfig, gate_mouth: Vec2) -> Result<Self, StrategyError> {
        Self::build(cfg, gate_mouth, None)
    }

    /// As [`Defender::new`], keeping waypoints inside a tank of `length` x `width` (m) centred on
    /// the origin.
    pub fn in_tank(
        cfg: &DefenderConfig,
        gate_mouth: Vec2,
        length: f64,
        width: f64,
    ) -> Result<Self, StrategyError> {
        Self::build(cfg, gate_mouth, Some((length, width)))
    }

    fn build(
        cfg: &DefenderConfig,
        gate_mouth: Vec2,
        tank: Option<(f64, f64)>,
    ) -> Result<Self, StrategyError> {
        cfg.validate()?;
        let pusher = Pusher::for_player(cfg.pusher, gate_mouth, tank)?;
        Ok(Self {
            cfg: *cfg,
            pusher,
            gate_mouth,
            threatened: false,
            on_station: false,
        })
    }

    /// Whether the defender is currently clearing the disk.
    pub fn is_clearing(&self) -> bool {
        self.threatened
    }

    /// Unit direction from the gate mouth toward the disk, limited to `max_guard_angle` off -x.
    fn guard_direction(&self, disk: Vec2) -> Vec2 {
        let d = disk - self.gate_mouth;
        let angle_from_minus_x = wrap_angle(d.y.atan2(d.x) - PI);
        let limited = angle_from_minus_x.clamp(-self.cfg.max_guard_angle, self.cfg.max_guard_angle);
        Vec2::from_angle(PI + limited)
    }

    /// The guard point for a disk at `disk` (world frame, m): `guard_distance` from the mouth toward
    /// the disk, or closer to the mouth when the disk is nearer than that, so the defender stays on
    /// the gate side of the disk.
    pub fn guard_point(&self, disk: Vec2) -> Vec2 {
        let room = disk.distance(self.gate_mouth) - self.pusher.config().actions.push_distance;
        let distance = self
            .cfg
            .guard_distance
            .min(room)
            .max(0.5 * self.cfg.guard_distance);
        self.gate_mouth + self.guard_direction(disk) * distance
    }

    /// Where a threatened defender that is not on the gate side of the disk goes: `cover_distance`
    /// from the disk toward the gate mouth, from where it can charge the disk away from the gate;
    /// the guard point when the disk is too close to the mouth for that.
    pub fn cover_point(&self, disk: Vec2) -> Vec2 {
        let to_mouth = self.gate_mouth - disk;
        let distance = to_mouth.length();
        if distance <= self.cfg.cover_distance + 0.5 * self.cfg.guard_distance {
            return self.guard_point(disk);
        }
        disk + to_mouth / distance * self.cfg.cover_distance
    }

    /// The clearing target for a disk at `disk` (world frame, m).
    ///
    /// Upfield: `clear_distance` toward -x of the gate mouth at the disk's own y, so the defender
    /// drives the disk straight back toward the offence's side. (Clearing radially away from the
    /// mouth pinned a disk beside the gate into the corner.) A disk within `wall_band` of the gate
    /// wall leaves no room to get behind it on the gate side, so it is cleared along the wall,
    /// away from the mouth, instead.
    pub fn clear_target(&self, disk: Vec2) -> Vec2 {
        if self.gate_mouth.x - disk.x < self.cfg.wall_band {
            let side = if disk.y >= self.gate_mouth.y {
                1.0
            } else {
                -1.0
            };
            Vec2::new(
                disk.x - self.cfg.wall_band,
                disk.y + side * self.cfg.clear_distance,
            )
        } else {
            Vec2::new(self.gate_mouth.x - self.cfg.clear_distance, disk.y)
        }
    }

    /// This step's decision, as [`Defender::act`], turning sharply away from any of the `others`
    /// (the other fish's observed poses) within `avoid_radius` ahead of it.
    pub fn act_among(
        &mut self,
        pose: &Pose,
        disk: Vec2,
        others: &[Pose],
    ) -> Result<Decision, StrategyError> {
        let mut decision = self.act(pose, disk)?;
        if decision.command.speed_level == 0 || self.cfg.avoid_radius <= 0.0 {
            return Ok(decision);
        }
        let ahead = others.iter().find_map(|other| {
            let offset = other.position - pose.position;
            let bearing = wrap_angle(offset.y.atan2(offset.x) - pose.heading);
            (offset.length() < self.cfg.avoid_radius && bearing.abs() <= self.cfg.avoid_half_angle)
                .then_some(bearing)
        });
        if let Some(bearing) = ahead {
            // Away from the obstacle: right if it is on the left (bearing > 0), else left.
            decision.command.turn_level = if bearing > 0.0 {
                FishCommand::SHARPEST_RIGHT
            } else {
                FishCommand::SHARPEST_LEFT
            };
            decision.action = ActionKind::Avoid;
        }
        Ok(decision)
    }

    /// This step's decision from the defender's observed pose and the observed disk.
    pub fn act(&mut self, pose: &Pose, disk: Vec2) -> Result<Decision, StrategyError> {
        let distance = disk.distance(self.gate_mouth);
        let was = self.threatened;
        self.threatened = if was {
            distance <= self.cfg.threat_radius * self.cfg.threat_release
        } else {
            distance < self.cfg.threat_radius
        };
        if self.threatened {
            if !was {
                self.pusher.reset();
            }
            let clear = self.clear_target(disk);
            let too_far = pose.position.distance(self.gate_mouth) > self.cfg.max_chase;
            let on_gate_side = if self.cfg.charge {
                // Charging knocks the disk along defender -> disk: only worth it when that points
                // within 60 degrees of the clearing direction.
                let knock = (disk - pose.position).normalize_or_zero();
                let wanted = (clear - disk).normalize_or_zero();
                knock.dot(wanted) > 0.5
            } else {
                self.pusher.is_behind(pose.position, disk, clear)?
            };
            if too_far || !on_gate_side {
                // Not between the disk and the gate, or chased too far upfield: get back onto the
                // guard line first (it lies behind the disk for the clearing target) instead of
                // swimming round the disk and leaving the gate open.
                return Ok(self.guard(pose, disk));
            }
            let region = DiskFrame::new(disk, clear)
                .map(|f| self.pusher.config().regions.classify(&f, pose.position))
                .unwrap_or(Region::Buffer);
            if self.cfg.charge {
                // Straight at the disk centre at push speed: from the gate side of the disk that
                // knocks it away from the gate. (Line-following l1 from beside it, as action 1
                // does, missed the disk more often than not.)
                let to_disk = disk - pose.position;
                let a = &self.pusher.config().actions;
                let mut command = steer(pose, to_disk.y.atan2(to_disk.x), a.push_speed_level, a);
                command.speed_level = command.speed_level.min(self.cfg.max_speed_level);
                return Ok(Decision {
                    command,
                    action: ActionKind::Push,
                    region,
                });
            }
            let mut d = self.pusher.decide(pose, disk, clear)?;
            d.command.speed_level = d.command.speed_level.min(self.cfg.max_speed_level);
            return Ok(d);
        }
        Ok(self.guard(pose, disk))
    }

    /// Holds the guard point facing the disk. A fish cannot hover: on station (within
    /// `guard_tolerance`, left again only beyond `STATION_RELEASE` times it) it only turns to face
    /// the disk at `face_speed_level`; off station it swims back, but only while the guard point is
    /// ahead, so a drifting defender turns toward the disk instead of looping round its station.
    fn guard(&mut self, pose: &Pose, disk: Vec2) -> Decision {
        let guard = if self.threatened {
            self.cover_point(disk)
        } else {
            self.guard_point(disk)
        };
        let region = DiskFrame::new(disk, self.clear_target(disk))
            .map(|f| self.pusher.config().regions.classify(&f, pose.position))
            .unwrap_or(Region::Buffer);
        let a = self.pusher.config().actions;
        let distance = pose.position.distance(guard);
        self.on_station = if self.on_station {
            distance <= self.cfg.guard_tolerance * STATION_RELEASE
        } else {
            distance <= self.cfg.guard_tolerance
        };
        let to_guard = guard - pose.position;
        let guard_ahead = wrap_angle(to_guard.y.atan2(to_guard.x) - pose.heading).abs() < FRAC_PI_2;
        let near = distance <= self.cfg.guard_tolerance * STATION_RELEASE;
        if !self.on_station && (!near || guard_ahead) {
            let mut command = swim_to(pose, self.avoid_disk(pose.position, guard, disk), &a);
            command.speed_level = command.speed_level.min(self.cfg.max_speed_level);
            return Decision {
                command,
                action: ActionKind::SwimTo,
                region,
            };
        }
        if disk.distance(self.gate_mouth) < pose.position.distance(self.gate_mouth) {
            // The disk is nearer the gate than the defender: creeping toward it to face it would
            // push it in. Hold still and let the attacker take the risk.
            return Decision {
                command: FishCommand::STOP,
                action: ActionKind::Idle,
                region,
            };
        }
        let to_disk = disk - pose.position;
        let bearing = to_disk.y.atan2(to_disk.x);
        // A fish turns only while its tail beats: turn at `face_speed_level` until it faces the
        // disk, then let the tail rest so it does not creep off station.
        let command = if wrap_angle(bearing - pose.heading).abs() > FACE_TOLERANCE {
            steer(pose, bearing, self.cfg.face_speed_level, &a)
        } else {
            FishCommand::STOP
        };
        Decision {
            command,
            action: ActionKind::Face,
            region,
        }
    }

    /// Waypoint toward `goal` that keeps the defender clear of the disk: if the straight path from
    /// `from` passes within `orbit_radius` of the disk, a point beside the disk on the defender's
    /// side instead. (Swimming back to the guard point straight through the disk scored own goals.)
    fn avoid_disk(&self, from: Vec2, goal: Vec2, disk: Vec2) -> Vec2 {
        let clearance = self.pusher.config().orbit_radius;
        let path = goal - from;
        let length_squared = path.length_squared();
        if length_squared < 1e-12 {
            return goal;
        }
        let t = ((disk - from).dot(path) / length_squared).clamp(0.0, 1.0);
        let closest = from + path * t;
        if closest.distance(disk) >= clearance {
            return goal;
        }
        let side = (from - disk).perp_dot(path).signum();
        let normal = path.normalize().perp() * -side;
        disk + normal * clearance
    }

    /// Command of a defender taken out of play: swim to the parking spot beside the gate, then stop.
    pub fn park(&self, pose: &Pose) -> FishCommand {
        let side = if pose.position.y >= self.gate_mouth.y {
            1.0
        } else {
            -1.0
        };
        let spot =
            self.gate_mouth + Vec2::new(self.cfg.park_offset.x, side * self.cfg.park_offset.y);
        if pose.position.distance(spot) <= self.cfg.guard_tolerance {
            FishCommand::STOP
        } else {
            swim_to(pose, spot, &self.pusher.config().actions)
        }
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

    fn defender() -> Defender {
        Defender::in_tank(&DefenderConfig::default(), GATE, 3.0, 2.0).unwrap()
    }

    #[test]
    fn on_guard_it_holds_the_line_to_the_disk_and_faces_it() {
        let mut d = defender();
        // Disk far upfield (3 m from the mouth): no threat.
        let disk = Vec2::new(-1.4, 0.0);
        let guard = d.guard_point(disk);
        assert!((guard - Vec2::new(1.0, 0.0)).length() < 1e-12);
        let facing = d.act(&pose(1.0, 0.0, PI), disk).unwrap();
        assert_eq!(facing.action, ActionKind::Face);
        assert_eq!(facing.command, FishCommand::STOP);
        let turning = d.act(&pose(1.0, 0.0, 0.0), disk).unwrap();
        assert_eq!(turning.action, ActionKind::Face);
        assert_eq!(turning.command.speed_level, 6);
        assert!(!d.is_clearing());
    }

    #[test]
    fn a_threatening_disk_is_charged_from_the_gate_side() {
        let mut d = defender();
        let disk = Vec2::new(0.5, 0.0);
        let decision = d.act(&pose(1.0, 0.0, PI), disk).unwrap();
        assert!(d.is_clearing());
        assert_eq!(decision.action, ActionKind::Push);
        assert_eq!(decision.command.speed_level, 15);
        assert_eq!(decision.command.turn_level, 7);
    }

    #[test]
    fn from_the_wrong_side_it_covers_instead_of_pushing_the_disk_in() {
        let mut d = defender();
        let disk = Vec2::new(0.5, 0.0);
        // Upfield of the disk: charging would knock it toward the gate.
        let decision = d.act(&pose(0.0, 0.0, 0.0), disk).unwrap();
        assert_eq!(decision.action, ActionKind::SwimTo);
        let cover = d.cover_point(disk);
        assert!((cover - Vec2::new(1.0, 0.0)).length() < 1e-12);
        // The straight path runs through the disk, so it aims beside it.
        assert!(decision.command.turn_level != 7);
    }

    #[test]
    fn a_fish_ahead_makes_the_defender_turn_away() {
        let mut d = defender();
        let disk = Vec2::new(0.5, 0.0);
        let me = pose(1.0, 0.0, PI);
        // Blocker 0.3 m ahead, slightly to the defender's left (-y when facing -x).
        let blocker = pose(0.7, -0.05, 0.0);
        let decision = d.act_among(&me, disk, &[blocker]).unwrap();
        assert_eq!(decision.action, ActionKind::Avoid);
        assert_eq!(decision.command.turn_level, FishCommand::SHARPEST_RIGHT);
        // Behind the defender, or beyond the radius, it does not matter.
        for other in [pose(1.3, 0.0, 0.0), pose(0.5, 0.6, 0.0)] {
            let decision = d.act_among(&me, disk, &[other]).unwrap();
            assert_eq!(decision.action, ActionKind::Push);
        }
    }

    #[test]
    fn a_disk_by_the_gate_wall_is_cleared_along_the_wall() {
        let d = defender();
        let t = d.clear_target(Vec2::new(1.35, 0.5));
        assert!(t.y > 1.5 && t.x < 1.35);
        let t = d.clear_target(Vec2::new(0.5, -0.3));
        assert_eq!(t, Vec2::new(0.0, -0.3));
    }

    #[test]
    fn a_parked_defender_goes_beside_the_gate_and_stops() {
        let d = defender();
        let spot = GATE + Vec2::new(-0.3, 0.8);
        assert_eq!(d.park(&pose(spot.x, spot.y, 0.0)), FishCommand::STOP);
        assert!(d.park(&pose(1.0, 0.2, 0.0)).speed_level > 0);
    }

    #[test]
    fn bad_configs_are_rejected() {
        for cfg in [
            DefenderConfig {
                threat_release: 0.5,
                ..DefenderConfig::default()
            },
            DefenderConfig {
                max_guard_angle: 2.0,
                ..DefenderConfig::default()
            },
            DefenderConfig {
                face_speed_level: 16,
                ..DefenderConfig::default()
            },
            DefenderConfig {
                guard_distance: f64::NAN,
                ..DefenderConfig::default()
            },
        ] {
            assert!(Defender::new(&cfg, GATE).is_err());
        }
    }
}
