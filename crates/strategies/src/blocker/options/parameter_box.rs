//! The box a policy search samples a controller's parameters from: one `[lo, hi]` per parameter.

use serde::{Deserialize, Serialize};

use crate::error::StrategyError;

/// Lower and upper bounds of each parameter of a flat parameter vector, fixed before any search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParameterBox {
    /// Lower bound of each parameter (its unit is the parameter's).
    pub lo: Vec<f64>,
    /// Upper bound of each parameter, at least its lower bound.
    pub hi: Vec<f64>,
}

impl ParameterBox {
    /// A box from its bounds.
    ///
    /// # Errors
    /// [`StrategyError::Empty`] for no parameter, [`StrategyError::LengthMismatch`] for bounds of different
    /// lengths, [`StrategyError::InvalidParameter`] for a non-finite bound or `lo > hi`.
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> Result<Self, StrategyError> {
        let bounds = Self { lo, hi };
        bounds.validate()?;
        Ok(bounds)
    }

    /// The box repeating `[lo, hi]` per group of parameters: `pattern[j]` bounds parameter
    /// `i * pattern.len() + j`, for `groups` groups.
    ///
    /// # Errors
    /// As [`ParameterBox::new`].
    pub fn repeated(pattern: &[(f64, f64)], groups: usize) -> Result<Self, StrategyError> {
        let n = pattern.len() * groups;
        let lo = pattern.iter().map(|b| b.0).cycle().take(n).collect();
        let hi = pattern.iter().map(|b| b.1).cycle().take(n).collect();
        Self::new(lo, hi)
    }

    /// Checks the bounds.
    ///
    /// # Errors
    /// As [`ParameterBox::new`].
    pub fn validate(&self) -> Result<(), StrategyError> {
        if self.lo.is_empty() {
            return Err(StrategyError::Empty {
                what: "a parameter box",
            });
        }
        if self.lo.len() != self.hi.len() {
            return Err(StrategyError::LengthMismatch {
                what: "a parameter box's lower and upper bounds",
                first: self.lo.len(),
                second: self.hi.len(),
            });
        }
        for (&lo, &hi) in self.lo.iter().zip(&self.hi) {
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(StrategyError::non_finite("parameter box bound", (lo, hi)));
            }
            if lo > hi {
                return Err(StrategyError::parameter(
                    "parameter box lower bound",
                    lo,
                    "at most the upper bound",
                ));
            }
        }
        Ok(())
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.lo.len()
    }

    /// Always false for a checked box.
    pub fn is_empty(&self) -> bool {
        self.lo.is_empty()
    }

    /// Whether `params` has one value per parameter, each finite and within its bounds.
    pub fn contains(&self, params: &[f64]) -> bool {
        params.len() == self.lo.len()
            && params
                .iter()
                .zip(self.lo.iter().zip(&self.hi))
                .all(|(&p, (&lo, &hi))| p.is_finite() && lo <= p && p <= hi)
    }

    /// `params` with each value clamped into its bounds (a sample of a search distribution made
    /// feasible); NaN becomes the lower bound.
    ///
    /// # Errors
    /// [`StrategyError::WrongLength`] when `params` does not have one value per parameter.
    pub fn clamp(&self, params: &[f64]) -> Result<Vec<f64>, StrategyError> {
        if params.len() != self.lo.len() {
            return Err(StrategyError::WrongLength {
                what: "a parameter vector",
                got: params.len(),
                expected: self.lo.len(),
            });
        }
        Ok(params
            .iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(&p, (&lo, &hi))| if p.is_nan() { lo } else { p.clamp(lo, hi) })
            .collect())
    }
}
