//! Triangular norms and conorms, implication and aggregation operators.
//!
//! [`TNorm`] and [`SNorm`] hold every norm of fuzzylite 6, computed with fuzzylite's formulas (including its
//! 1e-6 tolerance in the comparisons of the drastic, nilpotent and Hamacher norms, see
//! [`tolerance`](crate::tolerance)), so an imported engine gives fuzzylite's numbers.

use serde::{Deserialize, Serialize};

use crate::tolerance::{fl_max, fl_min, is_eq, is_gt, is_lt};

/// A T-norm: fuzzy AND, used to combine antecedent degrees (and, in an [`Engine`](crate::engine::Engine),
/// as the implication operator).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum TNorm {
    /// `min(a, b)`: the classic Mamdani conjunction (and the paper's). fuzzylite's `Minimum`.
    #[default]
    Min,
    /// `a * b`: smooth; over a Ruspini product partition the firing strengths sum to 1.
    /// fuzzylite's `AlgebraicProduct`.
    Product,
    /// `max(0, a + b - 1)` (Lukasiewicz).
    BoundedDifference,
    /// `min(a, b)` if `max(a, b) = 1`, else 0.
    DrasticProduct,
    /// `a b / (2 - (a + b - a b))`.
    EinsteinProduct,
    /// `a b / (a + b - a b)`, 0 when `a + b = 0`.
    HamacherProduct,
    /// `min(a, b)` if `a + b > 1`, else 0.
    NilpotentMinimum,
}

impl TNorm {
    /// Combines two degrees in [0, 1].
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Min => fl_min(a, b),
            Self::Product => a * b,
            Self::BoundedDifference => fl_max(0.0, a + b - 1.0),
            Self::DrasticProduct => {
                if is_eq(fl_max(a, b), 1.0) {
                    fl_min(a, b)
                } else {
                    0.0
                }
            }
            Self::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            Self::HamacherProduct => {
                if is_eq(a + b, 0.0) {
                    0.0
                } else {
                    (a * b) / (a + b - a * b)
                }
            }
            Self::NilpotentMinimum => {
                if is_gt(a + b, 1.0) {
                    fl_min(a, b)
                } else {
                    0.0
                }
            }
        }
    }

    /// The neutral element (1).
    pub const IDENTITY: f64 = 1.0;

    /// Every T-norm, in fuzzylite's alphabetical order of names.
    pub const ALL: [TNorm; 7] = [
        Self::Product,
        Self::BoundedDifference,
        Self::DrasticProduct,
        Self::EinsteinProduct,
        Self::HamacherProduct,
        Self::Min,
        Self::NilpotentMinimum,
    ];

    /// The fuzzylite (FLL) name.
    pub fn fll_name(self) -> &'static str {
        match self {
            Self::Min => "Minimum",
            Self::Product => "AlgebraicProduct",
            Self::BoundedDifference => "BoundedDifference",
            Self::DrasticProduct => "DrasticProduct",
            Self::EinsteinProduct => "EinsteinProduct",
            Self::HamacherProduct => "HamacherProduct",
            Self::NilpotentMinimum => "NilpotentMinimum",
        }
    }

    /// The T-norm with fuzzylite (FLL) name `name`.
    pub fn from_fll_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.fll_name() == name)
    }
}

/// An S-norm: fuzzy OR, used for disjunctive antecedents (and, in an [`Engine`](crate::engine::Engine), as
/// the aggregation operator).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum SNorm {
    /// `max(a, b)`. fuzzylite's `Maximum`.
    #[default]
    Max,
    /// `a + b - a b`. fuzzylite's `AlgebraicSum`.
    ProbabilisticSum,
    /// `min(1, a + b)`.
    BoundedSum,
    /// `max(a, b)` if `min(a, b) = 0`, else 1.
    DrasticSum,
    /// `(a + b) / (1 + a b)`.
    EinsteinSum,
    /// `(a + b - 2 a b) / (1 - a b)`, 1 when `a b = 1`.
    HamacherSum,
    /// `max(a, b)` if `a + b < 1`, else 1.
    NilpotentMaximum,
    /// `(a + b) / max(1, a + b)`.
    NormalizedSum,
    /// `a + b`, unbounded.
    UnboundedSum,
}

impl SNorm {
    /// Combines two degrees in [0, 1] (`UnboundedSum` may exceed 1).
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Max => fl_max(a, b),
            Self::ProbabilisticSum => a + b - a * b,
            Self::BoundedSum => fl_min(1.0, a + b),
            Self::DrasticSum => {
                if is_eq(fl_min(a, b), 0.0) {
                    fl_max(a, b)
                } else {
                    1.0
                }
            }
            Self::EinsteinSum => (a + b) / (1.0 + a * b),
            Self::HamacherSum => {
                if is_eq(a * b, 1.0) {
                    1.0
                } else {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                }
            }
            Self::NilpotentMaximum => {
                if is_lt(a + b, 1.0) {
                    fl_max(a, b)
                } else {
                    1.0
                }
            }
            Self::NormalizedSum => (a + b) / fl_max(1.0, a + b),
            Self::UnboundedSum => a + b,
        }
    }

    /// The neutral element (0).
    pub const IDENTITY: f64 = 0.0;

    /// Every S-norm.
    pub const ALL: [SNorm; 9] = [
        Self::ProbabilisticSum,
        Self::BoundedSum,
        Self::DrasticSum,
        Self::EinsteinSum,
        Self::HamacherSum,
        Self::Max,
        Self::NilpotentMaximum,
        Self::NormalizedSum,
        Self::UnboundedSum,
    ];

    /// The fuzzylite (FLL) name.
    pub fn fll_name(self) -> &'static str {
        match self {
            Self::Max => "Maximum",
            Self::ProbabilisticSum => "AlgebraicSum",
            Self::BoundedSum => "BoundedSum",
            Self::DrasticSum => "DrasticSum",
            Self::EinsteinSum => "EinsteinSum",
            Self::HamacherSum => "HamacherSum",
            Self::NilpotentMaximum => "NilpotentMaximum",
            Self::NormalizedSum => "NormalizedSum",
            Self::UnboundedSum => "UnboundedSum",
        }
    }

    /// The S-norm with fuzzylite (FLL) name `name`.
    pub fn from_fll_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.fll_name() == name)
    }
}

/// How a rule's firing strength shapes its consequent term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Implication {
    /// Clip the term at the firing strength: `min(w, mu(x))` (Mamdani, the paper's choice).
    #[default]
    Min,
    /// Scale the term by the firing strength: `w * mu(x)` (Larsen).
    Product,
}

impl Implication {
    /// The implied degree at a point where the term has degree `mu`.
    #[inline]
    pub fn apply(self, strength: f64, mu: f64) -> f64 {
        match self {
            Self::Min => strength.min(mu),
            Self::Product => strength * mu,
        }
    }
}

/// How the implied terms of all fired rules combine into one output fuzzy set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Aggregation {
    /// Pointwise maximum (Mamdani).
    #[default]
    Max,
    /// Pointwise sum, unbounded (additive systems); the degree may exceed 1, the centroid stays meaningful.
    Sum,
    /// Pointwise `min(1, sum)`.
    BoundedSum,
}
