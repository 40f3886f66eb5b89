//! The settings every options blocker shares: the option set, how often it decides, the partition.

use serde::{Deserialize, Serialize};

use crate::blocker::options::option_set::OptionSet;
use crate::blocker::options::partition::PartitionConfig;
use crate::error::StrategyError;

/// Control steps between two decisions by default: 10 steps of 0.1 s, one second, about the fish's
/// yaw-rate lag, so an option has time to show its effect before the next choice.
pub const DEFAULT_DECISION_STEPS: u32 = 10;

/// Most control steps between two decisions: a whole trial of the paper (3000 steps).
pub const MAX_DECISION_STEPS: u32 = 3000;

/// The options, the decision period and the partition of an options blocker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptionsConfig {
    /// The options to choose from.
    pub options: OptionSet,
    /// Control steps (of 0.1 s) each decision runs before the next, 1 to [`MAX_DECISION_STEPS`].
    pub decision_steps: u32,
    /// The fuzzy partition of the features whose cells are the controllers' rules.
    pub partition: PartitionConfig,
}

impl Default for OptionsConfig {
    fn default() -> Self {
        Self {
            options: OptionSet::default(),
            decision_steps: DEFAULT_DECISION_STEPS,
            partition: PartitionConfig::default(),
        }
    }
}

impl OptionsConfig {
    /// Checks the option set, the period and the partition.
    ///
    /// # Errors
    /// [`StrategyError::ZeroCount`] for a zero period, [`StrategyError::TooLarge`] for a period beyond
    /// [`MAX_DECISION_STEPS`], and the errors of [`OptionSet::validate`] and
    /// [`PartitionConfig::validate`].
    pub fn validate(&self) -> Result<(), StrategyError> {
        self.options.validate()?;
        if self.decision_steps == 0 {
            return Err(StrategyError::ZeroCount {
                name: "decision_steps",
            });
        }
        if self.decision_steps > MAX_DECISION_STEPS {
            return Err(StrategyError::TooLarge {
                name: "decision_steps",
                value: f64::from(self.decision_steps),
                max: f64::from(MAX_DECISION_STEPS),
            });
        }
        self.partition.validate()
    }
}
