//! The linear features the TD learner over the options reads: tile coding of the seven option features,
//! or the firing strengths of a uniform fuzzy partition of them (the paper's framework).

use rl::{Activation, TileCoder, TileDimension};
use serde::{Deserialize, Serialize};
use strategies::StrategyError;
use strategies::blocker::options::{
    FEATURE_COUNT, FEATURE_RANGES, OptionFeatures, PartitionConfig, RulePartition,
};

/// Most tilings or intervals per feature of [`TdFeatures::Tiles`].
pub const MAX_TILE_RESOLUTION: usize = 64;

/// Which linear features the learner's option values are built on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TdFeatures {
    /// Single-feature tile codings, Keepaway style (Stone, Sutton and Kuhlmann, Adaptive Behavior
    /// 2005): each of the seven option features gets `tilings` offset tilings of `intervals` equal
    /// intervals over its fixed range (`FEATURE_RANGES`), so a value is a sum of one learned function
    /// per feature. The heading is tiled as a line over (-pi, pi] (its wrap at pi is a tile edge).
    Tiles {
        /// Offset tilings per feature, 1 to [`MAX_TILE_RESOLUTION`].
        tilings: usize,
        /// Intervals per tiling over the feature's range, 1 to [`MAX_TILE_RESOLUTION`].
        intervals: usize,
    },
    /// The product rules of a uniform Ruspini partition of the features (paper "Cooperation of
    /// Multiple Fish-like Microrobots Based on Reinforcement Learning", section IV: fuzzy states whose
    /// firing strengths weigh the values); the values interpolate multilinearly between rule centres.
    Fuzzy(PartitionConfig),
}

impl Default for TdFeatures {
    /// Eight tilings of eight intervals per feature: 504 features per option, a tile a little under
    /// 0.5 m wide on a distance, a resolution of about 0.06 m after the offsets.
    fn default() -> Self {
        Self::Tiles {
            tilings: 8,
            intervals: 8,
        }
    }
}

/// The built features of a [`TdFeatures`]: option features in, a sparse [`Activation`] whose weights
/// sum to 1 out.
#[derive(Clone, Debug, PartialEq)]
pub enum FeatureMap {
    /// One single-dimension coder per option feature; feature `f`'s tiles come after those of `0..f`.
    Tiles(Vec<TileCoder>),
    /// The rule partition.
    Fuzzy(RulePartition),
}

impl FeatureMap {
    /// The features of `config`.
    ///
    /// # Errors
    /// [`StrategyError::InvalidParameter`] for a tiling resolution of 0 or above
    /// [`MAX_TILE_RESOLUTION`], and the errors of the tile coder or the partition.
    pub fn new(config: TdFeatures) -> Result<Self, StrategyError> {
        match config {
            TdFeatures::Tiles { tilings, intervals } => {
                for (name, value) in [("tilings", tilings), ("intervals", intervals)] {
                    if value == 0 || value > MAX_TILE_RESOLUTION {
                        return Err(StrategyError::InvalidParameter {
                            name,
                            value: value as f64,
                            expected: "1 to 64 per option feature",
                        });
                    }
                }
                let coders = FEATURE_RANGES
                    .iter()
                    .map(|&(lo, hi)| {
                        TileCoder::new(vec![TileDimension { lo, hi, intervals }], tilings)
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(Self::Tiles(coders))
            }
            TdFeatures::Fuzzy(partition) => Ok(Self::Fuzzy(RulePartition::new(partition)?)),
        }
    }

    /// Number of features per option.
    pub fn len(&self) -> usize {
        match self {
            Self::Tiles(coders) => coders.iter().map(TileCoder::feature_count).sum(),
            Self::Fuzzy(partition) => partition.rules(),
        }
    }

    /// Always false: a built map has at least one feature.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The active features at `features` and their weights (summing to 1).
    ///
    /// # Errors
    /// [`StrategyError::NonFinite`] for a non-finite feature, and the errors of the coder or partition.
    pub fn activation(&self, features: &OptionFeatures) -> Result<Activation, StrategyError> {
        let values = features.to_array();
        if !values.iter().all(|v| v.is_finite()) {
            return Err(StrategyError::NonFinite {
                what: "TD learner features",
                value: format!("{values:?}"),
            });
        }
        match self {
            Self::Tiles(coders) => {
                let weight = 1.0 / coders.iter().map(TileCoder::tilings).sum::<usize>() as f64;
                let mut pairs = Vec::with_capacity(FEATURE_COUNT * coders[0].tilings());
                let mut offset = 0;
                for (coder, value) in coders.iter().zip(values) {
                    for tile in coder.active(&[value])? {
                        pairs.push((offset + tile, weight));
                    }
                    offset += coder.feature_count();
                }
                Ok(Activation::fuzzy(pairs)?)
            }
            Self::Fuzzy(partition) => {
                let pairs = partition.activate(features)?.iter().collect();
                Ok(Activation::fuzzy(pairs)?)
            }
        }
    }
}
