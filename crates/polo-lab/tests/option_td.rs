//! The TD learner over the options (`polo_lab::option_td`): the interceptor at budget 0, determinism,
//! budget accounting, the goal terminal and the cap a truncation, learning, the final choice, files,
//! bad inputs. Short trials (`max_steps` 300 to 600), a few dozen of them.

use std::path::PathBuf;

use polo_lab::evaluation::play_brains;
use polo_lab::option_td::{
    FeatureMap, OptionSarsa, SarsaOptionsConfig, SarsaOptionsLearner, TdFeatures,
};
use polo_lab::{BlockerLearner, LabError, STEPS_PER_TRIAL_EQUIVALENT};
use proptest::prelude::*;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{Exploration, LinearSarsa, RlError, Schedule};
use strategies::blocker::options::{FEATURE_RANGES, INTERCEPTOR_OPTION, OptionFeatures};
use strategies::blocker::{InterceptorBlocker, InterceptorConfig};
use strategies::game::GameConfig;
use strategies::{BlockerBrain, StrategyError, TrialEnd, TrialReport, run_trial};

fn short_game(max_steps: u32) -> GameConfig {
    GameConfig {
        max_steps,
        ..GameConfig::default()
    }
}

fn recorded(game: &GameConfig, brain: &mut dyn BlockerBrain, seed: u64) -> TrialReport {
    run_trial(game, brain, seed, true).unwrap()
}

/// Asserts two trials are the same, step for step: outcome, events and every recorded pose.
fn assert_same_trial(a: &TrialReport, b: &TrialReport) {
    assert_eq!(a.outcome, b.outcome);
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.events, b.events);
    assert_eq!(a.recording, b.recording);
    assert!(a.recording.is_some());
}

#[test]
fn the_untrained_greedy_policy_is_the_interceptor_bit_for_bit() {
    let game = short_game(600);
    for config in [SarsaOptionsConfig::default(), SarsaOptionsConfig::fuzzy()] {
        let learner = SarsaOptionsLearner::with_config(config, 7, &game, 1).unwrap();
        assert_eq!(learner.used(), 0.0);
        for seed in [3, 11, 29] {
            let mut interceptor = InterceptorBlocker::new(InterceptorConfig::default()).unwrap();
            let expected = recorded(&game, &mut interceptor, seed);
            let mut brain = learner.brain(&game).unwrap();
            assert_same_trial(&recorded(&game, brain.as_mut(), seed), &expected);
        }
    }
}

#[test]
fn same_seed_same_weights_other_seed_other_weights() {
    let game = short_game(300);
    let run = |seed| {
        let mut learner = SarsaOptionsLearner::new(seed, &game, 1).unwrap();
        learner.advance_to(3.0).unwrap();
        learner
    };
    let (a, b, c) = (run(5), run(5), run(6));
    let bits = |l: &SarsaOptionsLearner| {
        let sarsa = l.values().sarsa();
        let features = sarsa.config().features;
        (0..sarsa.config().actions)
            .flat_map(|a| (0..features).map(move |i| (a, i)))
            .map(|(a, i)| sarsa.weight(a, i).unwrap().to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.steps(), b.steps());
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn the_budget_counts_every_step_played() {
    let game = short_game(300);
    let mut learner = SarsaOptionsLearner::new(1, &game, 2).unwrap();
    let mut manual = SarsaOptionsLearner::new(1, &game, 2).unwrap();
    learner.advance_to(2.0).unwrap();
    let mut steps = 0u64;
    let mut last = 0;
    while trial_equivalents(steps) < 2.0 {
        last = manual.play_training_trial().unwrap();
        steps += u64::from(last);
    }
    assert_eq!(learner.steps(), steps);
    assert_eq!(learner.trials(), manual.trials());
    assert_eq!(learner.used(), steps as f64 / STEPS_PER_TRIAL_EQUIVALENT);
    assert!(learner.used() >= 2.0);
    assert!(trial_equivalents(steps - u64::from(last)) < 2.0);
    // Already past: nothing more is played.
    learner.advance_to(1.0).unwrap();
    assert_eq!(learner.steps(), steps);

    // The final choice's two evaluations count too, on the seeds after the training ones.
    let next = learner.training_seed(learner.trials()).unwrap();
    let pick = learner.finalize(6).unwrap();
    assert_eq!(pick.scenarios, 6);
    let evaluated = |brain: &(dyn Fn() -> Result<Box<dyn BlockerBrain>, LabError> + Sync)| {
        play_brains(&game, next..next + 6, 1, brain)
            .unwrap()
            .iter()
            .map(|r| u64::from(r.goal_step.unwrap_or(game.max_steps)))
            .sum::<u64>()
    };
    let greedy = evaluated(&|| Ok(Box::new(manual.greedy_brain(&game)?)));
    let interceptor = evaluated(&|| Ok(Box::new(InterceptorBlocker::new(Default::default())?)));
    assert_eq!(learner.steps(), steps + greedy + interceptor);
}

fn trial_equivalents(steps: u64) -> f64 {
    polo_lab::trial_equivalents(steps)
}

#[test]
fn training_seeds_are_below_the_held_out_ranges_and_used_once() {
    let game = short_game(300);
    for seed in [0, 1, u64::MAX] {
        let learner = SarsaOptionsLearner::new(seed, &game, 1).unwrap();
        let first = learner.training_seed(0).unwrap();
        let last = learner
            .training_seed(polo_lab::option_td::TRAINING_SEED_SPAN - 1)
            .unwrap();
        assert!(last < 1_000_000 && first < last);
        assert!(matches!(
            learner.training_seed(polo_lab::option_td::TRAINING_SEED_SPAN),
            Err(LabError::TooManyTrials { .. })
        ));
    }
}

fn features(scale: f64) -> OptionFeatures {
    OptionFeatures {
        defender_disk: 0.4 * scale,
        disk_gate: 1.5 * scale,
        attacker_disk: 0.2 * scale,
        blocker_defender: 0.9 * scale,
        defender_heading_to_disk: 0.3 * scale,
        blocker_blocking_point: 0.5 * scale,
        disk_side: 0.1 * scale,
    }
}

/// Greedy values with one-step backups and alpha 0.1, so one decision's update is known exactly.
fn greedy_values(alpha: f64, lambda: f64) -> OptionSarsa {
    let config = SarsaOptionsConfig {
        alpha: Schedule::constant(alpha),
        lambda,
        exploration: Exploration::Greedy,
        ..SarsaOptionsConfig::default()
    };
    let map = FeatureMap::new(config.features).unwrap();
    let sarsa = LinearSarsa::new(config.sarsa_config(map.len())).unwrap();
    OptionSarsa::new(sarsa, map, true).unwrap()
}

/// Plays one decision of ten steps at `f`, rewarded `last_reward` on its tenth step, ended by `end`.
fn one_decision(values: &mut OptionSarsa, f: &OptionFeatures, last_reward: f64, end: TrialEnd) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    assert_eq!(values.decide(f, &mut rng).unwrap(), INTERCEPTOR_OPTION);
    for step in 0..10 {
        values
            .reward(if step == 9 { last_reward } else { 0.0 })
            .unwrap();
    }
    values.end_decision(10, f, Some(end)).unwrap();
}

#[test]
fn a_goal_is_terminal_and_the_cap_bootstraps() {
    let margin = SarsaOptionsConfig::default().interceptor_margin;
    let (alpha, gamma) = (0.1, 0.999_f64);
    let f = features(1.0);

    let mut goal = greedy_values(alpha, 0.0);
    one_decision(&mut goal, &f, 1.0, TrialEnd::Goal);
    let target = gamma.powi(9);
    let expected = margin + alpha * (target - margin);
    assert!((goal.values(&f).unwrap()[INTERCEPTOR_OPTION] - expected).abs() < 1e-12);

    let mut cut = greedy_values(alpha, 0.0);
    one_decision(&mut cut, &f, 0.0, TrialEnd::TimeLimit);
    let bootstrap = gamma.powi(10) * margin;
    let expected = margin + alpha * (bootstrap - margin);
    let value = cut.values(&f).unwrap()[INTERCEPTOR_OPTION];
    assert!((value - expected).abs() < 1e-12, "{value} vs {expected}");
    // A terminal cap would have pulled the value toward 0: margin * (1 - alpha).
    assert!(value > margin * (1.0 - alpha) + 0.001);
    assert!(cut.is_idle() && goal.is_idle());
    assert_eq!(cut.sarsa().episodes(), 1);
}

#[test]
fn a_continuing_decision_learns_at_the_next_decision_on_sarsas_next_option() {
    let margin = SarsaOptionsConfig::default().interceptor_margin;
    let alpha = 0.1;
    let (f, g) = (features(1.0), features(0.5));
    let mut values = greedy_values(alpha, 0.0);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
    values.decide(&f, &mut rng).unwrap();
    for _ in 0..10 {
        values.reward(0.0).unwrap();
    }
    values.end_decision(10, &g, None).unwrap();
    // Not learned yet: Sarsa needs the next option (the value is still the margin, up to the rounding
    // of a sum of 56 tile weights).
    assert!((values.values(&f).unwrap()[INTERCEPTOR_OPTION] - margin).abs() < 1e-15);
    let before_g = values.values(&g).unwrap()[INTERCEPTOR_OPTION];
    assert_eq!(values.decide(&g, &mut rng).unwrap(), INTERCEPTOR_OPTION);
    let expected = margin + alpha * (0.999_f64.powi(10) * before_g - margin);
    assert!((values.values(&f).unwrap()[INTERCEPTOR_OPTION] - expected).abs() < 1e-12);
    assert_eq!(values.sarsa().decisions(), 1);
}

#[test]
fn a_decision_out_of_order_is_an_error_not_garbage() {
    let mut values = greedy_values(0.1, 0.0);
    let f = features(1.0);
    assert!(matches!(
        values.reward(0.0),
        Err(StrategyError::Internal(_))
    ));
    assert!(values.end_decision(10, &f, None).is_err());
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    values.decide(&f, &mut rng).unwrap();
    values.reward(0.0).unwrap();
    // One reward, but ten steps claimed.
    assert!(values.end_decision(10, &f, Some(TrialEnd::Goal)).is_err());
    values.end_trial();
    assert!(values.is_idle());
    let mut bad = f;
    bad.disk_gate = f64::NAN;
    assert!(matches!(
        values.decide(&bad, &mut rng),
        Err(StrategyError::NonFinite { .. })
    ));
    assert!(values.reward(f64::INFINITY).is_err());
}

#[test]
fn learning_moves_the_weights_and_explores_other_options() {
    let game = short_game(300);
    let mut learner = SarsaOptionsLearner::new(9, &game, 1).unwrap();
    let fresh = learner.values().sarsa().clone();
    learner.advance_to(4.0).unwrap();
    let sarsa = learner.values().sarsa();
    assert!(sarsa.decisions() > 0);
    assert_eq!(sarsa.episodes(), learner.trials());
    let features = sarsa.config().features;
    let moved = |a: usize| {
        (0..features)
            .filter(|&i| sarsa.weight(a, i) != fresh.weight(a, i))
            .count()
    };
    assert!(moved(INTERCEPTOR_OPTION) > 0);
    assert!((1..sarsa.config().actions).any(|a| moved(a) > 0));
}

#[test]
fn the_final_choice_ships_what_it_says() {
    let game = short_game(400);
    let mut learner = SarsaOptionsLearner::new(4, &game, 2).unwrap();
    learner.advance_to(2.0).unwrap();
    assert!(learner.describe().contains("no final choice"));
    let pick = learner.finalize(8).unwrap();
    assert!(pick.gain.is_finite() && pick.standard_error >= 0.0);
    let words = learner.describe();
    assert!(words.starts_with("sarsa-options"));
    assert_eq!(learner.final_pick(), Some(pick));
    let seed = 77;
    let mut shipped = learner.brain(&game).unwrap();
    let shipped = recorded(&game, shipped.as_mut(), seed);
    if pick.learned_kept {
        assert!(words.contains("learned policy kept"));
        let mut greedy = learner.greedy_brain(&game).unwrap();
        assert_same_trial(&shipped, &recorded(&game, &mut greedy, seed));
    } else {
        assert!(words.contains("interceptor kept"));
        let mut interceptor = InterceptorBlocker::new(InterceptorConfig::default()).unwrap();
        assert_same_trial(&shipped, &recorded(&game, &mut interceptor, seed));
    }
    // More training voids the choice.
    learner.play_training_trial().unwrap();
    assert_eq!(learner.final_pick(), None);
}

#[test]
fn a_tie_keeps_the_interceptor() {
    // At budget 0 the greedy policy is the interceptor: every paired difference is 0.
    let game = short_game(300);
    let mut learner = SarsaOptionsLearner::new(2, &game, 1).unwrap();
    let pick = learner.finalize(5).unwrap();
    assert!(!pick.learned_kept);
    assert_eq!((pick.gain, pick.standard_error), (0.0, 0.0));
}

fn temp_file(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("polo-lab-option-td-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn a_saved_learner_continues_exactly_and_a_corrupt_file_is_refused() {
    let game = short_game(300);
    let mut learner = SarsaOptionsLearner::new(3, &game, 1).unwrap();
    learner.advance_to(1.0).unwrap();
    let path = temp_file("learner.fpopttd");
    learner.save(&path).unwrap();
    let mut back = SarsaOptionsLearner::load(&path, 2).unwrap();
    assert_eq!(back.values(), learner.values());
    assert_eq!(back.steps(), learner.steps());
    learner.advance_to(2.0).unwrap();
    back.advance_to(2.0).unwrap();
    assert_eq!(back.values(), learner.values());
    assert_eq!(back.describe(), learner.describe());

    let mut bytes = std::fs::read(&path).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0x5a;
    let corrupt = temp_file("corrupt.fpopttd");
    std::fs::write(&corrupt, &bytes).unwrap();
    assert!(matches!(
        SarsaOptionsLearner::load(&corrupt, 1),
        Err(LabError::Rl(_))
    ));
    std::fs::write(&corrupt, &bytes[..10]).unwrap();
    assert!(matches!(
        SarsaOptionsLearner::load(&corrupt, 1),
        Err(LabError::Rl(_))
    ));
    assert!(SarsaOptionsLearner::load(&temp_file("missing"), 1).is_err());
}

#[test]
fn bad_settings_are_typed_errors() {
    let game = GameConfig::default();
    let with = |config: SarsaOptionsConfig| SarsaOptionsLearner::with_config(config, 1, &game, 1);
    assert!(matches!(
        SarsaOptionsLearner::new(1, &game, 0),
        Err(LabError::ZeroCount { name: "threads" })
    ));
    for gamma in [0.0, -0.5, 1.5, f64::NAN] {
        let config = SarsaOptionsConfig {
            gamma,
            ..SarsaOptionsConfig::default()
        };
        assert!(matches!(
            with(config),
            Err(LabError::InvalidParameter { name: "gamma", .. })
        ));
    }
    for margin in [0.0, -0.1, f64::INFINITY, f64::NAN] {
        let config = SarsaOptionsConfig {
            interceptor_margin: margin,
            ..SarsaOptionsConfig::default()
        };
        assert!(matches!(
            with(config),
            Err(LabError::InvalidParameter {
                name: "interceptor_margin",
                ..
            })
        ));
    }
    for z in [-1.0, 11.0, f64::NAN] {
        let config = SarsaOptionsConfig {
            final_z: z,
            ..SarsaOptionsConfig::default()
        };
        assert!(with(config).is_err());
    }
    for lambda in [-0.1, 1.1, f64::NAN] {
        let config = SarsaOptionsConfig {
            lambda,
            ..SarsaOptionsConfig::default()
        };
        assert!(matches!(
            with(config),
            Err(LabError::Rl(RlError::InvalidParameter { .. }))
        ));
    }
    let config = SarsaOptionsConfig {
        alpha: Schedule::constant(2.0),
        ..SarsaOptionsConfig::default()
    };
    assert!(matches!(with(config), Err(LabError::Rl(_))));
    for (tilings, intervals) in [(0, 8), (8, 0), (65, 8)] {
        let config = SarsaOptionsConfig {
            features: TdFeatures::Tiles { tilings, intervals },
            ..SarsaOptionsConfig::default()
        };
        assert!(matches!(
            with(config),
            Err(LabError::Strategy(StrategyError::InvalidParameter { .. }))
        ));
    }
    let bad_game = GameConfig {
        max_steps: 0,
        ..GameConfig::default()
    };
    assert!(SarsaOptionsLearner::new(1, &bad_game, 1).is_err());
    let mut learner = SarsaOptionsLearner::new(1, &short_game(300), 1).unwrap();
    for budget in [f64::NAN, -1.0, f64::INFINITY] {
        assert!(matches!(
            learner.advance_to(budget),
            Err(LabError::InvalidParameter { name: "budget", .. })
        ));
    }
    assert!(matches!(
        learner.finalize(0),
        Err(LabError::ZeroCount { name: "scenarios" })
    ));
    assert_eq!(learner.steps(), 0);
}

/// Option features anywhere in (and a little beyond) their fixed ranges.
fn any_features() -> impl Strategy<Value = OptionFeatures> {
    let unit = || 0.0..1.0_f64;
    (unit(), unit(), unit(), unit(), unit(), unit(), unit()).prop_map(|u| {
        let spread = |k: usize, x: f64| {
            let (lo, hi) = FEATURE_RANGES[k];
            lo - 0.1 + x * (hi - lo + 0.2)
        };
        OptionFeatures {
            defender_disk: spread(0, u.0),
            disk_gate: spread(1, u.1),
            attacker_disk: spread(2, u.2),
            blocker_defender: spread(3, u.3),
            defender_heading_to_disk: spread(4, u.4),
            blocker_blocking_point: spread(5, u.5),
            disk_side: spread(6, u.6),
        }
    })
}

proptest! {
    #[test]
    fn features_are_sparse_in_range_and_sum_to_one(f in any_features()) {
        for config in [TdFeatures::default(), SarsaOptionsConfig::fuzzy().features] {
            let map = FeatureMap::new(config).unwrap();
            let phi = map.activation(&f).unwrap();
            let sum: f64 = phi.iter().map(|(_, w)| w).sum();
            prop_assert!((sum - 1.0).abs() < 1e-12);
            prop_assert!(phi.iter().all(|(i, w)| i < map.len() && w >= 0.0));
            if let TdFeatures::Tiles { tilings, .. } = config {
                prop_assert_eq!(phi.len(), 7 * tilings);
            }
        }
    }

    #[test]
    fn the_untrained_greedy_option_is_the_interceptor_everywhere(f in any_features()) {
        let values = greedy_values(0.1, 0.0).frozen();
        let mut frozen = values;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
        prop_assert_eq!(frozen.decide(&f, &mut rng).unwrap(), INTERCEPTOR_OPTION);
    }
}

fn env_list(name: &str, default: &str) -> Vec<f64> {
    std::env::var(name)
        .unwrap_or_else(|_| default.to_owned())
        .split(',')
        .map(|s| s.trim().parse().unwrap())
        .collect()
}

/// Options the greedy policy picks over `seeds` (one trial each): counts per option.
fn greedy_option_counts(
    learner: &SarsaOptionsLearner,
    game: &GameConfig,
    seeds: std::ops::Range<u64>,
) -> Vec<u64> {
    let mut counts = vec![0; learner.config().options.options.len()];
    let mut brain = learner.greedy_brain(game).unwrap();
    for seed in seeds {
        run_trial(game, &mut brain, seed, false).unwrap();
        for d in brain.last_trial_decisions() {
            counts[d.choice.option] += 1;
        }
    }
    counts
}

/// The learning run of `docs/blocker.md`, "The TD learner over the options": replicas (seeds
/// `FISHPOLO_TD_SEEDS`, default 101,102,103) trained to each budget of `FISHPOLO_TD_BUDGETS`
/// (trial-equivalents, default 1000), each checkpoint's greedy brain paired with the interceptor on
/// the first 1000 tuning seeds; the last checkpoint also makes the final choice on
/// `FISHPOLO_TD_FINAL` (default 500) fresh training seeds. `FISHPOLO_TD_FEATURES=fuzzy` uses the
/// fuzzy partition. Replicas train in parallel, one thread each.
///
/// `cargo test -p polo-lab --test option_td -- --ignored --nocapture td_learning_run`
#[test]
#[ignore = "measurement: about 3x10^3 training trials and 4x10^3 evaluation trials at the defaults"]
fn td_learning_run() {
    use polo_lab::evaluation::{PairedComparison, TUNING_SEEDS};
    let game = GameConfig::default();
    let seeds: Vec<u64> = env_list("FISHPOLO_TD_SEEDS", "101,102,103")
        .into_iter()
        .map(|s| s as u64)
        .collect();
    let budgets = env_list("FISHPOLO_TD_BUDGETS", "1000");
    let final_scenarios = env_list("FISHPOLO_TD_FINAL", "500")[0] as u64;
    let config = match std::env::var("FISHPOLO_TD_FEATURES").as_deref() {
        Ok("fuzzy") => SarsaOptionsConfig::fuzzy(),
        _ => SarsaOptionsConfig::default(),
    };
    let threads = 2;
    let tuning = TUNING_SEEDS.start..TUNING_SEEDS.start + 1000;
    let interceptor = play_brains(&game, tuning.clone(), threads, &|| {
        Ok(Box::new(InterceptorBlocker::new(
            InterceptorConfig::default(),
        )?))
    })
    .unwrap();
    let base = interceptor.iter().filter(|r| r.won()).count() as f64 / 1000.0;
    println!("interceptor on tuning seeds 1000000..1001000: {base:.3}");
    let started = std::time::Instant::now();
    println!(
        "| replica | trial-equivalents | trials | greedy win rate | minus interceptor (95% interval) | McNemar p | decisions not the interceptor (50 seeds) |"
    );
    println!("|---|---|---|---|---|---|---|");
    std::thread::scope(|scope| {
        for &seed in &seeds {
            let (game, config, budgets) = (&game, config.clone(), &budgets);
            let (interceptor, tuning) = (&interceptor, tuning.clone());
            scope.spawn(move || {
                let mut learner = SarsaOptionsLearner::with_config(config, seed, game, 1).unwrap();
                for &budget in budgets {
                    learner.advance_to(budget).unwrap();
                    let trained = started.elapsed().as_secs_f64();
                    let results = play_brains(game, tuning.clone(), 1, &|| {
                        Ok(Box::new(learner.greedy_brain(game)?))
                    })
                    .unwrap();
                    let c = PairedComparison::new("greedy", &results, "interceptor", interceptor)
                        .unwrap();
                    let wins = results.iter().filter(|r| r.won()).count() as f64 / 1000.0;
                    let counts =
                        greedy_option_counts(&learner, game, tuning.start..tuning.start + 50);
                    let total: u64 = counts.iter().sum();
                    let other = 1.0 - counts[INTERCEPTOR_OPTION] as f64 / total as f64;
                    println!(
                        "| {seed} | {:.0} | {} | {wins:.3} | {:+.3} ({:+.3}, {:+.3}) | {:.3} | {:.3} {:?} | (trained at {trained:.0} s)",
                        learner.used(),
                        learner.trials(),
                        c.difference,
                        c.ci95.0,
                        c.ci95.1,
                        c.mcnemar_p,
                        other,
                        counts
                    );
                }
                let pick = learner.finalize(final_scenarios).unwrap();
                println!(
                    "replica {seed}: {} (learned minus interceptor {:+.3} +- {:.3} on {final_scenarios} fresh training seeds); {:.0} trial-equivalents in all; {}",
                    if pick.learned_kept {
                        "learned policy kept"
                    } else {
                        "interceptor kept"
                    },
                    pick.gain,
                    pick.standard_error,
                    learner.used(),
                    learner.describe()
                );
            });
        }
    });
    println!("done after {:.0} s", started.elapsed().as_secs_f64());
}

/// The learner's cost per control step, for `valgrind --tool=callgrind`: plays the first
/// `FISHPOLO_TD_TRIALS` (default 1) training seeds of learner seed 1, with the learner training
/// (`FISHPOLO_TD_BRAIN=learner`, the default) or with the interceptor (`interceptor`), and prints the
/// control steps played. The difference of two runs (2 trials minus 1) leaves out the set-up.
///
/// `cargo test -p polo-lab --test option_td -- --ignored --exact td_overhead_probe`
#[test]
#[ignore = "probe for callgrind"]
fn td_overhead_probe() {
    let trials = env_list("FISHPOLO_TD_TRIALS", "1")[0] as u64;
    let game = GameConfig::default();
    let mut learner = SarsaOptionsLearner::new(1, &game, 1).unwrap();
    let mut steps = 0u64;
    if std::env::var("FISHPOLO_TD_BRAIN").as_deref() == Ok("interceptor") {
        let mut interceptor = InterceptorBlocker::new(InterceptorConfig::default()).unwrap();
        for index in 0..trials {
            let seed = learner.training_seed(index).unwrap();
            steps += u64::from(
                run_trial(&game, &mut interceptor, seed, false)
                    .unwrap()
                    .steps,
            );
        }
    } else {
        for _ in 0..trials {
            steps += u64::from(learner.play_training_trial().unwrap());
        }
    }
    println!("{trials} trials, {steps} control steps");
    assert!(steps > 0);
}
