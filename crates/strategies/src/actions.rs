//! The primitive actions of paper section V, each turning a situation into a gait command.
//!
//! - Action 0, [`swim_to`]: point-to-point swimming with the heading controller [`steer`].
//! - Action 1, [`push_along`]: approach the pushing point G behind the disk through the temporary
//!   goals of eq. (8) ([`temporary_goal`]), then drive the disk along the line l1 toward the target.
//! - Action 2, [`shake_head`]: near G with a large heading error (eq. 9, [`should_shake_head`]),
//!   a sharp turn toward the disk so the head throws it forward.
//! - Action 3, [`tail_pat`]: beside the disk (assistant regions), a sharp turn away from the disk
//!   so the tail sweeps into it ([`tail_pat_helps`] says when that sends the disk toward the target).

use std::f64::consts::PI;

use polo_sim::{FishCommand, Pose};
use serde::{Deserialize, Serialize};

use crate::error::{StrategyError, check_each};
use crate::frame::{DiskFrame, Vec2, wrap_angle};

/// Gains, speeds and geometry of the primitive actions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActionConfig {
    /// Proportional gain of the heading controller, turn levels per rad of heading error. Default
    /// 20.0: the sharpest turn (7 levels) is commanded from 0.35 rad (20 degrees) of error. The
    /// fish's yaw rate lags its command by about a second, so a softer gain (9, full turn at 45
    /// degrees) left it circling wide of its goals; measured over 100 lone-attacker trials, gains 5,
    /// 9, 14, 20 and 30 scored 23, 60, 82, 88 and 88-96 %.
    pub heading_gain: f64,
    /// Speed level for travelling, 0..=15. Default 15 (full speed).
    pub cruise_speed_level: u8,
    /// Lowest speed level used while slowing toward a point, 0..=15. Default 6 (about 0.13 m/s):
    /// slow enough to stop in a fraction of a body length, fast enough still to turn.
    pub min_speed_level: u8,
    /// Distance to a target point below which point-to-point swimming slows down, m. Default 0.3 m.
    pub slow_radius: f64,
    /// Heading error above which the fish slows to `turn_speed_level` to turn on a tighter circle,
    /// rad. Default pi/2.
    pub slow_turn_angle: f64,
    /// Speed level used while turning through a large heading error, 0..=15. Default 9 (about
    /// 1.2 Hz): slow enough to turn tightly, fast enough that the turn itself does not take long.
    pub turn_speed_level: u8,
    /// Radius of the fish's tightest turn, m. Default 0.2 m (Table I). A temporary goal inside one
    /// of the fish's turning circles cannot be reached (the fish would orbit it); action 1 then
    /// backs out to a point `2 * turn_radius` behind G on l1 instead.
    pub turn_radius: f64,
    /// Distance rho from the disk centre back to the pushing point G along l1, m. Default 0.35 m:
    /// the fish's reference point sits that far behind the disk when its nose is a few centimetres
    /// from the disk (half a body length 0.2 m + disk radius 0.058 m + about 0.09 m run-up).
    pub push_distance: f64,
    /// Radius r of the circle C tangent to l1 at G (eq. 8), m. Default 0.25 m: just above the
    /// fish's minimum turning radius (0.20 m) so the arc into G can be flown.
    pub approach_radius: f64,
    /// delta of eq. (9): radius of the neighbourhood of G in which the head shake may fire, m.
    /// Default 0.05 m (the paper's value).
    pub delta: f64,
    /// zeta of eq. (9): heading error to the push direction from which the head shake fires, rad.
    /// Default pi/15 (the paper's value).
    pub zeta: f64,
    /// Lateral distance from l1 within which a fish behind the disk counts as lined up and starts
    /// to drive, m. Default 0.2 m: the line follower closes such an offset before or while it meets
    /// the disk, and every re-push re-aims l1 from the disk's new position; a tighter capture (0.1 m)
    /// sent the fish round the approach loop again and again (60 % instead of 95 % lone wins).
    pub line_tolerance: f64,
    /// Largest error between the fish's heading and the line follower's heading at which a fish
    /// starts to drive, rad. Default 0.8 rad (about 46 degrees): the strong heading controller
    /// turns that much within a few tenths of a second. (This is not eq. (9)'s zeta, which only
    /// triggers the head shake near G.)
    pub drive_heading_tolerance: f64,
    /// How far behind the disk centre (disk-frame x <= -this) a fish must be to start driving, m.
    /// Default 0.15 m: the nose (0.11 m ahead of the pose centre) is then still behind the disk.
    pub drive_min_behind: f64,
    /// Look-ahead distance of the line-following push, m. Default 0.3 m.
    pub push_lookahead: f64,
    /// Speed level of the push, 0..=15. Default 15.
    pub push_speed_level: u8,
    /// Speed level of the head shake (action 2), 0..=15. Default 8: a sharp turn at moderate speed
    /// swings the head quickly without overrunning G.
    pub shake_speed_level: u8,
    /// Speed level of the tail pat (action 3), 0..=15. Default 10.
    pub pat_speed_level: u8,
    /// Largest distance from the fish's reference point to the disk centre at which a tail pat can
    /// reach the disk, m. Default 0.3 m (tail length 0.178 m + disk radius + a margin).
    pub pat_reach: f64,
    /// A tail pat is used only if the direction it knocks the disk is within this angle of the
    /// disk-to-target direction, rad. Default pi/3.
    pub pat_max_angle: f64,
}

impl Default for ActionConfig {
    fn default() -> Self {
        Self {
            heading_gain: 20.0,
            cruise_speed_level: FishCommand::MAX_SPEED,
            min_speed_level: 6,
            slow_radius: 0.3,
            slow_turn_angle: PI / 2.0,
            turn_speed_level: 9,
            turn_radius: 0.2,
            push_distance: 0.35,
            approach_radius: 0.25,
            delta: 0.05,
            zeta: PI / 15.0,
            line_tolerance: 0.2,
            drive_heading_tolerance: 0.8,
            drive_min_behind: 0.15,
            push_lookahead: 0.3,
            push_speed_level: FishCommand::MAX_SPEED,
            shake_speed_level: 8,
            pat_speed_level: 10,
            pat_reach: 0.3,
            pat_max_angle: PI / 3.0,
        }
    }
}

impl ActionConfig {
    /// Checks every length and gain is finite and positive, angles are in range and speed levels
    /// are at most 15.
    pub fn validate(&self) -> Result<(), StrategyError> {
        let positive = [
            ("heading_gain", self.heading_gain),
            ("slow_radius", self.slow_radius),
            ("push_distance", self.push_distance),
            ("approach_radius", self.approach_radius),
            ("delta", self.delta),
            ("line_tolerance", self.line_tolerance),
            ("drive_min_behind", self.drive_min_behind),
            ("turn_radius", self.turn_radius),
            ("push_lookahead", self.push_lookahead),
            ("pat_reach", self.pat_reach),
        ];
        check_each(&positive, |v| v > 0.0, "finite and > 0")?;
        let angles = [
            ("slow_turn_angle", self.slow_turn_angle),
            ("zeta", self.zeta),
            ("drive_heading_tolerance", self.drive_heading_tolerance),
            ("pat_max_angle", self.pat_max_angle),
        ];
        check_each(&angles, |v| v > 0.0 && v <= PI, "in (0, pi] rad")?;
        let levels = [
            ("cruise_speed_level", self.cruise_speed_level),
            ("min_speed_level", self.min_speed_level),
            ("turn_speed_level", self.turn_speed_level),
            ("push_speed_level", self.push_speed_level),
            ("shake_speed_level", self.shake_speed_level),
            ("pat_speed_level", self.pat_speed_level),
        ];
        for (name, v) in levels {
            if v > FishCommand::MAX_SPEED {
                return Err(StrategyError::LevelTooHigh {
                    name,
                    value: v,
                    max: FishCommand::MAX_SPEED,
                });
            }
        }
        if self.min_speed_level > self.cruise_speed_level {
            return Err(StrategyError::Misordered {
                lower: "min_speed_level",
                lower_value: f64::from(self.min_speed_level),
                upper: "cruise_speed_level",
                upper_value: f64::from(self.cruise_speed_level),
            });
        }
        Ok(())
    }
}

fn pose_is_finite(pose: &Pose) -> bool {
    pose.position.is_finite() && pose.heading.is_finite()
}

/// Heading controller: the gait command that turns the fish toward `desired_heading` (rad, world
/// frame) at `speed_level` (clamped to 0..=15).
///
/// The turn level is proportional to the wrapped heading error (positive error turns left, toward
/// lower levels), saturating at the sharpest turns. Non-finite input gives [`FishCommand::STOP`].
pub fn steer(
    pose: &Pose,
    desired_heading: f64,
    speed_level: u8,
    cfg: &ActionConfig,
) -> FishCommand {
    if !pose_is_finite(pose) || !desired_heading.is_finite() {
        return FishCommand::STOP;
    }
    let error = wrap_angle(desired_heading - pose.heading);
    let offset = (cfg.heading_gain * error).round().clamp(
        -f64::from(FishCommand::STRAIGHT_TURN),
        f64::from(FishCommand::STRAIGHT_TURN),
    );
    // `offset` is an integer in [-7, 7], so the level is an integer in [0, 14].
    let turn_level = (f64::from(FishCommand::STRAIGHT_TURN) - offset) as u8;
    FishCommand {
        speed_level: speed_level.min(FishCommand::MAX_SPEED),
        turn_level,
    }
}

/// Action 0: point-to-point swimming toward `target` (world frame, m).
///
/// Full cruise speed far away, slowing linearly inside `slow_radius` down to `min_speed_level`,
/// and slowing to `turn_speed_level` while the heading error exceeds `slow_turn_angle` (a slower
/// fish turns on a tighter circle). Non-finite input gives [`FishCommand::STOP`].
pub fn swim_to(pose: &Pose, target: Vec2, cfg: &ActionConfig) -> FishCommand {
    if !pose_is_finite(pose) || !target.is_finite() {
        return FishCommand::STOP;
    }
    let to_target = target - pose.position;
    let distance = to_target.length();
    if distance < 1e-9 {
        return steer(pose, pose.heading, cfg.min_speed_level, cfg);
    }
    let desired = to_target.y.atan2(to_target.x);
    let signed_error = wrap_angle(desired - pose.heading);
    let error = signed_error.abs();
    let desired = if error > 5.0 * PI / 6.0 {
        // Target nearly behind: which way to turn is decided by the noise on the heading, and a fish
        // that flips between sharp left and sharp right never turns. Turn toward the tank centre
        // (the world origin) instead, which also keeps the nose off the walls.
        let left = Vec2::from_angle(pose.heading).perp();
        let side = if (-pose.position).dot(left) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        pose.heading + side * error
    } else {
        desired
    };
    let mut level = if distance >= cfg.slow_radius {
        f64::from(cfg.cruise_speed_level)
    } else {
        let span = f64::from(cfg.cruise_speed_level - cfg.min_speed_level);
        f64::from(cfg.min_speed_level) + span * distance / cfg.slow_radius
    };
    if error > cfg.slow_turn_angle {
        level = level.min(f64::from(cfg.turn_speed_level));
    }
    steer(pose, desired, level.round() as u8, cfg)
}

/// Whether `target` lies inside one of the fish's tightest turning circles (left or right): it
/// cannot be reached by turning toward it, the fish would orbit it.
pub fn inside_turning_circles(pose: &Pose, target: Vec2, radius: f64) -> bool {
    let left = Vec2::from_angle(pose.heading).perp();
    [1.0, -1.0]
        .iter()
        .any(|side| target.distance(pose.position + left * (side * radius)) < radius)
}

/// Intersections of the circle (centre, radius) with the line through `point` along unit
/// `direction`, as parameters t of `point + t * direction`, smallest first.
///
/// A tangent line (discriminant within rounding of zero) gives one intersection twice.
pub fn circle_line_intersections(
    centre: Vec2,
    radius: f64,
    point: Vec2,
    direction: Vec2,
) -> Option<(f64, f64)> {
    let offset = point - centre;
    let b = direction.dot(offset);
    let c = offset.length_squared() - radius * radius;
    let discriminant = b * b - c;
    // Relative tolerance: a tangent line computed in floating point misses or cuts the circle by
    // a few ulps of r^2.
    let tolerance = 1e-12 * radius * radius;
    if discriminant < -tolerance {
        return None;
    }
    let root = discriminant.max(0.0).sqrt();
    Some((-b - root, -b + root))
}

/// The temporary goal of action 1 (paper Fig. 11, eq. 8), all in disk-frame coordinates (m).
///
/// G = (-`push_distance`, 0) lies on l1 behind the disk. C is the circle of radius
/// `approach_radius` tangent to l1 at G, on the fish's side of l1 (centre (x_G, +r) when the fish
/// is at y >= 0, (x_G, -r) otherwise). l4 is the perpendicular bisector of the fish-G segment.
/// The goal is the intersection of C and l4 with the smaller x (the one touching point if l4 is
/// tangent to C), or G itself when they do not meet or the fish stands on G.
///
/// The construction is only meaningful while G lies between the fish and the disk (fish behind
/// the disk, x < 0, the paper's condition `(x_D - x_F)(x_C - x_D) > 0`); in front of the disk the
/// goal is G.
pub fn temporary_goal(fish_local: Vec2, push_distance: f64, approach_radius: f64) -> Vec2 {
    let g = Vec2::new(-push_distance, 0.0);
    if fish_local.x.is_nan() || fish_local.x >= 0.0 {
        return g;
    }
    let chord = fish_local - g;
    let Some(along_chord) = chord.try_normalize() else {
        return g;
    };
    let side = if fish_local.y >= 0.0 { 1.0 } else { -1.0 };
    let centre = Vec2::new(g.x, side * approach_radius);
    let midpoint = (fish_local + g) * 0.5;
    let bisector = along_chord.perp();
    match circle_line_intersections(centre, approach_radius, midpoint, bisector) {
        Some((t0, t1)) => {
            let p0 = midpoint + bisector * t0;
            let p1 = midpoint + bisector * t1;
            if p1.x < p0.x { p1 } else { p0 }
        }
        None => g,
    }
}

/// What action 1 decided this step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum PushPhase {
    /// Swimming toward this temporary goal (world frame, m) to reach G lined up.
    Approach(Vec2),
    /// Lined up behind the disk: driving along l1 through the disk.
    Drive,
}

/// Action 1: push the disk at `disk` along the exact direction to `target` (world frame, m).
///
/// The push is a line follower on l1: the fish steers to the point `push_lookahead` ahead of its
/// projection on l1 (but not beyond the disk centre), at `push_speed_level`, so lateral drift is
/// corrected while the nose drives the disk. A fish starts driving when it is lined up: at least `drive_min_behind` behind the disk,
/// within `line_tolerance` of l1 and within `drive_heading_tolerance` of the follower's heading.
/// Otherwise it swims to the temporary goal of [`temporary_goal`] (eq. 8), which brings it round
/// to G; a goal inside the fish's turning circles, which it would orbit, is replaced by a point
/// `2 * turn_radius` behind G on l1, from which the fish comes back along l1. `engaged` (already driving) widens both tolerances by `slack` (>= 1) and only asks the fish
/// to stay behind the disk centre, so vision noise does not throw a pushing fish back to the
/// approach. Errors on non-finite input or a disk on its target.
pub fn push_along(
    pose: &Pose,
    disk: Vec2,
    target: Vec2,
    cfg: &ActionConfig,
    engaged: bool,
    slack: f64,
) -> Result<(FishCommand, PushPhase), StrategyError> {
    if !pose_is_finite(pose) {
        return Err(StrategyError::non_finite("fish pose", pose));
    }
    let frame = DiskFrame::new(disk, target)?;
    let local = frame.to_local(pose.position);
    // Aim at l1 `push_lookahead` ahead of the fish, but never beyond the disk centre: close to the
    // disk the fish drives through its centre and keeps contact instead of passing beside it.
    let aim_ahead = cfg.push_lookahead.min(-local.x).max(1e-3);
    let follow_heading = (-local.y).atan2(aim_ahead);
    let heading_error = wrap_angle(frame.heading_to_local(pose.heading) - follow_heading);
    let (widen, behind) = if engaged {
        (slack.max(1.0), 0.0)
    } else {
        (1.0, cfg.drive_min_behind)
    };
    let lined_up = local.x <= -behind
        && local.y.abs() <= cfg.line_tolerance * widen
        && heading_error.abs() <= cfg.drive_heading_tolerance * widen;
    if lined_up {
        let desired = frame.heading_to_world(follow_heading);
        return Ok((
            steer(pose, desired, cfg.push_speed_level, cfg),
            PushPhase::Drive,
        ));
    }
    let mut goal = frame.to_world(temporary_goal(
        local,
        cfg.push_distance,
        cfg.approach_radius,
    ));
    if inside_turning_circles(pose, goal, cfg.turn_radius) {
        goal = frame.to_world(Vec2::new(-cfg.push_distance - 2.0 * cfg.turn_radius, 0.0));
    }
    Ok((swim_to(pose, goal, cfg), PushPhase::Approach(goal)))
}

/// The pushing point G of a disk at `disk` aimed at `target` (world frame, m).
pub fn pushing_point(disk: Vec2, target: Vec2, cfg: &ActionConfig) -> Result<Vec2, StrategyError> {
    let frame = DiskFrame::new(disk, target)?;
    Ok(frame.to_world(Vec2::new(-cfg.push_distance, 0.0)))
}

/// Eq. (9): the fish is within `delta` of G and its heading is at least `zeta` off the push
/// direction `beta` (rad).
pub fn should_shake_head(pose: &Pose, g: Vec2, beta: f64, cfg: &ActionConfig) -> bool {
    pose_is_finite(pose)
        && pose.position.distance(g) <= cfg.delta
        && wrap_angle(pose.heading - beta).abs() >= cfg.zeta
}

/// Action 2: shake head, a sharp turn toward the disk at `shake_speed_level`.
pub fn shake_head(pose: &Pose, disk: Vec2, cfg: &ActionConfig) -> FishCommand {
    if !pose_is_finite(pose) || !disk.is_finite() {
        return FishCommand::STOP;
    }
    let to_disk = disk - pose.position;
    let error = wrap_angle(to_disk.y.atan2(to_disk.x) - pose.heading);
    FishCommand {
        speed_level: cfg.shake_speed_level.min(FishCommand::MAX_SPEED),
        turn_level: if error >= 0.0 {
            FishCommand::SHARPEST_LEFT
        } else {
            FishCommand::SHARPEST_RIGHT
        },
    }
}

/// Direction (world frame, unit) in which a tail pat knocks the disk: turning away from the disk
/// swings the tail toward it, i.e. along the fish's normal on the disk's side.
fn pat_direction(pose: &Pose, disk: Vec2) -> Vec2 {
    let heading = Vec2::from_angle(pose.heading);
    let left = heading.perp();
    if (disk - pose.position).dot(left) >= 0.0 {
        left
    } else {
        -left
    }
}

/// Whether a tail pat by this fish would send the disk toward `target`: the disk is within
/// `pat_reach`, beside or behind the fish's reference point (where the tail sweeps), and the knock
/// direction is within `pat_max_angle` of the disk-to-target direction.
pub fn tail_pat_helps(pose: &Pose, disk: Vec2, target: Vec2, cfg: &ActionConfig) -> bool {
    if !pose_is_finite(pose) || !disk.is_finite() || !target.is_finite() {
        return false;
    }
    let to_disk = disk - pose.position;
    let Some(to_target) = (target - disk).try_normalize() else {
        return false;
    };
    let heading = Vec2::from_angle(pose.heading);
    to_disk.length() <= cfg.pat_reach
        && to_disk.dot(heading) <= 0.0
        && pat_direction(pose, disk).dot(to_target) >= cfg.pat_max_angle.cos()
}

/// Action 3: tail pat, a sharp turn away from the disk at `pat_speed_level` so the tail sweeps
/// into it.
pub fn tail_pat(pose: &Pose, disk: Vec2, cfg: &ActionConfig) -> FishCommand {
    if !pose_is_finite(pose) || !disk.is_finite() {
        return FishCommand::STOP;
    }
    let knock = pat_direction(pose, disk);
    let left = Vec2::from_angle(pose.heading).perp();
    // Turning left swings the tail to the right, and vice versa.
    let turn_level = if knock.dot(left) > 0.0 {
        FishCommand::SHARPEST_RIGHT
    } else {
        FishCommand::SHARPEST_LEFT
    };
    FishCommand {
        speed_level: cfg.pat_speed_level.min(FishCommand::MAX_SPEED),
        turn_level,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(x: f64, y: f64, heading: f64) -> Pose {
        Pose {
            position: Vec2::new(x, y),
            heading,
        }
    }

    #[test]
    fn steer_turns_toward_the_desired_heading() {
        let cfg = ActionConfig::default();
        let p = pose(0.0, 0.0, 0.0);
        assert_eq!(
            steer(&p, 0.0, 10, &cfg).turn_level,
            FishCommand::STRAIGHT_TURN
        );
        assert_eq!(
            steer(&p, 1.0, 10, &cfg).turn_level,
            FishCommand::SHARPEST_LEFT
        );
        assert_eq!(
            steer(&p, -1.0, 10, &cfg).turn_level,
            FishCommand::SHARPEST_RIGHT
        );
        // Proportional below saturation: 0.1 rad at 20 levels/rad is 2 levels left.
        assert_eq!(steer(&p, 0.1, 10, &cfg).turn_level, 5);
        assert_eq!(steer(&p, -0.1, 10, &cfg).turn_level, 9);
        // Error wraps: from heading 3.0 to -3.0 is a small left turn, not a big right one.
        assert!(
            steer(&pose(0.0, 0.0, 3.0), -3.0, 10, &cfg).turn_level < FishCommand::STRAIGHT_TURN
        );
        assert_eq!(steer(&p, 0.0, 99, &cfg).speed_level, FishCommand::MAX_SPEED);
        assert_eq!(steer(&p, f64::NAN, 10, &cfg), FishCommand::STOP);
    }

    #[test]
    fn swim_to_slows_near_the_target_and_in_sharp_turns() {
        let cfg = ActionConfig::default();
        let p = pose(0.0, 0.0, 0.0);
        assert_eq!(swim_to(&p, Vec2::new(2.0, 0.0), &cfg).speed_level, 15);
        assert!(swim_to(&p, Vec2::new(0.1, 0.0), &cfg).speed_level < 15);
        let behind = swim_to(&p, Vec2::new(-2.0, 0.0), &cfg);
        assert_eq!(behind.speed_level, cfg.turn_speed_level);
    }

    #[test]
    fn shake_and_pat_turn_the_right_way() {
        let cfg = ActionConfig::default();
        // Disk ahead-left: shaking turns left.
        let p = pose(0.0, 0.0, 0.0);
        assert_eq!(
            shake_head(&p, Vec2::new(0.3, 0.1), &cfg).turn_level,
            FishCommand::SHARPEST_LEFT
        );
        // Disk on the right, behind the centre: pat turns left so the tail swings right.
        let cmd = tail_pat(&p, Vec2::new(-0.1, -0.1), &cfg);
        assert_eq!(cmd.turn_level, FishCommand::SHARPEST_LEFT);
        // The knock (to the fish's right, -y) helps only a target toward -y.
        assert!(tail_pat_helps(
            &p,
            Vec2::new(-0.1, -0.1),
            Vec2::new(-0.1, -1.0),
            &cfg
        ));
        assert!(!tail_pat_helps(
            &p,
            Vec2::new(-0.1, -0.1),
            Vec2::new(-0.1, 1.0),
            &cfg
        ));
    }

    #[test]
    fn eq9_needs_both_closeness_and_heading_error() {
        let cfg = ActionConfig::default();
        let g = Vec2::ZERO;
        assert!(should_shake_head(&pose(0.03, 0.0, 0.3), g, 0.0, &cfg));
        assert!(!should_shake_head(&pose(0.03, 0.0, 0.1), g, 0.0, &cfg));
        assert!(!should_shake_head(&pose(0.2, 0.0, 0.3), g, 0.0, &cfg));
    }
}
