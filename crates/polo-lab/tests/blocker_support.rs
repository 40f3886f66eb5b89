//! The support mode (the blocker pushes the disk while the defender is far from it) and the policy
//! selection at the end of training.

use polo_lab::evaluation::play_brains;
use polo_lab::selection::Candidate;
use polo_lab::selection::PolicySearch;
use polo_lab::selection::select_policy;
use polo_lab::training::{Preset, TrainConfig, Trainer};
use rl::checked::{self, FileKind};
use serde::Serialize;
use strategies::blocker::{
    ControllerBlocker, HeadingAction, HeadingActionConfig, InterceptorVariant, JOINT_STATES,
    POLICY_FILE_KIND, Policy, StateConfig, SupportMode, VariantBlocker,
};
use strategies::game::GameConfig;
use strategies::gate_centre;
use strategies::{StrategyError, Vec2};

fn forward_policy(game: &GameConfig) -> Policy {
    Policy {
        greedy: vec![Some(HeadingAction::Forward.index() as u8); JOINT_STATES],
        state: StateConfig::default(),
        heading: HeadingActionConfig::default(),
        gate: gate_centre(game),
        support: None,
        block_lateral: 0.0,
    }
}

fn with_support(policy: &Policy, beyond: f64, game: &GameConfig) -> Policy {
    Policy {
        support: Some(SupportMode::for_game(beyond, game).unwrap()),
        ..policy.clone()
    }
}

/// FORWARD everywhere is the interceptor, so FORWARD plus a support mode must be the hand-written
/// variant that pushes beyond the same distance, trial for trial.
#[test]
fn forward_with_support_is_the_pushing_variant_of_the_interceptor() {
    let game = GameConfig::default();
    let policy = with_support(&forward_policy(&game), 0.8, &game);
    let controller = play_brains(&game, 500..540, 2, &|| {
        Ok(Box::new(ControllerBlocker::new(&policy)?))
    })
    .unwrap();
    let variant = InterceptorVariant {
        support_beyond: Some(0.8),
        ..InterceptorVariant::default()
    };
    let hand_written = play_brains(&game, 500..540, 2, &|| {
        Ok(Box::new(VariantBlocker::new(variant, &game)?))
    })
    .unwrap();
    assert_eq!(controller, hand_written);
    // And the support mode changes play: without it some trial ends differently.
    let plain = forward_policy(&game);
    let blocking = play_brains(&game, 500..540, 2, &|| {
        Ok(Box::new(ControllerBlocker::new(&plain)?))
    })
    .unwrap();
    assert_ne!(controller, blocking);
}

/// The blocking point's lateral shift is the hand-written variant's, with and without support.
#[test]
fn a_lateral_shift_is_the_shifted_variant_of_the_interceptor() {
    let game = GameConfig::default();
    for (lateral, support) in [(0.1, None), (-0.15, None), (0.1, Some(0.6))] {
        let mut policy = forward_policy(&game);
        if let Some(beyond) = support {
            policy = with_support(&policy, beyond, &game);
        }
        policy.block_lateral = lateral;
        let controller = play_brains(&game, 600..630, 2, &|| {
            Ok(Box::new(ControllerBlocker::new(&policy)?))
        })
        .unwrap();
        let variant = InterceptorVariant {
            lateral,
            support_beyond: support,
            ..InterceptorVariant::default()
        };
        let hand_written = play_brains(&game, 600..630, 2, &|| {
            Ok(Box::new(VariantBlocker::new(variant, &game)?))
        })
        .unwrap();
        assert_eq!(
            controller, hand_written,
            "lateral {lateral}, support {support:?}"
        );
        let unshifted = Policy {
            block_lateral: 0.0,
            ..policy.clone()
        };
        let plain = play_brains(&game, 600..630, 2, &|| {
            Ok(Box::new(ControllerBlocker::new(&unshifted)?))
        })
        .unwrap();
        assert_ne!(controller, plain, "lateral {lateral} changed nothing");
    }
}

#[test]
fn toward_disk_side_points_to_the_disk_side_of_the_heading_line() {
    use strategies::blocker::toward_disk_side;
    let defender = polo_sim::Pose {
        position: Vec2::new(1.0, 2.0),
        heading: 0.0,
    };
    // Disk to the defender's left (+y): shift to +y; to its right: -y; negative lateral: opposite.
    let left = toward_disk_side(&defender, Vec2::new(3.0, 2.5), 0.1);
    assert!((left - Vec2::new(0.0, 0.1)).length() < 1e-15, "{left:?}");
    let right = toward_disk_side(&defender, Vec2::new(3.0, 1.5), 0.1);
    assert!((right - Vec2::new(0.0, -0.1)).length() < 1e-15, "{right:?}");
    let away = toward_disk_side(&defender, Vec2::new(3.0, 2.5), -0.2);
    assert!((away - Vec2::new(0.0, -0.2)).length() < 1e-15, "{away:?}");
    assert_eq!(
        toward_disk_side(&defender, Vec2::new(3.0, 2.5), 0.0).length(),
        0.0
    );
}

#[test]
fn the_controls_drop_the_support_mode() {
    let game = GameConfig::default();
    let policy = with_support(&forward_policy(&game), 1.0, &game);
    assert_eq!(
        policy.summary(),
        "5184 rules, 0 departing from FORWARD, pushes beyond 1 m"
    );
    assert!(
        policy
            .forward_everywhere()
            .summary()
            .ends_with("never pushes")
    );
    assert!(policy.forward_everywhere().support.is_none());
    assert!(policy.shuffled(3).support.is_none());
    let shifted = Policy {
        block_lateral: 0.1,
        ..policy
    };
    assert_eq!(
        shifted.summary(),
        "5184 rules, 0 departing from FORWARD, pushes beyond 1 m, blocks 0.1 m toward the disk's side"
    );
    assert_eq!(shifted.forward_everywhere().block_lateral, 0.0);
    assert_eq!(shifted.shuffled(3).block_lateral, 0.0);
}

#[test]
fn a_policy_with_support_round_trips_and_version_1_and_2_files_still_load() {
    let game = GameConfig::default();
    let mut policy = with_support(&forward_policy(&game), 0.6, &game);
    policy.block_lateral = -0.05;
    let bytes = policy.to_bytes().unwrap();
    assert_eq!(Policy::from_bytes(&bytes).unwrap(), policy);

    #[derive(Serialize)]
    struct PolicyV2 {
        greedy: Vec<Option<u8>>,
        state: StateConfig,
        heading: HeadingActionConfig,
        gate: Vec2,
        support: Option<SupportMode>,
    }
    let v2 = PolicyV2 {
        greedy: policy.greedy.clone(),
        state: policy.state.clone(),
        heading: policy.heading.clone(),
        gate: policy.gate,
        support: policy.support,
    };
    let kind = FileKind {
        version: 2,
        ..POLICY_FILE_KIND
    };
    let old = checked::encode(&kind, &v2).unwrap();
    let read = Policy::from_bytes(&old).unwrap();
    assert_eq!(read.support, policy.support);
    assert_eq!(
        read.block_lateral, 0.0,
        "a version-2 file blocks at the interceptor's point"
    );

    #[derive(Serialize)]
    struct PolicyV1 {
        greedy: Vec<Option<u8>>,
        state: StateConfig,
        heading: HeadingActionConfig,
        gate: Vec2,
    }
    let plain = forward_policy(&game);
    let v1 = PolicyV1 {
        greedy: plain.greedy.clone(),
        state: plain.state.clone(),
        heading: plain.heading.clone(),
        gate: plain.gate,
    };
    let kind = FileKind {
        version: 1,
        ..POLICY_FILE_KIND
    };
    let old = checked::encode(&kind, &v1).unwrap();
    assert_eq!(Policy::from_bytes(&old).unwrap(), plain);
    // A version this build does not know is still refused.
    let future = checked::encode(
        &FileKind {
            version: 9,
            ..POLICY_FILE_KIND
        },
        &v1,
    )
    .unwrap();
    assert!(Policy::from_bytes(&future).is_err());
}

#[test]
fn bad_support_settings_are_typed_errors() {
    let game = GameConfig::default();
    for beyond in [f64::NAN, -0.5, 0.0, f64::INFINITY] {
        let err = SupportMode::for_game(beyond, &game).unwrap_err();
        assert!(
            matches!(
                err,
                StrategyError::InvalidParameter {
                    name: "support beyond",
                    ..
                }
            ),
            "{beyond}: {err}"
        );
    }
    let mut policy = with_support(&forward_policy(&game), 0.8, &game);
    policy.support.as_mut().unwrap().tank[1] = f64::NAN;
    assert!(policy.validate().is_err());
    assert!(ControllerBlocker::new(&policy).is_err());
    // Learned in a longer tank: refused for this game.
    let mut longer = with_support(&forward_policy(&game), 0.8, &game);
    longer.support.as_mut().unwrap().tank[0] += 1.0;
    assert!(longer.validate().is_ok());
    assert!(longer.validate_for(&game).is_err());
    for lateral in [f64::NAN, 1.5, -2.0, f64::INFINITY] {
        let shifted = Policy {
            block_lateral: lateral,
            ..forward_policy(&game)
        };
        let err = shifted.validate().unwrap_err();
        assert!(
            matches!(
                err,
                StrategyError::InvalidParameter {
                    name: "policy block_lateral",
                    ..
                }
            ),
            "{lateral}: {err}"
        );
        assert!(ControllerBlocker::new(&shifted).is_err());
    }
    for search in [
        PolicySearch {
            radii: vec![0.8, f64::NAN],
            ..PolicySearch::default()
        },
        PolicySearch {
            radii: vec![-1.0],
            ..PolicySearch::default()
        },
        PolicySearch {
            scenarios: 0,
            ..PolicySearch::default()
        },
        PolicySearch {
            scenarios: polo_lab::evaluation::MAX_TRIALS as usize + 1,
            ..PolicySearch::default()
        },
        PolicySearch {
            z: -1.0,
            ..PolicySearch::default()
        },
        PolicySearch {
            laterals: vec![],
            ..PolicySearch::default()
        },
        PolicySearch {
            laterals: vec![0.1, f64::NAN],
            ..PolicySearch::default()
        },
        PolicySearch {
            laterals: vec![1.01],
            ..PolicySearch::default()
        },
    ] {
        assert!(search.validate().is_err(), "{search:?}");
    }
    let search = PolicySearch::default();
    assert!(select_policy(&search, &game, &forward_policy(&game), &[], &[1, 2], 1).is_err());
}

/// A learned-looking rule set: SHARP-LEFT in every third state, FORWARD elsewhere.
fn departing_policy(game: &GameConfig) -> Policy {
    let mut policy = forward_policy(game);
    for (s, rule) in policy.greedy.iter_mut().enumerate() {
        if s % 3 == 0 {
            *rule = Some(HeadingAction::SharpLeft.index() as u8);
        }
    }
    policy
}

#[test]
fn candidates_make_the_policies_they_name() {
    let game = GameConfig::default();
    let learned = departing_policy(&game);
    let search = PolicySearch {
        radii: vec![1.0, 0.6],
        laterals: vec![0.0, 0.1],
        ..PolicySearch::default()
    };
    let candidates = search.candidates();
    // The learned rules alone, then {FORWARD, rules} x {1.0, 0.6 m} x {0, 0.1 m}.
    assert_eq!(candidates.len(), 9);
    assert_eq!(
        Candidate::INTERCEPTOR.apply(&learned, &game).unwrap(),
        learned.forward_everywhere()
    );
    for c in &candidates {
        let policy = c.apply(&learned, &game).unwrap();
        assert_eq!(policy.departures() > 0, c.learned_rules, "{c}");
        assert_eq!(policy.support.map(|s| s.beyond), c.push_beyond, "{c}");
        assert_eq!(policy.block_lateral, c.block_lateral, "{c}");
    }
    assert_eq!(
        candidates[3].to_string(),
        "FORWARD, push beyond 1 m, lateral +0.1 m"
    );
}

#[test]
fn the_selection_counts_what_it_plays_and_adopts_only_with_evidence() {
    let game = GameConfig::default();
    let learned = departing_policy(&game);
    let seeds: Vec<u64> = (7_000..7_060).collect();
    let search = PolicySearch {
        radii: vec![0.8],
        laterals: vec![0.0, 0.1],
        scenarios: seeds.len(),
        z: 0.0,
        midway: None,
        nested: false,
        confirm: 0,
        confirm_max: 0,
    };
    let one = select_policy(&search, &game, &learned, &seeds, &[], 1).unwrap();
    let two = select_policy(&search, &game, &learned, &seeds, &[], 2).unwrap();
    assert_eq!(one.confirmation, None);
    assert_eq!(one, two, "the thread count changed the selection");
    // The wins it reports are those of playing each policy on the scenarios.
    let wins = |p: &Policy| {
        seeds
            .iter()
            .filter(|&&s| {
                let mut brain = ControllerBlocker::new(p).unwrap();
                strategies::game::run_trial(&game, &mut brain, s, false)
                    .unwrap()
                    .outcome
                    .is_goal()
            })
            .count()
    };
    assert_eq!(one.reference_wins, wins(&learned.forward_everywhere()));
    for (c, w) in one.candidates.iter().zip(&one.wins) {
        assert_eq!(*w, wins(&c.apply(&learned, &game).unwrap()), "{c}");
    }
    let n = seeds.len() as f64;
    for (gain, w) in one.gains.iter().zip(&one.wins) {
        let expected = (*w as f64 - one.reference_wins as f64) / n;
        assert!((gain.mean - expected).abs() < 1e-12);
    }
    // With z = 0 the best positive candidate is taken; with an impossible margin none is, and the
    // adopted policy is the interceptor.
    let best = one
        .gains
        .iter()
        .enumerate()
        .filter(|(_, g)| g.mean > 0.0)
        .fold(None, |best: Option<(usize, f64)>, (i, g)| match best {
            Some((_, m)) if m >= g.mean => best,
            _ => Some((i, g.mean)),
        })
        .map(|(i, _)| i);
    assert_eq!(one.chosen, best);
    let strict = PolicySearch {
        z: 1e6,
        ..search.clone()
    };
    let none = select_policy(&strict, &game, &learned, &seeds, &[], 2).unwrap();
    assert_eq!(none.chosen, None);
    assert_eq!(none.adopted(), Candidate::INTERCEPTOR);
    // Nested: the learned rules with a support mode qualify only with more wins than FORWARD with
    // the same support mode and shift (at z = 0, any paired gain over it).
    let nested_search = PolicySearch {
        nested: true,
        ..search.clone()
    };
    let nested = select_policy(&nested_search, &game, &learned, &seeds, &[], 2).unwrap();
    assert_eq!(
        nested.gains, one.gains,
        "the gains over the interceptor do not change"
    );
    let parents = nested_search.parents();
    let twin_of = |i: usize| -> Option<usize> {
        let c = nested.candidates[i];
        (c.learned_rules && c.push_beyond.is_some()).then(|| {
            nested
                .candidates
                .iter()
                .position(|f| {
                    !f.learned_rules
                        && f.push_beyond == c.push_beyond
                        && f.block_lateral == c.block_lateral
                })
                .unwrap()
        })
    };
    let mut expected: Option<usize> = None;
    for (i, g) in nested.gains.iter().enumerate() {
        assert_eq!(parents[i], twin_of(i), "{}", nested.candidates[i]);
        let beats_twin = twin_of(i).is_none_or(|t| nested.wins[i] > nested.wins[t]);
        if g.mean > 0.0 && beats_twin && expected.is_none_or(|e| g.mean > nested.gains[e].mean) {
            expected = Some(i);
        }
    }
    assert_eq!(nested.chosen, expected);
    assert!(search.parents().iter().all(Option::is_none));
}

#[test]
fn a_finished_run_carries_its_search_into_the_policy() {
    let game = GameConfig {
        max_steps: 300,
        ..GameConfig::default()
    };
    let mut config = TrainConfig::preset(Preset::Default, game, 6, 21);
    config.search = Some(PolicySearch {
        radii: vec![1.0, 0.6],
        laterals: vec![0.1],
        scenarios: 20,
        z: 0.0,
        midway: None,
        nested: true,
        confirm: 10,
        confirm_max: 0,
    });
    let mut trainer = Trainer::new(config.clone()).unwrap();
    while !trainer.finished() {
        assert!(trainer.selection().is_none());
        trainer.run_trial().unwrap();
    }
    let selection = trainer.selection().unwrap().clone();
    assert_eq!(selection.scenarios, 20);
    let policy = trainer.policy().unwrap();
    let adopted = selection.adopted();
    assert_eq!(policy.support.map(|s| s.beyond), adopted.push_beyond);
    assert_eq!(policy.block_lateral, adopted.block_lateral);
    if !adopted.learned_rules {
        assert_eq!(policy.departures(), 0);
    }
    // Resuming the finished run from a checkpoint gives the same selection and policy.
    let path = std::env::temp_dir().join(format!("fishpolo-selection-{}.ckpt", std::process::id()));
    trainer.save_checkpoint(&path, "run").unwrap();
    let resumed = Trainer::load_checkpoint(&path).unwrap().trainer;
    std::fs::remove_file(&path).unwrap();
    assert_eq!(resumed.selection(), Some(&selection));
    assert_eq!(resumed.policy().unwrap(), policy);
    // The scenarios follow the run's trials and none was learned from.
    let scenarios = config.search_scenarios();
    assert_eq!(scenarios.len(), 20);
    assert!(
        trainer
            .history()
            .iter()
            .all(|t| !scenarios.contains(&t.seed))
    );
    // The second look's scenarios follow the first look's, and neither was learned from.
    let fresh = config.confirm_scenarios();
    assert_eq!(fresh.len(), 10);
    assert_eq!(
        fresh,
        (26..36)
            .map(|t| polo_lab::training::training_trial_seed(21, t))
            .collect::<Vec<_>>()
    );
    assert!(fresh.iter().all(|s| !scenarios.contains(s)));
    assert!(trainer.history().iter().all(|t| !fresh.contains(&t.seed)));
    if let Some(second) = &selection.confirmation {
        assert_eq!(second.scenarios, 10);
    }
    // The faithful preset has no selection and never pushes.
    let faithful = TrainConfig::preset(Preset::Faithful, GameConfig::default(), 6, 21);
    assert!(faithful.search.is_none());
}

/// The wins (1 or 0 per seed) of `policy` through the controller on `seeds`, played one by one.
fn wins_on(game: &GameConfig, policy: &Policy, seeds: &[u64]) -> Vec<f64> {
    seeds
        .iter()
        .map(|&s| {
            let mut brain = ControllerBlocker::new(policy).unwrap();
            let won = strategies::game::run_trial(game, &mut brain, s, false)
                .unwrap()
                .outcome
                .is_goal();
            f64::from(u8::from(won))
        })
        .collect()
}

/// The second look re-plays the first look's finalist, the candidate it refines and the interceptor
/// on the fresh seeds, and chooses again with the same rule on both lists together.
#[test]
fn the_second_look_chooses_again_on_all_scenarios() {
    let game = GameConfig::default();
    let learned = departing_policy(&game);
    let seeds: Vec<u64> = (7_000..7_040).collect();
    let fresh: Vec<u64> = (9_000..9_040).collect();
    let search = PolicySearch {
        radii: vec![0.8],
        laterals: vec![0.1],
        scenarios: seeds.len(),
        z: 0.0,
        midway: None,
        nested: true,
        confirm: fresh.len(),
        confirm_max: 0,
    };
    let first = select_policy(&search, &game, &learned, &seeds, &[], 2).unwrap();
    let both = select_policy(&search, &game, &learned, &seeds, &fresh, 2).unwrap();
    assert_eq!(
        both,
        select_policy(&search, &game, &learned, &seeds, &fresh, 1).unwrap()
    );
    // The first look's figures are kept as they were.
    assert_eq!(
        (&both.gains, &both.wins, both.reference_wins),
        (&first.gains, &first.wins, first.reference_wins)
    );
    let parents = search.parents();
    let picked = rl::PairedSelection {
        chosen: first.chosen,
        gains: first.gains.clone(),
    };
    let chain = rl::confirmation_chain(&picked, &parents).unwrap();
    let Some(second) = &both.confirmation else {
        assert!(chain.is_empty(), "a finalist was not confirmed");
        assert_eq!(both.chosen, None);
        return;
    };
    assert_eq!(second.first_choice, first.chosen);
    assert_eq!(second.finalists, chain);
    assert_eq!(second.scenarios, fresh.len());
    // Its figures are those of playing each finalist on the seeds of both looks.
    let scores = |p: &Policy, seeds: &[u64]| wins_on(&game, p, seeds);
    let all: Vec<u64> = seeds.iter().chain(&fresh).copied().collect();
    let reference = scores(&learned.forward_everywhere(), &all);
    let count = |s: &[f64]| s.iter().filter(|&&w| w > 0.5).count();
    assert_eq!(second.reference_wins, count(&reference[seeds.len()..]));
    let finalist_scores: Vec<Vec<f64>> = chain
        .iter()
        .map(|&i| scores(&both.candidates[i].apply(&learned, &game).unwrap(), &all))
        .collect();
    for ((w, s), g) in second.wins.iter().zip(&finalist_scores).zip(&second.gains) {
        assert_eq!(*w, count(&s[seeds.len()..]));
        assert_eq!(*g, rl::PairedGain::new(&reference, s).unwrap());
    }
    let slices: Vec<&[f64]> = finalist_scores.iter().map(Vec::as_slice).collect();
    let again = rl::select_paired_nested(&reference, &slices, &rl::chain_parents(chain.len()), 0.0)
        .unwrap();
    assert_eq!(both.chosen, again.chosen.map(|k| chain[k]));
    assert!(both.to_string().contains("fresh scenarios"), "{both}");
}

/// While the second look adopts nothing and a finalist still gains, it plays another round of
/// `confirm` fresh seeds, up to `confirm_max`, and chooses again on everything so far: its figures
/// and choice are those of replaying the finalists on the seeds of the rounds it played.
#[test]
fn the_second_look_plays_rounds_until_it_is_decided() {
    let game = GameConfig::default();
    let learned = departing_policy(&game);
    let seeds: Vec<u64> = (7_000..7_030).collect();
    let fresh: Vec<u64> = (9_000..9_040).collect();
    let scores = |p: &Policy, seeds: &[u64]| wins_on(&game, p, seeds);
    let mut most_rounds = 0;
    for z in [0.0, 1.0, 1e6] {
        let search = PolicySearch {
            radii: vec![0.8],
            laterals: vec![0.1],
            scenarios: seeds.len(),
            z,
            midway: None,
            nested: true,
            confirm: 10,
            confirm_max: fresh.len(),
        };
        assert_eq!(search.second_look_limit(), fresh.len());
        let both = select_policy(&search, &game, &learned, &seeds, &fresh, 2).unwrap();
        assert_eq!(
            both,
            select_policy(&search, &game, &learned, &seeds, &fresh, 1).unwrap(),
            "z {z}: the thread count changed the selection"
        );
        let Some(second) = &both.confirmation else {
            continue;
        };
        assert_eq!(second.scenarios, 10 * second.rounds, "z {z}");
        // Replay: after each round, choose on the first seeds and the fresh ones so far.
        let policies: Vec<Policy> = std::iter::once(learned.forward_everywhere())
            .chain(
                second
                    .finalists
                    .iter()
                    .map(|&i| both.candidates[i].apply(&learned, &game).unwrap()),
            )
            .collect();
        let parents = rl::chain_parents(second.finalists.len());
        let all: Vec<u64> = seeds.iter().chain(&fresh).copied().collect();
        let played: Vec<Vec<f64>> = policies.iter().map(|p| scores(p, &all)).collect();
        let mut expected = None;
        for rounds in 1..=4 {
            let so_far = seeds.len() + 10 * rounds;
            let slices: Vec<&[f64]> = played[1..].iter().map(|s| &s[..so_far]).collect();
            let choice =
                rl::select_paired_nested(&played[0][..so_far], &slices, &parents, z).unwrap();
            let undecided = choice.chosen.is_none() && choice.gains.iter().any(|g| g.mean > 0.0);
            if !undecided || rounds == 4 {
                expected = Some((rounds, choice));
                break;
            }
        }
        let (rounds, choice) = expected.unwrap();
        assert_eq!(second.rounds, rounds, "z {z}");
        assert_eq!(second.gains, choice.gains, "z {z}");
        assert_eq!(both.chosen, choice.chosen.map(|k| second.finalists[k]));
        most_rounds = most_rounds.max(rounds);
    }
    // An unreachable bar keeps a gaining finalist undecided to the limit.
    assert_eq!(most_rounds, 4, "no case played more than one round");
}

/// A limit below `confirm` plays one round, and no second look plays none.
#[test]
fn the_second_look_limit_is_at_least_one_round() {
    let mut search = PolicySearch {
        confirm: 400,
        confirm_max: 0,
        ..PolicySearch::default()
    };
    assert_eq!(search.second_look_limit(), 400);
    search.confirm_max = 1600;
    assert_eq!(search.second_look_limit(), 1600);
    search.confirm = 0;
    assert_eq!(search.second_look_limit(), 0);
    search.confirm_max = 20_000_000;
    assert!(search.validate().is_err());
}
