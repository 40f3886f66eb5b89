//! Tile coding of a few continuous features: [`TileCoder`] (design in its docs).

use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::error::{Result, RlError};

/// Largest number of features a tile coder may have (the weights of one action are a dense vector of
/// this many `f64`).
pub const MAX_TILE_FEATURES: usize = 1 << 26;

/// One continuous feature of a [`TileCoder`]: its range, in its own unit, and its number of intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TileDimension {
    /// Lower end of the range (the feature's unit, e.g. m or rad).
    pub lo: f64,
    /// Upper end of the range, `> lo`.
    pub hi: f64,
    /// Tiles across the range in one tiling, `>= 1`.
    pub intervals: usize,
}

/// A tile coder: maps a point of a few continuous features to `tilings` active feature indices.
///
/// Tile coding of a few continuous features (Sutton and Barto, *Reinforcement Learning: An
/// Introduction*, 2nd ed. 2018, section 9.5.4).
///
/// Each feature `d` has a range `[lo_d, hi_d]` cut into `intervals_d` tiles of width
/// `w_d = (hi_d - lo_d) / intervals_d`. There are `tilings` such grids, each shifted by a fraction
/// of a tile: tiling `t` is displaced in dimension `d` by `((2 d + 1) t mod tilings) / tilings` tile
/// widths. These asymmetric displacements `1, 3, 5, ...` are the ones Miller and Glanz (1996) and
/// Sutton and Barto (section 9.5.4) recommend: uniform displacements put all tilings' boundaries on
/// the diagonal and generalise along it. A shifted grid needs one tile more per dimension to cover
/// the range, so each tiling has `prod_d (intervals_d + 1)` tiles, and tiling `t` owns the feature
/// indices `[t * that, (t + 1) * that)`.
///
/// A point activates exactly one tile per tiling. Values outside a range count as the range's edge
/// (clamped), so a state beyond the expected range generalises from the nearest one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TileCoderData", into = "TileCoderData")]
pub struct TileCoder {
    dimensions: Vec<TileDimension>,
    tilings: usize,
    tiles_per_tiling: usize,
}

/// The serialised form of a [`TileCoder`], validated on the way back in.
#[derive(Clone, Serialize, Deserialize)]
struct TileCoderData {
    dimensions: Vec<TileDimension>,
    tilings: usize,
}

impl From<TileCoder> for TileCoderData {
    fn from(coder: TileCoder) -> Self {
        Self {
            dimensions: coder.dimensions,
            tilings: coder.tilings,
        }
    }
}

impl TryFrom<TileCoderData> for TileCoder {
    type Error = RlError;

    fn try_from(data: TileCoderData) -> Result<Self> {
        Self::new(data.dimensions, data.tilings).map_err(|e| RlError::Corrupt(e.to_string()))
    }
}

impl TileCoder {
    /// A tile coder over `dimensions` with `tilings` offset tilings.
    ///
    /// # Errors
    /// [`RlError::Empty`] for no dimension, [`RlError::InvalidBounds`] for a non-finite range or
    /// `lo >= hi`, [`RlError::InvalidParameter`] for zero intervals or zero tilings, and
    /// [`RlError::InvalidShape`] when the features would exceed [`MAX_TILE_FEATURES`].
    pub fn new(dimensions: Vec<TileDimension>, tilings: usize) -> Result<Self> {
        if dimensions.is_empty() {
            return Err(RlError::Empty("tile-coding dimensions"));
        }
        for (index, d) in dimensions.iter().enumerate() {
            if !(d.lo.is_finite() && d.hi.is_finite() && d.lo < d.hi) {
                return Err(RlError::InvalidBounds {
                    dimension: index,
                    lo: d.lo,
                    hi: d.hi,
                });
            }
            if d.intervals == 0 {
                return Err(RlError::InvalidParameter {
                    name: "intervals",
                    value: 0.0,
                    reason: "a dimension needs at least one interval",
                });
            }
        }
        if tilings == 0 {
            return Err(RlError::InvalidParameter {
                name: "tilings",
                value: 0.0,
                reason: "at least one tiling is needed",
            });
        }
        let tiles_per_tiling = dimensions
            .iter()
            .try_fold(1usize, |n, d| n.checked_mul(d.intervals + 1))
            .ok_or_else(too_many_features)?;
        match tiles_per_tiling.checked_mul(tilings) {
            Some(total) if total <= MAX_TILE_FEATURES => Ok(Self {
                dimensions,
                tilings,
                tiles_per_tiling,
            }),
            _ => Err(too_many_features()),
        }
    }

    /// Number of tilings: the number of active features of every point.
    pub fn tilings(&self) -> usize {
        self.tilings
    }

    /// Total number of features (all tiles of all tilings).
    pub fn feature_count(&self) -> usize {
        self.tiles_per_tiling * self.tilings
    }

    /// The dimensions, as given.
    pub fn dimensions(&self) -> &[TileDimension] {
        &self.dimensions
    }

    /// The active feature indices of `point`, one per tiling, in tiling order (hence increasing).
    ///
    /// # Errors
    /// [`RlError::LengthMismatch`] when `point` has another dimension, [`RlError::InvalidParameter`]
    /// for a NaN coordinate (infinities clamp to the edge like any value outside the range).
    pub fn active(&self, point: &[f64]) -> Result<Vec<usize>> {
        let mut out = Vec::with_capacity(self.tilings);
        self.active_into(point, &mut out)?;
        Ok(out)
    }

    /// As [`TileCoder::active`], writing into `out` (cleared first) to reuse its allocation.
    ///
    /// # Errors
    /// As [`TileCoder::active`]; `out` is left empty on error.
    pub fn active_into(&self, point: &[f64], out: &mut Vec<usize>) -> Result<()> {
        out.clear();
        if point.len() != self.dimensions.len() {
            return Err(RlError::LengthMismatch {
                what: "tile-coding features",
                expected: self.dimensions.len(),
                found: point.len(),
            });
        }
        if let Some(&bad) = point.iter().find(|x| x.is_nan()) {
            return Err(RlError::InvalidParameter {
                name: "feature",
                value: bad,
                reason: "must not be NaN",
            });
        }
        for tiling in 0..self.tilings {
            let mut index = 0;
            for (d, (dimension, &x)) in self.dimensions.iter().zip(point).enumerate() {
                index = index * (dimension.intervals + 1) + self.tile(tiling, d, dimension, x);
            }
            out.push(tiling * self.tiles_per_tiling + index);
        }
        Ok(())
    }

    /// The active features of `point` as an [`Activation`], weight `1 / tilings` each, so that a
    /// linear value `sum_i w_i phi_i` is the mean of the active tiles' weights.
    ///
    /// # Errors
    /// As [`TileCoder::active`].
    pub fn activation(&self, point: &[f64]) -> Result<Activation> {
        let active = self.active(point)?;
        if self.tilings == 1 {
            return Ok(Activation::crisp(active[0]));
        }
        let weight = 1.0 / self.tilings as f64;
        Activation::fuzzy(active.into_iter().map(|i| (i, weight)).collect())
    }

    /// The tile of coordinate `x` in dimension `d` of tiling `tiling`, in `0..=intervals`.
    fn tile(&self, tiling: usize, d: usize, dimension: &TileDimension, x: f64) -> usize {
        let intervals = dimension.intervals as f64;
        let clamped = x.clamp(dimension.lo, dimension.hi);
        let scaled = (clamped - dimension.lo) / (dimension.hi - dimension.lo) * intervals;
        let shift = ((2 * d + 1) * tiling % self.tilings) as f64 / self.tilings as f64;
        ((scaled + shift).floor() as usize).min(dimension.intervals)
    }
}

fn too_many_features() -> RlError {
    RlError::InvalidShape {
        states: usize::MAX,
        actions: 1,
        reason: "more tile features than MAX_TILE_FEATURES",
    }
}
