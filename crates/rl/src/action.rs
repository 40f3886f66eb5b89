//! What a learner chose to do.

use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::error::{Result, RlError};
use crate::q_table::check_shape;
use crate::selection::greedy_index;

/// An action returned by [`Learner::act`](crate::Learner::act) and passed back in a
/// [`Transition`](crate::Transition).
///
/// - `Crisp(a)`: one action index for the whole state. Every algorithm except
///   [`Algorithm::FuzzyQ`](crate::Algorithm::FuzzyQ) uses it.
/// - `Local(u)`: fuzzy Q-learning's local actions, `u[k]` chosen by the `k`-th entry of the activation
///   (same order as [`Activation::iter`]). To execute a single discrete action take
///   [`Action::dominant`] (weighted vote); to blend continuous outputs use [`Action::action_weights`].
///
/// A fuzzy-Q learner also accepts `Crisp(a)` in a transition: it means every active state took `a`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum Action {
    /// One action for the whole state.
    Crisp(usize),
    /// One local action per active state (fuzzy Q-learning).
    Local(Vec<usize>),
}

impl Action {
    /// The local actions: the single action of a crisp one, or the per-state list.
    pub fn local_actions(&self) -> &[usize] {
        match self {
            Self::Crisp(a) => std::slice::from_ref(a),
            Self::Local(u) => u,
        }
    }

    /// Total activation weight behind each of `actions` actions: `w[a] = sum_k phi_k [u_k = a]`.
    /// This is the fuzzy-Q inferred action as a distribution; it sums to 1. A crisp action gives a one-hot
    /// vector.
    ///
    /// # Errors
    /// [`RlError::InvalidShape`] if `actions` is 0 or above [`MAX_TABLE_ENTRIES`](crate::MAX_TABLE_ENTRIES),
    /// [`RlError::ActionOutOfRange`], [`RlError::ActionMismatch`] if a local action list does not have
    /// one entry per active state.
    pub fn action_weights(&self, state: &Activation, actions: usize) -> Result<Vec<f64>> {
        // The vector has `actions` entries: an absurd count must not abort the process on allocation.
        check_shape(1, actions)?;
        let mut weights = vec![0.0; actions];
        let check = |a: usize| {
            if a < actions {
                Ok(a)
            } else {
                Err(RlError::ActionOutOfRange { index: a, actions })
            }
        };
        match self {
            Self::Crisp(a) => weights[check(*a)?] = 1.0,
            Self::Local(u) => {
                if u.len() != state.len() {
                    return Err(RlError::ActionMismatch(format!(
                        "{} local actions for {} active states",
                        u.len(),
                        state.len()
                    )));
                }
                for (&a, (_, w)) in u.iter().zip(state) {
                    weights[check(a)?] += w;
                }
            }
        }
        Ok(weights)
    }

    /// The single action to execute: the crisp action, or the local action with the largest total
    /// weight (ties to the lowest action index).
    ///
    /// # Errors
    /// As [`Action::action_weights`].
    pub fn dominant(&self, state: &Activation, actions: usize) -> Result<usize> {
        match self {
            Self::Crisp(a) if *a < actions => Ok(*a),
            _ => Ok(greedy_index(&self.action_weights(state, actions)?)),
        }
    }
}
