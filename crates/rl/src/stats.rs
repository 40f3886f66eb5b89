//! Learning statistics.

use serde::{Deserialize, Serialize};

/// Running statistics of TD errors (Welford's algorithm: numerically stable, deterministic).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TdErrorStats {
    count: u64,
    mean: f64,
    m2: f64,
    mean_abs: f64,
    max_abs: f64,
    last: f64,
}

impl TdErrorStats {
    /// Adds one TD error.
    pub fn push(&mut self, delta: f64) {
        self.count += 1;
        let n = self.count as f64;
        let d = delta - self.mean;
        self.mean += d / n;
        self.m2 += d * (delta - self.mean);
        self.mean_abs += (delta.abs() - self.mean_abs) / n;
        self.max_abs = self.max_abs.max(delta.abs());
        self.last = delta;
    }

    /// Number of TD errors seen.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Mean TD error (0 if none).
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Population variance of the TD errors (0 with fewer than 2).
    pub fn variance(&self) -> f64 {
        if self.count < 2 {
            0.0
        } else {
            self.m2 / self.count as f64
        }
    }

    /// Mean absolute TD error: a convergence indicator (0 if none).
    pub fn mean_abs(&self) -> f64 {
        self.mean_abs
    }

    /// Largest absolute TD error.
    pub fn max_abs(&self) -> f64 {
        self.max_abs
    }

    /// Most recent TD error (0 if none).
    pub fn last(&self) -> f64 {
        self.last
    }

    /// `true` if every accumulator is finite (false only after TD errors near f64::MAX).
    pub(crate) fn is_finite(&self) -> bool {
        [self.mean, self.m2, self.mean_abs, self.max_abs, self.last]
            .iter()
            .all(|v| v.is_finite())
    }
}

/// Counters and TD-error statistics of a [`Learner`](crate::Learner). Visit counts live in its
/// [`QTable`](crate::QTable).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LearnerStats {
    /// Completed episodes (calls to `end_episode`).
    pub episodes: u64,
    /// Learning steps over all episodes (successful calls to `learn`).
    pub steps: u64,
    /// Learning steps in the current episode.
    pub episode_steps: u64,
    /// Sum of rewards in the current episode.
    pub episode_return: f64,
    /// Steps of the last completed episode.
    pub last_episode_steps: u64,
    /// Sum of rewards of the last completed episode.
    pub last_episode_return: f64,
    /// TD errors over all steps.
    pub td_error: TdErrorStats,
    /// TD errors of the current episode.
    pub episode_td_error: TdErrorStats,
    /// TD errors of the last completed episode.
    pub last_episode_td_error: TdErrorStats,
}

impl LearnerStats {
    /// `true` if every accumulator is finite (false only after rewards or TD errors near f64::MAX).
    pub(crate) fn is_finite(&self) -> bool {
        self.episode_return.is_finite()
            && self.last_episode_return.is_finite()
            && self.td_error.is_finite()
            && self.episode_td_error.is_finite()
            && self.last_episode_td_error.is_finite()
    }
}
