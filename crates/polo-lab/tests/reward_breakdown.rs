//! The evaluation's reward breakdown against the reward meter of each trial (paper section IV-B,
//! item 4).

use strategies::blocker::RewardConfig;

/// The meter's term totals add up to its totals, and the breakdown's means are the per-trial means
/// of playing each seed with a meter, for any thread count.
#[test]
fn the_reward_breakdown_is_the_mean_of_each_trials_terms() {
    use polo_lab::LabError;
    use polo_lab::evaluation::reward_breakdown;
    use strategies::BlockerBrain;
    use strategies::blocker::{InterceptorBlocker, InterceptorConfig, RewardMeter};
    use strategies::game::{GameConfig, run_trial};

    let game = GameConfig {
        max_steps: 400,
        ..GameConfig::default()
    };
    let paper = RewardConfig::paper();
    let seeds = 1_000_000..1_000_006;
    let new_brain = || -> Result<Box<dyn BlockerBrain>, LabError> {
        Ok(Box::new(InterceptorBlocker::new(
            InterceptorConfig::default(),
        )?))
    };
    let mut sums = [0.0; 4];
    let mut wins = 0;
    let mut steps = 0_u64;
    let mut any_term = false;
    for seed in seeds.clone() {
        let mut brain = new_brain().unwrap();
        let mut meter = RewardMeter::new(brain.as_mut(), paper.clone());
        let report = run_trial(&game, &mut meter, seed, false).unwrap();
        let t = meter.term_totals();
        assert!((t.total() - meter.total()).abs() < 1e-9, "seed {seed}");
        assert!((t.paper_total() - meter.paper_total()).abs() < 1e-9);
        for (sum, term) in sums.iter_mut().zip([
            t.crossed_between,
            t.defender_turned_away,
            t.defender_holds_disk,
            t.goal,
        ]) {
            *sum += term;
            any_term |= term != 0.0;
        }
        wins += usize::from(report.outcome.is_goal());
        steps += u64::from(report.steps);
    }
    assert!(
        any_term,
        "no reward term in six trials: the check would be empty"
    );
    let one = reward_breakdown(&game, &paper, seeds.clone(), 1, &new_brain).unwrap();
    let two = reward_breakdown(&game, &paper, seeds.clone(), 2, &new_brain).unwrap();
    assert_eq!(one, two, "the thread count changed the breakdown");
    assert_eq!(one.trials, 6);
    assert_eq!(one.wins, wins);
    assert!((one.mean_steps - steps as f64 / 6.0).abs() < 1e-12);
    let m = one.mean_terms;
    for (mean, sum) in [
        m.crossed_between,
        m.defender_turned_away,
        m.defender_holds_disk,
        m.goal,
    ]
    .iter()
    .zip(sums)
    {
        assert!((mean - sum / 6.0).abs() < 1e-9, "{mean} vs {}", sum / 6.0);
    }
    assert!(reward_breakdown(&game, &paper, 5..5, 1, &new_brain).is_err());
    let bad = RewardConfig {
        goal: f64::NAN,
        ..RewardConfig::paper()
    };
    assert!(reward_breakdown(&game, &bad, seeds, 1, &new_brain).is_err());
}
