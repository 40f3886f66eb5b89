//! A box of continuous parameters `[lo_d, hi_d]`: the search space of the black-box optimisers.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError};

/// How a candidate drawn outside the box is brought back in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum BoundaryRule {
    /// To the nearest bound. Mass outside the box piles up on its faces, so a search distribution
    /// centred near a face keeps proposing the face itself.
    Clamp,
    /// Mirrored at the bound it crossed (repeatedly, for a step longer than the box): a Gaussian
    /// centred near a face stays a smooth density inside the box.
    #[default]
    Reflect,
}

/// Per-dimension bounds of a parameter vector, in the parameters' own units.
///
/// Built by [`ParameterBox::new`], which refuses an empty box, bounds of different lengths, a
/// non-finite bound and `lo > hi`; `lo == hi` fixes that parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterBox {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl ParameterBox {
    /// The box `[lo[d], hi[d]]` for every dimension `d`.
    ///
    /// # Errors
    /// [`RlError::Empty`] for no dimension, [`RlError::LengthMismatch`] when `lo` and `hi` differ in
    /// length, [`RlError::InvalidBounds`] for a non-finite bound or `lo > hi`.
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> Result<Self> {
        if lo.is_empty() {
            return Err(RlError::Empty("box dimensions"));
        }
        if lo.len() != hi.len() {
            return Err(RlError::LengthMismatch {
                what: "upper bounds",
                expected: lo.len(),
                found: hi.len(),
            });
        }
        for (dimension, (&l, &h)) in lo.iter().zip(&hi).enumerate() {
            if !(l.is_finite() && h.is_finite() && l <= h) {
                return Err(RlError::InvalidBounds {
                    dimension,
                    lo: l,
                    hi: h,
                });
            }
        }
        Ok(Self { lo, hi })
    }

    /// Number of parameters.
    pub fn dimensions(&self) -> usize {
        self.lo.len()
    }

    /// Lower bounds.
    pub fn lo(&self) -> &[f64] {
        &self.lo
    }

    /// Upper bounds.
    pub fn hi(&self) -> &[f64] {
        &self.hi
    }

    /// Whether `point` has the box's dimension and lies inside it (bounds included).
    pub fn contains(&self, point: &[f64]) -> bool {
        point.len() == self.dimensions()
            && point
                .iter()
                .zip(self.lo.iter().zip(&self.hi))
                .all(|(&x, (&l, &h))| x >= l && x <= h)
    }

    /// Checks that `point` is a finite point of the box's dimension (it may lie outside).
    ///
    /// # Errors
    /// [`RlError::LengthMismatch`] or [`RlError::InvalidParameter`] for a non-finite coordinate.
    pub fn check_point(&self, what: &'static str, point: &[f64]) -> Result<()> {
        if point.len() != self.dimensions() {
            return Err(RlError::LengthMismatch {
                what,
                expected: self.dimensions(),
                found: point.len(),
            });
        }
        if let Some(&bad) = point.iter().find(|x| !x.is_finite()) {
            return Err(RlError::InvalidParameter {
                name: what,
                value: bad,
                reason: "coordinates must be finite",
            });
        }
        Ok(())
    }

    /// Checks a search's start: finite coordinates of the box's dimension ([`Self::check_point`]),
    /// inside the box.
    ///
    /// # Errors
    /// As [`Self::check_point`] (named `start`), and [`RlError::InvalidParameter`] for a start
    /// outside the box.
    pub fn check_start(&self, start: &[f64]) -> Result<()> {
        self.check_point("start", start)?;
        if !self.contains(start) {
            return Err(RlError::InvalidParameter {
                name: "start",
                value: f64::NAN,
                reason: "must lie inside the box",
            });
        }
        Ok(())
    }

    /// `point` brought into the box by `rule`, coordinate by coordinate.
    pub fn bring_inside(&self, rule: BoundaryRule, point: &mut [f64]) {
        for ((x, &l), &h) in point.iter_mut().zip(&self.lo).zip(&self.hi) {
            *x = match rule {
                BoundaryRule::Clamp => x.clamp(l, h),
                BoundaryRule::Reflect => reflect(*x, l, h),
            };
        }
    }

    /// A point drawn uniformly from the box (one `f64` per dimension from `rng`).
    pub fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> Vec<f64> {
        self.lo
            .iter()
            .zip(&self.hi)
            .map(|(&l, &h)| l + (h - l) * rng.random::<f64>())
            .collect()
    }
}

/// `x` folded into `[lo, hi]` by mirroring at the bounds: the reflection has period `2 (hi - lo)`.
fn reflect(x: f64, lo: f64, hi: f64) -> f64 {
    // Inside points stay bit-identical: the folding arithmetic below would round them.
    if (lo..=hi).contains(&x) {
        return x;
    }
    let width = hi - lo;
    if width <= 0.0 || !x.is_finite() {
        return x.clamp(lo, hi);
    }
    let folded = (x - lo).rem_euclid(2.0 * width);
    let inside = if folded > width {
        2.0 * width - folded
    } else {
        folded
    };
    (lo + inside).clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_mirrors_at_both_bounds() {
        assert!((reflect(1.25, 0.0, 1.0) - 0.75).abs() < 1e-15);
        assert!((reflect(-0.25, 0.0, 1.0) - 0.25).abs() < 1e-15);
        assert!((reflect(2.25, 0.0, 1.0) - 0.25).abs() < 1e-15);
        assert_eq!(reflect(0.5, 0.0, 1.0), 0.5);
        assert_eq!(reflect(3.0, 2.0, 2.0), 2.0);
    }
}
