//! The ask/tell interface shared by the black-box optimisers ([`Cem`](crate::Cem),
//! [`RandomSearch`](crate::RandomSearch)).
//!
//! The optimiser owns no simulator: `ask` hands out candidate parameter vectors, the caller evaluates
//! them however it likes (in parallel, on shared scenario seeds, with short branched rollouts) and
//! `tell`s their scores, in the same order, with the cost of each evaluation in trial-equivalents
//! ([`Budget`]). Higher scores are better.
//!
//! Noise: give every candidate of one `ask` the *same* scenario seeds (common random numbers). The
//! ranking inside a generation is then decided by the candidates' differences on identical scenarios,
//! from which the noise the candidates share has cancelled.

use crate::budget::Budget;
use crate::error::Result;

/// A black-box maximiser over a [`ParameterBox`](crate::ParameterBox), driven by ask/tell.
pub trait AskTell {
    /// The next candidates to evaluate, each inside the box.
    ///
    /// # Errors
    /// [`RlError::BudgetSpent`](crate::RlError::BudgetSpent) once the budget is spent.
    fn ask(&mut self) -> Result<Vec<Vec<f64>>>;

    /// The scores (higher is better) and costs (trial-equivalents) of the candidates of the last
    /// [`AskTell::ask`], in its order. On error the optimiser is unchanged and still waits.
    ///
    /// # Errors
    /// [`RlError::NothingAsked`](crate::RlError::NothingAsked),
    /// [`RlError::LengthMismatch`](crate::RlError::LengthMismatch) for a wrong number of scores or
    /// costs, [`RlError::InvalidParameter`](crate::RlError::InvalidParameter) for a non-finite score
    /// or a bad cost.
    fn tell(&mut self, scores: &[f64], costs: &[f64]) -> Result<()>;

    /// The parameters the optimiser would return now.
    fn incumbent(&self) -> &[f64];

    /// The budget: spent so far, and the learning-curve log.
    fn budget(&self) -> &Budget;

    /// Whether the budget is spent (no more `ask`).
    fn is_done(&self) -> bool {
        self.budget().is_spent()
    }
}

/// Checks a `tell`: `expected` candidates are waiting, and `scores` and `costs` hold one finite score
/// and one valid cost each.
pub(crate) fn check_told(expected: usize, scores: &[f64], costs: &[f64]) -> Result<()> {
    use crate::error::RlError;
    if expected == 0 {
        return Err(RlError::NothingAsked);
    }
    for (what, list) in [("scores", scores), ("costs", costs)] {
        if list.len() != expected {
            return Err(RlError::LengthMismatch {
                what,
                expected,
                found: list.len(),
            });
        }
    }
    if let Some(&bad) = scores.iter().find(|s| !s.is_finite()) {
        return Err(RlError::InvalidParameter {
            name: "score",
            value: bad,
            reason: "must be finite",
        });
    }
    if let Some(&bad) = costs.iter().find(|c| !(c.is_finite() && **c >= 0.0)) {
        return Err(RlError::InvalidParameter {
            name: "cost",
            value: bad,
            reason: "must be finite and >= 0",
        });
    }
    Ok(())
}
