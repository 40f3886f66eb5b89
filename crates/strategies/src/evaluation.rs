//! Evaluating a blocker: win rate of the offence over held-out seeds, with a 95% Wilson interval.
//!
//! Evaluation trials are greedy (the learned brain uses its Mamdani controller, no exploration) and
//! start from seeds at or above [`HELD_OUT_SEED_BASE`], which training never uses
//! (see [`crate::training::training_trial_seed`]). Trials are split over threads by seed and merged in
//! seed order, so the result does not depend on the thread count.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::blocker::{BlockerKind, Policy, make_brain};
use crate::error::StrategyError;
use crate::game::{GameConfig, Outcome, run_trial};

/// First evaluation seed: training trial seeds are always below it, so evaluation never replays a
/// start the blocker learned on.
pub const HELD_OUT_SEED_BASE: u64 = 1_000_000;

/// The normal quantile for a two-sided 95% interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// Wilson score interval for a binomial proportion: `successes` out of `n` trials, normal quantile `z`
/// (use [`Z_95`] for 95%).
///
/// Unlike the normal ("Wald") interval it stays inside [0, 1] and is not degenerate at 0 or n successes.
/// With `n = 0` the interval is the whole [0, 1]; `successes > n` is clamped to `n`.
pub fn wilson_interval(successes: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n_f = n as f64;
    let p = successes.min(n) as f64 / n_f;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n_f;
    let centre = (p + z2 / (2.0 * n_f)) / denominator;
    let half = z * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt() / denominator;
    // At 0 or n successes the bound on that side is exactly 0 or 1; computed, it can miss by a rounding.
    let low = if successes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let high = if successes >= n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (low, high)
}

/// One row of an evaluation table: how the offence fared with one blocker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalRow {
    /// Blocker name (`"none"`, `"random"`, `"handcoded"`, `"learned"`).
    pub blocker: String,
    /// Number of trials played.
    pub trials: u64,
    /// Trials the offence won (goal before the step limit).
    pub wins: u64,
    /// `wins / trials`.
    pub win_rate: f64,
    /// 95% Wilson interval of the win rate.
    pub ci95: (f64, f64),
    /// Mean control steps to the goal over won trials; `None` without wins.
    pub mean_steps_to_goal: Option<f64>,
    /// Median control steps to the goal over won trials; `None` without wins.
    pub median_steps_to_goal: Option<f64>,
    /// Trials that ran to the step limit (defended).
    pub defended: u64,
    /// Mean total blocker reward per trial.
    pub mean_total_reward: f64,
    /// First seed of the evaluated range.
    pub first_seed: u64,
}

impl EvalRow {
    /// True when the two rows' 95% intervals do not overlap and this row's is the higher one.
    pub fn clearly_better_than(&self, other: &EvalRow) -> bool {
        self.ci95.0 > other.ci95.1
    }
}

/// Outcome of one evaluation trial, kept for the merge.
#[derive(Clone, Copy, Debug)]
struct TrialResult {
    goal_step: Option<u32>,
    total_reward: f64,
}

/// Plays one greedy trial per seed in `seeds` with a fresh brain of `kind` (using `policy` for
/// [`BlockerKind::Learned`]) and tallies the offence's wins, split over `threads` threads (at least 1).
///
/// The result is identical for every thread count.
///
/// # Errors
/// An empty seed range, a learned blocker without a policy, or any error of the game.
pub fn evaluate(
    game: &GameConfig,
    kind: BlockerKind,
    policy: Option<&Policy>,
    seeds: Range<u64>,
    threads: usize,
) -> Result<EvalRow, StrategyError> {
    if seeds.is_empty() {
        return Err(StrategyError::InvalidConfig(
            "evaluation needs a non-empty seed range".into(),
        ));
    }
    // Fail early, before spawning threads, on a missing policy.
    make_brain(kind, policy)?;
    let seed_list: Vec<u64> = seeds.clone().collect();
    let results = parallel_map(&seed_list, threads, |seed| {
        let mut brain = make_brain(kind, policy)?;
        let report = run_trial(game, brain.as_mut(), seed, false)?;
        let goal_step = match report.outcome {
            Outcome::Goal { step } => Some(step),
            Outcome::Defended => None,
        };
        Ok(TrialResult {
            goal_step,
            total_reward: report.total_reward,
        })
    })?;
    Ok(tally(kind, seeds.start, &results))
}

fn tally(kind: BlockerKind, first_seed: u64, results: &[TrialResult]) -> EvalRow {
    let trials = results.len() as u64;
    let mut steps: Vec<u32> = results.iter().filter_map(|r| r.goal_step).collect();
    let wins = steps.len() as u64;
    steps.sort_unstable();
    let mean_steps_to_goal = (!steps.is_empty())
        .then(|| steps.iter().map(|&s| f64::from(s)).sum::<f64>() / steps.len() as f64);
    let median_steps_to_goal = (!steps.is_empty()).then(|| {
        let mid = steps.len() / 2;
        if steps.len() % 2 == 1 {
            f64::from(steps[mid])
        } else {
            0.5 * (f64::from(steps[mid - 1]) + f64::from(steps[mid]))
        }
    });
    let mean_total_reward = results.iter().map(|r| r.total_reward).sum::<f64>() / trials as f64;
    EvalRow {
        blocker: kind.name().to_string(),
        trials,
        wins,
        win_rate: wins as f64 / trials as f64,
        ci95: wilson_interval(wins, trials, Z_95),
        mean_steps_to_goal,
        median_steps_to_goal,
        defended: trials - wins,
        mean_total_reward,
        first_seed,
    }
}

/// Applies `job` to every item on `threads` scoped threads (item `i` goes to thread `i % threads`) and
/// returns the results in item order; the first error in item order wins.
pub(crate) fn parallel_map<T, R, F>(
    items: &[T],
    threads: usize,
    job: F,
) -> Result<Vec<R>, StrategyError>
where
    T: Copy + Sync,
    R: Send,
    F: Fn(T) -> Result<R, StrategyError> + Sync,
{
    let threads = threads.clamp(1, items.len().max(1));
    if threads == 1 {
        return items.iter().map(|&item| job(item)).collect();
    }
    let mut slots: Vec<Option<Result<R, StrategyError>>> = (0..items.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let job = &job;
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                scope.spawn(move || {
                    items
                        .iter()
                        .enumerate()
                        .skip(t)
                        .step_by(threads)
                        .map(|(i, &item)| (i, job(item)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for handle in handles {
            match handle.join() {
                Ok(done) => {
                    for (i, result) in done {
                        slots[i] = Some(result);
                    }
                }
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
    });
    slots
        .into_iter()
        .map(|slot| {
            slot.unwrap_or_else(|| Err(StrategyError::InvalidConfig("worker lost a result".into())))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::strategy::Strategy;

    #[test]
    fn wilson_matches_a_hand_computed_case() {
        // 50 of 100 at z = 1.96: centre 0.5, half-width 1.96 * sqrt(0.0025 + 0.000096) / 1.038416.
        let (lo, hi) = wilson_interval(50, 100, 1.96);
        let half = 1.96 * (0.0025f64 + 1.96 * 1.96 / 40_000.0).sqrt() / (1.0 + 1.96 * 1.96 / 100.0);
        assert!((lo - (0.5 - half)).abs() < 1e-12);
        assert!((hi - (0.5 + half)).abs() < 1e-12);
        assert!((hi - lo - 0.1924).abs() < 1e-3);
    }

    #[test]
    fn wilson_is_not_degenerate_at_the_ends() {
        let (lo, hi) = wilson_interval(0, 20, Z_95);
        assert_eq!(lo, 0.0);
        assert!(hi > 0.1 && hi < 0.2);
        let (lo, hi) = wilson_interval(20, 20, Z_95);
        assert!(lo > 0.8 && lo < 0.9);
        assert_eq!(hi, 1.0);
        assert_eq!(wilson_interval(0, 0, Z_95), (0.0, 1.0));
    }

    #[test]
    fn wilson_narrows_with_more_trials() {
        let (lo1, hi1) = wilson_interval(50, 100, Z_95);
        let (lo2, hi2) = wilson_interval(500, 1000, Z_95);
        assert!(hi2 - lo2 < hi1 - lo1);
        // Wilson score interval: n = 1000 at p = 0.5 gives about +/- 3 points.
        assert!((hi2 - lo2 - 0.062).abs() < 0.002);
    }

    proptest::proptest! {
        #[test]
        fn wilson_contains_the_rate_and_stays_in_the_unit_interval(
            (successes, n) in (1u64..5000).prop_flat_map(|n| (0..=n, proptest::strategy::Just(n)))
        ) {
            let (lo, hi) = wilson_interval(successes, n, Z_95);
            let p = successes as f64 / n as f64;
            proptest::prop_assert!((0.0..=1.0).contains(&lo) && (0.0..=1.0).contains(&hi));
            proptest::prop_assert!(lo <= p && p <= hi, "{} not in [{}, {}]", p, lo, hi);
            // Four times the trials at the same rate never widens the interval.
            let (lo4, hi4) = wilson_interval(4 * successes, 4 * n, Z_95);
            proptest::prop_assert!(hi4 - lo4 <= hi - lo + 1e-12);
        }
    }

    #[test]
    fn parallel_map_keeps_item_order_and_first_error() {
        let items: Vec<u64> = (0..37).collect();
        for threads in 1..5 {
            let out = parallel_map(&items, threads, |x| Ok(x * x)).unwrap();
            assert_eq!(out, items.iter().map(|x| x * x).collect::<Vec<_>>());
        }
        let err = parallel_map(&items, 3, |x| {
            if x == 5 || x == 9 {
                Err(StrategyError::InvalidInput(format!("bad {x}")))
            } else {
                Ok(x)
            }
        })
        .unwrap_err();
        assert!(err.to_string().contains("bad 5"));
    }
}
