//! Evaluating a blocker: win rate of the offence over held-out seeds, with a 95% Wilson interval, and
//! paired comparisons of two blockers on the same seeds (difference with a 95% interval, exact McNemar
//! test).
//!
//! Evaluation trials are greedy (the learned brain uses its Mamdani controller, no exploration) and
//! start from seeds at or above [`HELD_OUT_SEED_BASE`], which training never uses
//! (see [`crate::training::training_trial_seed`]). Trials are split over threads by seed and merged in
//! seed order, so the result does not depend on the thread count.
//!
//! Two seed ranges keep tuning honest: settings are compared on [`TUNING_SEEDS`] (with training seeds
//! [`TUNING_TRAINING_SEEDS`]); the tables in the docs are measured once on [`REPORTING_SEEDS`] (with
//! training seeds [`REPORTING_TRAINING_SEEDS`]), which no comparison during development looks at.
//! [`CONFIRMATION_SEEDS`] is a third range, kept for confirming a result after the reporting range has
//! been looked at (`cargo xtask probe --range reporting` shows the reporting range's numbers for the
//! interceptor's family, so a design built on that family is confirmed on seeds nothing has seen).
//! [`HOLDOUT_SEEDS`] is a fourth, played once for the final tables of the default configuration after
//! every setting and every table on the other ranges was fixed: the one range no decision has seen.

use std::ops::{Range, RangeInclusive};

use serde::{Deserialize, Serialize};

use crate::error::LabError;
use crate::parallel::map_in_order;
use strategies::blocker::{BlockerKind, Policy, RewardMeter, make_brain};
use strategies::game::{GameConfig, Outcome, TrialReport, run_trial};
use strategies::player::BlockerBrain;
use strategies::reward::{RewardConfig, RewardTerms};

/// First evaluation seed: training trial seeds are always below it, so evaluation never replays a
/// start the blocker learned on.
pub const HELD_OUT_SEED_BASE: u64 = 1_000_000;

/// Most trials one evaluation (and one policy selection) plays: ten million, 80 MB of per-trial
/// results and days of play on two cores, far beyond the 1000 of the protocol. Beyond it the
/// evaluation fails with [`LabError::TooManyTrials`] before anything is played or allocated.
pub const MAX_TRIALS: u64 = 10_000_000;

/// Evaluation seeds for comparing settings during development (1000 trials).
pub const TUNING_SEEDS: Range<u64> = 1_000_000..1_001_000;
/// Evaluation seeds of the reported tables (1000 trials), never used to choose a setting.
pub const REPORTING_SEEDS: Range<u64> = 2_000_000..2_001_000;
/// Evaluation seeds for confirming a result on starts no comparison or table has looked at (1000
/// trials).
pub const CONFIRMATION_SEEDS: Range<u64> = 3_000_000..3_001_000;
/// Evaluation seeds played once, after every setting was fixed, for the final tables of the default
/// configuration (1000 trials).
pub const HOLDOUT_SEEDS: Range<u64> = 4_000_000..4_001_000;
/// Training-run seeds of the tuning comparisons.
pub const TUNING_TRAINING_SEEDS: RangeInclusive<u64> = 101..=105;
/// Training-run seeds of the reported study (ten replicas).
pub const REPORTING_TRAINING_SEEDS: RangeInclusive<u64> = 1..=10;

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

/// Outcome of one evaluation trial.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialResult {
    /// The trial's seed.
    pub seed: u64,
    /// Control steps to the goal, `None` when defended.
    pub goal_step: Option<u32>,
    /// Sum of the blocker's reward terms over the trial (debounced; shaping is a learner's own and not
    /// counted).
    pub total_reward: f64,
}

impl TrialResult {
    /// Whether the offence won.
    pub fn won(&self) -> bool {
        self.goal_step.is_some()
    }
}

/// Plays one greedy trial per seed in `seeds` with a fresh brain of `kind` (built from `policy` for the
/// kinds that need one), split over `threads` threads (at least 1); results in seed order, identical
/// for every thread count.
///
/// # Errors
/// An empty seed range, a missing policy, or any error of the game or the brain (a failing learned
/// controller fails the evaluation).
pub fn play(
    game: &GameConfig,
    kind: BlockerKind,
    policy: Option<&Policy>,
    seeds: Range<u64>,
    threads: usize,
) -> Result<Vec<TrialResult>, LabError> {
    check_seed_range(&seeds, "evaluation")?;
    // Fail early, before spawning threads, on a missing policy.
    make_brain(kind, policy)?;
    play_brains(game, seeds, threads, &|| {
        make_brain(kind, policy).map_err(LabError::from)
    })
}

/// Plays one trial per seed in `seeds` with a fresh brain from `new_brain`, split over `threads`
/// threads (at least 1); results in seed order, identical for every thread count. [`play`] is this with
/// the brains of a [`BlockerKind`].
///
/// # Errors
/// An empty seed range, or any error of `new_brain`, the game or the brain.
pub fn play_brains(
    game: &GameConfig,
    seeds: Range<u64>,
    threads: usize,
    new_brain: &(dyn Fn() -> Result<Box<dyn BlockerBrain>, LabError> + Sync),
) -> Result<Vec<TrialResult>, LabError> {
    play_metered(
        game,
        &game.reward,
        seeds,
        threads,
        new_brain,
        |seed, report, meter| {
            let goal_step = match report.outcome {
                Outcome::Goal { step } => Some(step),
                Outcome::Defended => None,
            };
            TrialResult {
                seed,
                goal_step,
                total_reward: meter.total(),
            }
        },
    )
}

/// A non-empty range of at most [`MAX_TRIALS`] seeds, for `what`.
fn check_seed_range(seeds: &Range<u64>, what: &'static str) -> Result<(), LabError> {
    if seeds.is_empty() {
        return Err(LabError::SeedRange {
            start: seeds.start,
            end: seeds.end,
        });
    }
    let trials = seeds.end - seeds.start;
    if trials > MAX_TRIALS {
        return Err(LabError::TooManyTrials {
            what,
            trials,
            max: MAX_TRIALS,
        });
    }
    Ok(())
}

/// The one evaluation loop: one trial per seed with a fresh brain from `new_brain`, scored by a
/// [`RewardMeter`] with `reward`, each trial summarised by `summary`; results in seed order on
/// `threads` threads, the first failure in seed order reported.
fn play_metered<R: Send>(
    game: &GameConfig,
    reward: &RewardConfig,
    seeds: Range<u64>,
    threads: usize,
    new_brain: &(dyn Fn() -> Result<Box<dyn BlockerBrain>, LabError> + Sync),
    summary: impl Fn(u64, &TrialReport, &RewardMeter<'_>) -> R + Sync,
) -> Result<Vec<R>, LabError> {
    check_seed_range(&seeds, "evaluation")?;
    let trials = map_in_order(seeds.collect(), threads, "evaluation", |_, seed| {
        let mut brain = new_brain()?;
        let mut meter = RewardMeter::new(brain.as_mut(), reward.clone());
        let report = run_trial(game, &mut meter, seed, false)?;
        Ok::<_, LabError>(summary(seed, &report, &meter))
    })?;
    // Every trial has run; the first failure in seed order is the one reported.
    trials.into_iter().collect()
}

/// Where a blocker's reward comes from: the mean of each reward term per trial over a seed range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RewardBreakdown {
    /// Trials played.
    pub trials: usize,
    /// Trials the offence won.
    pub wins: usize,
    /// Mean control steps per trial (a defended trial counts all its steps).
    pub mean_steps: f64,
    /// Mean of each term per trial (reward units), scored with the breakdown's reward settings.
    pub mean_terms: RewardTerms,
}

/// Plays one trial per seed in `seeds` with a fresh brain from `new_brain` (as [`play_brains`]) and
/// scores every step with `reward`, term by term: which terms a blocker earns, and how often. Sums are
/// taken in seed order, so the result does not depend on the thread count.
///
/// # Errors
/// An empty seed range, invalid `reward` settings, or any error of `new_brain`, the game or the brain.
pub fn reward_breakdown(
    game: &GameConfig,
    reward: &RewardConfig,
    seeds: Range<u64>,
    threads: usize,
    new_brain: &(dyn Fn() -> Result<Box<dyn BlockerBrain>, LabError> + Sync),
) -> Result<RewardBreakdown, LabError> {
    reward.validate()?;
    let trials = play_metered(
        game,
        reward,
        seeds,
        threads,
        new_brain,
        |_, report, meter| (report.outcome.is_goal(), report.steps, meter.term_totals()),
    )?;
    let n = trials.len();
    let mut terms = RewardTerms::default();
    let mut steps = 0_u64;
    for (_, s, t) in &trials {
        terms += *t;
        steps += u64::from(*s);
    }
    Ok(RewardBreakdown {
        trials: n,
        wins: trials.iter().filter(|(won, _, _)| *won).count(),
        mean_steps: steps as f64 / n as f64,
        mean_terms: terms.scaled(1.0 / n as f64),
    })
}

/// Plays `kind` on `seeds` (see [`play`]) and tallies the offence's wins.
///
/// # Errors
/// As [`play`].
pub fn evaluate(
    game: &GameConfig,
    kind: BlockerKind,
    policy: Option<&Policy>,
    seeds: Range<u64>,
    threads: usize,
) -> Result<EvalRow, LabError> {
    let results = play(game, kind, policy, seeds, threads)?;
    EvalRow::from_results(kind.name(), &results)
}

impl EvalRow {
    /// The row of a blocker named `name` from its trials.
    ///
    /// # Errors
    /// No trials, or a trial whose total reward is NaN or infinite.
    pub fn from_results(name: &str, results: &[TrialResult]) -> Result<Self, LabError> {
        let first_seed = results
            .first()
            .map(|r| r.seed)
            .ok_or_else(|| LabError::Empty {
                what: "an evaluation row's trial list",
            })?;
        if let Some(r) = results.iter().find(|r| !r.total_reward.is_finite()) {
            return Err(LabError::non_finite("trial total reward", r));
        }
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
        Ok(EvalRow {
            blocker: name.to_string(),
            trials,
            wins,
            win_rate: wins as f64 / trials as f64,
            ci95: wilson_interval(wins, trials, Z_95),
            mean_steps_to_goal,
            median_steps_to_goal,
            defended: trials - wins,
            mean_total_reward,
            first_seed,
        })
    }
}

/// Two blockers compared on the same seeds: the offence's win-rate difference (first minus second)
/// with a 95% paired interval, and the exact two-sided McNemar p-value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairedComparison {
    /// Name of the first blocker.
    pub first: String,
    /// Name of the second blocker.
    pub second: String,
    /// Shared seeds.
    pub trials: u64,
    /// Seeds the offence won with both.
    pub both: u64,
    /// Seeds won with the first only (discordant).
    pub first_only: u64,
    /// Seeds won with the second only (discordant).
    pub second_only: u64,
    /// `(first_only - second_only) / trials`: win rate of the first minus the second's.
    pub difference: f64,
    /// 95% interval of the difference for matched pairs (normal approximation with the paired variance).
    pub ci95: (f64, f64),
    /// Exact two-sided McNemar p-value: the binomial test of `first_only` out of the discordant pairs
    /// at one half. 1 when there is no discordant pair.
    pub mcnemar_p: f64,
}

/// Two non-empty lists of equal length `first` and `second`, or [`LabError::Unpaired`].
fn check_paired(first: usize, second: usize) -> Result<(), LabError> {
    if first == 0 || first != second {
        return Err(LabError::Unpaired { first, second });
    }
    Ok(())
}

impl PairedComparison {
    /// Compares `first` with `second`, trial by trial.
    ///
    /// # Errors
    /// Empty or unequal seed lists, seeds that differ, or more than [`MAX_TRIALS`] trials.
    pub fn new(
        first_name: &str,
        first: &[TrialResult],
        second_name: &str,
        second: &[TrialResult],
    ) -> Result<Self, LabError> {
        check_paired(first.len(), second.len())?;
        if let Some((a, b)) = first.iter().zip(second).find(|(a, b)| a.seed != b.seed) {
            return Err(LabError::SeedMismatch {
                first: a.seed,
                second: b.seed,
            });
        }
        let wins =
            |results: &[TrialResult]| results.iter().map(TrialResult::won).collect::<Vec<_>>();
        Self::from_wins(first_name, &wins(first), second_name, &wins(second))
    }

    /// Compares two blockers from whether the offence won each shared seed (`first[i]` and
    /// `second[i]` on the same seed, the caller's promise): for results played elsewhere, such as a
    /// Python agent's.
    ///
    /// # Errors
    /// Empty or unequal lists, or lists longer than [`MAX_TRIALS`]
    /// ([`LabError::TooManyTrials`]).
    pub fn from_wins(
        first_name: &str,
        first: &[bool],
        second_name: &str,
        second: &[bool],
    ) -> Result<Self, LabError> {
        check_paired(first.len(), second.len())?;
        if first.len() as u64 > MAX_TRIALS {
            return Err(LabError::TooManyTrials {
                what: "paired comparison",
                trials: first.len() as u64,
                max: MAX_TRIALS,
            });
        }
        let count = |f: fn(bool, bool) -> bool| {
            first.iter().zip(second).filter(|&(&a, &b)| f(a, b)).count() as u64
        };
        let both = count(|a, b| a && b);
        let first_only = count(|a, b| a && !b);
        let second_only = count(|a, b| !a && b);
        let trials = first.len() as u64;
        Ok(Self {
            first: first_name.to_string(),
            second: second_name.to_string(),
            trials,
            both,
            first_only,
            second_only,
            difference: (first_only as f64 - second_only as f64) / trials as f64,
            ci95: paired_difference_interval(first_only, second_only, trials, Z_95),
            mcnemar_p: mcnemar_exact_p(first_only, second_only)?,
        })
    }

    /// True when the first is better with `p < alpha`.
    pub fn first_better(&self, alpha: f64) -> bool {
        self.difference > 0.0 && self.mcnemar_p < alpha
    }

    /// The smallest win-rate difference this comparison could have shown at `p < alpha`, given its
    /// number of discordant seeds ([`detectable_difference`]).
    ///
    /// `None` also for counts no comparison makes (discordant seeds overflowing `u64` or more than the
    /// trials, as a hand-edited or corrupt serialised comparison may hold).
    pub fn detectable_difference(&self, alpha: f64) -> Option<f64> {
        let discordant = self.first_only.checked_add(self.second_only)?;
        detectable_difference(discordant, self.trials, alpha)
    }
}

/// The smallest win-rate difference `(b - c) / trials` that the exact McNemar test declares
/// significant (`p < alpha`) when `b + c = discordant` of the `trials` seeds are discordant; `None`
/// when not even `b = discordant, c = 0` is, or when `discordant > trials` or `trials` exceeds
/// [`MAX_TRIALS`] (counts no comparison of this crate makes).
///
/// This is the resolution of a paired comparison: two blockers whose outcomes differ on 44% of 1000
/// seeds (as any two different blockers of this game do, `docs/blocker.md`) cannot be told apart below
/// a difference of about 0.04, however the seeds are chosen.
pub fn detectable_difference(discordant: u64, trials: u64, alpha: f64) -> Option<f64> {
    if discordant > trials || trials == 0 || trials > MAX_TRIALS {
        return None;
    }
    // `discordant <= MAX_TRIALS` here, so the test always has its p-value.
    let significant = |b: u64| mcnemar_exact_p(b, discordant - b).is_ok_and(|p| p < alpha);
    if !significant(discordant) {
        return None;
    }
    // The p-value falls as b grows past discordant / 2: bisect for the first significant b.
    let (mut lo, mut hi) = (discordant / 2, discordant);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if significant(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let b = if significant(lo) { lo } else { hi };
    Some((2 * b) as f64 / trials as f64 - discordant as f64 / trials as f64)
}

/// Interval of a matched-pairs difference of proportions, `d +/- z se` with `d = (b - c) / n` and
/// `se = sqrt(b + c - (b - c)^2 / n) / n` (`b`, `c` the discordant counts), clamped to [-1, 1].
pub fn paired_difference_interval(b: u64, c: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (-1.0, 1.0);
    }
    let (b, c, n) = (b as f64, c as f64, n as f64);
    let d = (b - c) / n;
    let se = (b + c - (b - c) * (b - c) / n).max(0.0).sqrt() / n;
    ((d - z * se).max(-1.0), (d + z * se).min(1.0))
}

/// Exact two-sided McNemar p-value for discordant counts `b` and `c`: `min(1, 2 P(X <= min(b, c)))`
/// with `X ~ Binomial(b + c, 1/2)`, summed in log space so large counts neither underflow nor overflow.
///
/// The sum takes `min(b, c)` terms, so at most [`MAX_TRIALS`] discordant pairs are accepted.
///
/// # Errors
/// [`LabError::TooManyTrials`] when `b + c` exceeds [`MAX_TRIALS`] (or overflows `u64`): such
/// counts would take hours to sum.
pub fn mcnemar_exact_p(b: u64, c: u64) -> Result<f64, LabError> {
    let n = b
        .checked_add(c)
        .filter(|&n| n <= MAX_TRIALS)
        .ok_or_else(|| LabError::TooManyTrials {
            what: "McNemar test (discordant pairs)",
            trials: b.saturating_add(c),
            max: MAX_TRIALS,
        })?;
    if n == 0 {
        return Ok(1.0);
    }
    let k = b.min(c);
    let nf = n as f64;
    // ln C(n, i) + n ln(1/2), term by term: C(n, i) = C(n, i - 1) (n - i + 1) / i. The terms are
    // computed twice, the same way (no list of them is kept): once for the largest, once to sum.
    let log_terms = || {
        (0..=k).scan(-nf * std::f64::consts::LN_2, move |log_term, i| {
            if i > 0 {
                *log_term += ((n - i + 1) as f64).ln() - (i as f64).ln();
            }
            Some(*log_term)
        })
    };
    let largest = log_terms().fold(f64::NEG_INFINITY, f64::max);
    let tail = largest.exp() * log_terms().map(|t| (t - largest).exp()).sum::<f64>();
    Ok((2.0 * tail).min(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::strategy::Strategy;

    #[test]
    fn the_evaluation_ranges_are_disjoint_and_held_out() {
        let ranges = [
            TUNING_SEEDS,
            REPORTING_SEEDS,
            CONFIRMATION_SEEDS,
            HOLDOUT_SEEDS,
        ];
        for (i, a) in ranges.iter().enumerate() {
            assert!(
                a.start >= HELD_OUT_SEED_BASE && a.end - a.start == 1000,
                "{a:?}"
            );
            for b in &ranges[i + 1..] {
                assert!(a.end <= b.start || b.end <= a.start, "{a:?} overlaps {b:?}");
            }
        }
    }

    #[test]
    fn empty_and_oversized_seed_ranges_fail_before_any_play() {
        let game = GameConfig::default();
        let err = play(&game, BlockerKind::HandCoded, None, 5..5, 1).unwrap_err();
        assert!(matches!(err, LabError::SeedRange { start: 5, end: 5 }));
        // 10^14 trials would abort on allocating their seeds; they are refused at once.
        let huge = 1_000_000..1_000_000 + 100_000_000_000_000;
        let err = play(&game, BlockerKind::HandCoded, None, huge, 1).unwrap_err();
        assert!(matches!(
            err,
            LabError::TooManyTrials {
                trials: 100_000_000_000_000,
                max: MAX_TRIALS,
                ..
            }
        ));
        let over = 0..MAX_TRIALS + 1;
        let reward = RewardConfig::default();
        let err = reward_breakdown(&game, &reward, over, 1, &|| {
            make_brain(BlockerKind::HandCoded, None).map_err(LabError::from)
        })
        .unwrap_err();
        assert!(matches!(err, LabError::TooManyTrials { .. }));
    }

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
    fn detectable_difference_is_the_first_significant_split() {
        // 10 discordant of 100: 9 vs 1 gives p = 2 * 11 / 1024 = 0.021, 8 vs 2 gives 2 * 56 / 1024 = 0.109.
        let d = detectable_difference(10, 100, 0.05).unwrap();
        assert!((d - 0.08).abs() < 1e-12, "{d}");
        // Too few discordant seeds to ever be significant: 5 vs 0 gives p = 2 / 32 = 0.0625.
        assert_eq!(detectable_difference(5, 100, 0.05), None);
        assert_eq!(detectable_difference(0, 100, 0.05), None);
        assert_eq!(detectable_difference(101, 100, 0.05), None);
        // 440 of 1000 (two independent coin flips at 0.69): about 1.96 sqrt(440) / 1000 = 0.041.
        let d = detectable_difference(440, 1000, 0.05).unwrap();
        assert!((0.040..0.046).contains(&d), "{d}");
    }

    proptest::proptest! {
        #[test]
        fn detectable_difference_splits_significance(
            (discordant, trials) in (6u64..600).prop_flat_map(|d| (proptest::strategy::Just(d), d..2 * d + 10)),
        ) {
            let Some(d) = detectable_difference(discordant, trials, 0.05) else {
                return Ok(());
            };
            // d = (b - c) / trials with b + c = discordant: recover b and check both sides of the split.
            let b = ((d * trials as f64 + discordant as f64) / 2.0).round() as u64;
            proptest::prop_assert!(mcnemar_exact_p(b, discordant - b).unwrap() < 0.05);
            proptest::prop_assert!(mcnemar_exact_p(b - 1, discordant - b + 1).unwrap() >= 0.05);
        }
    }

    #[test]
    fn mcnemar_matches_hand_computed_binomial_tails() {
        // b = 0, c = 5: 2 * 0.5^5.
        assert!((mcnemar_exact_p(0, 5).unwrap() - 0.0625).abs() < 1e-15);
        // b = 2, c = 8: 2 * (1 + 10 + 45) / 1024.
        assert!((mcnemar_exact_p(2, 8).unwrap() - 112.0 / 1024.0).abs() < 1e-12);
        assert_eq!(
            mcnemar_exact_p(8, 2).unwrap(),
            mcnemar_exact_p(2, 8).unwrap()
        );
        assert_eq!(mcnemar_exact_p(5, 5).unwrap(), 1.0);
        assert_eq!(mcnemar_exact_p(0, 0).unwrap(), 1.0);
        // Large counts stay finite and tiny: 0 vs 2000.
        let p = mcnemar_exact_p(0, 2000).unwrap();
        assert!(p.is_finite() && p < 1e-300 || p == 0.0);
        // 120 vs 80 of 200 discordant: z = 40 / sqrt(200) = 2.83, p ~ 0.0057 (normal approximation).
        let p = mcnemar_exact_p(120, 80).unwrap();
        assert!(p > 0.004 && p < 0.008, "{p}");
    }

    #[test]
    fn huge_mcnemar_counts_are_refused_not_summed() {
        // u64::MAX + 1 used to overflow; 2^31 + 2^31 discordant pairs to allocate 16 GiB of terms
        // and sum them for minutes.
        for (b, c) in [(u64::MAX, 1), (1 << 31, 1 << 31), (MAX_TRIALS, 1)] {
            let err = mcnemar_exact_p(b, c).unwrap_err();
            assert!(
                matches!(
                    err,
                    LabError::TooManyTrials {
                        max: MAX_TRIALS,
                        ..
                    }
                ),
                "{err:?}"
            );
        }
        let p = mcnemar_exact_p(MAX_TRIALS / 2, MAX_TRIALS / 2).unwrap();
        assert_eq!(p, 1.0);
        // A comparison with impossible counts (a corrupt serialised one) has no detectable difference
        // instead of panicking or allocating terabytes.
        let mut cmp =
            PairedComparison::from_wins("a", &[true, false], "b", &[false, false]).unwrap();
        cmp.first_only = u64::MAX;
        cmp.second_only = 2;
        assert_eq!(cmp.detectable_difference(0.05), None);
        cmp.trials = u64::MAX;
        cmp.first_only = 1 << 40;
        cmp.second_only = 1 << 40;
        assert_eq!(cmp.detectable_difference(0.05), None);
        assert_eq!(detectable_difference(1 << 40, u64::MAX, 0.05), None);
    }

    #[test]
    fn non_finite_trial_rewards_are_refused() {
        let trial = TrialResult {
            seed: 1,
            goal_step: Some(3),
            total_reward: f64::NAN,
        };
        let err = EvalRow::from_results("x", &[trial]).unwrap_err();
        assert!(matches!(err, LabError::NonFinite { .. }), "{err:?}");
    }

    #[test]
    fn paired_interval_matches_the_formula() {
        // b = 60, c = 40 of n = 1000: d = 0.02, se = sqrt(100 - 0.4) / 1000.
        let (lo, hi) = paired_difference_interval(60, 40, 1000, Z_95);
        let se = (100.0f64 - 0.4).sqrt() / 1000.0;
        assert!((lo - (0.02 - Z_95 * se)).abs() < 1e-12);
        assert!((hi - (0.02 + Z_95 * se)).abs() < 1e-12);
        assert_eq!(paired_difference_interval(0, 0, 10, Z_95), (0.0, 0.0));
    }

    #[test]
    fn paired_comparison_counts_discordant_seeds() {
        let trial = |seed, won: bool| TrialResult {
            seed,
            goal_step: won.then_some(100),
            total_reward: 0.0,
        };
        let a = [
            trial(1, true),
            trial(2, true),
            trial(3, false),
            trial(4, false),
        ];
        let b = [
            trial(1, true),
            trial(2, false),
            trial(3, false),
            trial(4, false),
        ];
        let cmp = PairedComparison::new("a", &a, "b", &b).unwrap();
        assert_eq!((cmp.both, cmp.first_only, cmp.second_only), (1, 1, 0));
        assert_eq!(cmp.difference, 0.25);
        assert_eq!(cmp.mcnemar_p, 1.0);
        assert!(!cmp.first_better(0.05));
        let shifted = [
            trial(9, true),
            trial(2, false),
            trial(3, false),
            trial(4, false),
        ];
        assert!(PairedComparison::new("a", &a, "b", &shifted).is_err());
        assert!(PairedComparison::new("a", &a, "b", &b[..2]).is_err());
        let wins = |r: &[TrialResult]| r.iter().map(TrialResult::won).collect::<Vec<_>>();
        assert_eq!(
            PairedComparison::from_wins("a", &wins(&a), "b", &wins(&b)).unwrap(),
            cmp
        );
        assert!(PairedComparison::from_wins("a", &[], "b", &[]).is_err());
        assert!(PairedComparison::from_wins("a", &[true], "b", &[true, false]).is_err());
    }
}
