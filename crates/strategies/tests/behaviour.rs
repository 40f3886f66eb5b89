//! Behaviour of the attacker, the defender and the game loop on the real `polo_sim` world.
//!
//! The thresholds are the issue's: a lone attacker scores in at least 90 of 100 seeded trials within
//! 3000 steps; the defender lowers the attacker's win rate clearly (non-overlapping 95 % Wilson
//! intervals), and leaves it inside the band where a blocker can still change the result.

use polo_sim::{FishCommand, Observation};
use rand::rngs::Xoshiro256PlusPlus;
use strategies::StrategyError;
use strategies::blocker::IdleBlocker;
use strategies::game::{GameConfig, Outcome, TrialReport, run_trial};
use strategies::player::{BlockerBrain, StepFeedback, TrialEnd};

/// Counts the calls the game makes, to check the brain protocol.
#[derive(Default)]
struct Counting {
    acts: u32,
    feedbacks: u32,
    dones: u32,
    last_done: bool,
    ends: u32,
    goals: u32,
}

impl BlockerBrain for Counting {
    fn act(
        &mut self,
        _obs: &Observation,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        self.acts += 1;
        Ok(FishCommand::straight(8))
    }
    fn feedback(&mut self, step: &StepFeedback<'_>) -> Result<(), StrategyError> {
        assert!(step.after.time > step.before.time);
        let done = step.end.is_some();
        self.feedbacks += 1;
        self.dones += u32::from(done);
        self.last_done = done;
        if step.end == Some(TrialEnd::Goal) {
            self.goals += 1;
        }
        Ok(())
    }
    fn end_trial(&mut self) {
        self.ends += 1;
    }
}

const TRIALS: u64 = 100;

fn wins(cfg: &GameConfig, seeds: std::ops::Range<u64>) -> u64 {
    seeds
        .filter(|&seed| {
            let report = run_trial(cfg, &mut IdleBlocker, seed, false).expect("trial runs");
            assert!(report.steps <= cfg.max_steps);
            report.outcome.is_goal()
        })
        .count() as u64
}

/// 95 % Wilson score interval of `k` successes in `n` trials.
fn wilson(k: u64, n: u64) -> (f64, f64) {
    let z = 1.959_963_984_540_054_f64;
    let n = n as f64;
    let p = k as f64 / n;
    let denominator = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denominator;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denominator;
    (centre - half, centre + half)
}

fn lone_config() -> GameConfig {
    GameConfig {
        defender_enabled: false,
        ..GameConfig::default()
    }
}

#[test]
fn lone_attacker_scores_in_at_least_90_of_100_trials() {
    let cfg = lone_config();
    assert_eq!(cfg.max_steps, 3000);
    let won = wins(&cfg, 0..TRIALS);
    assert!(
        won >= 90,
        "lone attacker scored in {won} of {TRIALS} trials"
    );
}

#[test]
fn the_defender_lowers_the_win_rate_clearly_but_leaves_room_for_a_blocker() {
    let lone = wins(&lone_config(), 0..TRIALS);
    let defended = wins(&GameConfig::default(), 0..TRIALS);
    eprintln!(
        "attacker win rate over {TRIALS} seeds: alone {lone}, against the defender {defended}"
    );
    let (lone_low, _) = wilson(lone, TRIALS);
    let (defended_low, defended_high) = wilson(defended, TRIALS);
    assert!(
        defended_high < lone_low,
        "with the defender {defended}/{TRIALS} ({defended_low:.2}-{defended_high:.2}) vs alone {lone}/{TRIALS} (from {lone_low:.2})"
    );
    // The balance band of docs/strategies.md: hard enough that a blocker can raise the rate,
    // not so hard that it cannot.
    let rate = defended as f64 / TRIALS as f64;
    assert!(
        (0.10..=0.60).contains(&rate),
        "attacker vs defender win rate {rate}"
    );
}

fn same(a: &TrialReport, b: &TrialReport) -> bool {
    a.seed == b.seed && a.outcome == b.outcome && a.steps == b.steps && a.events == b.events
}

#[test]
fn a_trial_is_a_pure_function_of_config_and_seed() {
    let cfg = GameConfig {
        max_steps: 400,
        ..GameConfig::default()
    };
    let a = run_trial(&cfg, &mut IdleBlocker, 17, false).unwrap();
    let b = run_trial(&cfg, &mut IdleBlocker, 17, false).unwrap();
    assert!(same(&a, &b));
    let c = run_trial(&cfg, &mut IdleBlocker, 18, false).unwrap();
    assert!(!same(&a, &c), "different seeds gave identical trials");
}

#[test]
fn the_game_drives_the_brain_protocol_and_reports_consistently() {
    let cfg = GameConfig {
        max_steps: 250,
        ..GameConfig::default()
    };
    let mut brain = Counting::default();
    let report = run_trial(&cfg, &mut brain, 3, true).unwrap();
    assert_eq!(brain.acts, report.steps);
    assert_eq!(brain.feedbacks, report.steps);
    assert_eq!(brain.dones, 1);
    assert!(brain.last_done);
    assert_eq!(brain.ends, 1);
    assert_eq!(brain.goals, u32::from(report.outcome.is_goal()));
    match report.outcome {
        Outcome::Goal { step } => assert_eq!(step, report.steps),
        Outcome::Defended => assert_eq!(report.steps, cfg.max_steps),
    }
    assert!(
        report
            .events
            .iter()
            .all(|(step, _)| *step >= 1 && *step <= report.steps)
    );
    let recording = report.recording.expect("asked for a recording");
    assert_eq!(recording.len(), report.steps as usize + 1);
}

#[test]
fn bad_configurations_are_rejected() {
    let zero_steps = GameConfig {
        max_steps: 0,
        ..GameConfig::default()
    };
    assert!(run_trial(&zero_steps, &mut IdleBlocker, 0, false).is_err());
    let mut nan_gain = GameConfig::default();
    nan_gain.attacker.pusher.actions.heading_gain = f64::NAN;
    assert!(run_trial(&nan_gain, &mut IdleBlocker, 0, false).is_err());
    let mut bad_regions = GameConfig::default();
    bad_regions.defender.pusher.regions.radius = -1.0;
    assert!(run_trial(&bad_regions, &mut IdleBlocker, 0, false).is_err());
    let mut bad_world = GameConfig::default();
    bad_world.world.tank.length = f64::NAN;
    assert!(run_trial(&bad_world, &mut IdleBlocker, 0, false).is_err());
}
