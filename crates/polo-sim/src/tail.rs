//! Fast tail kinematics: the gait table's servo angles at any phase, turned into joint points
//! without library trigonometry on the hot path.
//!
//! The table interpolates the servo angles linearly between its rows, so the absolute angle of
//! link `j` at fraction `s` between rows `i` and `i + 1` is `Psi_j(i) + s dPsi_j(i) + W_j theta`,
//! where `Psi_j` sums the straight gait's servo angles, `W_j` sums the deflection weights and
//! `theta` is the tail deflection. Its direction is the product of three rotations: one stored per
//! row, one small (`s dPsi`, a short series) and one per deflection (cached by the fish). The result
//! equals `fishbody::joint_positions` of `GaitTable::joint_angles_at` to rounding (tested).

use crate::fish::{FishGeometry, TAIL_POINTS};
use crate::math::{Vec2, unit};

/// Per-row rotations of the straight gait and the deflection weights, derived from a gait table.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TailKinematics {
    head_half: f64,
    link_lengths: [f64; 3],
    /// Sum of the deflection weights of joints `0..=j`.
    cumulative_weights: [f64; 3],
    /// Rows of the gait table.
    rows: usize,
    /// Direction of each link's absolute angle (straight gait) at `SUB_ROWS` evenly spaced
    /// fractions of each row interval: index `row * SUB_ROWS + sub`.
    axes: Vec<[Vec2; 3]>,
    /// Change of each link's absolute angle from each row to the next (rad).
    row_steps: Vec<[f64; 3]>,
}

/// Stored directions per row interval; the rest of the way is a short series over at most
/// `1 / SUB_ROWS` of the interval.
const SUB_ROWS: usize = 8;

impl TailKinematics {
    pub fn new(table: &fishbody::GaitTable, geometry: &FishGeometry) -> Self {
        let rows = table.rows();
        let straight = table.straight_turn_level();
        let absolute = |row: usize| {
            let relative = table.row_angles(straight, row);
            let mut sum = 0.0;
            let mut out = [0.0; 3];
            for (slot, &a) in out.iter_mut().zip(relative) {
                sum += a;
                *slot = sum;
            }
            out
        };
        let row_steps: Vec<[f64; 3]> = (0..rows)
            .map(|r| {
                let (now, next) = (absolute(r), absolute((r + 1) % rows));
                [next[0] - now[0], next[1] - now[1], next[2] - now[2]]
            })
            .collect();
        let mut axes = Vec::with_capacity(rows * SUB_ROWS);
        for (r, steps) in row_steps.iter().enumerate() {
            let base = absolute(r).map(unit);
            for sub in 0..SUB_ROWS {
                let s = sub as f64 / SUB_ROWS as f64;
                axes.push(std::array::from_fn(|j| rotate(base[j], unit(s * steps[j]))));
            }
        }
        let w = geometry.deflection_weights;
        Self {
            head_half: geometry.head_half,
            link_lengths: geometry.link_lengths,
            cumulative_weights: [w[0], w[0] + w[1], w[0] + w[1] + w[2]],
            rows,
            axes,
            row_steps,
        }
    }

    /// Rotation of each link by the tail deflection `theta` (rad): computed when it changes.
    pub fn deflection_axes(&self, theta: f64) -> [Vec2; 3] {
        self.cumulative_weights.map(|w| unit(w * theta))
    }

    /// Joint points in the body frame (m; x forward, y left, origin at the fish's centre) at
    /// `phase` (cycles, in [0, 1)) with the deflection rotations `deflection`.
    #[inline]
    pub fn shape(&self, phase: f64, deflection: &[Vec2; 3]) -> [Vec2; TAIL_POINTS] {
        let rows = self.rows;
        let position = phase * rows as f64;
        // Through `u32`: `phase` is in [0, 1), and the narrower saturating cast is cheaper.
        let mut row = position as u32 as usize;
        let mut fraction = position - row as f64;
        if row >= rows {
            row = 0;
            fraction = 0.0;
        }
        let sub = ((fraction * SUB_ROWS as f64) as u32 as usize).min(SUB_ROWS - 1);
        let rest = fraction - sub as f64 / SUB_ROWS as f64;
        let axes = &self.axes[row * SUB_ROWS + sub];
        let steps = &self.row_steps[row];
        // Tail frame: +x toward the tail, +y to the fish's left; body x = -head_half - tail x.
        let mut point = Vec2::new(-self.head_half, 0.0);
        let mut out = [point; TAIL_POINTS];
        for j in 0..3 {
            let dir = rotate(rotate(axes[j], tiny_unit(rest * steps[j])), deflection[j]);
            point += Vec2::new(-dir.x, dir.y) * self.link_lengths[j];
            out[j + 1] = point;
        }
        out
    }
}

/// `a` rotated by the unit vector `b` (complex product).
#[inline]
fn rotate(a: Vec2, b: Vec2) -> Vec2 {
    Vec2::new(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x)
}

/// `(cos x, sin x)` by Taylor series for `|x| <= 0.1` rad (error below 1e-17 there).
#[inline]
fn tiny_unit(x: f64) -> Vec2 {
    let x2 = x * x;
    let sin =
        x * (1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 / 362_880.0))));
    let cos = 1.0
        + x2 * (-0.5
            + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40_320.0 - x2 / 3_628_800.0))));
    Vec2::new(cos, sin)
}

/// `(cos x, sin x)` by Taylor series (Horner form, multiplications only) for `|x| <= 1` rad, where
/// the error is below 4e-15.
#[inline]
pub(crate) fn small_unit(x: f64) -> Vec2 {
    const S: [f64; 8] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const C: [f64; 9] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    let x2 = x * x;
    let sin = x * (1.0 + x2 * S.iter().rev().fold(0.0, |acc, &c| c + x2 * acc));
    let cos = 1.0 + x2 * C.iter().rev().fold(0.0, |acc, &c| c + x2 * acc);
    Vec2::new(cos, sin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WorldConfig;

    #[test]
    fn series_matches_library_trigonometry() {
        for i in -100..=100 {
            let x = i as f64 / 100.0;
            let u = small_unit(x);
            assert!(
                (u.x - x.cos()).abs() < 4e-15 && (u.y - x.sin()).abs() < 4e-15,
                "{x}"
            );
        }
    }

    #[test]
    fn short_series_matches_library_trigonometry() {
        for i in -100..=100 {
            let x = i as f64 / 1000.0;
            let u = tiny_unit(x);
            assert!(
                (u.x - x.cos()).abs() < 3e-16 && (u.y - x.sin()).abs() < 3e-16,
                "{x}"
            );
        }
    }

    #[test]
    fn row_steps_are_small_enough_for_the_short_series() {
        let config = WorldConfig::default();
        let table = fishbody::GaitTable::new(&config.robot, &config.gait).unwrap();
        let tail = TailKinematics::new(&table, &FishGeometry::new(&config));
        let largest = tail
            .row_steps
            .iter()
            .flatten()
            .fold(0.0_f64, |m, s| m.max(s.abs()));
        assert!(
            largest / SUB_ROWS as f64 <= 0.1,
            "largest step {largest} rad"
        );
    }

    #[test]
    fn fast_shape_equals_fishbody_kinematics() {
        let config = WorldConfig::default();
        let table = fishbody::GaitTable::new(&config.robot, &config.gait).unwrap();
        let geometry = FishGeometry::new(&config);
        let tail = TailKinematics::new(&table, &geometry);
        for turn in [0, 3, 7, 11, 14] {
            let theta = table.deflection(turn);
            let axes = tail.deflection_axes(theta);
            for k in 0..200 {
                let phase = k as f64 / 200.0;
                let mut angles = [0.0; 3];
                table.joint_angles_at(turn, phase, &mut angles);
                let mut points = [[0.0; 2]; 4];
                fishbody::joint_positions(table.link_lengths(), &angles, &mut points);
                let fast = tail.shape(phase, &axes);
                for (p, q) in points.iter().zip(fast) {
                    let expected = Vec2::new(-geometry.head_half - p[0], p[1]);
                    assert!(
                        expected.distance(q) < 1e-12,
                        "turn {turn} phase {phase}: {expected} vs {q}"
                    );
                }
            }
        }
    }
}
