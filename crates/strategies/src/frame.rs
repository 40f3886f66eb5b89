//! The disk frame of paper section V: origin at the disk, x axis toward the player's target.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use crate::error::StrategyError;

/// 2-D vector in metres (the same type as `polo_sim::math::Vec2`).
pub type Vec2 = glam::DVec2;

/// Wraps an angle in radians to `(-pi, pi]`.
///
/// Non-finite input is returned unchanged (NaN stays NaN), so callers that validate their inputs
/// see the problem instead of a silently plausible angle.
pub fn wrap_angle(angle: f64) -> f64 {
    if !angle.is_finite() {
        return angle;
    }
    // `%` (an fmod call) returns an angle already within one turn unchanged, bit for bit.
    let mut a = if angle.abs() < TAU {
        angle
    } else {
        angle % TAU
    };
    if a <= -PI {
        a += TAU;
    } else if a > PI {
        a -= TAU;
    }
    a
}

/// A frame attached to the disk: origin at the disk centre, +x from the disk toward the target
/// (the gate for the offence), +y to the left of that direction.
///
/// Working regions and the pushing geometry of actions 1-3 are expressed in this frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiskFrame {
    /// Disk centre in the world frame, m.
    pub origin: Vec2,
    /// Unit vector from the disk toward the target, world frame.
    pub axis: Vec2,
}

impl DiskFrame {
    /// Builds the frame of a disk at `disk` whose player aims at `target` (both world frame, m).
    ///
    /// Errors when either point is not finite or when the disk sits on the target (the direction
    /// to push is then undefined).
    pub fn new(disk: Vec2, target: Vec2) -> Result<Self, StrategyError> {
        if !disk.is_finite() || !target.is_finite() {
            return Err(StrategyError::non_finite(
                "disk frame point",
                (disk, target),
            ));
        }
        let axis = (target - disk)
            .try_normalize()
            .ok_or(StrategyError::CoincidentPoints { disk, target })?;
        Ok(Self { origin: disk, axis })
    }

    /// Direction of the x axis in the world frame, rad (the paper's beta).
    pub fn beta(&self) -> f64 {
        self.axis.y.atan2(self.axis.x)
    }

    /// Unit vector of the local +y axis in the world frame.
    pub fn normal(&self) -> Vec2 {
        self.axis.perp()
    }

    /// World point to disk-frame coordinates, m.
    pub fn to_local(&self, world: Vec2) -> Vec2 {
        let d = world - self.origin;
        Vec2::new(d.dot(self.axis), d.dot(self.normal()))
    }

    /// Disk-frame coordinates to world point, m.
    pub fn to_world(&self, local: Vec2) -> Vec2 {
        self.origin + self.axis * local.x + self.normal() * local.y
    }

    /// World heading to disk-frame heading, rad in `(-pi, pi]`.
    pub fn heading_to_local(&self, world_heading: f64) -> f64 {
        wrap_angle(world_heading - self.beta())
    }

    /// Disk-frame heading to world heading, rad in `(-pi, pi]`.
    pub fn heading_to_world(&self, local_heading: f64) -> f64 {
        wrap_angle(local_heading + self.beta())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5 - TAU) + 0.5).abs() < 1e-12);
        assert!(wrap_angle(f64::NAN).is_nan());
    }

    #[test]
    fn frame_round_trips_and_points_at_target() {
        let f = DiskFrame::new(Vec2::new(1.0, 1.0), Vec2::new(1.0, 3.0)).unwrap();
        assert!((f.beta() - PI / 2.0).abs() < 1e-12);
        let target_local = f.to_local(Vec2::new(1.0, 3.0));
        assert!((target_local - Vec2::new(2.0, 0.0)).length() < 1e-12);
        // A point to the left of "disk -> target" (here -x in the world) has local y > 0.
        assert!(f.to_local(Vec2::new(0.0, 1.0)).y > 0.0);
        let p = Vec2::new(-0.3, 2.2);
        assert!((f.to_world(f.to_local(p)) - p).length() < 1e-12);
        assert!((f.heading_to_world(f.heading_to_local(0.4)) - 0.4).abs() < 1e-12);
    }

    #[test]
    fn degenerate_frames_are_rejected() {
        assert!(DiskFrame::new(Vec2::ONE, Vec2::ONE).is_err());
        assert!(DiskFrame::new(Vec2::new(f64::NAN, 0.0), Vec2::ONE).is_err());
    }
}
