//! Racing candidates on shared scenarios: [`Race`] (design in its docs).

use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError, check_range};

/// The confidence bound a [`Race`] tests with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RaceBound {
    /// Hoeffding: `mean + R sqrt(ln(1/delta) / (2 t))` for differences of range `R`.
    Hoeffding,
    /// Empirical Bernstein (Maurer and Pontil 2009, theorem 4):
    /// `mean + sqrt(2 V ln(2/delta) / t) + 7 R ln(2/delta) / (3 (t - 1))`, `V` the sample variance.
    Bernstein,
}

/// A race among candidates scored on shared scenarios, in batches.
///
/// Racing: dropping candidates whose paired scores show, with high confidence, that they are worse
/// than the leader, as scores arrive in batches on scenarios shared by every candidate still running.
///
/// Maron and Moore ("Hoeffding races", NIPS 1993) evaluate all candidates on the same stream of test
/// points and drop a candidate as soon as a confidence bound shows that it is not the best; Heidrich-
/// Meisner and Igel ("Hoeffding and Bernstein races for selecting policies in evolutionary direct
/// policy search", ICML 2009) use such races to spend evaluations where candidates are close. Here the
/// bound is on the *paired* difference `d_k = s_i,k - s_L,k` between candidate `i` and the leader `L`
/// on scenario `k`: with common random numbers its spread is much smaller than a single score's, and
/// the empirical Bernstein bound ([`RaceBound::Bernstein`], Maurer and Pontil, "Empirical Bernstein
/// bounds and sample variance penalization", COLT 2009, theorem 4) profits from that, where
/// Hoeffding's ([`RaceBound::Hoeffding`]) sees only the range.
///
/// Candidate `i` is dropped after batch `b` when the upper confidence bound of its mean paired
/// difference to the leader is below 0. Each test is run at level `delta / (K (K - 1) b (b + 1))` for
/// `K` candidates, a union bound over the ordered pairs and, since `sum_b 1 / (b (b + 1)) = 1`, over
/// the batches: the probability that the truly best candidate is ever dropped is at most `delta`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Race {
    scores: Vec<Vec<f64>>,
    alive: Vec<bool>,
    lo: f64,
    hi: f64,
    delta: f64,
    bound: RaceBound,
    batches: u64,
}

impl Race {
    /// A race among `candidates` whose scores lie in `[lo, hi]`, dropping the true best with
    /// probability at most `delta`.
    ///
    /// # Errors
    /// [`RlError::Empty`] for no candidate, [`RlError::InvalidBounds`] for a non-finite range or
    /// `lo >= hi`, [`RlError::InvalidParameter`] for `delta` outside `(0, 1)`.
    pub fn new(candidates: usize, lo: f64, hi: f64, delta: f64, bound: RaceBound) -> Result<Self> {
        if candidates == 0 {
            return Err(RlError::Empty("race candidates"));
        }
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(RlError::InvalidBounds {
                dimension: 0,
                lo,
                hi,
            });
        }
        check_range(
            "delta",
            delta,
            f64::MIN_POSITIVE,
            1.0 - f64::EPSILON,
            "must be in (0, 1)",
        )?;
        Ok(Self {
            scores: vec![Vec::new(); candidates],
            alive: vec![true; candidates],
            lo,
            hi,
            delta,
            bound,
            batches: 0,
        })
    }

    /// The candidates still running, in index order: the order [`Race::add_batch`] expects.
    pub fn alive(&self) -> Vec<usize> {
        (0..self.alive.len()).filter(|&i| self.alive[i]).collect()
    }

    /// Mean score of candidate `i` over the scenarios it played (`None` before any, or out of range).
    pub fn mean(&self, i: usize) -> Option<f64> {
        let scores = self.scores.get(i)?;
        (!scores.is_empty()).then(|| scores.iter().sum::<f64>() / scores.len() as f64)
    }

    /// Scenarios played by the candidates still running.
    pub fn scenarios(&self) -> usize {
        self.alive().first().map_or(0, |&i| self.scores[i].len())
    }

    /// The running candidate with the highest mean (ties to the lowest index).
    pub fn leader(&self) -> usize {
        let alive = self.alive();
        let mut best = alive[0];
        for &i in &alive[1..] {
            if self.mean(i) > self.mean(best) {
                best = i;
            }
        }
        best
    }

    /// Adds one batch of scores, `scores[j]` for the `j`-th running candidate (see [`Race::alive`]),
    /// all on the same scenarios, then drops the candidates shown worse than the leader. Returns the
    /// dropped indices. On error nothing changes.
    ///
    /// # Errors
    /// [`RlError::LengthMismatch`] for a slice per running candidate missing or of another length
    /// than the first, [`RlError::Empty`] for an empty batch, [`RlError::InvalidParameter`] for a
    /// score that is not finite or lies outside `[lo, hi]`.
    pub fn add_batch(&mut self, scores: &[&[f64]]) -> Result<Vec<usize>> {
        let alive = self.alive();
        self.check_batch(&alive, scores)?;
        for (&i, batch) in alive.iter().zip(scores) {
            self.scores[i].extend_from_slice(batch);
        }
        self.batches += 1;
        let level = self.level();
        let leader = self.leader();
        let mut dropped = Vec::new();
        for &i in &alive {
            if i != leader && self.upper_bound(i, leader, level) < 0.0 {
                self.alive[i] = false;
                dropped.push(i);
            }
        }
        Ok(dropped)
    }

    /// Successive halving (Karnin, Koren and Somekh, "Almost optimal exploration in multi-armed
    /// bandits", ICML 2013): keeps the better half of the running candidates by mean, rounded up, and
    /// returns the dropped ones. Without a confidence test, so the true best may go: use it where
    /// the budget, not the confidence, decides.
    pub fn halve(&mut self) -> Vec<usize> {
        let mut order = self.alive();
        order.sort_by(|&a, &b| {
            let (ma, mb) = (
                self.mean(a).unwrap_or(f64::MIN),
                self.mean(b).unwrap_or(f64::MIN),
            );
            mb.total_cmp(&ma)
        });
        let dropped = order.split_off(order.len().div_ceil(2));
        for &i in &dropped {
            self.alive[i] = false;
        }
        dropped
    }

    fn check_batch(&self, alive: &[usize], scores: &[&[f64]]) -> Result<()> {
        if scores.len() != alive.len() {
            return Err(RlError::LengthMismatch {
                what: "score batches (one per running candidate)",
                expected: alive.len(),
                found: scores.len(),
            });
        }
        let n = scores[0].len();
        if n == 0 {
            return Err(RlError::Empty("scenarios in a batch"));
        }
        for batch in scores {
            if batch.len() != n {
                return Err(RlError::LengthMismatch {
                    what: "scores in a batch",
                    expected: n,
                    found: batch.len(),
                });
            }
            if let Some(&bad) = batch
                .iter()
                .find(|s| !(s.is_finite() && **s >= self.lo && **s <= self.hi))
            {
                return Err(RlError::InvalidParameter {
                    name: "score",
                    value: bad,
                    reason: "must be finite and within the race's [lo, hi]",
                });
            }
        }
        Ok(())
    }

    /// The test level of the current batch: `delta / (K (K - 1) b (b + 1))`.
    fn level(&self) -> f64 {
        let k = self.alive.len() as f64;
        let b = self.batches as f64;
        self.delta / ((k * (k - 1.0)).max(1.0) * b * (b + 1.0))
    }

    /// Upper confidence bound of the mean of `scores[i] - scores[leader]` at `level`.
    fn upper_bound(&self, i: usize, leader: usize, level: f64) -> f64 {
        let differences: Vec<f64> = self.scores[i]
            .iter()
            .zip(&self.scores[leader])
            .map(|(a, b)| a - b)
            .collect();
        let t = differences.len() as f64;
        let mean = differences.iter().sum::<f64>() / t;
        let range = 2.0 * (self.hi - self.lo);
        match self.bound {
            RaceBound::Hoeffding => mean + range * ((1.0 / level).ln() / (2.0 * t)).sqrt(),
            RaceBound::Bernstein => {
                if differences.len() < 2 {
                    return f64::INFINITY;
                }
                let variance = differences
                    .iter()
                    .map(|d| (d - mean) * (d - mean))
                    .sum::<f64>()
                    / (t - 1.0);
                let log = (2.0 / level).ln();
                mean + (2.0 * variance * log / t).sqrt() + 7.0 * range * log / (3.0 * (t - 1.0))
            }
        }
    }
}
