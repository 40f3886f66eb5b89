//! Action-selection rules over one row of action values: greedy, epsilon-greedy, Boltzmann (paper eq. 7).
//!
//! All rules are deterministic functions of the values and the random stream they are handed.

use rand::{Rng, RngExt};

use crate::error::{Result, RlError};

/// Temperatures below this are raised to it, so that `Q / T` never divides by zero.
///
/// With the maximum subtracted first, any `T` this small already gives the greedy distribution.
pub const MIN_TEMPERATURE: f64 = 1e-9;

/// Rows up to this many actions are handled on the stack, without allocating.
const STACK_ACTIONS: usize = 32;

/// Index of the largest value, ties broken toward the lowest index. An empty slice gives 0.
///
/// Values are assumed finite (tables guarantee it).
pub fn greedy_index(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, &v) in values.iter().enumerate().skip(1) {
        if v > values[best] {
            best = i;
        }
    }
    best
}

/// The greedy action of `values` (ties to the lowest index), after checking the row.
///
/// # Errors
/// [`RlError::InvalidShape`] if `values` is empty, [`RlError::InvalidParameter`] if a value is not finite.
pub fn select_greedy(values: &[f64]) -> Result<usize> {
    checked_max(values)?;
    Ok(greedy_index(values))
}

/// Epsilon-greedy: with probability `epsilon` a uniformly random action, otherwise the greedy one.
///
/// Draws one `f64` and, when exploring, one index from `rng`.
///
/// # Errors
/// As [`select_greedy`], plus [`RlError::InvalidParameter`] if `epsilon` is outside `[0, 1]`.
pub fn select_epsilon_greedy<R: Rng + ?Sized>(
    values: &[f64],
    epsilon: f64,
    rng: &mut R,
) -> Result<usize> {
    checked_max(values)?;
    crate::error::check_range("epsilon", epsilon, 0.0, 1.0, "must be in [0, 1]")?;
    if rng.random::<f64>() < epsilon {
        Ok(rng.random_range(0..values.len()))
    } else {
        Ok(greedy_index(values))
    }
}

/// Boltzmann (softmax) selection, paper eq. 7: `Pr(a) = exp(Q(a)/T) / sum_b exp(Q(b)/T)`.
///
/// Computed stably: the maximum is subtracted before exponentiating and `T` is floored at
/// [`MIN_TEMPERATURE`], so any finite values and any `T` (including `+inf`, which gives the uniform
/// distribution) work. Draws one `f64` from `rng`.
///
/// # Errors
/// As [`select_greedy`], plus [`RlError::InvalidParameter`] if `temperature` is NaN.
pub fn select_boltzmann<R: Rng + ?Sized>(
    values: &[f64],
    temperature: f64,
    rng: &mut R,
) -> Result<usize> {
    let max = checked_max(values)?;
    let temperature = floor_temperature(temperature)?;
    let mut weights = [0.0; STACK_ACTIONS];
    if values.len() <= STACK_ACTIONS {
        let weights = &mut weights[..values.len()];
        let mut sum = 0.0;
        for (w, &v) in weights.iter_mut().zip(values) {
            *w = boltzmann_weight(v, max, temperature);
            sum += *w;
        }
        Ok(pick_from_weights(weights, sum, rng))
    } else {
        let weights: Vec<f64> = values
            .iter()
            .map(|&v| boltzmann_weight(v, max, temperature))
            .collect();
        let sum = weights.iter().sum();
        Ok(pick_from_weights(&weights, sum, rng))
    }
}

/// Writes the Boltzmann probabilities of `values` at `temperature` into `out` (same length).
///
/// The result sums to 1 within rounding and holds no NaN or infinity.
///
/// # Errors
/// As [`select_boltzmann`], plus [`RlError::ActionMismatch`] if `out` has another length.
pub fn boltzmann_probabilities(values: &[f64], temperature: f64, out: &mut [f64]) -> Result<()> {
    let max = checked_max(values)?;
    let temperature = floor_temperature(temperature)?;
    check_out_len(values, out)?;
    let mut sum = 0.0;
    for (p, &v) in out.iter_mut().zip(values) {
        *p = boltzmann_weight(v, max, temperature);
        sum += *p;
    }
    // sum >= 1: the maximal entry contributes exp(0) = 1.
    for p in out.iter_mut() {
        *p /= sum;
    }
    Ok(())
}

/// Writes the epsilon-greedy probabilities into `out`: `epsilon / n` everywhere plus `1 - epsilon` on
/// the greedy action.
///
/// # Errors
/// As [`select_epsilon_greedy`], plus [`RlError::ActionMismatch`] if `out` has another length.
pub fn epsilon_greedy_probabilities(values: &[f64], epsilon: f64, out: &mut [f64]) -> Result<()> {
    checked_max(values)?;
    crate::error::check_range("epsilon", epsilon, 0.0, 1.0, "must be in [0, 1]")?;
    check_out_len(values, out)?;
    let uniform = epsilon / values.len() as f64;
    out.fill(uniform);
    out[greedy_index(values)] += 1.0 - epsilon;
    Ok(())
}

/// Writes the greedy policy into `out`: 1 on the greedy action (lowest index on ties), 0 elsewhere.
///
/// # Errors
/// As [`select_greedy`], plus [`RlError::ActionMismatch`] if `out` has another length.
pub fn greedy_probabilities(values: &[f64], out: &mut [f64]) -> Result<()> {
    checked_max(values)?;
    check_out_len(values, out)?;
    out.fill(0.0);
    out[greedy_index(values)] = 1.0;
    Ok(())
}

/// `exp((v - max) / temperature)`, the unnormalised Boltzmann weight of `v` (`<= max`, both finite).
#[inline]
fn boltzmann_weight(v: f64, max: f64, temperature: f64) -> f64 {
    let gap = v - max;
    if gap.is_finite() {
        (gap / temperature).exp()
    } else {
        // The gap of values of opposite signs near f64::MAX overflows to -inf, and -inf / inf would be
        // NaN; dividing first keeps both terms finite (and gives 0 - 0 at an infinite temperature).
        (v / temperature - max / temperature).exp()
    }
}

fn pick_from_weights<R: Rng + ?Sized>(weights: &[f64], sum: f64, rng: &mut R) -> usize {
    let threshold = rng.random::<f64>() * sum;
    let mut cumulative = 0.0;
    let mut last_positive = 0;
    for (i, &w) in weights.iter().enumerate() {
        cumulative += w;
        if w > 0.0 {
            last_positive = i;
            if threshold < cumulative {
                return i;
            }
        }
    }
    // Rounding can leave the threshold just above the final cumulative sum.
    last_positive
}

/// Largest value of a non-empty, all-finite row.
fn checked_max(values: &[f64]) -> Result<f64> {
    if values.is_empty() {
        return Err(RlError::InvalidShape {
            states: 1,
            actions: 0,
            reason: "no action to select from",
        });
    }
    let mut max = f64::NEG_INFINITY;
    for &v in values {
        if !v.is_finite() {
            return Err(RlError::InvalidParameter {
                name: "action value",
                value: v,
                reason: "must be finite",
            });
        }
        max = max.max(v);
    }
    Ok(max)
}

fn floor_temperature(temperature: f64) -> Result<f64> {
    if temperature.is_nan() {
        return Err(RlError::InvalidParameter {
            name: "temperature",
            value: temperature,
            reason: "must not be NaN",
        });
    }
    Ok(temperature.max(MIN_TEMPERATURE))
}

fn check_out_len(values: &[f64], out: &[f64]) -> Result<()> {
    if out.len() == values.len() {
        Ok(())
    } else {
        Err(RlError::ActionMismatch(format!(
            "{} values but {} output slots",
            values.len(),
            out.len()
        )))
    }
}
