//! Semi-Markov decisions: a decision held for several primitive steps (Sutton, Precup & Singh 1999,
//! "Between MDPs and semi-MDPs").
//!
//! A decision taken at `t` and held for `k` steps earns `R = r_t + g r_{t+1} + ... + g^(k-1) r_(t+k-1)`
//! (per-step discount `g`) and bootstraps on the state reached with `g^k`:
//! `Q(s, a) <- Q(s, a) + alpha [R + g^k max_a' Q(s', a') - Q(s, a)]`. [`HoldReturn`] accumulates `R` and
//! `k`; [`Transition::with_duration`](crate::Transition::with_duration) hands `k` to the learner, which
//! then discounts the bootstrap by `gamma^k`. With `k = 1` this is one-step Q-learning exactly.

use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError, check_range};

/// The discounted reward of one held decision, accumulated step by step.
///
/// Deserialisation rejects a non-finite sum or a discount outside `[0, 1]` with [`RlError::Corrupt`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "HoldReturnData")]
pub struct HoldReturn {
    sum: f64,
    discount: f64,
    steps: u32,
}

/// The serialised form of a [`HoldReturn`], validated on the way back in.
#[derive(Deserialize)]
struct HoldReturnData {
    sum: f64,
    discount: f64,
    steps: u32,
}

impl TryFrom<HoldReturnData> for HoldReturn {
    type Error = RlError;

    fn try_from(data: HoldReturnData) -> Result<Self> {
        // `push` keeps the sum finite and the discount a product of gammas in [0, 1].
        if !data.sum.is_finite() || !(0.0..=1.0).contains(&data.discount) {
            return Err(RlError::Corrupt(format!(
                "hold return with sum {} and discount {}",
                data.sum, data.discount
            )));
        }
        Ok(Self {
            sum: data.sum,
            discount: data.discount,
            steps: data.steps,
        })
    }
}

impl Default for HoldReturn {
    fn default() -> Self {
        Self::new()
    }
}

impl HoldReturn {
    /// An empty hold: no step yet, return 0.
    pub fn new() -> Self {
        Self {
            sum: 0.0,
            discount: 1.0,
            steps: 0,
        }
    }

    /// Adds the reward of the next primitive step; `gamma` is the per-step discount in `[0, 1]`.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`] for a non-finite reward or gamma outside `[0, 1]`, and
    /// [`RlError::NonFiniteUpdate`] if the sum overflows. On error nothing changes.
    pub fn push(&mut self, reward: f64, gamma: f64) -> Result<()> {
        check_range("reward", reward, f64::MIN, f64::MAX, "must be finite")?;
        check_range("gamma", gamma, 0.0, 1.0, "must be in [0, 1]")?;
        let sum = self.sum + self.discount * reward;
        if !sum.is_finite() {
            return Err(RlError::NonFiniteUpdate { td_error: sum });
        }
        self.sum = sum;
        self.discount *= gamma;
        self.steps = self.steps.saturating_add(1);
        Ok(())
    }

    /// The discounted reward so far.
    pub fn reward(&self) -> f64 {
        self.sum
    }

    /// Primitive steps accumulated.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// `gamma^steps`: the discount the learner applies to the bootstrap after this hold.
    pub fn bootstrap_discount(&self) -> f64 {
        self.discount
    }
}

/// `gamma^steps`, the discount over `steps` primitive steps.
///
/// # Errors
/// [`RlError::InvalidParameter`] for gamma outside `[0, 1]` or `steps == 0`.
pub fn discount_over(gamma: f64, steps: u32) -> Result<f64> {
    check_range("gamma", gamma, 0.0, 1.0, "must be in [0, 1]")?;
    if steps == 0 {
        return Err(RlError::InvalidParameter {
            name: "duration",
            value: 0.0,
            reason: "a transition spans at least one step",
        });
    }
    // powi(1) is gamma exactly, so one-step transitions are bit-identical to plain Q-learning.
    Ok(gamma.powi(steps.min(i32::MAX as u32) as i32))
}

/// `sum_i gamma^i rewards[i]`: the discounted return of a sequence of per-step rewards.
///
/// # Errors
/// As [`HoldReturn::push`].
pub fn discounted_sum(rewards: &[f64], gamma: f64) -> Result<f64> {
    let mut hold = HoldReturn::new();
    for &r in rewards {
        hold.push(r, gamma)?;
    }
    Ok(hold.reward())
}
