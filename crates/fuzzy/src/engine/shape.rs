//! Every fuzzylite 6 term, with fuzzylite's formulas and tolerant comparisons.

use crate::error::FuzzyError;
use crate::membership::MembershipFunction;
use crate::tolerance::{is_eq, is_ge, is_gt, is_le, is_lt, scale};

use super::function::Formula;

/// The shape of a term: fuzzylite's term classes with their parameters (the height is kept beside it, in
/// [`EngineTerm`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// `1 / (1 + |(x - center) / width|^(2 slope))`.
    Bell {
        /// Centre.
        center: f64,
        /// Width (non-zero).
        width: f64,
        /// Slope.
        slope: f64,
    },
    /// 1 from `start` towards `direction` (`direction > start`: for `x >= start`), 0 elsewhere.
    Binary {
        /// The step.
        start: f64,
        /// Which side is 1.
        direction: f64,
    },
    /// `(end - inflection) / (2 end - inflection - x)` below `end` (increasing when `inflection <= end`),
    /// 1 beyond; mirrored when decreasing.
    Concave {
        /// Point of degree 0.5.
        inflection: f64,
        /// Point of degree 1.
        end: f64,
    },
    /// The constant `value` whatever `x` (a zero-order Takagi-Sugeno output).
    Constant {
        /// The value.
        value: f64,
    },
    /// `0.5 (1 + cos(2 pi (x - center) / width))` on `[center - width/2, center + width/2]`.
    Cosine {
        /// Centre.
        center: f64,
        /// Width (> 0).
        width: f64,
    },
    /// Linear interpolation between `(x, y)` points sorted by x, constant beyond the ends.
    Discrete {
        /// The points.
        points: Vec<(f64, f64)>,
    },
    /// An expression of the engine's variables and of `x`.
    Function(Box<Formula>),
    /// `exp(-(x - mean)^2 / (2 sd^2))`.
    Gaussian {
        /// Mean.
        mean: f64,
        /// Standard deviation (non-zero).
        sd: f64,
    },
    /// A Gaussian left of `mean_a`, 1 between the means, a Gaussian right of `mean_b`.
    GaussianProduct {
        /// Left mean.
        mean_a: f64,
        /// Left standard deviation.
        sd_a: f64,
        /// Right mean.
        mean_b: f64,
        /// Right standard deviation.
        sd_b: f64,
    },
    /// `c_0 x_0 + ... + c_{n-1} x_{n-1} (+ c_n)` of the engine's input values (first-order Takagi-Sugeno).
    Linear {
        /// One coefficient per input, and an optional constant.
        coefficients: Vec<f64>,
    },
    /// An S-shape rising from `bottom_left` to `top_left` times a Z-shape falling from `top_right` to
    /// `bottom_right`.
    PiShape {
        /// Foot of the rise.
        bottom_left: f64,
        /// Top of the rise.
        top_left: f64,
        /// Top of the fall.
        top_right: f64,
        /// Foot of the fall.
        bottom_right: f64,
    },
    /// Linear from 0 at `start` to 1 at `end` (either order), constant beyond.
    Ramp {
        /// Degree 0.
        start: f64,
        /// Degree 1.
        end: f64,
    },
    /// 1 on `[start, end]`, 0 elsewhere.
    Rectangle {
        /// Left edge.
        start: f64,
        /// Right edge.
        end: f64,
    },
    /// `1 / (1 + exp(-slope (x - inflection)))`.
    Sigmoid {
        /// Point of degree 0.5.
        inflection: f64,
        /// Steepness.
        slope: f64,
    },
    /// `|s(x; left, rising) - s(x; right, falling)|` of two sigmoids.
    SigmoidDifference {
        /// Inflection of the first sigmoid.
        left: f64,
        /// Slope of the first sigmoid.
        rising: f64,
        /// Slope of the second sigmoid.
        falling: f64,
        /// Inflection of the second sigmoid.
        right: f64,
    },
    /// `s(x; left, rising) s(x; right, falling)` of two sigmoids.
    SigmoidProduct {
        /// Inflection of the first sigmoid.
        left: f64,
        /// Slope of the first sigmoid.
        rising: f64,
        /// Slope of the second sigmoid.
        falling: f64,
        /// Inflection of the second sigmoid.
        right: f64,
    },
    /// `exp(-|10 (x - center) / width|)`.
    Spike {
        /// Centre.
        center: f64,
        /// Width (non-zero).
        width: f64,
    },
    /// Smooth (quadratic) step from 0 at `start` to 1 at `end`.
    SShape {
        /// Degree 0.
        start: f64,
        /// Degree 1.
        end: f64,
    },
    /// 0 outside `[a, d]`, 1 on `[b, c]`, linear flanks (`a = -inf` or `d = inf` open a side).
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// 0 outside `[a, c]`, 1 at `b`, linear flanks (`a = -inf` or `c = inf` open a side).
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// Smooth (quadratic) step from 1 at `start` to 0 at `end`.
    ZShape {
        /// Degree 1.
        start: f64,
        /// Degree 0.
        end: f64,
    },
}

/// The values a term may read besides `x`: the engine's input values (after lock-range) and output values.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// Input values, in the engine's order.
    pub inputs: &'a [f64],
    /// Output values (the last defuzzified ones), in the engine's order.
    pub outputs: &'a [f64],
}

impl Context<'_> {
    /// No variables: for terms that do not read any.
    pub const EMPTY: Context<'static> = Context {
        inputs: &[],
        outputs: &[],
    };
}

/// A named term: a shape scaled by a height (ignored by `Constant`, `Linear` and `Function`, as in fuzzylite).
#[derive(Debug, Clone, PartialEq)]
pub struct EngineTerm {
    /// The term's name.
    pub name: String,
    /// Its shape.
    pub shape: Shape,
    /// Its height (1 by default).
    pub height: f64,
}

fn sigmoid(x: f64, inflection: f64, slope: f64) -> f64 {
    1.0 / (1.0 + (-slope * (x - inflection)).exp())
}

fn s_rise(x: f64, start: f64, end: f64) -> f64 {
    if is_le(x, start) {
        0.0
    } else if is_le(x, 0.5 * (start + end)) {
        2.0 * ((x - start) / (end - start)).powi(2)
    } else if is_lt(x, end) {
        1.0 - 2.0 * ((x - end) / (end - start)).powi(2)
    } else {
        1.0
    }
}

fn z_fall(x: f64, start: f64, end: f64) -> f64 {
    if is_le(x, start) {
        1.0
    } else if is_le(x, 0.5 * (start + end)) {
        1.0 - 2.0 * ((x - start) / (end - start)).powi(2)
    } else if is_lt(x, end) {
        2.0 * ((x - end) / (end - start)).powi(2)
    } else {
        0.0
    }
}

// The shapes below take the height `h` and apply it where fuzzylite's formula does (`h * (x - a) / (b - a)`
// is `(h * (x - a)) / (b - a)` in C++), so that a height other than 1 rounds as in fuzzylite.

fn triangle(x: f64, a: f64, b: f64, c: f64, h: f64) -> f64 {
    if is_lt(x, a) || is_gt(x, c) {
        h * 0.0
    } else if is_eq(x, b) {
        h
    } else if is_lt(x, b) {
        if a == f64::NEG_INFINITY {
            h
        } else {
            h * (x - a) / (b - a)
        }
    } else if c == f64::INFINITY {
        h
    } else {
        h * (c - x) / (c - b)
    }
}

fn trapezoid(x: f64, a: f64, b: f64, c: f64, d: f64, h: f64) -> f64 {
    if is_lt(x, a) || is_gt(x, d) {
        h * 0.0
    } else if is_lt(x, b) {
        if a == f64::NEG_INFINITY {
            h
        } else {
            h * ((x - a) / (b - a)).min(1.0)
        }
    } else if is_le(x, c) {
        h
    } else if is_lt(x, d) {
        if d == f64::INFINITY {
            h
        } else {
            h * (d - x) / (d - c)
        }
    } else if d == f64::INFINITY {
        h
    } else {
        h * 0.0
    }
}

fn ramp(x: f64, start: f64, end: f64, h: f64) -> f64 {
    if is_eq(start, end) {
        h * 0.0
    } else if is_lt(start, end) {
        if is_le(x, start) {
            h * 0.0
        } else if is_ge(x, end) {
            h
        } else {
            h * (x - start) / (end - start)
        }
    } else if is_ge(x, start) {
        h * 0.0
    } else if is_le(x, end) {
        h
    } else {
        h * (start - x) / (start - end)
    }
}

fn concave(x: f64, inflection: f64, end: f64, h: f64) -> f64 {
    if is_le(inflection, end) {
        if is_lt(x, end) {
            return h * (end - inflection) / (2.0 * end - inflection - x);
        }
    } else if is_gt(x, end) {
        return h * (inflection - end) / (inflection - 2.0 * end + x);
    }
    h
}

fn discrete(x: f64, points: &[(f64, f64)]) -> f64 {
    let (first, last) = (points[0], points[points.len() - 1]);
    if points.len() == 1 || is_le(x, first.0) {
        return first.1;
    }
    if is_ge(x, last.0) {
        return last.1;
    }
    // fuzzylite's binary searches: the first point at or after x (a `lower_bound`, compared exactly) gives
    // its y when x is tolerantly equal to it; otherwise x interpolates between that point's predecessor and
    // the first point after x (an `upper_bound`). Between two points of one x (a jump) the later one's
    // predecessor is the earlier, so a point just past a jump reads the jump's upper end.
    let lower = points.partition_point(|p| p.0 < x);
    if is_eq(x, points[lower].0) {
        return points[lower].1;
    }
    let upper = points.partition_point(|p| p.0 <= x);
    let (lo, hi) = (points[lower - 1], points[upper]);
    scale(x, lo.0, hi.0, lo.1, hi.1)
}

fn linear(coefficients: &[f64], inputs: &[f64]) -> f64 {
    let mut sum: f64 = coefficients.iter().zip(inputs).map(|(c, v)| c * v).sum();
    if coefficients.len() > inputs.len() {
        sum += coefficients[coefficients.len() - 1];
    }
    sum
}

impl Shape {
    /// The shape's value at `x` with height `h` (which the value terms `Constant`, `Linear` and
    /// `Function` ignore), with the height applied where fuzzylite's expression applies it.
    fn membership_with_height(&self, x: f64, h: f64, ctx: Context<'_>) -> f64 {
        use std::f64::consts::PI;
        match self {
            Self::Bell {
                center,
                width,
                slope,
            } => h * (1.0 / (1.0 + ((x - center) / width).abs().powf(2.0 * slope))),
            Self::Binary { start, direction } => {
                let on = (direction > start && is_ge(x, *start))
                    || (direction < start && is_le(x, *start));
                h * f64::from(u8::from(on))
            }
            Self::Concave { inflection, end } => concave(x, *inflection, *end, h),
            Self::Constant { value } => *value,
            Self::Cosine { center, width } => {
                if is_lt(x, center - 0.5 * width) || is_gt(x, center + 0.5 * width) {
                    h * 0.0
                } else {
                    h * 0.5 * (1.0 + (2.0 / width * PI * (x - center)).cos())
                }
            }
            Self::Discrete { points } => h * discrete(x, points),
            Self::Function(f) => f.evaluate(x, ctx),
            Self::Gaussian { mean, sd } => h * (-(x - mean) * (x - mean) / (2.0 * sd * sd)).exp(),
            Self::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => {
                let a = if is_lt(x, *mean_a) {
                    (-(x - mean_a) * (x - mean_a) / (2.0 * sd_a * sd_a)).exp()
                } else {
                    1.0
                };
                let b = if is_gt(x, *mean_b) {
                    (-(x - mean_b) * (x - mean_b) / (2.0 * sd_b * sd_b)).exp()
                } else {
                    1.0
                };
                h * a * b
            }
            Self::Linear { coefficients } => linear(coefficients, ctx.inputs),
            Self::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => h * s_rise(x, *bottom_left, *top_left) * z_fall(x, *top_right, *bottom_right),
            Self::Ramp { start, end } => ramp(x, *start, *end, h),
            Self::Rectangle { start, end } => {
                h * f64::from(u8::from(!(is_lt(x, *start) || is_gt(x, *end))))
            }
            Self::Sigmoid { inflection, slope } => h / (1.0 + (-slope * (x - inflection)).exp()),
            Self::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            } => h * (sigmoid(x, *left, *rising) - sigmoid(x, *right, *falling)).abs(),
            Self::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => {
                // fuzzylite's expression, `h / (a b)`, not the product of the two sigmoids: the two round
                // differently in the last bit, which a Hamacher sum or a Tsukamoto inverse can amplify.
                let a = 1.0 + (-rising * (x - left)).exp();
                let b = 1.0 + (-falling * (x - right)).exp();
                h / (a * b)
            }
            Self::Spike { center, width } => h * (-(10.0 / width * (x - center)).abs()).exp(),
            Self::SShape { start, end } => h * s_rise(x, *start, *end),
            Self::Trapezoid { a, b, c, d } => trapezoid(x, *a, *b, *c, *d, h),
            Self::Triangle { a, b, c } => triangle(x, *a, *b, *c, h),
            Self::ZShape { start, end } => h * z_fall(x, *start, *end),
        }
    }

    /// True for the terms whose value does not depend on `x` through a shape (Takagi-Sugeno consequents).
    pub fn ignores_height(&self) -> bool {
        matches!(
            self,
            Self::Constant { .. } | Self::Linear { .. } | Self::Function(_)
        )
    }

    /// True for the terms fuzzylite treats as monotonic in Tsukamoto inference.
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self,
            Self::Concave { .. }
                | Self::Ramp { .. }
                | Self::Sigmoid { .. }
                | Self::SShape { .. }
                | Self::ZShape { .. }
        )
    }

    /// Points where the shape has a kink, a peak or changes formula: where quadrature should split.
    pub fn feature_points(&self) -> Vec<f64> {
        match self {
            Self::Bell { center, .. } | Self::Spike { center, .. } => vec![*center],
            Self::Binary { start, .. } => vec![*start],
            Self::Concave { end, .. } => vec![*end],
            Self::Cosine { center, width } => {
                vec![center - 0.5 * width, *center, center + 0.5 * width]
            }
            Self::Discrete { points } => points.iter().map(|p| p.0).collect(),
            Self::Gaussian { mean, .. } => vec![*mean],
            Self::GaussianProduct { mean_a, mean_b, .. } => vec![*mean_a, *mean_b],
            Self::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => vec![
                *bottom_left,
                0.5 * (bottom_left + top_left),
                *top_left,
                *top_right,
                0.5 * (top_right + bottom_right),
                *bottom_right,
            ],
            Self::Ramp { start, end } | Self::Rectangle { start, end } => vec![*start, *end],
            Self::SShape { start, end } | Self::ZShape { start, end } => {
                vec![*start, 0.5 * (start + end), *end]
            }
            Self::Sigmoid { inflection, .. } => vec![*inflection],
            Self::SigmoidDifference { left, right, .. }
            | Self::SigmoidProduct { left, right, .. } => {
                vec![*left, *right]
            }
            Self::Trapezoid { a, b, c, d } => vec![*a, *b, *c, *d],
            Self::Triangle { a, b, c } => vec![*a, *b, *c],
            Self::Constant { .. } | Self::Function(_) | Self::Linear { .. } => Vec::new(),
        }
    }

    /// fuzzylite's class name, as written in FLL.
    pub fn class_name(&self) -> &'static str {
        match self {
            Self::Bell { .. } => "Bell",
            Self::Binary { .. } => "Binary",
            Self::Concave { .. } => "Concave",
            Self::Constant { .. } => "Constant",
            Self::Cosine { .. } => "Cosine",
            Self::Discrete { .. } => "Discrete",
            Self::Function(_) => "Function",
            Self::Gaussian { .. } => "Gaussian",
            Self::GaussianProduct { .. } => "GaussianProduct",
            Self::Linear { .. } => "Linear",
            Self::PiShape { .. } => "PiShape",
            Self::Ramp { .. } => "Ramp",
            Self::Rectangle { .. } => "Rectangle",
            Self::Sigmoid { .. } => "Sigmoid",
            Self::SigmoidDifference { .. } => "SigmoidDifference",
            Self::SigmoidProduct { .. } => "SigmoidProduct",
            Self::Spike { .. } => "Spike",
            Self::SShape { .. } => "SShape",
            Self::Trapezoid { .. } => "Trapezoid",
            Self::Triangle { .. } => "Triangle",
            Self::ZShape { .. } => "ZShape",
        }
    }
}

impl EngineTerm {
    /// A term of height 1; fails on parameters for which fuzzylite's formula would give NaN at some finite
    /// `x` (a zero width or standard deviation, unsorted discrete points, NaN anywhere).
    pub fn new(name: impl Into<String>, shape: Shape) -> Result<Self, FuzzyError> {
        validate(&shape)?;
        Ok(Self {
            name: name.into(),
            shape,
            height: 1.0,
        })
    }

    /// The same term scaled by a finite `height`.
    pub fn with_height(mut self, height: f64) -> Result<Self, FuzzyError> {
        crate::error::finite(self.shape.class_name(), "height", height)?;
        self.height = height;
        Ok(self)
    }

    /// The degree at `x` (fuzzylite's `membership`); NaN `x` gives NaN, as in fuzzylite.
    #[inline]
    pub fn membership(&self, x: f64, ctx: Context<'_>) -> f64 {
        if x.is_nan() && !self.shape.ignores_height() {
            return f64::NAN;
        }
        self.shape.membership_with_height(x, self.height, ctx)
    }

    /// The x where a monotonic term reaches `w` (fuzzylite's `tsukamoto`); other terms give
    /// `membership(w)`, as fuzzylite does.
    pub fn tsukamoto(&self, w: f64, (min, max): (f64, f64), ctx: Context<'_>) -> f64 {
        match &self.shape {
            Shape::Ramp { start, end } => scale(w, 0.0, 1.0, *start, *end),
            Shape::Sigmoid { inflection, slope } => {
                let rising = is_ge(*slope, 0.0);
                if is_eq(w, 1.0) {
                    if rising { max } else { min }
                } else if is_eq(w, 0.0) {
                    if rising { min } else { max }
                } else {
                    inflection + (1.0 / w - 1.0).ln() / -slope
                }
            }
            Shape::SShape { start, end } => {
                let d = end - start;
                let a = start + (0.5 * w * d * d).sqrt();
                let b = end + (-0.5 * (w - 1.0) * d * d).sqrt();
                self.closer_inverse(w, a, b, ctx)
            }
            Shape::ZShape { start, end } => {
                let d = end - start;
                let a = start + (-0.5 * (w - 1.0) * d * d).sqrt();
                let b = end + (0.5 * w * d * d).sqrt();
                self.closer_inverse(w, a, b, ctx)
            }
            Shape::Concave { inflection, end } => {
                (inflection - end) / self.membership(w, ctx) + 2.0 * end - inflection
            }
            _ => self.membership(w, ctx),
        }
    }

    /// Of two candidate inverses, the one whose degree is closer to `w` (ties to the second).
    fn closer_inverse(&self, w: f64, a: f64, b: f64, ctx: Context<'_>) -> f64 {
        if (w - self.membership(a, ctx)).abs() < (w - self.membership(b, ctx)).abs() {
            a
        } else {
            b
        }
    }

    /// The term as a piecewise-linear [`MembershipFunction`] when it is one over `range` (triangles,
    /// trapezoids, rectangles, ramps, discrete points, binary steps, constants in [0, 1]), for the exact
    /// integration; `None` otherwise.
    pub fn piecewise_linear(&self, (min, max): (f64, f64)) -> Option<MembershipFunction> {
        let pts = self.vertices(min, max)?;
        if self.height <= 0.0 || self.height > 1.0 {
            return None;
        }
        let peak = pts.iter().map(|p| p.1).fold(0.0, f64::max);
        if peak <= 0.0 || pts.iter().any(|p| !(0.0..=1.0).contains(&p.1)) {
            return None;
        }
        MembershipFunction::polyline(pts)
            .ok()?
            .with_height(self.height)
            .ok()
    }

    /// Unit-height vertices over `[min, max]` of the piecewise-linear shapes.
    fn vertices(&self, min: f64, max: f64) -> Option<Vec<(f64, f64)>> {
        let clamp = |x: f64| x.clamp(min, max);
        Some(match &self.shape {
            Shape::Triangle { a, b, c } => open_ends(&[(*a, 0.0), (*b, 1.0), (*c, 0.0)], min, max),
            Shape::Trapezoid { a, b, c, d } => {
                open_ends(&[(*a, 0.0), (*b, 1.0), (*c, 1.0), (*d, 0.0)], min, max)
            }
            Shape::Rectangle { start, end } => vec![
                (clamp(*start), 0.0),
                (clamp(*start), 1.0),
                (clamp(*end), 1.0),
                (clamp(*end), 0.0),
            ],
            Shape::Ramp { start, end } if start < end => vec![(*start, 0.0), (*end, 1.0)],
            Shape::Ramp { start, end } if start > end => vec![(*end, 1.0), (*start, 0.0)],
            Shape::Discrete { points } => points.clone(),
            Shape::Binary { start, direction } if direction > start => {
                vec![(clamp(*start), 0.0), (clamp(*start), 1.0)]
            }
            Shape::Binary { start, direction } if direction < start => {
                vec![(clamp(*start), 1.0), (clamp(*start), 0.0)]
            }
            _ => return None,
        })
    }
}

/// Vertices of a triangle or trapezoid whose feet may be infinite: an infinite foot becomes a flat 1 up to
/// the range's end (fuzzylite returns 1 there).
fn open_ends(pts: &[(f64, f64)], min: f64, max: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(pts.len());
    for &(x, y) in pts {
        if x == f64::NEG_INFINITY {
            out.push((min.min(pts[1].0), 1.0));
        } else if x == f64::INFINITY {
            out.push((max.max(pts[pts.len() - 2].0), 1.0));
        } else {
            out.push((x, y));
        }
    }
    out
}

fn nonzero(what: &str, name: &str, v: f64) -> Result<(), FuzzyError> {
    crate::error::finite(what, name, v)?;
    if v == 0.0 {
        return Err(FuzzyError::invalid(
            what,
            format!("`{name}` must be non-zero"),
        ));
    }
    Ok(())
}

fn all_finite(what: &str, values: &[(&str, f64)]) -> Result<(), FuzzyError> {
    for (name, v) in values {
        crate::error::finite(what, name, *v)?;
    }
    Ok(())
}

fn not_nan(what: &str, values: &[(&str, f64)]) -> Result<(), FuzzyError> {
    for (name, v) in values {
        if v.is_nan() {
            return Err(FuzzyError::invalid(what, format!("`{name}` is NaN")));
        }
    }
    Ok(())
}

fn validate(shape: &Shape) -> Result<(), FuzzyError> {
    let w = shape.class_name();
    match shape {
        // fuzzylite's own usage is `Binary start inf` (or `-inf`): only the direction's side of the start
        // matters, so an infinite direction is valid.
        Shape::Binary { start, direction } => {
            all_finite(w, &[("start", *start)])?;
            if direction.is_nan() {
                return Err(FuzzyError::InvalidParameters {
                    what: w.to_owned(),
                    reason: "parameter `direction` must be a number or +-inf, got NaN".into(),
                });
            }
            Ok(())
        }
        Shape::Concave { inflection, end } => {
            all_finite(w, &[("inflection", *inflection), ("end", *end)])
        }
        Shape::Constant { value } => all_finite(w, &[("value", *value)]),
        Shape::Discrete { points } => validate_discrete(points),
        Shape::Function(_) => Ok(()),
        Shape::Linear { coefficients } => {
            let named: Vec<(&str, f64)> =
                coefficients.iter().map(|c| ("coefficient", *c)).collect();
            all_finite(w, &named)
        }
        Shape::PiShape {
            bottom_left,
            top_left,
            top_right,
            bottom_right,
        } => all_finite(
            w,
            &[
                ("bottomLeft", *bottom_left),
                ("topLeft", *top_left),
                ("topRight", *top_right),
                ("bottomRight", *bottom_right),
            ],
        ),
        Shape::Ramp { start, end }
        | Shape::Rectangle { start, end }
        | Shape::SShape { start, end }
        | Shape::ZShape { start, end } => all_finite(w, &[("start", *start), ("end", *end)]),
        Shape::Sigmoid { inflection, slope } => {
            all_finite(w, &[("inflection", *inflection), ("slope", *slope)])
        }
        Shape::SigmoidDifference {
            left,
            rising,
            falling,
            right,
        }
        | Shape::SigmoidProduct {
            left,
            rising,
            falling,
            right,
        } => all_finite(
            w,
            &[
                ("left", *left),
                ("rising", *rising),
                ("falling", *falling),
                ("right", *right),
            ],
        ),
        Shape::Trapezoid { a, b, c, d } => {
            not_nan(w, &[("a", *a), ("d", *d)])?;
            all_finite(w, &[("b", *b), ("c", *c)])
        }
        Shape::Triangle { a, b, c } => {
            not_nan(w, &[("a", *a), ("c", *c)])?;
            all_finite(w, &[("b", *b)])
        }
        _ => validate_smooth(shape),
    }
}

/// The shapes with a width or standard deviation that must be non-zero.
fn validate_smooth(shape: &Shape) -> Result<(), FuzzyError> {
    let w = shape.class_name();
    match shape {
        Shape::Bell {
            center,
            width,
            slope,
        } => {
            all_finite(w, &[("center", *center), ("slope", *slope)])?;
            nonzero(w, "width", *width)
        }
        Shape::Cosine { center, width } => {
            all_finite(w, &[("center", *center)])?;
            nonzero(w, "width", *width)
        }
        Shape::Gaussian { mean, sd } => {
            all_finite(w, &[("mean", *mean)])?;
            nonzero(w, "standard deviation", *sd)
        }
        Shape::GaussianProduct {
            mean_a,
            sd_a,
            mean_b,
            sd_b,
        } => {
            all_finite(w, &[("meanA", *mean_a), ("meanB", *mean_b)])?;
            nonzero(w, "standardDeviationA", *sd_a)?;
            nonzero(w, "standardDeviationB", *sd_b)
        }
        Shape::Spike { center, width } => {
            all_finite(w, &[("center", *center)])?;
            nonzero(w, "width", *width)
        }
        _ => Ok(()),
    }
}

fn validate_discrete(points: &[(f64, f64)]) -> Result<(), FuzzyError> {
    if points.is_empty() {
        return Err(FuzzyError::too_few("Discrete points", 1, 0));
    }
    for &(x, y) in points {
        all_finite("Discrete", &[("x", x), ("y", y)])?;
    }
    if points.windows(2).any(|p| p[1].0 < p[0].0) {
        return Err(FuzzyError::invalid(
            "Discrete",
            "points must be sorted by x (non-decreasing)",
        ));
    }
    Ok(())
}
