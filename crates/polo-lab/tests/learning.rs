//! Learning works: over a training run the trend line of total reward per trial rises and the trend line
//! of steps to win falls (paper Figs. 14 and 15), and the trained blocker makes the offence win more often
//! than no blocker and than a random blocker, on held-out seeds, with non-overlapping 95% Wilson intervals.
//!
//! One training run of two replicas is shared by the tests of this file.

use std::sync::OnceLock;

use polo_lab::TrendLine;
use polo_lab::evaluation::{EvalRow, HELD_OUT_SEED_BASE, evaluate};
use polo_lab::training::{TrainConfig, TrialSummary, train_replicas};
use strategies::blocker::{BlockerKind, Policy, Variant};
use strategies::game::GameConfig;

/// Trials per training run.
const TRIALS: usize = 2000;
/// Replica seeds (each replica is a whole run from its own seed).
const REPLICAS: [u64; 2] = [1, 2];
/// Held-out evaluation trials per blocker.
const EVAL_TRIALS: u64 = 500;
/// Threads used for training and evaluation.
const THREADS: usize = 2;

fn config() -> TrainConfig {
    TrainConfig::new(GameConfig::default(), TRIALS, 0, Variant::Paper)
}

fn trained() -> &'static [(Policy, Vec<TrialSummary>)] {
    static RUNS: OnceLock<Vec<(Policy, Vec<TrialSummary>)>> = OnceLock::new();
    RUNS.get_or_init(|| train_replicas(&config(), &REPLICAS, THREADS, &|_, _| {}).unwrap())
}

/// Least-squares trend of `value` over the trial index, for each replica.
fn trends(value: impl Fn(&TrialSummary) -> f64) -> Vec<TrendLine> {
    trained()
        .iter()
        .map(|(_, history)| {
            let points: Vec<(f64, f64)> =
                history.iter().map(|s| (s.trial as f64, value(s))).collect();
            TrendLine::fit(&points).unwrap()
        })
        .collect()
}

#[test]
fn total_reward_trend_rises() {
    for (replica, trend) in trends(|s| s.total_reward).iter().enumerate() {
        assert!(
            trend.slope > 0.0,
            "replica {replica}: reward trend slope {}",
            trend.slope
        );
    }
}

#[test]
fn steps_to_win_trend_falls() {
    let max_steps = config().game.max_steps;
    for (replica, trend) in trends(|s| f64::from(s.steps_to_win(max_steps)))
        .iter()
        .enumerate()
    {
        assert!(
            trend.slope < 0.0,
            "replica {replica}: steps-to-win trend slope {}",
            trend.slope
        );
    }
}

fn eval(kind: BlockerKind, policy: Option<&Policy>) -> EvalRow {
    let seeds = HELD_OUT_SEED_BASE..HELD_OUT_SEED_BASE + EVAL_TRIALS;
    evaluate(&config().game, kind, policy, seeds, THREADS).unwrap()
}

#[test]
fn trained_blocker_beats_no_blocker_and_a_random_one() {
    // The first replica's policy, fixed before looking at any result.
    let policy = &trained()[0].0;
    let learned = eval(BlockerKind::Learned, Some(policy));
    let none = eval(BlockerKind::None, None);
    let random = eval(BlockerKind::Random, None);
    let table = format!("learned {learned:?}\nnone {none:?}\nrandom {random:?}");
    assert!(learned.clearly_better_than(&none), "{table}");
    assert!(learned.clearly_better_than(&random), "{table}");
}
