//! The trigonometry of the tail deflections a fish passes through, precomputed.
//!
//! A fish's tail deflection slews toward its turn level's at the servo rate: each sub-step it moves by
//! `(target - deflection).clamp(-step, step)`, and each change needs the deflection's sine and cosine
//! and the three link rotations ([`TailKinematics::deflection_axes`]), four library `sin_cos` calls.
//! The deflections reached are few: every slew that starts at rest (0) or at a turn level's deflection
//! and runs to another level's passes through the same values, in the same floating-point sequence.
//! [`DeflectionTable`] holds them all with their trigonometry, computed by the very functions the
//! fish would call, so a looked-up value is the computed one bit for bit. A deflection not in the
//! table (a slew redirected half-way) is computed as before.

use crate::math::Vec2;
use crate::tail::TailKinematics;

/// The sine, cosine and link rotations of one deflection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DeflectionTrig {
    /// `deflection.sin_cos()`.
    pub sin_cos: (f64, f64),
    /// [`TailKinematics::deflection_axes`] of the deflection.
    pub axes: [Vec2; 3],
}

impl DeflectionTrig {
    /// Computed with library trigonometry.
    pub fn of(deflection: f64, tail: &TailKinematics) -> Self {
        Self {
            sin_cos: deflection.sin_cos(),
            axes: tail.deflection_axes(deflection),
        }
    }
}

/// Most deflections the table holds (a bound on its memory, about 150 KiB; the default robot's slews
/// reach a few hundred).
const MAX_ENTRIES: usize = 2048;
/// Key of an empty slot: a NaN pattern, never a deflection (deflections are finite).
const EMPTY: u64 = u64::MAX;

/// Deflections keyed by their bits in an open-addressing hash table (linear probing), read-only once
/// built and shared by every world of a model.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DeflectionTable {
    keys: Vec<u64>,
    values: Vec<DeflectionTrig>,
    /// `64 - log2(keys.len())`: the hash's shift.
    shift: u32,
}

impl DeflectionTable {
    /// Every deflection of a complete slew, at most `step` (rad) per sub-step, from rest or from any
    /// of `levels` (rad) to any of `levels`.
    pub fn new(tail: &TailKinematics, levels: &[f64], step: f64) -> Self {
        let reached = slew_values(levels, step);
        let slots = (2 * reached.len()).next_power_of_two().max(2);
        let mut table = Self {
            keys: vec![EMPTY; slots],
            values: vec![DeflectionTrig::of(0.0, tail); slots],
            shift: 64 - slots.trailing_zeros(),
        };
        for theta in reached {
            let mut slot = table.slot(theta.to_bits());
            while table.keys[slot] != EMPTY && table.keys[slot] != theta.to_bits() {
                slot = (slot + 1) & (slots - 1);
            }
            table.keys[slot] = theta.to_bits();
            table.values[slot] = DeflectionTrig::of(theta, tail);
        }
        table
    }

    /// The trigonometry of `theta`, if the table holds it.
    #[inline]
    pub fn get(&self, theta: f64) -> Option<&DeflectionTrig> {
        let key = theta.to_bits();
        let mask = self.keys.len() - 1;
        let mut slot = self.slot(key);
        loop {
            let k = *self.keys.get(slot)?;
            if k == key {
                return self.values.get(slot);
            }
            if k == EMPTY {
                return None;
            }
            slot = (slot + 1) & mask;
        }
    }

    /// Number of deflections held.
    #[cfg(test)]
    fn len(&self) -> usize {
        self.keys.iter().filter(|&&k| k != EMPTY).count()
    }

    #[inline]
    fn slot(&self, key: u64) -> usize {
        (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> self.shift) as usize
    }
}

/// The distinct deflections (first reached first) of the slews from 0 and each of `levels` to each of
/// `levels`, by the sub-step's own update, at most [`MAX_ENTRIES`].
fn slew_values(levels: &[f64], step: f64) -> Vec<f64> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    let starts = std::iter::once(0.0).chain(levels.iter().copied());
    for start in starts {
        for &target in levels {
            let mut theta: f64 = start;
            // A slew covers at most the levels' span; the bound only guards against a bad `step`.
            for _ in 0..4096 {
                if out.len() >= MAX_ENTRIES {
                    return out;
                }
                if seen.insert(theta.to_bits()) {
                    out.push(theta);
                }
                // As `substep::drive_fish`.
                let next = theta + (target - theta).clamp(-step, step);
                if next.to_bits() == theta.to_bits() {
                    break;
                }
                theta = next;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WorldConfig;
    use crate::fish::FishGeometry;

    fn default_tail() -> (TailKinematics, Vec<f64>, f64) {
        let config = WorldConfig::default();
        let table = fishbody::GaitTable::new(&config.robot, &config.gait).unwrap();
        let tail = TailKinematics::new(&table, &FishGeometry::new(&config));
        let levels = (0..table.turn_levels())
            .map(|l| table.deflection(l))
            .collect();
        let step = config.hydro.deflection_rate * config.physics.dt;
        (tail, levels, step)
    }

    #[test]
    fn looked_up_values_are_the_computed_ones_bit_for_bit() {
        let (tail, levels, step) = default_tail();
        let table = DeflectionTable::new(&tail, &levels, step);
        let values = slew_values(&levels, step);
        assert_eq!(table.len(), values.len());
        assert!(values.len() < MAX_ENTRIES, "{} values", values.len());
        for theta in values {
            assert_eq!(table.get(theta), Some(&DeflectionTrig::of(theta, &tail)));
        }
        for &level in &levels {
            assert!(table.get(level).is_some());
        }
        // Values off every slew are not held.
        assert_eq!(table.get(0.123_456_789), None);
        assert_eq!(table.get(f64::NAN), None);
    }

    #[test]
    fn a_degenerate_step_still_builds_a_bounded_table() {
        let (tail, levels, _) = default_tail();
        let tiny = DeflectionTable::new(&tail, &levels, 1e-9);
        assert!(tiny.len() <= MAX_ENTRIES);
        let none = DeflectionTable::new(&tail, &[], 0.06);
        assert_eq!(none.get(0.0), None);
    }
}
