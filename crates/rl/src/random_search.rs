//! Uniform random search over a box: the baseline a learner of parameters must beat.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use crate::budget::Budget;
use crate::error::{Result, RlError};
use crate::optimiser::{AskTell, check_told};
use crate::parameter_box::ParameterBox;

/// Random search: each `ask` draws `batch` points uniformly from the box; the incumbent is the
/// best-scoring point told so far (ties to the earliest), starting from the caller's start point.
///
/// With noisy scores the best single score favours the luckiest point (the winner's curse); re-play
/// the incumbent against the start on fresh scenarios ([`select_paired`](crate::select_paired))
/// before trusting it, as for [`Cem`](crate::Cem).
#[derive(Debug, Clone)]
pub struct RandomSearch {
    bounds: ParameterBox,
    batch: usize,
    rng: Xoshiro256PlusPlus,
    budget: Budget,
    pending: Vec<Vec<f64>>,
    incumbent: Vec<f64>,
    incumbent_score: Option<f64>,
}

impl RandomSearch {
    /// Random search in `bounds`, `batch` points per `ask`, stopping after `budget` trial-equivalents;
    /// `start` is the incumbent until a point is scored; `seed` seeds its own random stream.
    ///
    /// # Errors
    /// [`RlError::Empty`] for `batch == 0`, those of [`ParameterBox::check_point`] for `start`
    /// (which must also lie in the box: [`RlError::InvalidParameter`]), those of [`Budget::new`].
    pub fn new(
        bounds: ParameterBox,
        start: Vec<f64>,
        batch: usize,
        budget: f64,
        seed: u64,
    ) -> Result<Self> {
        if batch == 0 {
            return Err(RlError::Empty("candidates per batch"));
        }
        bounds.check_start(&start)?;
        Ok(Self {
            bounds,
            batch,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            budget: Budget::new(budget)?,
            pending: Vec::new(),
            incumbent: start,
            incumbent_score: None,
        })
    }

    /// The best single score told so far (`None` before the first `tell`).
    pub fn incumbent_score(&self) -> Option<f64> {
        self.incumbent_score
    }
}

impl AskTell for RandomSearch {
    fn ask(&mut self) -> Result<Vec<Vec<f64>>> {
        if self.budget.is_spent() {
            return Err(RlError::BudgetSpent {
                limit: self.budget.limit(),
            });
        }
        self.pending = (0..self.batch)
            .map(|_| self.bounds.sample_uniform(&mut self.rng))
            .collect();
        Ok(self.pending.clone())
    }

    fn tell(&mut self, scores: &[f64], costs: &[f64]) -> Result<()> {
        check_told(self.pending.len(), scores, costs)?;
        self.budget.charge(costs)?;
        let pending = std::mem::take(&mut self.pending);
        for (point, &score) in pending.into_iter().zip(scores) {
            if self.incumbent_score.is_none_or(|best| score > best) {
                self.incumbent = point;
                self.incumbent_score = Some(score);
            }
        }
        let score = self.incumbent_score.unwrap_or(f64::NAN);
        self.budget.record(self.incumbent.clone(), score);
        Ok(())
    }

    fn incumbent(&self) -> &[f64] {
        &self.incumbent
    }

    fn budget(&self) -> &Budget {
        &self.budget
    }
}
