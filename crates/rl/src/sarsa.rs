//! On-policy one-step rules: SARSA(0) and expected SARSA.

use crate::activation::WEIGHT_SUM_TOLERANCE;
use crate::error::{Result, RlError};
use crate::q_learning::{check_transition, checked_delta, update_entry};
use crate::q_table::QTable;

/// SARSA(0) TD error `r + gamma Q(s', a') - Q(s, a)`, with `a'` the action actually taken next;
/// `next = None` is terminal.
///
/// # Errors
/// Index errors, [`RlError::InvalidParameter`] for a non-finite reward or gamma outside `[0, 1]`,
/// [`RlError::NonFiniteUpdate`].
pub fn sarsa_td_error(
    q: &QTable,
    state: usize,
    action: usize,
    reward: f64,
    next: Option<(usize, usize)>,
    gamma: f64,
) -> Result<f64> {
    check_transition(q, state, action, reward, gamma)?;
    let next_value = match next {
        Some((next_state, next_action)) => q.get(next_state, next_action)?,
        None => 0.0,
    };
    checked_delta(reward + gamma * next_value - q.value_of(state, action))
}

/// One SARSA(0) update; returns the TD error. On error the table is unchanged.
///
/// # Errors
/// As [`sarsa_td_error`], plus alpha outside `[0, 1]`.
pub fn sarsa_update(
    q: &mut QTable,
    state: usize,
    action: usize,
    reward: f64,
    next: Option<(usize, usize)>,
    alpha: f64,
    gamma: f64,
) -> Result<f64> {
    update_entry(q, state, action, alpha, |q| {
        sarsa_td_error(q, state, action, reward, next, gamma)
    })
}

/// Expected SARSA TD error `r + gamma sum_a' pi(a'|s') Q(s', a') - Q(s, a)`, with `policy` the
/// probabilities of the behaviour policy in `s'` (one per action); `next = None` is terminal.
///
/// # Errors
/// As [`sarsa_td_error`], plus [`RlError::ActionMismatch`] if the policy has the wrong length and
/// [`RlError::InvalidParameter`] if a probability is outside `[0, 1]` or not finite, or the
/// probabilities do not sum to 1 (within [`WEIGHT_SUM_TOLERANCE`] per action).
pub fn expected_sarsa_td_error(
    q: &QTable,
    state: usize,
    action: usize,
    reward: f64,
    next: Option<(usize, &[f64])>,
    gamma: f64,
) -> Result<f64> {
    check_transition(q, state, action, reward, gamma)?;
    let next_value = match next {
        Some((next_state, policy)) => {
            let row = q.row(next_state)?;
            if policy.len() != row.len() {
                return Err(RlError::ActionMismatch(format!(
                    "policy has {} probabilities for {} actions",
                    policy.len(),
                    row.len()
                )));
            }
            for &p in policy {
                crate::error::check_range("probability", p, 0.0, 1.0, "must be in [0, 1]")?;
            }
            // A policy that is not a distribution would give a plausible but wrong expectation.
            let total: f64 = policy.iter().sum();
            if (total - 1.0).abs() > WEIGHT_SUM_TOLERANCE * policy.len() as f64 {
                return Err(RlError::InvalidParameter {
                    name: "policy",
                    value: total,
                    reason: "probabilities must sum to 1",
                });
            }
            row.iter().zip(policy).map(|(v, p)| v * p).sum()
        }
        None => 0.0,
    };
    checked_delta(reward + gamma * next_value - q.value_of(state, action))
}

/// One expected-SARSA update; returns the TD error. On error the table is unchanged.
///
/// # Errors
/// As [`expected_sarsa_td_error`], plus alpha outside `[0, 1]`.
pub fn expected_sarsa_update(
    q: &mut QTable,
    state: usize,
    action: usize,
    reward: f64,
    next: Option<(usize, &[f64])>,
    alpha: f64,
    gamma: f64,
) -> Result<f64> {
    update_entry(q, state, action, alpha, |q| {
        expected_sarsa_td_error(q, state, action, reward, next, gamma)
    })
}
