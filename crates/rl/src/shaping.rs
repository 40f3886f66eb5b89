//! Potential-based reward shaping (Ng, Harada & Russell 1999, "Policy invariance under reward
//! transformations").
//!
//! Adding `F(s, s') = gamma Phi(s') - Phi(s)` to every reward leaves the optimal policy unchanged for any
//! potential `Phi`, because the discounted sum of `F` along any trajectory telescopes to
//! `gamma^T Phi(s_T) - Phi(s_0)`, which no policy can farm. The discount must be the learner's own: with
//! `F = Phi(s') - Phi(s)` and `gamma < 1` the sum no longer telescopes, and standing still in a high
//! potential is rewarded by `(1 - gamma) Phi` every step, which biases the learner toward whatever keeps
//! `Phi` high. At a terminal state the potential is 0 (nothing follows it).

use crate::error::{Result, check_range};

/// The shaping reward of one primitive step: `gamma Phi(s') - Phi(s)`, or `-Phi(s)` when `s'` is
/// terminal.
///
/// # Errors
/// [`crate::RlError::InvalidParameter`] for a non-finite potential, gamma outside `[0, 1]`, or
/// potentials so large that the shaping reward overflows.
pub fn potential_shaping(
    gamma: f64,
    potential: f64,
    next_potential: f64,
    next_is_terminal: bool,
) -> Result<f64> {
    check_range("gamma", gamma, 0.0, 1.0, "must be in [0, 1]")?;
    check_range("potential", potential, f64::MIN, f64::MAX, "must be finite")?;
    check_range(
        "next_potential",
        next_potential,
        f64::MIN,
        f64::MAX,
        "must be finite",
    )?;
    let next = if next_is_terminal {
        0.0
    } else {
        next_potential
    };
    let shaping = gamma * next - potential;
    // Finite potentials of opposite signs near f64::MAX give an infinite reward the learner refuses.
    if !shaping.is_finite() {
        return Err(crate::RlError::InvalidParameter {
            name: "potential",
            value: potential,
            reason: "gamma * next_potential - potential must be finite",
        });
    }
    Ok(shaping)
}
