//! The policy-search learners (`cem-ts`, `random-ts`, `cem-constant`, `climb-ts`,
//! `raced-random-ts`, `climb-constant`) and the paper-Q wrapper on
//! short games: the interceptor start is the interceptor, budgets are charged and reached, the search
//! is deterministic whatever the thread count and whatever budgets were asked before, learning moves
//! the policy, and bad input is a typed error.

use polo_lab::LabError;
use polo_lab::ladder::{LEARNER_NAMES, learner_by_name, paper_q_by_name, policy_search_by_name};
use polo_lab::learner::BlockerLearner;
use polo_lab::policy_search_learner::{
    CONFIRMATION_SEED_BASE, PolicySearchLearner, PolicySearchSettings, final_choice_seeds,
    search_seeds,
};
use proptest::prelude::*;
use strategies::blocker::{BlockerKind, make_brain};
use strategies::game::{GameConfig, Outcome, run_trial};

/// Every policy-search learner of the registry.
fn searches() -> Vec<&'static str> {
    LEARNER_NAMES
        .into_iter()
        .filter(|name| policy_search_by_name(name, 1, &short_game(), 1).is_some())
        .collect()
}

/// A short game: trials of at most 300 control steps (a sixth of a trial-equivalent).
fn short_game() -> GameConfig {
    GameConfig {
        max_steps: 300,
        ..GameConfig::default()
    }
}

fn search(name: &str, seed: u64, threads: usize) -> PolicySearchLearner {
    policy_search_by_name(name, seed, &short_game(), threads)
        .expect("a policy-search name")
        .expect("valid settings")
}

/// Held-out seeds of the interceptor-start check, played in the full game.
const START_SEEDS: std::ops::Range<u64> = 1_000_000..1_000_012;

/// What each trial of `new_brain`'s brains did on [`START_SEEDS`] in the full game: its outcome,
/// length and every world event.
fn trials_of(
    new_brain: &dyn Fn() -> Box<dyn strategies::BlockerBrain>,
) -> Vec<(Option<u32>, u32, String)> {
    let game = GameConfig::default();
    START_SEEDS
        .map(|seed| {
            let mut brain = new_brain();
            let report = run_trial(&game, brain.as_mut(), seed, false).unwrap();
            let goal = match report.outcome {
                Outcome::Goal { step } => Some(step),
                Outcome::Defended => None,
            };
            (goal, report.steps, format!("{:?}", report.events))
        })
        .collect()
}

#[test]
fn the_start_of_every_learner_plays_the_interceptor_exactly() {
    let game = GameConfig::default();
    let expected = trials_of(&|| make_brain(BlockerKind::HandCoded, None).unwrap());
    assert!(expected.iter().any(|t| t.0.is_some()) && expected.iter().any(|t| t.0.is_none()));
    let names = searches();
    assert_eq!(names.len(), 7);
    for name in names {
        let learner = policy_search_by_name(name, 3, &game, 1).unwrap().unwrap();
        assert_eq!(learner.shipped_params(), learner.start());
        assert_eq!(
            trials_of(&|| learner.brain(&game).unwrap()),
            expected,
            "{name}"
        );
    }
    let paper = paper_q_by_name("paper-q", 3, &game, 1).unwrap().unwrap();
    assert_eq!(paper.used(), 0.0);
    assert_eq!(
        trials_of(&|| paper.brain(&game).unwrap()),
        expected,
        "paper-q before training"
    );
}

#[test]
fn budgets_are_reached_and_every_step_is_charged() {
    let mut learner = search("cem-ts", 5, 2);
    learner.advance_to(40.0).unwrap();
    let used = learner.used();
    assert!(used >= 40.0, "used {used}");
    assert!(!learner.history().is_empty());
    // The search's account is the last generation's, and the final choice's trials come on top.
    let last = learner.history().last().unwrap();
    assert_eq!(last.used, learner.search_used());
    assert!(used > learner.search_used());
    // A generation plays 6 shared scenarios per round, the incumbent in every round.
    assert_eq!(last.incumbent_trials % 6, 0);
    assert!(last.incumbent_trials > 0);
    // Nothing happens below what is used.
    learner.advance_to(10.0).unwrap();
    assert_eq!(learner.used(), used);
    assert!(learner.final_choice().is_some());
    assert!(learner.describe().starts_with("cem-ts (learned by Cem"));
}

#[test]
fn the_search_is_the_same_whatever_the_threads_and_earlier_budgets() {
    // The full game, whose trials mostly end well before the step limit: the first budget's
    // reserve is priced at the step limit (no trial played yet), the later ones at the search's mean
    // trial length, and the generations must come out the same anyway.
    let game = GameConfig::default();
    let full = |name: &str, threads| {
        policy_search_by_name(name, 7, &game, threads)
            .unwrap()
            .unwrap()
    };
    for name in ["cem-ts", "random-ts", "climb-ts"] {
        let mut direct = full(name, 1);
        direct.advance_to(250.0).unwrap();
        for budgets in [
            &[60.0, 250.0][..],
            &[5.0, 40.0, 150.0, 250.0],
            &[249.0, 250.0],
        ] {
            let mut stepped = full(name, 2);
            for &b in budgets {
                stepped.advance_to(b).unwrap();
            }
            let context = format!("{name} after {budgets:?}");
            assert_eq!(direct.history(), stepped.history(), "{context}");
            assert_eq!(direct.incumbent(), stepped.incumbent(), "{context}");
            assert_eq!(
                direct.shipped_params(),
                stepped.shipped_params(),
                "{context}"
            );
            assert_eq!(
                direct.used().to_bits(),
                stepped.used().to_bits(),
                "{context}"
            );
            assert_eq!(direct.final_choice(), stepped.final_choice(), "{context}");
        }
        assert!(direct.used() >= 250.0);
        assert!(
            direct.history().len() >= 2,
            "{name}: the search ran {:?}",
            direct.history()
        );
    }
}

#[test]
fn learning_moves_the_searched_policy() {
    for name in ["cem-ts", "random-ts", "cem-constant"] {
        let mut learner = search(name, 11, 2);
        learner.advance_to(30.0).unwrap();
        assert_ne!(learner.incumbent(), learner.start(), "{name}");
    }
    // The climbers keep a challenger only when it beats the incumbent's record: in short games, on
    // a small record, with no margin.
    for base in [
        PolicySearchSettings::climb_ts(),
        PolicySearchSettings::raced_random_ts(),
        PolicySearchSettings::climb_constant(),
    ] {
        let name = base.name.clone();
        let mut learner =
            PolicySearchLearner::new(small_record(base), &short_game(), 11, 2).unwrap();
        learner.advance_to(30.0).unwrap();
        assert_ne!(learner.incumbent(), learner.start(), "{name}");
        assert!(learner.intensifier().unwrap().accepted() >= 1, "{name}");
    }
}

/// `base` with a record of 4 to 8 scenarios and no margin: what short tests can move.
fn small_record(base: PolicySearchSettings) -> PolicySearchSettings {
    let mut settings = base;
    settings.intensify.first_look = 4;
    settings.intensify.incumbent_growth = 2;
    settings.intensify.max_scenarios = 8;
    settings.intensify.z = 0.0;
    settings
}

#[test]
fn the_intensifying_search_keeps_the_record_its_incumbent_played() {
    // The full game, so that trials end in goals and in defences.
    let game = GameConfig::default();
    for name in ["climb-ts", "climb-replay-ts", "raced-random-ts"] {
        let mut learner = policy_search_by_name(name, 7, &game, 2).unwrap().unwrap();
        learner.advance_to(150.0).unwrap();
        let search = learner.intensifier().expect("an intensifying search");
        assert!(
            search.challengers() >= 2,
            "{name}: {} challengers",
            search.challengers()
        );
        let record = search.incumbent_scores().to_vec();
        assert!(record.len() >= 16, "{name}");
        // The record is the incumbent's own outcomes on the first search scenarios, replayed.
        let seeds = search_seeds(7, 0..record.len());
        let mut incumbent_policy = learner.policy().unwrap();
        incumbent_policy.controller =
            strategies::blocker::options::TsOptionController::from_params(
                strategies::blocker::options::TsMode::Preferences,
                incumbent_policy.controller.rules(),
                incumbent_policy.controller.options(),
                expand(&learner, learner.incumbent()),
            )
            .unwrap();
        let replayed: Vec<f64> = seeds
            .iter()
            .map(|&seed| {
                let mut brain = incumbent_policy.boxed_brain(&game).unwrap();
                let report = run_trial(&game, brain.as_mut(), seed, false).unwrap();
                f64::from(u8::from(report.outcome.is_goal()))
            })
            .collect();
        assert_eq!(replayed, record, "{name}");
        // One history entry per judged challenger, with the record after its verdict.
        let last = learner.history().last().unwrap();
        assert!(learner.history().len() as u64 <= search.challengers());
        assert!(last.incumbent_trials <= record.len());
        let described = learner.describe();
        assert!(described.contains("challengers"), "{described}");
    }
}

#[test]
fn replaying_known_trials_makes_the_same_search_for_fewer_trials() {
    let game = GameConfig::default();
    let run = |name| {
        let mut learner = policy_search_by_name(name, 7, &game, 2).unwrap().unwrap();
        learner.advance_to(200.0).unwrap();
        learner
    };
    let simulated = run("climb-ts");
    let replaying = run("climb-replay-ts");
    assert_eq!(simulated.replayed_trials(), 0);
    assert!(replaying.replayed_trials() > 0);
    let (a, b) = (simulated.history(), replaying.history());
    assert!(a.len() >= 3, "{} challengers judged", a.len());
    assert!(b.len() >= a.len());
    for (x, y) in a.iter().zip(b) {
        // The same verdicts and records, challenger by challenger, reached with fewer trials.
        assert_eq!(
            (
                x.generation,
                x.incumbent_trials,
                x.incumbent_win_rate,
                &x.alive_after_round
            ),
            (
                y.generation,
                y.incumbent_trials,
                y.incumbent_win_rate,
                &y.alive_after_round
            )
        );
        assert!(y.used <= x.used);
    }
    assert!(b[a.len() - 1].used < a[a.len() - 1].used);
    let (s, r) = (
        simulated.intensifier().unwrap(),
        replaying.intensifier().unwrap(),
    );
    assert_eq!(
        s.incumbent_scores(),
        &r.incumbent_scores()[..s.incumbent_scores().len().min(r.incumbent_scores().len())]
    );
}

/// The controller's parameters of searched parameters `point` (a state-independent search's are
/// repeated for every rule).
fn expand(learner: &PolicySearchLearner, point: &[f64]) -> Vec<f64> {
    if point.len() == 10 && learner.settings().state_independent {
        point.iter().copied().cycle().take(40).collect()
    } else {
        point.to_vec()
    }
}

#[test]
fn the_state_independent_search_ties_every_rule() {
    // Without the final choice the incumbent ships as it is, so the tied rules are the learned ones.
    for base in [
        PolicySearchSettings::cem_constant(),
        PolicySearchSettings::climb_constant(),
    ] {
        let name = base.name.clone();
        let settings = PolicySearchSettings {
            final_choice: false,
            ..small_record(base)
        };
        let mut learner = PolicySearchLearner::new(settings, &short_game(), 13, 2).unwrap();
        learner.advance_to(30.0).unwrap();
        assert_eq!(learner.shipped_params(), learner.incumbent(), "{name}");
        assert_ne!(learner.shipped_params(), learner.start(), "{name}");
        assert_eq!(learner.incumbent().len(), 10);
        let policy = learner.policy().unwrap();
        let params = policy.controller.params();
        assert_eq!(params.len(), 40, "cem-ts's four rules of ten options");
        for rule in params.chunks(10) {
            assert_eq!(rule, learner.shipped_params(), "{name}");
        }
    }
    assert_eq!(search("cem-ts", 13, 1).start().len(), 40);
}

#[test]
fn the_paper_q_learner_pays_for_its_trials() {
    let mut learner = paper_q_by_name("paper-q", 2, &short_game(), 2)
        .unwrap()
        .unwrap();
    learner.advance_to(4.0).unwrap();
    let trainer = learner.trainer().unwrap();
    let steps: u64 = trainer.history().iter().map(|t| u64::from(t.steps)).sum();
    assert_eq!(learner.used(), polo_lab::trial_equivalents(steps));
    assert!(learner.used() >= 4.0);
    // A budget of 4 plans 4 trials; short games play on until the steps reach it.
    assert!(trainer.history().len() > 4);
    assert!(learner.policy().unwrap().is_some());
}

#[test]
fn bad_input_is_a_typed_error() {
    let game = short_game();
    let mut learner = search("cem-ts", 1, 1);
    for bad in [f64::NAN, f64::INFINITY, -1.0] {
        assert!(matches!(
            learner.advance_to(bad),
            Err(LabError::InvalidParameter { name: "budget", .. })
        ));
    }
    let mut settings = PolicySearchSettings::cem_ts();
    settings.population = 1;
    assert!(PolicySearchLearner::new(settings, &game, 1, 1).is_err());
    let mut settings = PolicySearchSettings::cem_ts();
    settings.z = f64::NAN;
    assert!(matches!(
        PolicySearchLearner::new(settings, &game, 1, 1),
        Err(LabError::InvalidParameter { name: "z", .. })
    ));
    let mut settings = PolicySearchSettings::cem_ts();
    settings.round_trials = 0;
    assert!(matches!(
        PolicySearchLearner::new(settings, &game, 1, 1),
        Err(LabError::ZeroCount {
            name: "round_trials"
        })
    ));
    for fraction in [0.5, -0.1, f64::NAN] {
        let mut settings = PolicySearchSettings::cem_ts();
        settings.confirm_fraction = fraction;
        assert!(matches!(
            PolicySearchLearner::new(settings, &game, 1, 1),
            Err(LabError::InvalidParameter { .. })
        ));
    }
    assert!(matches!(
        learner_by_name("ppo", 1, &game, 1),
        Err(LabError::UnknownChoice { .. })
    ));
    let mut settings = PolicySearchSettings::climb_ts();
    settings.intensify.first_look = 1;
    assert!(matches!(
        PolicySearchLearner::new(settings, &game, 1, 1),
        Err(LabError::Rl(_))
    ));
    let mut settings = PolicySearchSettings::climb_ts();
    settings.intensify.step_fraction = 0.0;
    assert!(PolicySearchLearner::new(settings, &game, 1, 1).is_err());
    for name in LEARNER_NAMES {
        assert_eq!(learner_by_name(name, 1, &game, 1).unwrap().name(), name);
    }
}

proptest! {
    #[test]
    fn search_and_final_choice_seeds_never_meet(seed in any::<u64>(), first in 0_usize..100_000) {
        let searched = search_seeds(seed, first..first + 50);
        let confirming = final_choice_seeds(seed, 50);
        prop_assert!(searched.iter().all(|&s| s < CONFIRMATION_SEED_BASE));
        prop_assert!(confirming.iter().all(|&s| (CONFIRMATION_SEED_BASE..1_000_000).contains(&s)));
    }
}
