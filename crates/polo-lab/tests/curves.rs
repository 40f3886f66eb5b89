//! The learning-curve study on a tiny budget: deterministic whatever the thread count, summaries
//! that are the replicas' statistics, the log axis, and typed errors for bad settings.

use polo_lab::LabError;
use polo_lab::curves::{CURVES_CSV_HEADER, CurveSettings, Curves, log_budgets, run_curves};
use polo_lab::ladder::{ladder_markdown, learner_by_name};
use proptest::prelude::*;
use strategies::blocker::shipped_policy;
use strategies::game::GameConfig;

fn short_game() -> GameConfig {
    GameConfig {
        max_steps: 300,
        ..GameConfig::default()
    }
}

fn settings(threads: usize) -> CurveSettings {
    CurveSettings {
        learners: vec!["cem-constant".to_owned(), "paper-q".to_owned()],
        replica_seeds: vec![101, 102],
        budgets: vec![25.0, 40.0],
        tuning_trials: 30,
        threads,
    }
}

fn curves(threads: usize) -> polo_lab::curves::Curves {
    let game = short_game();
    let make = |name: &str, seed: u64| learner_by_name(name, seed, &game, threads);
    let policy = shipped_policy().unwrap();
    let mut seen: Vec<polo_lab::curves::Curves> = Vec::new();
    let curves = run_curves(
        &game,
        &settings(threads),
        &make,
        Some(&policy),
        &mut |so_far| {
            seen.push(so_far.clone());
        },
    )
    .unwrap();
    assert_eq!(seen.len(), 2 * 2 * 2);
    // Each partial study holds the checkpoints finished so far, the finished study all of them.
    for (i, partial) in seen.iter().enumerate() {
        assert_eq!(partial.points[..], curves.points[..=i]);
        assert_eq!(partial.interceptor_win_rate, curves.interceptor_win_rate);
        assert_eq!(
            partial.summaries,
            polo_lab::curves::summarise(
                &curves.settings.learners,
                &curves.settings.budgets,
                &curves.points[..=i]
            )
        );
    }
    assert_eq!(seen.last(), Some(&curves));
    curves
}

#[test]
fn curves_do_not_depend_on_the_thread_count() {
    let one = curves(1);
    let two = curves(2);
    // Settings record the thread count; everything measured must agree bit for bit.
    assert_eq!(one.points, two.points);
    assert_eq!(one.summaries, two.summaries);
    assert_eq!(one.shipped, two.shipped);
    assert_eq!(
        one.interceptor_win_rate.to_bits(),
        two.interceptor_win_rate.to_bits()
    );

    assert_eq!(one.points.len(), 8);
    for p in &one.points {
        assert!(p.used >= p.budget, "{p:?}");
        let discordant = (p.learner_only as f64 - p.interceptor_only as f64) / 30.0;
        assert!((p.gain - discordant).abs() < 1e-12);
        assert!((p.win_rate - (one.interceptor_win_rate + p.gain)).abs() < 1e-12);
    }
    assert_eq!(one.summaries.len(), 4);
    for s in &one.summaries {
        let gains: Vec<f64> = one
            .points
            .iter()
            .filter(|p| p.learner == s.learner && p.budget == s.budget)
            .map(|p| p.gain)
            .collect();
        assert_eq!(s.replicas, 2);
        assert!((s.mean_gain - (gains[0] + gains[1]) / 2.0).abs() < 1e-12);
        assert!(s.min_gain <= s.mean_gain && s.mean_gain <= s.max_gain);
    }
    let csv = one.points_csv();
    assert_eq!(csv.lines().next(), Some(CURVES_CSV_HEADER));
    assert_eq!(csv.lines().count(), 9);
    let json = one.to_json().unwrap();
    assert!(json.contains("\"tuning_trials\": 30"));
    let table = ladder_markdown(
        &one.summaries,
        one.shipped.as_ref().map(|s| (s.gain, s.standard_error)),
    );
    assert!(table.contains("| cem-constant | 40 |"));
    assert!(table.contains("| paper-q | 40 |"));
    assert!(table.contains("today's shipped policy"));
}

fn study_of(learner: &str) -> Curves {
    let game = short_game();
    let make = |name: &str, seed: u64| learner_by_name(name, seed, &game, 2);
    let mut s = settings(2);
    s.learners = vec![learner.to_owned()];
    let policy = shipped_policy().unwrap();
    run_curves(&game, &s, &make, Some(&policy), &mut |_| {}).unwrap()
}

#[test]
fn studies_run_apart_merge_into_the_study_run_together() {
    let together = curves(2);
    let first = study_of("cem-constant");
    let second = study_of("paper-q");
    // Through JSON, as files written by two processes are read back.
    let parts = vec![
        Curves::from_json(&first.to_json().unwrap()).unwrap(),
        Curves::from_json(&second.to_json().unwrap()).unwrap(),
    ];
    let merged = Curves::merge(parts).unwrap();
    assert_eq!(merged.points, together.points);
    assert_eq!(merged.summaries, together.summaries);
    assert_eq!(merged.settings, together.settings);
    assert_eq!(merged.shipped, together.shipped);

    // The same study twice would count its replicas twice.
    assert!(matches!(
        Curves::merge(vec![first.clone(), first.clone()]),
        Err(LabError::Corrupt { .. })
    ));
    // Studies on other tuning seeds are not paired with each other.
    let mut other = second.clone();
    other.settings.tuning_trials += 1;
    assert!(matches!(
        Curves::merge(vec![first.clone(), other]),
        Err(LabError::Corrupt { .. })
    ));
    assert!(matches!(
        Curves::merge(Vec::new()),
        Err(LabError::Empty { .. })
    ));
    assert!(matches!(
        Curves::from_json("{\"settings\": 3"),
        Err(LabError::Decode { .. })
    ));
    let mut stray = first;
    stray.points[0].learner = "nobody".to_owned();
    assert!(matches!(
        Curves::merge(vec![stray]),
        Err(LabError::Corrupt { .. })
    ));
}

#[test]
fn bad_settings_are_typed_errors() {
    let game = short_game();
    let make = |name: &str, seed: u64| learner_by_name(name, seed, &game, 1);
    let run = |s: &CurveSettings| run_curves(&game, s, &make, None, &mut |_| {});
    let mut s = settings(1);
    s.budgets = vec![40.0, 25.0];
    assert!(matches!(run(&s), Err(LabError::InvalidParameter { .. })));
    let mut s = settings(1);
    s.budgets = vec![f64::NAN];
    assert!(matches!(run(&s), Err(LabError::InvalidParameter { .. })));
    let mut s = settings(1);
    s.replica_seeds = vec![3, 3];
    assert!(matches!(run(&s), Err(LabError::DuplicateSeed { seed: 3 })));
    let mut s = settings(1);
    s.learners.clear();
    assert!(matches!(run(&s), Err(LabError::Empty { .. })));
    let mut s = settings(1);
    s.tuning_trials = 0;
    assert!(matches!(run(&s), Err(LabError::ZeroCount { .. })));
    let mut s = settings(1);
    s.learners = vec!["nobody".to_owned()];
    assert!(matches!(run(&s), Err(LabError::UnknownChoice { .. })));
    assert!(log_budgets(999.0).is_err());
    assert!(log_budgets(f64::NAN).is_err());
    assert_eq!(log_budgets(1e4).unwrap(), vec![1e3, 3e3, 1e4]);
}

fn max_budgets() -> impl Strategy<Value = f64> {
    (0.0..1.0_f64).prop_map(|u| 1e3 * 10_f64.powf(3.0 * u))
}

proptest! {
    #[test]
    fn the_log_axis_steps_by_one_and_three(max in max_budgets()) {
        let budgets = log_budgets(max).unwrap();
        prop_assert_eq!(budgets[0], 1e3);
        prop_assert!(budgets.iter().all(|&b| b <= max));
        for pair in budgets.windows(2) {
            let ratio = pair[1] / pair[0];
            prop_assert!((ratio - 3.0).abs() < 1e-9 || (ratio - 10.0 / 3.0).abs() < 1e-9);
        }
        // The next point of the axis would pass the maximum.
        let last = *budgets.last().unwrap();
        let next = if (last.log10().fract()).abs() < 1e-9 { 3.0 * last } else { last * 10.0 / 3.0 };
        prop_assert!(next > max);
    }
}
