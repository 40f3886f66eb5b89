//! Budgets in trial-equivalents, and the learning-curve log of an optimiser.

use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError, check_range};

/// The cost of an evaluation that simulated `steps` primitive steps, in trial-equivalents of
/// `steps_per_trial` steps each (fractional for short rollouts).
///
/// # Errors
/// [`RlError::InvalidParameter`] when `steps_per_trial` is 0.
pub fn trial_equivalents(steps: u64, steps_per_trial: u64) -> Result<f64> {
    if steps_per_trial == 0 {
        return Err(RlError::InvalidParameter {
            name: "steps_per_trial",
            value: 0.0,
            reason: "a trial has at least one step",
        });
    }
    Ok(steps as f64 / steps_per_trial as f64)
}

/// One point of a learning curve: the budget spent so far and the optimiser's incumbent then.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BudgetPoint {
    /// Trial-equivalents spent when the point was logged.
    pub used: f64,
    /// The parameters the optimiser would return at that moment.
    pub incumbent: Vec<f64>,
    /// The incumbent's estimated score (in the caller's score unit), from the evaluations so far.
    pub score: f64,
}

/// A budget of trial-equivalents: evaluations are charged to it until it is spent.
///
/// Budgets in trial-equivalents, and the learning-curve log of an optimiser.
///
/// One full trial (an episode played to its end) costs 1. A shorter evaluation costs its simulated
/// steps over the steps of a full trial, so a rollout branched from a saved mid-trial state for 300
/// steps, in a game of 3000-step trials, costs 0.1. Comparing learners at equal budget then counts every
/// simulated step, candidate evaluations and confirmations included.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Budget {
    limit: f64,
    used: f64,
    log: Vec<BudgetPoint>,
}

impl Budget {
    /// A budget of `limit` trial-equivalents, nothing spent.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`] unless `limit` is finite and `> 0`.
    pub fn new(limit: f64) -> Result<Self> {
        check_range("budget", limit, f64::MIN_POSITIVE, f64::MAX, "must be > 0")?;
        Ok(Self {
            limit,
            used: 0.0,
            log: Vec::new(),
        })
    }

    /// Charges evaluations of the given costs (trial-equivalents each). All or nothing: on error
    /// nothing is charged.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`] for a negative or non-finite cost.
    pub fn charge(&mut self, costs: &[f64]) -> Result<()> {
        for &cost in costs {
            check_range("cost", cost, 0.0, f64::MAX, "must be finite and >= 0")?;
        }
        let total: f64 = costs.iter().sum();
        check_range("cost", total, 0.0, f64::MAX, "total must be finite")?;
        self.used += total;
        Ok(())
    }

    /// The limit (trial-equivalents).
    pub fn limit(&self) -> f64 {
        self.limit
    }

    /// Trial-equivalents spent so far.
    pub fn used(&self) -> f64 {
        self.used
    }

    /// Trial-equivalents left (0 once spent).
    pub fn remaining(&self) -> f64 {
        (self.limit - self.used).max(0.0)
    }

    /// Whether nothing is left: optimisers stop asking then. The last batch may overshoot the limit by
    /// less than one batch's cost.
    pub fn is_spent(&self) -> bool {
        self.used >= self.limit
    }

    /// Appends a learning-curve point at the budget spent so far.
    pub fn record(&mut self, incumbent: Vec<f64>, score: f64) {
        self.log.push(BudgetPoint {
            used: self.used,
            incumbent,
            score,
        });
    }

    /// The learning curve: one point per [`Budget::record`], in order.
    pub fn log(&self) -> &[BudgetPoint] {
        &self.log
    }
}
