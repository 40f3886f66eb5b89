//! `fuzzy`: membership functions, Ruspini / circular / product partitions, Mamdani inference and
//! defuzzification that is exact (analytic, no sampling) for piecewise-linear output terms.
//!
//! # Pieces
//! - [`MembershipFunction`]: triangle, trapezoid, shoulders, rectangle, singleton, Gaussian, bell, sigmoid,
//!   polyline; validated constructors, [`vertices`](MembershipFunction::vertices) for the piecewise-linear ones.
//! - [`LinguisticVariable`] / [`OutputVariable`]: named terms over a range.
//! - [`RuspiniPartition`], [`CircularPartition`], [`ProductPartition`]: strong partitions with sparse
//!   activation (at most 2 terms per variable, `2^d` cells for `d` variables) as [`SparseActivation`].
//! - [`MamdaniSystem`]: rules over linguistic variables; [`ProductRuleBase`]: one rule per cell of a product
//!   partition, evaluated sparsely (the fast path for thousands of rules).
//! - [`Defuzzifier`]: exact centroid and bisector, mean / smallest / largest of maximum, weighted average,
//!   sampled centroid (midpoint rule, as fuzzylite computes it).
//! - [`engine::Engine`]: fuzzylite 6's inference with every term, norm, hedge, activation method and
//!   defuzzifier, Takagi-Sugeno and Tsukamoto outputs and chained rules; sampled (fuzzylite's numbers) or
//!   exact integration.
//!
//! Exactness: the aggregate of clipped piecewise-linear terms is piecewise linear; its breakpoints are the
//! terms' vertices, the clip crossings and the crossings between clipped terms. Integrating `mu` and `x mu` on
//! each linear piece gives the centroid to rounding error (see `docs/fuzzy.md`). Gaussian, bell and sigmoid
//! terms fall back to the midpoint rule with [`OutputVariable::fallback_resolution`] samples (the
//! [`engine::Engine`] uses adaptive quadrature instead).
//!
//! FLL, the front door: [`fll::import`] reads any fuzzylite 6 engine (Mamdani, Takagi-Sugeno, Tsukamoto,
//! hybrid) into an [`engine::Engine`] that reproduces fuzzylite 6.0's outputs; [`fis::import`] and
//! [`fcl::import`] read MATLAB `.fis` and IEC 61131-7 `.fcl` files into the same engine, as fuzzylite reads
//! them (`import_with` in each module takes options). [`fll::import_mamdani`] and [`fll::export`] read and
//! write the Mamdani subset as a [`MamdaniSystem`] (its docs list what that subset leaves out).
//!
//! No rule fired: every evaluation returns the output's configured default, or `None`; never NaN.
//!
//! # Example: a two-input controller
//! ```
//! use fuzzy::{
//!     InferenceSettings, LinguisticVariable, MamdaniSystem, MembershipFunction, OutputVariable, Rule,
//!     RuspiniPartition, Term,
//! };
//!
//! # fn main() -> Result<(), fuzzy::FuzzyError> {
//! // Inputs: heading error (rad) and distance (m), each a 3-term Ruspini partition.
//! let error = LinguisticVariable::from_ruspini(
//!     "error",
//!     &RuspiniPartition::uniform(-1.0, 1.0, 3)?,
//!     &["LEFT", "AHEAD", "RIGHT"],
//! )?;
//! let distance = LinguisticVariable::from_ruspini(
//!     "distance",
//!     &RuspiniPartition::uniform(0.0, 2.0, 2)?,
//!     &["NEAR", "FAR"],
//! )?;
//! // Output: turn rate (rad/s) with triangular terms.
//! let turn = OutputVariable::new(
//!     "turn",
//!     -0.4,
//!     0.4,
//!     vec![
//!         Term::new("SHARP_LEFT", MembershipFunction::triangle(-0.4, -0.4, 0.0)?),
//!         Term::new("STRAIGHT", MembershipFunction::triangle(-0.2, 0.0, 0.2)?),
//!         Term::new("SHARP_RIGHT", MembershipFunction::triangle(0.0, 0.4, 0.4)?),
//!     ],
//! )?
//! .with_default(Some(0.0))?;
//! // if error is LEFT then SHARP_LEFT; if AHEAD then STRAIGHT; if RIGHT then SHARP_RIGHT.
//! let rules = vec![Rule::new(&[(0, 0)], 0), Rule::new(&[(0, 1)], 1), Rule::new(&[(0, 2)], 2)];
//! let system = MamdaniSystem::new(vec![error, distance], vec![turn], rules, InferenceSettings::default())?;
//!
//! let out = system.evaluate(&[0.0, 1.0])?;
//! assert!(out[0].unwrap().abs() < 1e-12); // symmetric: straight ahead
//! let out = system.evaluate(&[0.5, 1.0])?;
//! assert!(out[0].unwrap() > 0.0); // error to the right: turn right
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

mod activation;
mod circular;
pub mod engine;
mod error;
mod exact;
pub mod fcl;
pub mod fis;
pub mod fll;
mod mamdani;
mod membership;
mod norms;
mod output;
mod product;
mod product_rule_base;
mod rule;
mod ruspini;
mod settings;
mod span;
pub mod tolerance;
mod variable;

pub use activation::SparseActivation;
pub use circular::CircularPartition;
pub use error::{FuzzyError, MAX_RANGE_MAGNITUDE};
pub use exact::Piece;
pub use mamdani::MamdaniSystem;
pub use membership::{MembershipFunction, MembershipKind, Vertices};
pub use norms::{Aggregation, Implication, SNorm, TNorm};
pub use output::{
    AggregatedOutput, DEFAULT_FALLBACK_RESOLUTION, Defuzzifier, FiredTerm, OutputVariable,
    RAW_MOMENT_LIMIT,
};
pub use product::{MAX_PRODUCT_DIMENSIONS, Partition, ProductPartition};
pub use product_rule_base::ProductRuleBase;
pub use rule::{Atom, Connective, Consequent, Rule};
pub use ruspini::RuspiniPartition;
pub use settings::InferenceSettings;
pub use variable::{LinguisticVariable, Term};

/// Wraps an angle (rad) to (-pi, pi].
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let a = (angle + PI).rem_euclid(TAU) - PI;
    if a <= -PI { a + TAU } else { a }
}
