//! Static geometry: tank walls, gate posts and pocket, with the queries contacts and rules need.

use serde::{Deserialize, Serialize};

use crate::config::WorldConfig;
use crate::math::Vec2;

/// A one-sided wall: the line through `point` with inward `normal`, limited to the stretch
/// `tangent`-coordinates `[t_min, t_max]` measured from `point`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// A point on the wall line (m).
    pub point: Vec2,
    /// Unit normal pointing into the water.
    pub normal: Vec2,
    /// Start of the wall along its tangent `perp(normal)` (m from `point`).
    pub t_min: f64,
    /// End of the wall along its tangent (m from `point`).
    pub t_max: f64,
}

impl Wall {
    /// Signed distance (m) of `p` from the wall line, positive on the water side, if `p` lies
    /// alongside the wall; `None` beside its ends.
    #[inline]
    pub fn signed_distance(&self, p: Vec2) -> Option<f64> {
        let d = p - self.point;
        let t = d.perp_dot(self.normal);
        if t < self.t_min || t > self.t_max {
            return None;
        }
        Some(self.line_distance(p))
    }

    /// Signed distance (m) of `p` from the wall's whole line, whether or not `p` lies alongside
    /// the wall (equal to [`Wall::signed_distance`] where that is `Some`).
    #[inline]
    pub fn line_distance(&self, p: Vec2) -> f64 {
        (p - self.point).dot(self.normal)
    }
}

/// The tank, gate and pocket, built once from a [`WorldConfig`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Arena {
    /// Half the tank extents (m).
    pub half: Vec2,
    /// Half the gate width (m).
    pub gate_half_width: f64,
    /// Pocket depth (m).
    pub gate_depth: f64,
    /// Post radius (m).
    pub post_radius: f64,
    /// Post centres (m).
    pub posts: [Vec2; 2],
    /// Walls the disk collides with: tank walls (right wall split by the opening) and pocket walls.
    pub disk_walls: Vec<Wall>,
    /// Walls the fish collide with: as the disk's, or the closed right wall when fish may not enter.
    pub fish_walls: Vec<Wall>,
    /// Whether fish may swim into the pocket.
    pub fish_may_enter: bool,
}

impl Arena {
    /// Builds the geometry of `config` (assumed valid).
    pub fn new(config: &WorldConfig) -> Self {
        let half = Vec2::new(config.tank.length, config.tank.width) * 0.5;
        let g = config.gate.width * 0.5;
        let depth = config.gate.depth;
        let rp = config.gate.post_radius;
        // Along each wall, t runs along perp(normal) = (-n.y, n.x)... measured with perp_dot below.
        let wall = |point: Vec2, normal: Vec2, a: f64, b: f64| Wall {
            point,
            normal,
            t_min: a.min(b),
            t_max: a.max(b),
        };
        // For normal n, signed_distance uses t = d.perp_dot(n) = d.x n.y - d.y n.x.
        let left = wall(
            Vec2::new(-half.x, 0.0),
            Vec2::X,
            f64::NEG_INFINITY,
            f64::INFINITY,
        );
        let top = wall(
            Vec2::new(0.0, half.y),
            Vec2::NEG_Y,
            f64::NEG_INFINITY,
            f64::INFINITY,
        );
        let bottom = wall(
            Vec2::new(0.0, -half.y),
            Vec2::Y,
            f64::NEG_INFINITY,
            f64::INFINITY,
        );
        // Right wall, normal -x: t = d.x * 0 - d.y * (-1) = d.y.
        let right_full = wall(
            Vec2::new(half.x, 0.0),
            Vec2::NEG_X,
            f64::NEG_INFINITY,
            f64::INFINITY,
        );
        let right_upper = wall(Vec2::new(half.x, 0.0), Vec2::NEG_X, g + rp, f64::INFINITY);
        let right_lower = wall(
            Vec2::new(half.x, 0.0),
            Vec2::NEG_X,
            f64::NEG_INFINITY,
            -(g + rp),
        );
        // Pocket back wall, normal -x, t = y.
        let back = wall(Vec2::new(half.x + depth, 0.0), Vec2::NEG_X, -g, g);
        // Pocket side walls along x: top normal -y gives t = d.x*(-1) - 0 = -d.x.
        let side_top = wall(Vec2::new(half.x, g), Vec2::NEG_Y, -(depth + 1.0), 0.0);
        // Bottom normal +y gives t = d.x.
        let side_bottom = wall(Vec2::new(half.x, -g), Vec2::Y, 0.0, depth + 1.0);
        let disk_walls = vec![
            left,
            top,
            bottom,
            right_upper,
            right_lower,
            back,
            side_top,
            side_bottom,
        ];
        let fish_walls = if config.gate.fish_may_enter {
            disk_walls.clone()
        } else {
            vec![left, top, bottom, right_full]
        };
        Self {
            half,
            gate_half_width: g,
            gate_depth: depth,
            post_radius: rp,
            posts: [Vec2::new(half.x, g + rp), Vec2::new(half.x, -(g + rp))],
            disk_walls,
            fish_walls,
            fish_may_enter: config.gate.fish_may_enter,
        }
    }

    /// Centre of the gate mouth on the wall line (m).
    pub fn gate_mouth_center(&self) -> Vec2 {
        Vec2::new(self.half.x, 0.0)
    }

    /// `true` if a circle of `radius` at `c` lies entirely inside the pocket (behind the wall line),
    /// allowing `tolerance` (m) against the pocket's own walls: the goal rule.
    pub fn circle_in_pocket(&self, c: Vec2, radius: f64, tolerance: f64) -> bool {
        c.x - radius >= self.half.x
            && c.x + radius <= self.half.x + self.gate_depth + tolerance
            && c.y.abs() + radius <= self.gate_half_width + tolerance
    }

    /// `true` if the point `p` is inside the tank rectangle or the pocket, with `tolerance` (m).
    pub fn contains_point(&self, p: Vec2, tolerance: f64) -> bool {
        let in_tank = p.x.abs() <= self.half.x + tolerance && p.y.abs() <= self.half.y + tolerance;
        let in_pocket = p.x >= self.half.x - tolerance
            && p.x <= self.half.x + self.gate_depth + tolerance
            && p.y.abs() <= self.gate_half_width + tolerance;
        in_tank || in_pocket
    }

    /// `true` if the circle (`c`, `radius`) lies in the tank interior with margin `margin` (m), away
    /// from every wall and post: the broad-phase test that skips all wall contacts.
    #[inline]
    pub fn circle_clear_of_walls(&self, c: Vec2, radius: f64) -> bool {
        c.x - radius > -self.half.x
            && c.x + radius < self.half.x - self.post_radius
            && c.y.abs() + radius < self.half.y
    }

    /// `true` if the box with corners `lo`, `hi` (m) lies in the tank interior with margin `margin`
    /// (m), away from every wall and post: [`Arena::circle_clear_of_walls`] for a box.
    #[inline]
    pub(crate) fn box_clear_of_walls(&self, lo: Vec2, hi: Vec2, margin: f64) -> bool {
        lo.x - margin > -self.half.x
            && hi.x + margin < self.half.x - self.post_radius
            && lo.y - margin > -self.half.y
            && hi.y + margin < self.half.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_measure_inward_distances() {
        let arena = Arena::new(&WorldConfig::default());
        let p = Vec2::new(1.4, 0.5);
        // Right upper wall: 0.1 m inside.
        let d = arena.disk_walls[3].signed_distance(p).unwrap();
        assert!((d - 0.1).abs() < 1e-12);
        // Beside the opening the right wall does not exist for the disk.
        assert!(
            arena.disk_walls[3]
                .signed_distance(Vec2::new(1.4, 0.0))
                .is_none()
        );
        assert!(
            arena.disk_walls[4]
                .signed_distance(Vec2::new(1.4, 0.0))
                .is_none()
        );
        // The pocket side walls exist only behind the wall line.
        assert!(
            arena.disk_walls[6]
                .signed_distance(Vec2::new(1.55, 0.1))
                .is_some()
        );
        assert!(
            arena.disk_walls[6]
                .signed_distance(Vec2::new(1.45, 0.1))
                .is_none()
        );
        assert!(
            (arena.disk_walls[6]
                .signed_distance(Vec2::new(1.55, 0.1))
                .unwrap()
                - 0.1)
                .abs()
                < 1e-12
        );
        assert!(
            (arena.disk_walls[7]
                .signed_distance(Vec2::new(1.55, 0.1))
                .unwrap()
                - 0.3)
                .abs()
                < 1e-12
        );
        assert!(
            (arena.disk_walls[5]
                .signed_distance(Vec2::new(1.55, 0.1))
                .unwrap()
                - 0.1)
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn pocket_rule_needs_the_whole_disk() {
        let arena = Arena::new(&WorldConfig::default());
        let r = 0.058;
        assert!(arena.circle_in_pocket(Vec2::new(1.5 + r + 0.01, 0.0), r, 0.0));
        assert!(!arena.circle_in_pocket(Vec2::new(1.5 + r - 0.001, 0.0), r, 0.0));
        assert!(!arena.circle_in_pocket(Vec2::new(1.58, 0.2 - r + 0.001), r, 0.0));
    }
}
