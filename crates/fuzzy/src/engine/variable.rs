//! Input and output variables of an [`Engine`](super::Engine).

use crate::error::{FuzzyError, check_range};
use crate::norms::SNorm;

use super::shape::EngineTerm;

/// An input variable: a range and terms; with `lock_range` its value is clamped to the range.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineInput {
    /// Name.
    pub name: String,
    /// `(min, max)`.
    pub range: (f64, f64),
    /// Terms.
    pub terms: Vec<EngineTerm>,
    /// When false, every proposition on the variable has degree 0 (fuzzylite's `enabled: false`).
    pub enabled: bool,
    /// Clamp values to the range.
    pub lock_range: bool,
}

/// How a weighted defuzzifier reads its terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum WeightedType {
    /// Term by term (fuzzylite 6): Takagi-Sugeno for a `Constant`, `Linear` or `Function` term, Tsukamoto
    /// for the others.
    #[default]
    Automatic,
    /// `z = term(w)`: the term's value (Constant, Linear, Function).
    TakagiSugeno,
    /// `z` = the x where a monotonic term reaches `w`; other terms give `term(w)`.
    Tsukamoto,
}

/// An output's defuzzifier, with fuzzylite's semantics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EngineDefuzzifier {
    /// Centre of gravity.
    Centroid {
        /// fuzzylite's number of midpoint samples (used in sampled mode, and in exact mode only where no
        /// exact or adaptive method applies).
        resolution: usize,
    },
    /// The x splitting the area in halves.
    Bisector {
        /// Samples.
        resolution: usize,
    },
    /// Largest maximiser (sampled).
    LargestOfMaximum {
        /// Samples.
        resolution: usize,
    },
    /// Midpoint of the first plateau of maximal degree (sampled, as fuzzylite).
    MeanOfMaximum {
        /// Samples.
        resolution: usize,
    },
    /// Smallest maximiser (sampled).
    SmallestOfMaximum {
        /// Samples.
        resolution: usize,
    },
    /// `sum w z / sum w` over fired terms.
    WeightedAverage(WeightedType),
    /// `sum w z` over fired terms.
    WeightedSum(WeightedType),
}

impl EngineDefuzzifier {
    /// The samples of an integral defuzzifier, `None` for the weighted ones.
    pub fn resolution(&self) -> Option<usize> {
        match *self {
            Self::Centroid { resolution }
            | Self::Bisector { resolution }
            | Self::LargestOfMaximum { resolution }
            | Self::MeanOfMaximum { resolution }
            | Self::SmallestOfMaximum { resolution } => Some(resolution),
            Self::WeightedAverage(_) | Self::WeightedSum(_) => None,
        }
    }
}

/// An output variable.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineOutput {
    /// Name.
    pub name: String,
    /// `(min, max)`.
    pub range: (f64, f64),
    /// Terms.
    pub terms: Vec<EngineTerm>,
    /// When false, rules do not reach it and its value never changes.
    pub enabled: bool,
    /// Clamp results (defaults included) to the range.
    pub lock_range: bool,
    /// How fired terms combine (`None`: fuzzylite's `aggregation: none`, for weighted defuzzifiers).
    pub aggregation: Option<SNorm>,
    /// The defuzzifier.
    pub defuzzifier: EngineDefuzzifier,
    /// Value when no rule fired (`None`: fuzzylite's `nan`).
    pub default: Option<f64>,
    /// When no rule fired, keep the last value instead of the default.
    pub lock_previous: bool,
}

/// Checks an output's range where it enters the computation, as fuzzylite accepts it otherwise.
///
/// An integral defuzzifier (centroid, bisector, maxima) integrates over the range: `min < max`. A
/// weighted one (weighted average or sum: Takagi-Sugeno, Tsukamoto) never reads it except to clamp with
/// lock-range, so any finite range is taken (fuzzylite's `juggler` example declares `range: 0.000 0.000`);
/// with lock-range the clamp needs `min <= max`.
pub(crate) fn check_output_range(
    what: &str,
    (min, max): (f64, f64),
    integral: bool,
    lock_range: bool,
) -> Result<(), FuzzyError> {
    if integral {
        return check_range(what, min, max);
    }
    crate::error::finite(what, "min", min)?;
    crate::error::finite(what, "max", max)?;
    if min.abs().max(max.abs()) > crate::error::MAX_RANGE_MAGNITUDE {
        return Err(FuzzyError::invalid(
            what,
            format!(
                "range [{min}, {max}] exceeds +-{:e}",
                crate::error::MAX_RANGE_MAGNITUDE
            ),
        ));
    }
    if lock_range && min > max {
        return Err(FuzzyError::invalid(
            what,
            format!("lock-range needs min <= max, got [{min}, {max}]"),
        ));
    }
    Ok(())
}

/// Checks a variable's range: finite, `min < max`, and small enough that the integrals of the centroid
/// cannot overflow (|bounds| <= 1e300).
pub(crate) fn check_engine_range(what: &str, (min, max): (f64, f64)) -> Result<(), FuzzyError> {
    check_range(what, min, max)
}
