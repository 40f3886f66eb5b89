//! The noisy cross-entropy method over a box of continuous parameters. See [`Cem`].

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::budget::Budget;
use crate::error::{Result, RlError, check_range};
use crate::gaussian::standard_normal;
use crate::optimiser::{AskTell, check_told};
use crate::parameter_box::{BoundaryRule, ParameterBox};

/// The parameters of [`Cem`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CemConfig {
    /// Candidates sampled per generation (the incumbent, asked in addition, is not counted), `>= 2`.
    pub population: usize,
    /// Fraction of the population refit as elites, in `(0, 1]`; at least one elite.
    pub elite_fraction: f64,
    /// Weight of the new fit against the old, in `(0, 1]` (1: no smoothing).
    pub smoothing: f64,
    /// Noise added to each dimension's variance at generation 0, as a multiple of its initial
    /// variance, `>= 0` (Szita and Lorincz's `Z_t`).
    pub extra_noise: f64,
    /// Generations over which the added noise falls linearly to 0, `> 0`.
    pub noise_generations: f64,
    /// Elites of the previous generation asked again, after the incumbent, at most
    /// [`CemConfig::elites`]: re-scored on the new generation's scenarios, they compete with the new
    /// samples for elite places, so a point that was elite for a lucky score must earn its place
    /// again, and a truly good one is not lost to one unlucky generation. 0: plain CEM.
    pub reevaluated_elites: usize,
    /// How samples outside the box are brought in.
    pub boundary: BoundaryRule,
    /// Seed of the method's own random stream.
    pub seed: u64,
}

impl Default for CemConfig {
    fn default() -> Self {
        Self {
            population: 20,
            elite_fraction: 0.2,
            smoothing: 0.7,
            extra_noise: 0.1,
            noise_generations: 20.0,
            reevaluated_elites: 0,
            boundary: BoundaryRule::Reflect,
            seed: 0,
        }
    }
}

impl CemConfig {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`] naming the first field out of range.
    pub fn validate(&self) -> Result<()> {
        if self.population < 2 {
            return Err(RlError::InvalidParameter {
                name: "population",
                value: self.population as f64,
                reason: "must be >= 2",
            });
        }
        check_range(
            "elite_fraction",
            self.elite_fraction,
            f64::MIN_POSITIVE,
            1.0,
            "must be in (0, 1]",
        )?;
        check_range(
            "smoothing",
            self.smoothing,
            f64::MIN_POSITIVE,
            1.0,
            "must be in (0, 1]",
        )?;
        check_range(
            "extra_noise",
            self.extra_noise,
            0.0,
            f64::MAX,
            "must be >= 0",
        )?;
        if self.reevaluated_elites > self.elites() {
            return Err(RlError::InvalidParameter {
                name: "reevaluated_elites",
                value: self.reevaluated_elites as f64,
                reason: "at most the number of elites",
            });
        }
        check_range(
            "noise_generations",
            self.noise_generations,
            f64::MIN_POSITIVE,
            f64::MAX,
            "must be > 0",
        )?;
        Ok(())
    }

    /// Number of elites: the elite fraction of the population, rounded, at least 1.
    pub fn elites(&self) -> usize {
        ((self.elite_fraction * self.population as f64).round() as usize).clamp(1, self.population)
    }
}

/// The noisy cross-entropy method, driven by [`AskTell`].
///
/// The noisy cross-entropy method over a box of continuous parameters.
///
/// The cross-entropy method (Rubinstein 1999; de Boer, Kroese, Mannor and Rubinstein, "A tutorial on
/// the cross-entropy method", Ann. Oper. Res. 2005) keeps a diagonal Gaussian over the parameters,
/// samples a population, and refits the Gaussian to the best-scoring fraction (the elites), smoothed
/// with the previous fit. Szita and Lorincz ("Learning Tetris using the noisy cross-entropy method",
/// Neural Computation 2006, section 3) showed that the refit variance collapses before the optimum is
/// reached when scores are noisy, and cured it by adding a decreasing amount of noise `Z_t` to the
/// variance at each generation; [`CemConfig::extra_noise`] is that noise, as a fraction of the initial
/// variance, decreasing linearly to 0 over [`CemConfig::noise_generations`].
///
/// Each `ask` returns the current mean first, then the population: the mean is the incumbent, and
/// scoring it on the same scenarios as the population gives a fresh, paired estimate of it at every
/// generation (re-evaluation of the incumbent), logged in the [`Budget`]. Its score takes no part in
/// the refit, so the method is standard CEM on the other candidates (with
/// [`CemConfig::reevaluated_elites`] > 0, the last generation's best points are asked again after it
/// and compete with the new samples for elite places).
#[derive(Debug, Clone)]
pub struct Cem {
    config: CemConfig,
    bounds: ParameterBox,
    start: Vec<f64>,
    mean: Vec<f64>,
    variance: Vec<f64>,
    initial_variance: Vec<f64>,
    rng: Xoshiro256PlusPlus,
    budget: Budget,
    generation: u64,
    pending: Vec<Vec<f64>>,
    /// The previous generation's best points, asked again (see [`CemConfig::reevaluated_elites`]).
    kept_elites: Vec<Vec<f64>>,
}

impl Cem {
    /// CEM in `bounds` from the mean `start` (e.g. the hand-written controller's parameters) with
    /// standard deviation `initial_std[d]` per dimension (parameter units), stopping after `budget`
    /// trial-equivalents.
    ///
    /// # Errors
    /// Those of [`CemConfig::validate`], of [`ParameterBox::check_point`] for `start` and
    /// `initial_std`, [`RlError::InvalidParameter`] when `start` lies outside the box or a standard
    /// deviation is negative, and those of [`Budget::new`].
    pub fn new(
        config: CemConfig,
        bounds: ParameterBox,
        start: Vec<f64>,
        initial_std: &[f64],
        budget: f64,
    ) -> Result<Self> {
        config.validate()?;
        bounds.check_start(&start)?;
        bounds.check_point("initial_std", initial_std)?;
        if let Some(&bad) = initial_std.iter().find(|&&s| s < 0.0) {
            return Err(RlError::InvalidParameter {
                name: "initial_std",
                value: bad,
                reason: "must be >= 0",
            });
        }
        let variance: Vec<f64> = initial_std.iter().map(|s| s * s).collect();
        Ok(Self {
            config,
            bounds,
            mean: start.clone(),
            start,
            initial_variance: variance.clone(),
            variance,
            rng: Xoshiro256PlusPlus::seed_from_u64(config.seed),
            budget: Budget::new(budget)?,
            generation: 0,
            pending: Vec::new(),
            kept_elites: Vec::new(),
        })
    }

    /// The Gaussian's current mean (the incumbent).
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The Gaussian's current standard deviation per dimension.
    pub fn std(&self) -> Vec<f64> {
        self.variance.iter().map(|v| v.sqrt()).collect()
    }

    /// The starting point given to [`Cem::new`].
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// Generations refit so far.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The variance added at the current generation, per dimension.
    fn added_variance(&self, dimension: usize) -> f64 {
        let fade = (1.0 - self.generation as f64 / self.config.noise_generations).max(0.0);
        self.config.extra_noise * self.initial_variance[dimension] * fade
    }

    fn sample(&mut self) -> Vec<f64> {
        let mut point: Vec<f64> = (0..self.mean.len())
            .map(|d| self.mean[d] + self.variance[d].sqrt() * standard_normal(&mut self.rng))
            .collect();
        self.bounds.bring_inside(self.config.boundary, &mut point);
        point
    }

    /// Indices of the elites among the scored points: best first, ties to the earlier point.
    fn elite_indices(&self, scores: &[f64]) -> Vec<usize> {
        let mut order: Vec<usize> = (0..scores.len()).collect();
        order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
        order.truncate(self.config.elites());
        order
    }

    /// The elites of the last generation that the next `ask` re-asks, best first.
    pub fn kept_elites(&self) -> &[Vec<f64>] {
        &self.kept_elites
    }

    fn refit(&mut self, elites: &[&Vec<f64>]) {
        let n = elites.len() as f64;
        let s = self.config.smoothing;
        for d in 0..self.mean.len() {
            let elite_mean = elites.iter().map(|e| e[d]).sum::<f64>() / n;
            let elite_variance = elites
                .iter()
                .map(|e| (e[d] - elite_mean) * (e[d] - elite_mean))
                .sum::<f64>()
                / n;
            self.mean[d] = (1.0 - s) * self.mean[d] + s * elite_mean;
            self.variance[d] =
                (1.0 - s) * self.variance[d] + s * (elite_variance + self.added_variance(d));
        }
        // Smoothing keeps the mean a convex combination of points of the box, but rounding may not.
        self.bounds
            .bring_inside(BoundaryRule::Clamp, &mut self.mean);
    }
}

impl AskTell for Cem {
    /// The incumbent (the current mean) first, then the kept elites of the last generation (if
    /// [`CemConfig::reevaluated_elites`] > 0), then `population` samples.
    fn ask(&mut self) -> Result<Vec<Vec<f64>>> {
        if self.budget.is_spent() {
            return Err(RlError::BudgetSpent {
                limit: self.budget.limit(),
            });
        }
        let mut candidates = Vec::with_capacity(self.config.population + 1);
        candidates.push(self.mean.clone());
        candidates.extend(self.kept_elites.iter().cloned());
        for _ in 0..self.config.population {
            candidates.push(self.sample());
        }
        self.pending = candidates.clone();
        Ok(candidates)
    }

    fn tell(&mut self, scores: &[f64], costs: &[f64]) -> Result<()> {
        check_told(self.pending.len(), scores, costs)?;
        self.budget.charge(costs)?;
        let pending = std::mem::take(&mut self.pending);
        self.budget.record(self.mean.clone(), scores[0]);
        // Kept elites and new samples compete on the same scenarios.
        let elites = self.elite_indices(&scores[1..]);
        let elite_points: Vec<&Vec<f64>> = elites.iter().map(|&i| &pending[i + 1]).collect();
        self.refit(&elite_points);
        self.kept_elites = elite_points
            .iter()
            .take(self.config.reevaluated_elites)
            .map(|&p| p.clone())
            .collect();
        self.generation += 1;
        Ok(())
    }

    fn incumbent(&self) -> &[f64] {
        &self.mean
    }

    fn budget(&self) -> &Budget {
        &self.budget
    }
}
