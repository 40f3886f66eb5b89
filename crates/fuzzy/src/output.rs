//! Output variables and defuzzification.

use serde::{Deserialize, Serialize};

use crate::error::{FuzzyError, check_range, finite};
use crate::exact::{Piece, PlTable, PlTerm, for_each_piece};
use crate::membership::{MembershipFunction, MembershipKind};
use crate::norms::{Aggregation, Implication};
use crate::variable::{Term, check_terms};

/// Largest range bound for which the exact centroid integrates `x mu(x)` in `x` itself (`x^2` times the
/// area stays far below f64's limit); larger ranges integrate in the range's unit coordinate.
pub const RAW_MOMENT_LIMIT: f64 = 1e100;

/// Midpoint samples used for centroid-type defuzzifiers when a fired term is not piecewise linear.
pub const DEFAULT_FALLBACK_RESOLUTION: usize = 1000;

/// How the aggregated output fuzzy set becomes one crisp number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Defuzzifier {
    /// Centre of gravity `int x mu / int mu`, computed exactly for piecewise-linear terms.
    #[default]
    Centroid,
    /// The x splitting the area in two halves, exact for piecewise-linear terms.
    Bisector,
    /// Midpoint of the first plateau where the aggregate is maximal (fuzzylite 6's definition: a later
    /// plateau of the same height does not count).
    MeanOfMaximum,
    /// Smallest x where the aggregate is maximal.
    SmallestOfMaximum,
    /// Largest x where the aggregate is maximal.
    LargestOfMaximum,
    /// Firing-strength-weighted average of the fired terms' [centres](MembershipFunction::centre).
    WeightedAverage,
    /// Centroid by the midpoint rule with `resolution` samples over the range (fuzzylite's method).
    SampledCentroid {
        /// Number of samples, >= 1.
        resolution: usize,
    },
}

/// A consequent term with the strength it fired with (after rule weight), in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FiredTerm {
    /// Index of the output term.
    pub term: usize,
    /// Firing strength.
    pub strength: f64,
}

/// An output variable: name, range, named terms, defuzzifier, and the value to report when no rule fired.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawOutput")]
pub struct OutputVariable {
    name: String,
    min: f64,
    max: f64,
    terms: Vec<Term>,
    defuzzifier: Defuzzifier,
    default: Option<f64>,
    fallback_resolution: usize,
    lock_range: bool,
    /// Precomputed linear forms when every term is piecewise linear (derived from the terms, not stored).
    #[serde(skip)]
    table: Option<PlTable>,
}

#[derive(Deserialize)]
struct RawOutput {
    name: String,
    min: f64,
    max: f64,
    terms: Vec<Term>,
    defuzzifier: Defuzzifier,
    default: Option<f64>,
    fallback_resolution: usize,
    #[serde(default)]
    lock_range: bool,
}

impl TryFrom<RawOutput> for OutputVariable {
    type Error = FuzzyError;
    fn try_from(r: RawOutput) -> Result<Self, FuzzyError> {
        Self::new(r.name, r.min, r.max, r.terms)?
            .with_defuzzifier(r.defuzzifier)?
            .with_default(r.default)?
            .with_fallback_resolution(r.fallback_resolution)
            .map(|o| o.with_lock_range(r.lock_range))
    }
}

impl OutputVariable {
    /// An output over `[min, max]` with at least one term (unique names); centroid, no default.
    pub fn new(
        name: impl Into<String>,
        min: f64,
        max: f64,
        terms: Vec<Term>,
    ) -> Result<Self, FuzzyError> {
        check_range("output variable", min, max)?;
        check_terms("output variable terms", &terms)?;
        Ok(Self {
            name: name.into(),
            min,
            max,
            defuzzifier: Defuzzifier::Centroid,
            default: None,
            fallback_resolution: DEFAULT_FALLBACK_RESOLUTION,
            lock_range: false,
            table: pl_table(&terms_of(&terms), min, max),
            terms,
        })
    }

    /// Sets the defuzzifier (a sampled centroid needs a resolution >= 1).
    pub fn with_defuzzifier(mut self, d: Defuzzifier) -> Result<Self, FuzzyError> {
        if let Defuzzifier::SampledCentroid { resolution: 0 } = d {
            return Err(FuzzyError::invalid(
                "defuzzifier",
                "resolution must be >= 1",
            ));
        }
        self.defuzzifier = d;
        Ok(self)
    }

    /// Sets the value reported when no rule fired (finite), or `None` to report `None`.
    pub fn with_default(mut self, default: Option<f64>) -> Result<Self, FuzzyError> {
        if let Some(v) = default {
            finite("output variable", "default", v)?;
        }
        self.default = default;
        Ok(self)
    }

    /// Sets the number of midpoint samples used when a fired term is not piecewise linear (>= 1).
    pub fn with_fallback_resolution(mut self, n: usize) -> Result<Self, FuzzyError> {
        if n == 0 {
            return Err(FuzzyError::invalid(
                "output variable",
                "fallback resolution must be >= 1",
            ));
        }
        self.fallback_resolution = n;
        Ok(self)
    }

    /// With `lock` true, every result (the default included) is clamped to the range (fuzzylite's
    /// `lock-range`). Defuzzified values are always inside the range anyway; this matters for the default.
    pub fn with_lock_range(mut self, lock: bool) -> Self {
        self.lock_range = lock;
        self
    }

    /// True when results are clamped to the range.
    pub fn lock_range(&self) -> bool {
        self.lock_range
    }

    /// The variable's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `(min, max)`.
    pub fn range(&self) -> (f64, f64) {
        (self.min, self.max)
    }

    /// The terms.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// Index of the term called `name`.
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }

    /// The defuzzifier.
    pub fn defuzzifier(&self) -> Defuzzifier {
        self.defuzzifier
    }

    /// The no-rule-fired value.
    pub fn default_value(&self) -> Option<f64> {
        self.default
    }

    /// Samples used when a fired term is not piecewise linear.
    pub fn fallback_resolution(&self) -> usize {
        self.fallback_resolution
    }

    /// The aggregated output fuzzy set of `fired` terms (strengths <= 0 and unknown terms are ignored).
    pub fn aggregate<'a>(
        &'a self,
        fired: &'a [FiredTerm],
        implication: Implication,
        aggregation: Aggregation,
    ) -> AggregatedOutput<'a> {
        AggregatedOutput {
            var: self,
            fired,
            implication,
            aggregation,
        }
    }

    /// Defuzzifies `fired` with the variable's defuzzifier; the default (or `None`) when nothing fired.
    pub fn defuzzify(
        &self,
        fired: &[FiredTerm],
        implication: Implication,
        aggregation: Aggregation,
    ) -> Option<f64> {
        let value = self
            .aggregate(fired, implication, aggregation)
            .defuzzify(self.defuzzifier);
        self.finish(value)
    }

    /// [`defuzzify`](Self::defuzzify) of one merged strength per term (`strengths[term]`, 0 = not fired;
    /// at most 16 terms). The exact centroid over the precomputed table reads the strengths directly; it
    /// is the same computation as through a list of the fired terms, which every other case builds.
    pub(crate) fn defuzzify_merged(
        &self,
        strengths: &[f64],
        implication: Implication,
        aggregation: Aggregation,
    ) -> Option<f64> {
        if let (Some(table), Defuzzifier::Centroid) = (&self.table, self.defuzzifier) {
            let mut m = Moments::new(self.range());
            if m.is_raw() {
                table.for_each_piece(strengths, implication, aggregation, |p| m.add_raw(p));
            } else {
                table.for_each_piece(strengths, implication, aggregation, |p| m.add(p));
            }
            if let Some(c) = m.centroid() {
                return self.finish(Some(c.clamp(self.min, self.max)));
            }
        }
        let mut fired = [FiredTerm {
            term: 0,
            strength: 0.0,
        }; 16];
        let mut n = 0;
        for (term, &strength) in strengths.iter().enumerate() {
            if strength > 0.0 {
                fired[n] = FiredTerm { term, strength };
                n += 1;
            }
        }
        self.defuzzify(&fired[..n], implication, aggregation)
    }

    /// A defuzzified value, or the default when there is none; clamped to the range with lock-range.
    fn finish(&self, value: Option<f64>) -> Option<f64> {
        value.or(self.default).map(|v| {
            if self.lock_range {
                v.clamp(self.min, self.max)
            } else {
                v
            }
        })
    }
}

/// The aggregated output fuzzy set of some fired terms, ready to be defuzzified.
///
/// Every method returns `None` when no term fired with positive strength (or, for area-based ones, the
/// aggregate has zero area and no singleton fired).
#[derive(Debug, Clone, Copy)]
pub struct AggregatedOutput<'a> {
    var: &'a OutputVariable,
    fired: &'a [FiredTerm],
    implication: Implication,
    aggregation: Aggregation,
}

impl AggregatedOutput<'_> {
    fn active(&self) -> impl Iterator<Item = (&MembershipFunction, f64)> + '_ {
        self.fired
            .iter()
            .filter(|f| f.strength > 0.0)
            .filter_map(|f| self.var.terms.get(f.term).map(|t| (&t.mf, f.strength)))
    }

    /// True when some term fired.
    pub fn any_fired(&self) -> bool {
        self.active().next().is_some()
    }

    /// True when every fired term is piecewise linear, so the exact methods apply.
    pub fn is_piecewise_linear(&self) -> bool {
        self.active().all(|(mf, _)| mf.is_piecewise_linear())
    }

    /// The aggregated degree at `x`.
    pub fn degree(&self, x: f64) -> f64 {
        let mut acc: f64 = 0.0;
        for (mf, s) in self.active() {
            let d = self.implication.apply(s, mf.degree(x));
            acc = match self.aggregation {
                Aggregation::Max => acc.max(d),
                Aggregation::Sum => acc + d,
                Aggregation::BoundedSum => (acc + d).min(1.0),
            };
        }
        acc
    }

    /// Calls `f` on every linear piece of the aggregate over the output range, in increasing x; `false` (and
    /// no call) when a fired term is not piecewise linear. Pieces where the aggregate is 0 may be skipped.
    pub fn for_each_piece(&self, f: impl FnMut(Piece)) -> bool {
        if let Some(table) = &self.var.table {
            return self.table_pieces(table, f);
        }
        self.generic_pieces(f)
    }

    /// Aggregation straight from the fired terms' vertices.
    fn generic_pieces(&self, f: impl FnMut(Piece)) -> bool {
        let mut stack = [PlTerm::EMPTY; 8];
        let mut heap = Vec::new();
        let mut n = 0;
        for (mf, s) in self.active() {
            let Some(v) = mf.vertices() else {
                return false;
            };
            let t = PlTerm::new(v, s);
            if n < stack.len() {
                stack[n] = t;
            } else {
                if n == stack.len() {
                    heap.extend_from_slice(&stack);
                }
                heap.push(t);
            }
            n += 1;
        }
        let terms: &[PlTerm<'_>] = if n <= stack.len() { &stack[..n] } else { &heap };
        for_each_piece(
            terms,
            self.var.range(),
            self.implication,
            self.aggregation,
            f,
        );
        true
    }

    /// Aggregation through the variable's precomputed table: one strength per term (merged entries only; a
    /// term fired twice, as with min implication and sum aggregation, goes through the general path).
    fn table_pieces(&self, table: &PlTable, f: impl FnMut(Piece)) -> bool {
        let n = self.var.terms.len();
        let mut stack = [0.0; 16];
        let mut heap = Vec::new();
        let strengths: &mut [f64] = if n <= stack.len() {
            &mut stack[..n]
        } else {
            heap.resize(n, 0.0);
            &mut heap[..]
        };
        for fired in self.fired.iter().filter(|f| f.strength > 0.0 && f.term < n) {
            if strengths[fired.term] > 0.0 {
                return self.generic_pieces(f);
            }
            strengths[fired.term] = fired.strength;
        }
        table.for_each_piece(strengths, self.implication, self.aggregation, f);
        true
    }

    /// The pieces of the aggregate (see [`for_each_piece`](Self::for_each_piece)), `None` if not piecewise linear.
    pub fn pieces(&self) -> Option<Vec<Piece>> {
        let mut out = Vec::new();
        self.for_each_piece(|p| out.push(p)).then_some(out)
    }

    /// `(int mu dx, int x mu dx)` over the range, exact; `None` if not piecewise linear.
    pub fn exact_area_and_moment(&self) -> Option<(f64, f64)> {
        let (mut area, mut moment) = (0.0, 0.0);
        self.for_each_piece(|p| {
            area += p.area();
            moment += p.moment();
        })
        .then_some((area, moment))
    }

    /// Defuzzifies with `d`.
    pub fn defuzzify(&self, d: Defuzzifier) -> Option<f64> {
        match d {
            Defuzzifier::Centroid => self.centroid(),
            Defuzzifier::Bisector => self.bisector(),
            Defuzzifier::MeanOfMaximum => self.first_plateau().map(|(lo, hi)| 0.5 * (lo + hi)),
            Defuzzifier::SmallestOfMaximum => self.maxima().map(|m| m.0),
            Defuzzifier::LargestOfMaximum => self.maxima().map(|m| m.1),
            Defuzzifier::WeightedAverage => self.weighted_average(),
            Defuzzifier::SampledCentroid { resolution } => self.sampled_centroid(resolution),
        }
    }

    /// Centroid: exact for piecewise-linear terms, otherwise the midpoint rule with the variable's fallback
    /// resolution. A zero-area aggregate of fired singletons gives their strength-weighted mean.
    ///
    /// Beyond [`RAW_MOMENT_LIMIT`] the integrals are taken in the range's unit coordinate
    /// `u = (x - min) / (max - min)`, so they cannot overflow (`x^2` passes f64's limit near 1e154); below it
    /// in `x` itself, which keeps results bit-identical to the plain formula.
    pub fn centroid(&self) -> Option<f64> {
        let mut m = Moments::new(self.var.range());
        if !self.for_each_piece(|p| m.add(p)) {
            return self.sampled_centroid(self.var.fallback_resolution);
        }
        match m.centroid() {
            Some(c) => Some(self.clamp(c)),
            None => self.point_masses().map(|(mean, _, _)| mean),
        }
    }

    /// Bisector of area: exact for piecewise-linear terms, otherwise sampled.
    pub fn bisector(&self) -> Option<f64> {
        let Some(pieces) = self.pieces() else {
            return self
                .sampled(self.var.fallback_resolution, true)
                .and_then(|s| s.bisector);
        };
        let total: f64 = pieces.iter().map(Piece::area).sum();
        if total <= 0.0 {
            return self.point_masses().map(|(mean, _, _)| mean);
        }
        let mut left = 0.5 * total;
        for p in &pieces {
            let a = p.area();
            if a >= left && a > 0.0 {
                return Some(self.clamp(p.x0 + offset_for_area(p, left)));
            }
            left -= a;
        }
        pieces.last().map(|p| p.x1)
    }

    /// `(smallest, largest)` x where the aggregate is maximal: exact for piecewise-linear terms (relative
    /// tolerance 1e-12 on the maximum), otherwise sampled.
    pub fn maxima(&self) -> Option<(f64, f64)> {
        let Some(pieces) = self.pieces() else {
            return self
                .sampled(self.var.fallback_resolution, false)
                .and_then(|s| s.maxima);
        };
        let top = pieces.iter().map(|p| p.m0.max(p.m1)).fold(0.0, f64::max);
        if top <= 0.0 {
            return self.point_masses().map(|(_, lo, hi)| (lo, hi));
        }
        let tol = top * 1e-12;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for p in &pieces {
            if p.m0 >= top - tol {
                lo = lo.min(p.x0);
                hi = hi.max(p.x0);
            }
            if p.m1 >= top - tol {
                lo = lo.min(p.x1);
                hi = hi.max(p.x1);
            }
        }
        Some((lo, hi))
    }

    /// `(start, end)` of the first (smallest-x) interval where the aggregate is maximal: exact for
    /// piecewise-linear terms (relative tolerance 1e-12 on the maximum), otherwise sampled.
    pub fn first_plateau(&self) -> Option<(f64, f64)> {
        let Some(pieces) = self.pieces() else {
            return self
                .sampled(self.var.fallback_resolution, false)
                .and_then(|s| s.first_plateau);
        };
        let top = pieces.iter().map(|p| p.m0.max(p.m1)).fold(0.0, f64::max);
        if top <= 0.0 {
            return self.point_masses().map(|(_, lo, _)| (lo, lo));
        }
        let at_top = |m: f64| m >= top * (1.0 - 1e-12);
        let mut plateau: Option<(f64, f64)> = None;
        for p in &pieces {
            match plateau {
                None if at_top(p.m0) && at_top(p.m1) => plateau = Some((p.x0, p.x1)),
                None if at_top(p.m0) => return Some((p.x0, p.x0)),
                None if at_top(p.m1) => plateau = Some((p.x1, p.x1)),
                None => {}
                Some((lo, hi)) if at_top(p.m0) && at_top(p.m1) && p.x0 <= hi => {
                    plateau = Some((lo, p.x1));
                }
                Some(_) => break,
            }
        }
        plateau
    }

    /// Strength-weighted average of the fired terms' centres.
    pub fn weighted_average(&self) -> Option<f64> {
        let (mut w, mut wx) = (0.0, 0.0);
        for (mf, s) in self.active() {
            w += s;
            wx += s * mf.centre();
        }
        (w > 0.0).then(|| self.clamp(wx / w))
    }

    /// Centroid by the midpoint rule: `resolution` samples at `min + (i + 1/2) h`, `h = (max - min) / resolution`.
    pub fn sampled_centroid(&self, resolution: usize) -> Option<f64> {
        self.sampled(resolution, false).and_then(|s| s.centroid)
    }

    /// Midpoint-rule statistics in one pass (and a second one for the bisector), without storing the
    /// samples, so a huge resolution costs time but no memory.
    fn sampled(&self, resolution: usize, with_bisector: bool) -> Option<SampledStats> {
        if resolution == 0 || !self.any_fired() {
            return None;
        }
        let (min, max) = self.var.range();
        let h = (max - min) / resolution as f64;
        let x_at = |i: usize| min + (i as f64 + 0.5) * h;
        let (mut area, mut moment, mut top) = (0.0, 0.0, 0.0f64);
        let (mut first, mut last) = (0, 0);
        // End of the first plateau at the running maximum, and whether the scan is still on it.
        let (mut plateau_end, mut on_plateau) = (0, false);
        for i in 0..resolution {
            let x = x_at(i);
            let mu = self.degree(x);
            area += mu;
            moment += x * mu;
            if mu > top {
                (top, first, last, plateau_end, on_plateau) = (mu, i, i, i, true);
            } else if mu == top {
                last = i;
                if on_plateau {
                    plateau_end = i;
                }
            } else {
                on_plateau = false;
            }
        }
        if area <= 0.0 {
            let pm = self.point_masses()?;
            return Some(SampledStats {
                centroid: Some(pm.0),
                bisector: Some(pm.0),
                maxima: Some((pm.1, pm.2)),
                first_plateau: Some((pm.1, pm.1)),
            });
        }
        let mut bisector = None;
        if with_bisector {
            let mut half = 0.5 * area;
            for i in 0..resolution {
                let mu = self.degree(x_at(i));
                if mu >= half && mu > 0.0 {
                    bisector = Some(self.clamp(x_at(i) - 0.5 * h + h * half / mu));
                    break;
                }
                half -= mu;
            }
        }
        Some(SampledStats {
            centroid: Some(self.clamp(moment / area)),
            bisector,
            maxima: Some((x_at(first), x_at(last))),
            first_plateau: Some((x_at(first), x_at(plateau_end))),
        })
    }

    /// Fired singletons as point masses: `(weighted mean, smallest heaviest, largest heaviest)`.
    fn point_masses(&self) -> Option<(f64, f64, f64)> {
        let (min, max) = self.var.range();
        let (mut w, mut wx, mut top) = (0.0, 0.0, 0.0f64);
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (mf, s) in self.active() {
            let MembershipKind::Singleton { x } = *mf.kind() else {
                continue;
            };
            if !(min..=max).contains(&x) {
                continue;
            }
            let m = self.implication.apply(s, mf.height());
            w += m;
            wx += m * x;
            if m > top {
                top = m;
                lo = x;
                hi = x;
            } else if m == top {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
        (w > 0.0).then(|| (self.clamp(wx / w), lo, hi))
    }

    fn clamp(&self, x: f64) -> f64 {
        x.clamp(self.var.min, self.var.max)
    }
}

struct SampledStats {
    centroid: Option<f64>,
    bisector: Option<f64>,
    maxima: Option<(f64, f64)>,
    first_plateau: Option<(f64, f64)>,
}

/// `int mu` and `int u mu` summed piece by piece, `u` being `x` itself up to [`RAW_MOMENT_LIMIT`] and the
/// range's unit coordinate `(x - min) / (max - min)` beyond (so the moment cannot overflow).
struct Moments {
    origin: f64,
    width: f64,
    area: f64,
    moment: f64,
}

impl Moments {
    fn new((min, max): (f64, f64)) -> Self {
        let (origin, width) = if min.abs().max(max.abs()) > RAW_MOMENT_LIMIT {
            (min, max - min)
        } else {
            (0.0, 1.0)
        };
        Self {
            origin,
            width,
            area: 0.0,
            moment: 0.0,
        }
    }

    /// True when pieces are integrated in `x` itself (no change of coordinate).
    #[inline]
    fn is_raw(&self) -> bool {
        self.width == 1.0 && self.origin == 0.0
    }

    /// [`add`](Self::add) when [`is_raw`](Self::is_raw).
    #[inline]
    fn add_raw(&mut self, p: Piece) {
        self.area += p.area();
        self.moment += p.moment();
    }

    #[inline]
    fn add(&mut self, p: Piece) {
        let p = if self.is_raw() {
            p
        } else {
            Piece {
                x0: (p.x0 - self.origin) / self.width,
                x1: (p.x1 - self.origin) / self.width,
                ..p
            }
        };
        self.area += p.area();
        self.moment += p.moment();
    }

    /// The centroid in `x` (not clamped), when the area is positive.
    fn centroid(&self) -> Option<f64> {
        (self.area > 0.0).then(|| self.origin + self.width * (self.moment / self.area))
    }
}

/// Distance s from `p.x0` where the area under the piece reaches `target` (0 < target <= area).
pub(crate) fn offset_for_area(p: &Piece, target: f64) -> f64 {
    let h = p.x1 - p.x0;
    let slope = (p.m1 - p.m0) / h;
    // m0 s + slope s^2 / 2 = target, solved in the cancellation-free form.
    let disc = (p.m0 * p.m0 + 2.0 * slope * target).max(0.0);
    let denom = p.m0 + disc.sqrt();
    if denom > 0.0 {
        (2.0 * target / denom).min(h)
    } else {
        h
    }
}

fn terms_of(terms: &[Term]) -> Vec<&MembershipFunction> {
    terms.iter().map(|t| &t.mf).collect()
}

/// The precomputed table when every term is piecewise linear.
fn pl_table(mfs: &[&MembershipFunction], min: f64, max: f64) -> Option<PlTable> {
    let vertices: Option<Vec<_>> = mfs.iter().map(|m| m.vertices()).collect();
    vertices.map(|v| PlTable::new(&v, (min, max)))
}
