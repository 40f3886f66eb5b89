//! Working regions around the disk (paper section V, Fig. 10).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::{StrategyError, check_each};
use crate::frame::{DiskFrame, Vec2};

/// Where a point lies relative to the disk and the line from the disk to the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Region {
    /// Inside the circle, behind the disk: a nose push here drives the disk toward the target.
    Pushing,
    /// Inside the circle, to the left of the disk (local y > 0): semi-effective, a tail pat helps.
    LeftAssistant,
    /// Inside the circle, to the right of the disk (local y < 0): the mirror of `LeftAssistant`.
    RightAssistant,
    /// Inside the circle, between the disk and the target: touching the disk here pushes it backward.
    Overshot,
    /// Outside the circle: swim to an effective region first.
    Buffer,
}

impl Region {
    /// The region seen in a mirror across the disk-to-target line (left and right swap).
    pub fn mirrored(self) -> Self {
        match self {
            Region::LeftAssistant => Region::RightAssistant,
            Region::RightAssistant => Region::LeftAssistant,
            other => other,
        }
    }
}

/// Sizes of the working regions.
///
/// The circle is split into four sectors by angle about the disk, measured from the local +x axis
/// (toward the target): the Overshot sector around 0, the Pushing sector around pi, and the two
/// assistant sectors in between.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionConfig {
    /// Radius r of the working circle around the disk centre, m. Default 0.5 m: a fish length
    /// (0.4 m) plus the disk radius, so a fish whose centre is inside can reach the disk with its
    /// nose or tail within about one body length.
    pub radius: f64,
    /// Half-angle of the Pushing sector about the local -x axis, rad. Default pi/4: a fish within
    /// 45 degrees of the line behind the disk can line up on it with less than a turning radius
    /// of lateral correction.
    pub pushing_half_angle: f64,
    /// Half-angle of the Overshot sector about the local +x axis, rad. Default pi/3: anywhere
    /// ahead of the disk by more than 30 degrees of lateral offset a nose touch pushes it back.
    pub overshot_half_angle: f64,
}

impl Default for RegionConfig {
    fn default() -> Self {
        Self {
            radius: 0.5,
            pushing_half_angle: PI / 4.0,
            overshot_half_angle: PI / 3.0,
        }
    }
}

impl RegionConfig {
    /// Checks the radius is finite and positive, both half-angles are in `(0, pi)` and leave room
    /// for the assistant sectors (their sum is below pi).
    pub fn validate(&self) -> Result<(), StrategyError> {
        check_each(
            &[("region radius", self.radius)],
            |v| v > 0.0,
            "finite and > 0 m",
        )?;
        let half_angles = [
            ("pushing_half_angle", self.pushing_half_angle),
            ("overshot_half_angle", self.overshot_half_angle),
        ];
        check_each(&half_angles, |a| a > 0.0 && a < PI, "in (0, pi) rad")?;
        if self.pushing_half_angle + self.overshot_half_angle >= PI {
            return Err(StrategyError::parameter(
                "pushing_half_angle + overshot_half_angle",
                self.pushing_half_angle + self.overshot_half_angle,
                "< pi so the assistant sectors exist",
            ));
        }
        Ok(())
    }

    /// The region of a point given in disk-frame coordinates (m).
    ///
    /// Total: every finite point gets exactly one region. The circle's rim belongs to the inside;
    /// a sector boundary belongs to the Pushing or Overshot sector it closes. The disk centre itself
    /// counts as Overshot (a fish there has nowhere to push from). Non-finite points are Buffer.
    pub fn classify_local(&self, local: Vec2) -> Region {
        let distance = local.length();
        if distance.is_nan() || distance > self.radius {
            return Region::Buffer;
        }
        // |angle| from +x via |y| so that y = +0.0 and y = -0.0 classify identically (mirror symmetry).
        let abs_angle = local.y.abs().atan2(local.x);
        if abs_angle <= self.overshot_half_angle {
            Region::Overshot
        } else if abs_angle >= PI - self.pushing_half_angle {
            Region::Pushing
        } else if local.y > 0.0 {
            Region::LeftAssistant
        } else {
            Region::RightAssistant
        }
    }

    /// The region of a world point relative to `frame`.
    pub fn classify(&self, frame: &DiskFrame, world: Vec2) -> Region {
        self.classify_local(frame.to_local(world))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_points_fall_where_expected() {
        let c = RegionConfig::default();
        assert_eq!(c.classify_local(Vec2::new(-0.3, 0.0)), Region::Pushing);
        assert_eq!(c.classify_local(Vec2::new(0.3, 0.0)), Region::Overshot);
        assert_eq!(c.classify_local(Vec2::new(0.0, 0.3)), Region::LeftAssistant);
        assert_eq!(
            c.classify_local(Vec2::new(0.0, -0.3)),
            Region::RightAssistant
        );
        assert_eq!(c.classify_local(Vec2::new(0.0, 0.51)), Region::Buffer);
        assert_eq!(c.classify_local(Vec2::new(0.5, 0.0)), Region::Overshot);
        assert_eq!(c.classify_local(Vec2::ZERO), Region::Overshot);
        assert_eq!(c.classify_local(Vec2::new(f64::NAN, 0.0)), Region::Buffer);
    }

    #[test]
    fn invalid_configs_are_rejected() {
        let ok = RegionConfig::default();
        assert!(ok.validate().is_ok());
        assert!(RegionConfig { radius: 0.0, ..ok }.validate().is_err());
        assert!(
            RegionConfig {
                radius: f64::NAN,
                ..ok
            }
            .validate()
            .is_err()
        );
        assert!(
            RegionConfig {
                pushing_half_angle: 0.0,
                ..ok
            }
            .validate()
            .is_err()
        );
        assert!(
            RegionConfig {
                pushing_half_angle: 2.0,
                overshot_half_angle: 1.2,
                ..ok
            }
            .validate()
            .is_err()
        );
    }
}
