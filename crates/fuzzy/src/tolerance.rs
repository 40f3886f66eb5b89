//! fuzzylite's comparisons: two numbers closer than 1e-6 are equal.
//!
//! fuzzylite 6 compares with a tolerance (`fuzzylite::macheps`, 1e-6) almost everywhere: in membership
//! functions, norms, the rule firing threshold (a rule fires when its activation is greater than 0, that is
//! at least 1e-6) and the maximum-based defuzzifiers. Reproducing its numbers to 1e-9 needs the same
//! comparisons, so the fuzzylite-compatible code paths use these functions.

/// fuzzylite's default tolerance for equality.
pub const MACHEPS: f64 = 1e-6;

/// `a == b` within [`MACHEPS`] (two NaN are equal, as in fuzzylite).
#[inline]
pub fn is_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan())
}

/// `a < b` and not [`is_eq`].
#[inline]
pub fn is_lt(a: f64, b: f64) -> bool {
    !is_eq(a, b) && a < b
}

/// `a <= b` or [`is_eq`].
#[inline]
pub fn is_le(a: f64, b: f64) -> bool {
    is_eq(a, b) || a < b
}

/// `a > b` and not [`is_eq`].
#[inline]
pub fn is_gt(a: f64, b: f64) -> bool {
    !is_eq(a, b) && a > b
}

/// `a >= b` or [`is_eq`].
#[inline]
pub fn is_ge(a: f64, b: f64) -> bool {
    is_eq(a, b) || a > b
}

/// The smaller of `a` and `b`, ignoring a NaN operand (fuzzylite's `Op::min`).
#[inline]
pub fn fl_min(a: f64, b: f64) -> f64 {
    // `a < b` is false when either is NaN: then `a` is kept only if `b` is the NaN.
    if a < b || b.is_nan() { a } else { b }
}

/// The larger of `a` and `b`, ignoring a NaN operand (fuzzylite's `Op::max`).
#[inline]
pub fn fl_max(a: f64, b: f64) -> f64 {
    // `a > b` is false when either is NaN: then `a` is kept only if `b` is the NaN.
    if a > b || b.is_nan() { a } else { b }
}

/// Maps `x` linearly from `[from_min, from_max]` to `[to_min, to_max]` (fuzzylite's `Op::scale`).
#[inline]
pub fn scale(x: f64, from_min: f64, from_max: f64, to_min: f64, to_max: f64) -> f64 {
    (to_max - to_min) / (from_max - from_min) * (x - from_min) + to_min
}

/// `x` clamped to `[min, max]` (fuzzylite's `Op::bound`, which lock-range uses). Unlike the other
/// functions here it compares exactly, as fuzzylite's does: a value 1e-7 beyond the range is clamped.
#[inline]
pub fn bound(x: f64, min: f64, max: f64) -> f64 {
    if x > max {
        max
    } else if x < min {
        min
    } else {
        x
    }
}
