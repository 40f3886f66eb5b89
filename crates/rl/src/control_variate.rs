//! The control-variate estimator of a mean: subtracting a correlated quantity of known mean.

use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError, check_range};

/// A control-variate estimate and what it achieved on its samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControlVariateEstimate {
    /// The adjusted mean `mean_k (y_k - c (x_k - E[X]))`, in `Y`'s unit.
    pub mean: f64,
    /// The plain sample mean of `y`.
    pub plain_mean: f64,
    /// The least-squares coefficient `c = Cov(X, Y) / Var(X)` (0 when `x` does not vary).
    pub coefficient: f64,
    /// Standard error of the adjusted mean (sample standard deviation of the adjusted samples over
    /// sqrt(n)).
    pub standard_error: f64,
    /// Standard error of the plain mean.
    pub plain_standard_error: f64,
    /// `1 - Var(adjusted) / Var(y)` on the samples: the fraction of the variance removed, in `[0, 1]`
    /// up to rounding (0 when `y` does not vary).
    pub variance_reduction: f64,
}

/// The control-variate estimate of `E[Y]` from paired samples `y[k]`, `x[k]` and the known mean
///
/// The control-variate estimator of a mean: subtracting a correlated quantity of known mean.
///
/// To estimate `E[Y]` from samples `y_k`, given with each a sample `x_k` of a quantity whose mean
/// `E[X]` is known, the estimator `mean_k (y_k - c (x_k - E[X]))` is unbiased for any fixed `c`, and its
/// variance `Var(Y) - 2 c Cov(X, Y) + c^2 Var(X)` is smallest at `c* = Cov(X, Y) / Var(X)`, where it
/// is `(1 - rho^2) Var(Y)`, `rho` the correlation of `X` and `Y` (Glasserman, *Monte Carlo Methods in
/// Financial Engineering*, 2003, section 4.1). Here `c` is estimated by least squares from the same
/// samples, which adds a bias of order `1/n`.
///
/// In reinforcement learning `Y` is a noisy return and `X` a learned value estimate whose mean is known
/// (for example the value of the start state, averaged over the start distribution): the part of the
/// outcome the value estimate predicts is removed from the noise.
/// `x_mean` of `X`.
///
/// # Errors
/// [`RlError::LengthMismatch`] when `x` and `y` differ in length, [`RlError::Empty`] for fewer than
/// two samples, [`RlError::InvalidParameter`] for a non-finite sample or mean, or sums that overflow.
pub fn control_variate(y: &[f64], x: &[f64], x_mean: f64) -> Result<ControlVariateEstimate> {
    if y.len() != x.len() {
        return Err(RlError::LengthMismatch {
            what: "control samples",
            expected: y.len(),
            found: x.len(),
        });
    }
    if y.len() < 2 {
        return Err(RlError::Empty("pairs of samples beyond the first"));
    }
    check_range("x_mean", x_mean, f64::MIN, f64::MAX, "must be finite")?;
    for &v in y.iter().chain(x) {
        check_range("sample", v, f64::MIN, f64::MAX, "must be finite")?;
    }
    let n = y.len() as f64;
    let y_bar = y.iter().sum::<f64>() / n;
    let x_bar = x.iter().sum::<f64>() / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (&yk, &xk) in y.iter().zip(x) {
        sxx += (xk - x_bar) * (xk - x_bar);
        sxy += (xk - x_bar) * (yk - y_bar);
        syy += (yk - y_bar) * (yk - y_bar);
    }
    let coefficient = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let adjusted = |k: usize| y[k] - coefficient * (x[k] - x_mean);
    let mean = (0..y.len()).map(adjusted).sum::<f64>() / n;
    let sum_squares: f64 = (0..y.len()).map(|k| (adjusted(k) - mean).powi(2)).sum();
    let variance_reduction = if syy > 0.0 {
        1.0 - sum_squares / syy
    } else {
        0.0
    };
    let estimate = ControlVariateEstimate {
        mean,
        plain_mean: y_bar,
        coefficient,
        standard_error: (sum_squares / (n - 1.0) / n).sqrt(),
        plain_standard_error: (syy / (n - 1.0) / n).sqrt(),
        variance_reduction,
    };
    for value in [
        estimate.mean,
        estimate.coefficient,
        estimate.standard_error,
        estimate.plain_standard_error,
    ] {
        check_range(
            "estimate",
            value,
            f64::MIN,
            f64::MAX,
            "samples too large: sums overflow",
        )?;
    }
    Ok(estimate)
}
