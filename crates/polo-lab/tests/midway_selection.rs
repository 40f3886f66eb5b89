//! Training that plays a support mode and a lateral shift, and the midway policy selection that
//! adopts them partway through a run.

use polo_lab::selection::PolicySearch;
use polo_lab::training::{Preset, TrainConfig, Trainer};
use rl::Learner;
use strategies::blocker::{
    InterceptorVariant, LearningBlocker, LearningSetup, StateEncoder, SupportMode, VariantBlocker,
};
use strategies::game::{GameConfig, TrialReport, run_trial};

fn game() -> GameConfig {
    GameConfig {
        max_steps: 300,
        ..GameConfig::default()
    }
}

/// A learner, encoder and setup of the default preset, with the given support and shift.
fn learning_parts(
    game: &GameConfig,
    support: Option<f64>,
    block_lateral: f64,
) -> (Learner, StateEncoder, LearningSetup) {
    let cfg = TrainConfig::preset(Preset::Default, game.clone(), 10, 3);
    let learner = Learner::new(cfg.learner_config()).unwrap();
    let encoder = StateEncoder::new(cfg.state.clone()).unwrap();
    let setup = LearningSetup {
        heading: cfg.heading.clone(),
        gate: cfg.gate(),
        variant: cfg.variant,
        credit: cfg.learner.credit,
        n_step: cfg.learner.n_step,
        reward: game.reward.clone(),
        act_through: Some(cfg.learner.rules),
        support: support.map(|r| SupportMode::for_game(r, game).unwrap()),
        block_lateral,
    };
    (learner, encoder, setup)
}

/// Everything a recorded trial shows: outcome, length, events and every recorded pose.
fn fingerprint(report: &TrialReport) -> String {
    format!(
        "{:?} {} {:?} {:?}",
        report.outcome, report.steps, report.events, report.recording
    )
}

fn learning_trial(
    game: &GameConfig,
    support: Option<f64>,
    block_lateral: f64,
    seed: u64,
) -> (String, Learner) {
    let (mut learner, encoder, setup) = learning_parts(game, support, block_lateral);
    let report = {
        let mut brain = LearningBlocker::new(&mut learner, &encoder, &setup).unwrap();
        run_trial(game, &mut brain, seed, true).unwrap()
    };
    (fingerprint(&report), learner)
}

/// A support distance no defender ever exceeds changes nothing; one every defender always exceeds
/// makes the learning blocker the pushing attacker strategy, which decides and learns nothing.
#[test]
fn the_learning_blocker_pushes_like_the_support_mode_and_learns_nothing_meanwhile() {
    let game = game();
    for seed in [41, 42] {
        let (plain, plain_learner) = learning_trial(&game, None, 0.0, seed);
        let (never, never_learner) = learning_trial(&game, Some(100.0), 0.0, seed);
        assert_eq!(plain, never, "seed {seed}");
        assert_eq!(plain_learner.q_table(), never_learner.q_table());
        assert!(
            plain_learner.stats().steps > 0,
            "seed {seed}: nothing learned"
        );

        let (always, always_learner) = learning_trial(&game, Some(0.01), 0.0, seed);
        let variant = InterceptorVariant {
            support_beyond: Some(0.01),
            ..InterceptorVariant::default()
        };
        let mut pusher = VariantBlocker::new(variant, &game).unwrap();
        let pushing = fingerprint(&run_trial(&game, &mut pusher, seed, true).unwrap());
        assert_eq!(always, pushing, "seed {seed}");
        assert_eq!(always_learner.stats().steps, 0, "seed {seed}");
        assert_ne!(always, plain, "seed {seed}: pushing changed nothing");
    }
}

/// The lateral shift moves the point the learning blocker's heading actions turn from.
#[test]
fn the_learning_blocker_turns_from_the_shifted_blocking_point() {
    let game = game();
    let (plain, _) = learning_trial(&game, None, 0.0, 43);
    let (shifted, learner) = learning_trial(&game, None, 0.1, 43);
    assert_ne!(plain, shifted);
    assert!(learner.stats().steps > 0);
}

/// A push that interrupts a partly held decision ends the decision there: the trial learns fewer
/// steps than without support, but more than none.
#[test]
fn a_push_ends_the_held_decision_and_learning_resumes_after_it() {
    let game = game();
    let learned = |support: Option<f64>| learning_trial(&game, support, 0.0, 44).1.stats().steps;
    let without = learned(None);
    let with = learned(Some(0.5));
    assert!(with > 0 && with != without, "{with} vs {without}");
}

fn midway_config(midway: Option<f64>) -> TrainConfig {
    let mut cfg = TrainConfig::preset(Preset::Default, game(), 6, 3);
    cfg.search = Some(PolicySearch {
        radii: vec![0.8, 0.6],
        laterals: vec![0.1],
        scenarios: 12,
        z: 0.0,
        midway,
        nested: true,
        confirm: 6,
        confirm_max: 0,
    });
    cfg
}

fn run(cfg: &TrainConfig) -> Trainer {
    let mut trainer = Trainer::new(cfg.clone()).unwrap();
    trainer.run_to_end(&mut |_| {}).unwrap();
    trainer
}

#[test]
fn the_midway_selection_runs_once_at_its_trial_and_resumes_from_checkpoints() {
    let cfg = midway_config(Some(0.5));
    let mut trainer = Trainer::new(cfg.clone()).unwrap();
    for trial in 0..6 {
        assert_eq!(trainer.midway_selection().is_some(), trial >= 3, "{trial}");
        trainer.run_trial().unwrap();
    }
    let midway = trainer.midway_selection().unwrap().clone();
    assert_eq!(midway.scenarios, 12);
    let whole = run(&cfg);
    assert_eq!(whole.midway_selection(), Some(&midway));
    assert_eq!(whole.history(), trainer.history());
    // The end-of-training selection is the one a fresh search on the final rules makes, whatever the
    // midway selection played before it.
    let without = run(&midway_config(None));
    assert!(without.midway_selection().is_none());
    assert_eq!(
        without.history()[..3],
        whole.history()[..3],
        "the trials before the midway selection must not depend on it"
    );

    let dir = std::env::temp_dir().join(format!("fishpolo-midway-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for stop in [2, 4] {
        let path = dir.join(format!("at-{stop}.ckpt"));
        let mut first = Trainer::new(cfg.clone()).unwrap();
        for _ in 0..stop {
            first.run_trial().unwrap();
        }
        first.save_checkpoint(&path, "run-m").unwrap();
        let mut resumed = Trainer::load_checkpoint(&path).unwrap().trainer;
        assert_eq!(resumed.midway_selection().is_some(), stop >= 3, "{stop}");
        resumed.run_to_end(&mut |_| {}).unwrap();
        assert_eq!(resumed.history(), whole.history(), "stopped at {stop}");
        assert_eq!(resumed.midway_selection(), whole.midway_selection());
        // The resumed trainer has played nothing yet, so its end-of-training selection plays every
        // policy again where `whole` took the midway selection's wins: equal, as a replay must be.
        assert_eq!(resumed.selection(), whole.selection());
        assert_eq!(resumed.policy().unwrap(), whole.policy().unwrap());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// When the midway selection adopts pushing, the rest of training plays it: the later trials differ
/// from the run without the midway selection.
#[test]
fn training_after_the_midway_selection_plays_what_it_adopted() {
    let cfg = midway_config(Some(0.5));
    let whole = run(&cfg);
    let adopted = whole.midway_selection().unwrap().adopted();
    // This run's twelve scenarios favour pushing (z = 0 takes any positive gain).
    assert!(adopted.push_beyond.is_some(), "{adopted}");
    let without = run(&midway_config(None));
    assert_ne!(whole.history()[3..], without.history()[3..], "{adopted}");
}

#[test]
fn midway_fractions_outside_the_run_are_refused_or_have_no_trial() {
    for bad in [0.0, 1.0, -0.5, 1.5, f64::NAN] {
        let search = PolicySearch {
            midway: Some(bad),
            ..PolicySearch::default()
        };
        assert!(search.validate().is_err(), "{bad}");
        assert!(Trainer::new(midway_config(Some(bad))).is_err(), "{bad}");
    }
    let half = PolicySearch {
        midway: Some(0.5),
        ..PolicySearch::default()
    };
    assert_eq!(half.midway_trial(1000), Some(500));
    assert_eq!(half.midway_trial(7), Some(4));
    // A run of one trial has no trial strictly inside it: refused rather than silently skipped.
    assert_eq!(half.midway_trial(1), None);
    let mut one_trial = midway_config(Some(0.5));
    one_trial.trials = 1;
    assert!(Trainer::new(one_trial).is_err());
    assert_eq!(PolicySearch::default().midway_trial(1000), None);
}
