//! The rule premises of the option controllers: a uniform coarse fuzzy partition of each feature and
//! their product, one rule per cell (the premise table of a Takagi-Sugeno controller).
//!
//! Each used feature gets `n` triangular Ruspini terms spread evenly over its fixed range
//! ([`FEATURE_RANGES`]); the defender's heading relative to the disk, an angle, gets `n` terms evenly
//! around the circle (term 0 "facing the disk"). A cell's firing strength is the product of its terms'
//! degrees, so the strengths of the at most `2^d` active cells sum to 1.

use fuzzy::{
    CircularPartition, Partition, ProductPartition, RuspiniPartition, SparseActivation, TNorm,
};
use serde::{Deserialize, Serialize};

use crate::blocker::options::features::{
    FEATURE_COUNT, FEATURE_RANGES, HEADING_FEATURE, OptionFeatures,
};
use crate::error::StrategyError;

/// Most terms a feature may have (a coarse partition; `4^7` cells at most).
pub const MAX_TERMS: u8 = 4;

/// How many terms each feature has: 0 leaves the feature out, otherwise 2 to [`MAX_TERMS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartitionConfig {
    /// Terms per feature, in [`OptionFeatures::to_array`] order.
    pub terms: [u8; FEATURE_COUNT],
}

impl Default for PartitionConfig {
    /// Two terms ("near" and "far", or "facing" and "facing away") for each of the first six features,
    /// the disk's side left out: 64 rules, few enough for a policy search over one rule table.
    fn default() -> Self {
        Self {
            terms: [2, 2, 2, 2, 2, 2, 0],
        }
    }
}

impl PartitionConfig {
    /// Checks the term counts: each 0 or 2..=[`MAX_TERMS`], at least one feature used.
    ///
    /// # Errors
    /// [`StrategyError::InvalidParameter`] for a bad count, [`StrategyError::Empty`] with no feature.
    pub fn validate(&self) -> Result<(), StrategyError> {
        if let Some(&bad) = self.terms.iter().find(|&&n| n == 1 || n > MAX_TERMS) {
            return Err(StrategyError::parameter(
                "partition terms",
                f64::from(bad),
                "0 (feature unused) or 2 to 4",
            ));
        }
        if self.terms.iter().all(|&n| n == 0) {
            return Err(StrategyError::Empty {
                what: "the option partition's features",
            });
        }
        Ok(())
    }
}

/// The built product partition of the used features.
#[derive(Clone, Debug, PartialEq)]
pub struct RulePartition {
    config: PartitionConfig,
    used: Vec<usize>,
    product: ProductPartition,
}

impl RulePartition {
    /// The partition of `config`.
    ///
    /// # Errors
    /// As [`PartitionConfig::validate`].
    pub fn new(config: PartitionConfig) -> Result<Self, StrategyError> {
        config.validate()?;
        let mut used = Vec::new();
        let mut parts = Vec::new();
        for (feature, &n) in config.terms.iter().enumerate() {
            if n == 0 {
                continue;
            }
            let n = usize::from(n);
            let part: Partition = if feature == HEADING_FEATURE {
                CircularPartition::new(n)?.into()
            } else {
                let (lo, hi) = FEATURE_RANGES[feature];
                RuspiniPartition::uniform(lo, hi, n)?.into()
            };
            used.push(feature);
            parts.push(part);
        }
        Ok(Self {
            config,
            used,
            product: ProductPartition::new(parts)?,
        })
    }

    /// The configuration it was built from.
    pub fn config(&self) -> PartitionConfig {
        self.config
    }

    /// Number of rules (cells).
    pub fn rules(&self) -> usize {
        self.product.len()
    }

    /// The indices of the used features, in order.
    pub fn used_features(&self) -> &[usize] {
        &self.used
    }

    /// The active rules at `features` and their firing strengths (product of the terms' degrees; they
    /// sum to 1).
    ///
    /// # Errors
    /// [`StrategyError::NonFinite`] for a non-finite used feature.
    pub fn activate(&self, features: &OptionFeatures) -> Result<SparseActivation, StrategyError> {
        let all = features.to_array();
        let inputs: Vec<f64> = self.used.iter().map(|&f| all[f]).collect();
        if !inputs.iter().all(|v| v.is_finite()) {
            return Err(StrategyError::non_finite("partition inputs", inputs));
        }
        Ok(self.product.try_activate(&inputs, TNorm::Product)?)
    }
}
