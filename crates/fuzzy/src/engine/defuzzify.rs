//! Defuzzification of an engine output: fuzzylite's sampled algorithms, and the exact (or adaptive) centroid
//! and bisector.

use crate::norms::{Aggregation, Implication, SNorm, TNorm};
use crate::output::{FiredTerm, OutputVariable};
use crate::tolerance::{is_eq, is_ge, is_gt, is_le, is_lt};

use super::quadrature;
use super::shape::Context;
use super::variable::{EngineDefuzzifier, EngineOutput, WeightedType};

/// A fired term: which term, with which degree, under which implication (that of the rule's block).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Activated {
    pub term: usize,
    pub degree: f64,
    pub implication: Option<TNorm>,
}

/// How centroids and bisectors are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum IntegralMode {
    /// Analytic integration when the fired terms are piecewise linear under min or product implication and
    /// max, sum or bounded-sum aggregation; adaptive Gauss-Kronrod quadrature (relative error estimate
    /// below 1e-12) for other centroids; fuzzylite's sampling for the other bisectors.
    #[default]
    Exact,
    /// fuzzylite's midpoint sampling at the defuzzifier's resolution: reproduces fuzzylite's numbers.
    Sampled,
}

/// The aggregated fuzzy set of one output.
pub(crate) struct FuzzyOutput<'a> {
    pub var: &'a EngineOutput,
    pub fired: &'a [Activated],
    pub ctx: Context<'a>,
    /// The output as piecewise-linear terms, when all its terms are.
    pub linear: Option<&'a OutputVariable>,
}

impl FuzzyOutput<'_> {
    /// The aggregated degree at `x` (fuzzylite's `Aggregated::membership`).
    fn membership(&self, x: f64) -> f64 {
        let aggregation = self.var.aggregation.unwrap_or(SNorm::Max);
        self.fired.iter().fold(0.0, |mu, a| {
            let term = &self.var.terms[a.term];
            let implied = a
                .implication
                .unwrap_or(TNorm::Min)
                .apply(term.membership(x, self.ctx), a.degree);
            aggregation.apply(mu, implied)
        })
    }

    /// The crisp value (NaN where fuzzylite gives NaN, e.g. a zero area).
    pub fn defuzzify(&self, mode: IntegralMode) -> f64 {
        let (min, max) = self.var.range;
        match self.var.defuzzifier {
            EngineDefuzzifier::Centroid { resolution } => match mode {
                IntegralMode::Exact if self.is_fuzzy_set(resolution) => {
                    // An aggregate of zero area (a zero-width rectangle or triangle) has no exact
                    // centroid; fuzzylite's sampling gives it a value when a sample lands on it.
                    let c = self.exact_centroid();
                    if c.is_nan() {
                        self.sampled_centroid(resolution)
                    } else {
                        c
                    }
                }
                _ => self.sampled_centroid(resolution),
            },
            EngineDefuzzifier::Bisector { resolution } => match mode {
                IntegralMode::Exact if self.is_fuzzy_set(resolution) => self
                    .with_linear(|agg| agg.pieces().and_then(|p| rightmost_bisector(&p)))
                    .unwrap_or_else(|| self.sampled_bisector(resolution)),
                _ => self.sampled_bisector(resolution),
            },
            EngineDefuzzifier::SmallestOfMaximum { resolution } => {
                self.scan_maximum(resolution, min, is_gt)
            }
            EngineDefuzzifier::LargestOfMaximum { resolution } => {
                self.scan_maximum(resolution, max, is_ge)
            }
            EngineDefuzzifier::MeanOfMaximum { resolution } => self.mean_of_maximum(resolution),
            EngineDefuzzifier::WeightedAverage(t) => {
                let (sum, weights) = self.weighted(t);
                sum / weights
            }
            EngineDefuzzifier::WeightedSum(t) => self.weighted(t).0,
        }
    }

    /// `(sum w z, sum w)`: `z` is the term's value at `w` (Takagi-Sugeno) or its Tsukamoto inverse.
    ///
    /// `Automatic` decides term by term, as fuzzylite does: Takagi-Sugeno for `Constant`, `Linear` and
    /// `Function`, Tsukamoto for the others. The Tsukamoto evaluation already gives the plain term value
    /// for every kind without an inverse (those three included), so `Automatic` is evaluated as Tsukamoto.
    fn weighted(&self, kind: WeightedType) -> (f64, f64) {
        let kind = match kind {
            WeightedType::Automatic => WeightedType::Tsukamoto,
            k => k,
        };
        let (mut sum, mut weights) = (0.0, 0.0);
        for a in self.fired {
            let term = &self.var.terms[a.term];
            let w = a.degree;
            let z = match kind {
                WeightedType::TakagiSugeno => term.membership(w, self.ctx),
                _ => term.tsukamoto(w, self.var.range, self.ctx),
            };
            sum += w * z;
            weights += w;
        }
        (sum, weights)
    }

    fn sampled_centroid(&self, resolution: usize) -> f64 {
        let (min, max) = self.var.range;
        let dx = (max - min) / resolution as f64;
        let (mut area, mut moment) = (0.0, 0.0);
        for i in 0..resolution {
            let x = min + (i as f64 + 0.5) * dx;
            let y = self.membership(x);
            moment += y * x;
            area += y;
        }
        moment / area
    }

    /// fuzzylite's bisector: grows the area from both ends, always on the smaller side, and interpolates.
    fn sampled_bisector(&self, resolution: usize) -> f64 {
        let (min, max) = self.var.range;
        let dx = (max - min) / resolution as f64;
        let (mut left, mut right) = (0usize, 0usize);
        let (mut left_area, mut right_area) = (0.0, 0.0);
        let (mut x_left, mut x_right) = (min, max);
        for _ in 0..resolution {
            if is_le(left_area, right_area) {
                x_left = min + (left as f64 + 0.5) * dx;
                left_area += self.membership(x_left);
                left += 1;
            } else {
                x_right = max - (right as f64 + 0.5) * dx;
                right_area += self.membership(x_right);
                right += 1;
            }
        }
        (left_area * x_right + right_area * x_left) / (left_area + right_area)
    }

    /// fuzzylite's smallest and largest of maximum: the samples are scanned from the left, and a sample
    /// becomes the answer when `better(y, best)` (`is_gt` for the smallest, `is_ge` for the largest); the
    /// search starts at `start` (the range's minimum or maximum) with degree -1, so a `Function` or
    /// `Linear` term whose every sample lies below -1 gives that end. With `is_ge` the best degree follows
    /// a slope that falls by less than the 1e-6 tolerance per sample, as fuzzylite's does.
    fn scan_maximum(&self, resolution: usize, start: f64, better: fn(f64, f64) -> bool) -> f64 {
        let (min, max) = self.var.range;
        let dx = (max - min) / resolution as f64;
        let (mut best_x, mut best_y) = (start, -1.0);
        for i in 0..resolution {
            let x = min + (i as f64 + 0.5) * dx;
            let y = self.membership(x);
            if better(y, best_y) {
                (best_x, best_y) = (x, y);
            }
        }
        best_x
    }

    /// Midpoint of the first plateau of maximal degree (fuzzylite 6: a later plateau of equal height does
    /// not count).
    fn mean_of_maximum(&self, resolution: usize) -> f64 {
        let (min, max) = self.var.range;
        let dx = (max - min) / resolution as f64;
        let (mut y_max, mut smallest, mut largest) = (-1.0, min, max);
        let mut same_plateau = false;
        for i in 0..resolution {
            let x = min + (i as f64 + 0.5) * dx;
            let y = self.membership(x);
            if is_gt(y, y_max) {
                (y_max, smallest, largest) = (y, x, x);
                same_plateau = true;
            } else if is_eq(y, y_max) && same_plateau {
                largest = x;
            } else if is_lt(y, y_max) {
                same_plateau = false;
            }
        }
        0.5 * (largest + smallest)
    }

    /// True when every fired degree and every fired term's membership lies in [0, 1], so the aggregate is a
    /// fuzzy set with a well-defined area. A `Function`, `Linear` or `Constant` term, a height above 1 or a
    /// degree from value terms can leave [0, 1]; then the implication's formula can have a pole (Einstein
    /// and Hamacher products) or the area can vanish or turn negative, no integral is meaningful, and exact
    /// mode returns fuzzylite's sampled value instead. Terms that cannot leave [0, 1] are not evaluated; the
    /// others are checked at fuzzylite's sample points.
    fn is_fuzzy_set(&self, resolution: usize) -> bool {
        let unit = |d: f64| (0.0..=1.0).contains(&d);
        let (min, max) = self.var.range;
        let dx = (max - min) / resolution as f64;
        self.fired.iter().all(|a| {
            let term = &self.var.terms[a.term];
            unit(a.degree)
                && (super::sparse::is_proper(term)
                    || (0..resolution)
                        .all(|i| unit(term.membership(min + (i as f64 + 0.5) * dx, self.ctx))))
        })
    }

    /// Runs `f` on the piecewise-linear aggregate when one exists for these fired terms.
    fn with_linear(
        &self,
        f: impl FnOnce(crate::output::AggregatedOutput<'_>) -> Option<f64>,
    ) -> Option<f64> {
        let linear = self.linear?;
        let implication = match self.common_implication()? {
            TNorm::Min => Implication::Min,
            TNorm::Product => Implication::Product,
            _ => return None,
        };
        let aggregation = match self.var.aggregation? {
            SNorm::Max => Aggregation::Max,
            SNorm::UnboundedSum => Aggregation::Sum,
            SNorm::BoundedSum => Aggregation::BoundedSum,
            _ => return None,
        };
        let mut stack = [FiredTerm {
            term: 0,
            strength: 0.0,
        }; 16];
        let mut heap = Vec::new();
        let fired: &mut [FiredTerm] = if self.fired.len() <= stack.len() {
            &mut stack[..self.fired.len()]
        } else {
            heap.resize(
                self.fired.len(),
                FiredTerm {
                    term: 0,
                    strength: 0.0,
                },
            );
            &mut heap
        };
        for (f, a) in fired.iter_mut().zip(self.fired) {
            *f = FiredTerm {
                term: a.term,
                strength: a.degree,
            };
        }
        Some(f(linear.aggregate(fired, implication, aggregation)).unwrap_or(f64::NAN))
    }

    fn common_implication(&self) -> Option<TNorm> {
        let first = self.fired.first()?.implication.unwrap_or(TNorm::Min);
        self.fired
            .iter()
            .all(|a| a.implication.unwrap_or(TNorm::Min) == first)
            .then_some(first)
    }

    /// The centroid by exact integration where possible, otherwise by adaptive quadrature.
    fn exact_centroid(&self) -> f64 {
        if let Some(c) = self.with_linear(|agg| agg.centroid()) {
            return c;
        }
        let (min, max) = self.var.range;
        let width = max - min;
        let mut breaks = Vec::new();
        for a in self.fired {
            for x in self.var.terms[a.term].shape.feature_points() {
                breaks.push((x - min) / width);
            }
        }
        let (area, moment, _) =
            quadrature::integrate(|u| self.membership(min + width * u), (0.0, 1.0), &breaks);
        if area > 0.0 {
            min + width * (moment / area)
        } else {
            f64::NAN
        }
    }
}

/// The largest x with half the area on its left. Where a gap of zero degree separates two halves every x
/// in it bisects; fuzzylite's sampling lands at the gap's right end, and so does this.
fn rightmost_bisector(pieces: &[crate::exact::Piece]) -> Option<f64> {
    let total: f64 = pieces.iter().map(|p| p.area()).sum();
    if total <= 0.0 {
        return None;
    }
    let half = 0.5 * total;
    let slack = 1e-12 * total;
    let mut left = 0.0;
    for p in pieces {
        let a = p.area();
        if a > 0.0 && left + a > half + slack {
            let need = half - left;
            if need <= 0.0 {
                return Some(p.x0);
            }
            return Some(p.x0 + crate::output::offset_for_area(p, need));
        }
        left += a;
    }
    pieces.last().map(|p| p.x1)
}
