//! The menu of options a chooser picks from, fixed before any learning.

use serde::{Deserialize, Serialize};

use crate::blocker::options::option::{BlockerOption, ShadowLine};
use crate::error::StrategyError;

/// Most options a set may hold (a rule table holds one consequent per option and rule).
pub const MAX_OPTIONS: usize = 64;

/// Index of the interceptor, BLOCK(0.45 m, 0 m), in every option set: ties go to it, and a
/// continuous controller adjusts its standoff and shift.
pub const INTERCEPTOR_OPTION: usize = 0;

/// The options a chooser picks from; option [`INTERCEPTOR_OPTION`] is always the interceptor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptionSet {
    options: Vec<BlockerOption>,
}

impl Default for OptionSet {
    /// The menu for the TD learner, fixed in advance: the interceptor; BLOCK with the standoff 0.15 m
    /// shorter or longer and the point shifted 0.1 m toward or away from the disk's side; PUSH; SHADOW
    /// halfway along defender -> gate and gate -> disk; SCREEN 0.3 m off the attacker's lane; HOLD.
    /// Several of them are not known to help (HOLD, which is the "none" baseline, is known not to).
    fn default() -> Self {
        let block = |standoff, lateral| BlockerOption::Block { standoff, lateral };
        Self {
            options: vec![
                BlockerOption::INTERCEPTOR,
                block(0.3, 0.0),
                block(0.6, 0.0),
                block(0.45, 0.1),
                block(0.45, -0.1),
                BlockerOption::Push,
                BlockerOption::Shadow {
                    line: ShadowLine::DefenderToGate,
                    fraction: 0.5,
                },
                BlockerOption::Shadow {
                    line: ShadowLine::GateToDisk,
                    fraction: 0.5,
                },
                BlockerOption::Screen { offset: 0.3 },
                BlockerOption::Hold,
            ],
        }
    }
}

impl OptionSet {
    /// A set of `options`, checked ([`OptionSet::validate`]).
    ///
    /// # Errors
    /// As [`OptionSet::validate`].
    pub fn new(options: Vec<BlockerOption>) -> Result<Self, StrategyError> {
        let set = Self { options };
        set.validate()?;
        Ok(set)
    }

    /// Checks the set: 1 to [`MAX_OPTIONS`] valid options, the first the interceptor.
    ///
    /// # Errors
    /// [`StrategyError::Empty`], [`StrategyError::TooLarge`] for too many options, an option's
    /// [`StrategyError::InvalidParameter`], or [`StrategyError::InvalidParameter`] named
    /// `option set first option` when the first option is not the interceptor.
    pub fn validate(&self) -> Result<(), StrategyError> {
        let first = self.options.first().ok_or(StrategyError::Empty {
            what: "an option set",
        })?;
        if self.options.len() > MAX_OPTIONS {
            return Err(StrategyError::TooLarge {
                name: "option count",
                value: self.options.len() as f64,
                max: MAX_OPTIONS as f64,
            });
        }
        if *first != BlockerOption::INTERCEPTOR {
            let standoff = match *first {
                BlockerOption::Block { standoff, .. } => standoff,
                _ => f64::NAN,
            };
            return Err(StrategyError::parameter(
                "option set first option",
                standoff,
                "the interceptor, BLOCK at 0.45 m with no lateral shift",
            ));
        }
        self.options.iter().try_for_each(BlockerOption::validate)
    }

    /// The options, the interceptor first.
    pub fn options(&self) -> &[BlockerOption] {
        &self.options
    }

    /// Number of options.
    pub fn len(&self) -> usize {
        self.options.len()
    }

    /// Always false for a checked set.
    pub fn is_empty(&self) -> bool {
        self.options.is_empty()
    }

    /// The option at `index`.
    ///
    /// # Errors
    /// [`StrategyError::ActionOutOfRange`] when `index` is not in the set.
    pub fn get(&self, index: usize) -> Result<BlockerOption, StrategyError> {
        self.options
            .get(index)
            .copied()
            .ok_or(StrategyError::ActionOutOfRange {
                what: "blocker option",
                action: index,
                count: self.options.len(),
            })
    }
}
