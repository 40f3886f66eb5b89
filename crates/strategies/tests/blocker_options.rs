//! The blocker's options, features, partition, Takagi-Sugeno controller, options blocker and options
//! policy file. The crucial identities: a blocker that always chooses BLOCK(0.45 m, 0 m), and both
//! controllers' starting points, play the hand-coded interceptor bit for bit.

use std::f64::consts::PI;

use fuzzy::SparseActivation;
use polo_sim::{FishCommand, Observation, Pose};
use proptest::prelude::*;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::RlError;
use strategies::actions::ActionConfig;
use strategies::blocker::options::{
    BlockerOption, FEATURE_COUNT, FEATURE_RANGES, FixedOption, INTERCEPTOR_OPTION,
    OPTIONS_POLICY_FILE_KIND, OptionFeatures, OptionPlayer, OptionSet, OptionsBlocker,
    OptionsConfig, OptionsPolicy, ParameterBox, PartitionConfig, RulePartition, ShadowLine, TsMode,
    TsOptionController,
};
use strategies::blocker::{InterceptorBlocker, InterceptorConfig, blocking_point};
use strategies::game::{GameConfig, TrialReport, run_trial};
use strategies::{StrategyError, Vec2, swim_to};

/// Seeds of the identity tests: ten training-range seeds and ten tuning-range seeds.
fn identity_seeds() -> Vec<u64> {
    (1..=10).chain(1_000_000..1_000_010).collect()
}

fn interceptor_trial(game: &GameConfig, seed: u64) -> TrialReport {
    let mut brain = InterceptorBlocker::new(InterceptorConfig::default()).unwrap();
    run_trial(game, &mut brain, seed, true).unwrap()
}

fn assert_same_trial(a: &TrialReport, b: &TrialReport, what: &str) {
    assert_eq!(
        (a.outcome, a.steps, &a.events),
        (b.outcome, b.steps, &b.events),
        "{what}, seed {}",
        a.seed
    );
    assert!(
        a.recording == b.recording,
        "{what}: trajectories differ, seed {}",
        a.seed
    );
}

fn options_blocker(
    chooser: impl strategies::blocker::OptionChooser + Send + 'static,
) -> OptionsBlocker {
    OptionsBlocker::new(
        OptionsConfig::default(),
        Box::new(chooser),
        &GameConfig::default(),
    )
    .unwrap()
}

#[test]
fn always_choosing_the_interceptor_option_plays_the_interceptor_bit_for_bit() {
    let game = GameConfig::default();
    let mut brain = options_blocker(FixedOption(INTERCEPTOR_OPTION));
    let mut goals = 0;
    for seed in identity_seeds() {
        let a = run_trial(&game, &mut brain, seed, true).unwrap();
        assert_same_trial(
            &a,
            &interceptor_trial(&game, seed),
            "fixed interceptor option",
        );
        goals += u32::from(a.outcome.is_goal());
        // The log covers the trial: decisions every 10 steps, durations summing to its steps.
        let log = brain.last_trial_decisions();
        assert_eq!(log.len() as u32, a.steps.div_ceil(10), "seed {seed}");
        assert_eq!(log.iter().map(|d| d.duration).sum::<u32>(), a.steps);
        for (i, d) in log.iter().enumerate() {
            assert_eq!(d.step, 10 * i as u32);
            assert_eq!(d.choice.play, BlockerOption::INTERCEPTOR);
        }
    }
    // Both outcomes occur, so the comparison covered goals and defended trials.
    assert!(goals > 0 && goals < 20, "goals {goals}");
}

#[test]
fn both_controllers_start_at_the_interceptor_bit_for_bit() {
    let game = GameConfig::default();
    for mode in [TsMode::Preferences, TsMode::BlockPoint] {
        let policy = OptionsPolicy::interceptor(OptionsConfig::default(), mode, &game).unwrap();
        let bounds =
            TsOptionController::parameter_box(mode, policy.controller.rules(), 10).unwrap();
        assert!(bounds.contains(policy.controller.params()));
        let mut brain = policy.brain(&game).unwrap();
        for seed in identity_seeds() {
            let a = run_trial(&game, &mut brain, seed, true).unwrap();
            assert_same_trial(
                &a,
                &interceptor_trial(&game, seed),
                &format!("{mode:?} start"),
            );
        }
    }
}

#[test]
fn a_different_option_plays_a_different_game() {
    let game = GameConfig::default();
    let seeds: Vec<u64> = (1..=6).collect();
    for option in [1_usize, 5, 6, 9] {
        let mut brain = options_blocker(FixedOption(option));
        let differs = seeds.iter().any(|&seed| {
            let a = run_trial(&game, &mut brain, seed, true).unwrap();
            a.recording != interceptor_trial(&game, seed).recording
        });
        assert!(differs, "option {option} plays like the interceptor");
    }
}

#[test]
fn copies_and_replays_are_identical() {
    let game = GameConfig::default();
    let mut brain = options_blocker(FixedOption(5));
    let first = run_trial(&game, &mut brain, 7, true).unwrap();
    let mut copy = strategies::player::BlockerBrain::boxed_clone(&brain).unwrap();
    let again = run_trial(&game, copy.as_mut(), 7, true).unwrap();
    let replay = run_trial(&game, &mut brain, 7, true).unwrap();
    assert_same_trial(&again, &first, "copy");
    assert_same_trial(&replay, &first, "replay");
}

fn observation(attacker: Pose, blocker: Pose, defender: Pose, disk: Vec2) -> Observation {
    Observation {
        fish: [attacker, blocker, defender],
        disk,
    }
}

#[test]
fn features_are_the_documented_distances_and_angle() {
    let gate = Vec2::new(1.5, 0.0);
    let obs = observation(
        Pose::new(-0.5, 0.0, 0.0),
        Pose::new(0.0, 1.0, 0.0),
        Pose::new(1.0, 0.0, PI),
        Vec2::new(0.0, 0.0),
    );
    let f = OptionFeatures::from_observation(&obs, gate).unwrap();
    assert_eq!(f.defender_disk, 1.0);
    assert_eq!(f.disk_gate, 1.5);
    assert_eq!(f.attacker_disk, 0.5);
    assert!((f.blocker_defender - 2.0_f64.sqrt()).abs() < 1e-12);
    // The defender faces the disk.
    assert!(f.defender_heading_to_disk.abs() < 1e-12);
    // Blocking point (0.55, 0): distance from (0, 1).
    assert!((f.blocker_blocking_point - (0.55_f64.powi(2) + 1.0).sqrt()).abs() < 1e-12);
    assert_eq!(f.disk_side, 0.0);
    // The disk on the defender's left, a quarter turn: +pi/2, wrapped.
    let left = observation(
        obs.fish[0],
        obs.fish[1],
        Pose::new(1.0, 0.0, PI),
        Vec2::new(1.0, -1.0),
    );
    let f = OptionFeatures::from_observation(&left, gate).unwrap();
    assert!((f.defender_heading_to_disk - PI / 2.0).abs() < 1e-12);
    assert_eq!(f.disk_side, -1.0);
    assert_eq!(f.to_array()[6], -1.0);
}

#[test]
fn non_finite_features_are_refused() {
    let obs = observation(
        Pose::new(f64::NAN, 0.0, 0.0),
        Pose::default(),
        Pose::default(),
        Vec2::ZERO,
    );
    let err = OptionFeatures::from_observation(&obs, Vec2::new(1.5, 0.0)).unwrap_err();
    assert!(matches!(err, StrategyError::NonFinite { .. }), "{err}");
}

#[test]
fn option_behaviours_steer_to_their_targets() {
    let game = GameConfig::default();
    let mut player = OptionPlayer::for_game(&game).unwrap();
    let gate = player.gate();
    let defender = Pose::new(0.5, 0.3, 2.5);
    let blocker = Pose::new(-0.4, -0.5, 0.2);
    let disk = Vec2::new(-0.2, 0.4);
    let obs = observation(Pose::new(-1.0, 0.5, 0.0), blocker, defender, disk);
    let swim = ActionConfig::default();
    let to = |target: Vec2| swim_to(&blocker, target, &swim);
    let interceptor = InterceptorBlocker::new(InterceptorConfig::default()).unwrap();
    assert_eq!(
        player.command(&BlockerOption::INTERCEPTOR, &obs).unwrap(),
        to(interceptor.target(&obs))
    );
    let short = BlockerOption::Block {
        standoff: 0.3,
        lateral: 0.0,
    };
    assert_eq!(
        player.command(&short, &obs).unwrap(),
        to(blocking_point(defender.position, defender.heading, 0.3))
    );
    let shadow = BlockerOption::Shadow {
        line: ShadowLine::DefenderToGate,
        fraction: 0.25,
    };
    assert_eq!(
        player.command(&shadow, &obs).unwrap(),
        to(defender.position + (gate - defender.position) * 0.25)
    );
    let shadow = BlockerOption::Shadow {
        line: ShadowLine::GateToDisk,
        fraction: 0.5,
    };
    assert_eq!(
        player.command(&shadow, &obs).unwrap(),
        to((gate + disk) * 0.5)
    );
    assert_eq!(
        player.command(&BlockerOption::Hold, &obs).unwrap(),
        FishCommand::STOP
    );
}

#[test]
fn screen_stands_between_the_lane_and_the_defender_never_past_it() {
    let game = GameConfig::default();
    let mut player = OptionPlayer::for_game(&game).unwrap();
    let gate = player.gate();
    let disk = Vec2::new(gate.x - 1.0, gate.y);
    let blocker = Pose::new(-1.0, -0.8, 0.0);
    let swim = ActionConfig::default();
    // The defender 0.5 m above the lane's middle: the screen stands 0.3 m above the lane.
    let defender = Pose::new(gate.x - 0.5, gate.y + 0.5, 0.0);
    let obs = observation(Pose::new(-1.2, 0.0, 0.0), blocker, defender, disk);
    let screen = BlockerOption::Screen { offset: 0.3 };
    let expected = Vec2::new(gate.x - 0.5, gate.y + 0.3);
    let got = player.command(&screen, &obs).unwrap();
    assert_eq!(got, swim_to(&blocker, expected, &swim));
    // An offset longer than the defender's distance stops at the defender.
    let far = BlockerOption::Screen { offset: 0.9 };
    assert_eq!(
        player.command(&far, &obs).unwrap(),
        swim_to(&blocker, defender.position, &swim)
    );
}

#[test]
fn option_sets_and_options_are_checked() {
    assert_eq!(OptionSet::default().len(), 10);
    assert_eq!(
        OptionSet::default().options()[0],
        BlockerOption::INTERCEPTOR
    );
    let empty = OptionSet::new(vec![]).unwrap_err();
    assert!(matches!(empty, StrategyError::Empty { .. }), "{empty}");
    let first = OptionSet::new(vec![BlockerOption::Push]).unwrap_err();
    assert!(matches!(
        first,
        StrategyError::InvalidParameter {
            name: "option set first option",
            ..
        }
    ));
    for bad in [
        BlockerOption::Block {
            standoff: f64::NAN,
            lateral: 0.0,
        },
        BlockerOption::Block {
            standoff: -0.1,
            lateral: 0.0,
        },
        BlockerOption::Block {
            standoff: 0.45,
            lateral: 0.6,
        },
        BlockerOption::Shadow {
            line: ShadowLine::GateToDisk,
            fraction: 1.5,
        },
        BlockerOption::Screen {
            offset: f64::INFINITY,
        },
    ] {
        let err = OptionSet::new(vec![BlockerOption::INTERCEPTOR, bad]).unwrap_err();
        assert!(
            matches!(err, StrategyError::InvalidParameter { .. }),
            "{bad:?}: {err}"
        );
    }
    let many = OptionSet::new(vec![BlockerOption::INTERCEPTOR; 65]).unwrap_err();
    assert!(matches!(many, StrategyError::TooLarge { .. }), "{many}");
    assert!(OptionSet::default().get(10).is_err());
}

#[test]
fn configs_and_choosers_that_do_not_fit_are_refused() {
    let game = GameConfig::default();
    let zero = OptionsConfig {
        decision_steps: 0,
        ..OptionsConfig::default()
    };
    assert!(matches!(
        OptionsBlocker::new(zero, Box::new(FixedOption(0)), &game),
        Err(StrategyError::ZeroCount { .. })
    ));
    let outside = OptionsBlocker::new(OptionsConfig::default(), Box::new(FixedOption(10)), &game);
    assert!(matches!(
        outside,
        Err(StrategyError::ActionOutOfRange { .. })
    ));
    let small = TsOptionController::interceptor(TsMode::Preferences, 8, 10).unwrap();
    let wrong = OptionsBlocker::new(OptionsConfig::default(), Box::new(small), &game);
    assert!(matches!(wrong, Err(StrategyError::WrongLength { .. })));
    for terms in [
        [1, 2, 2, 2, 2, 2, 0],
        [0; FEATURE_COUNT],
        [5, 0, 0, 0, 0, 0, 0],
    ] {
        assert!(
            RulePartition::new(PartitionConfig { terms }).is_err(),
            "{terms:?}"
        );
    }
}

#[test]
fn the_default_partition_has_64_rules_over_six_features() {
    let partition = RulePartition::new(PartitionConfig::default()).unwrap();
    assert_eq!(partition.rules(), 64);
    assert_eq!(partition.used_features(), &[0, 1, 2, 3, 4, 5]);
    let three = RulePartition::new(PartitionConfig {
        terms: [3; FEATURE_COUNT],
    })
    .unwrap();
    assert_eq!(three.rules(), 3_usize.pow(7));
}

fn feature_values() -> impl Strategy<Value = [f64; FEATURE_COUNT]> {
    // Each feature from a bounded range a little wider than its fixed one (clamping included).
    let unit = proptest::array::uniform7(0.0..1.0_f64);
    unit.prop_map(|u| {
        let mut v = [0.0; FEATURE_COUNT];
        for (i, (lo, hi)) in FEATURE_RANGES.iter().enumerate() {
            v[i] = lo - 0.2 + (hi - lo + 0.4) * u[i];
        }
        v
    })
}

fn features_of(v: [f64; FEATURE_COUNT]) -> OptionFeatures {
    OptionFeatures {
        defender_disk: v[0],
        disk_gate: v[1],
        attacker_disk: v[2],
        blocker_defender: v[3],
        defender_heading_to_disk: v[4].clamp(-PI, PI),
        blocker_blocking_point: v[5],
        disk_side: v[6],
    }
}

fn params_in(bounds: &ParameterBox) -> impl Strategy<Value = Vec<f64>> {
    let (lo, hi) = (bounds.lo.clone(), bounds.hi.clone());
    proptest::collection::vec(0.0..=1.0_f64, bounds.len()).prop_map(move |u| {
        u.iter()
            .zip(lo.iter().zip(&hi))
            .map(|(t, (l, h))| l + (h - l) * t)
            .collect()
    })
}

proptest! {
    #[test]
    fn firing_strengths_sum_to_one_over_at_most_two_to_the_d_cells(v in feature_values()) {
        let partition = RulePartition::new(PartitionConfig { terms: [3, 2, 2, 3, 2, 2, 2] }).unwrap();
        let activation = partition.activate(&features_of(v)).unwrap();
        prop_assert!(!activation.is_empty() && activation.len() <= 128);
        prop_assert!((activation.total() - 1.0).abs() < 1e-12);
        prop_assert!(activation.iter().all(|(r, w)| r < partition.rules() && w > 0.0));
    }

    #[test]
    fn the_block_point_is_the_firing_weighted_average(v in feature_values(), seed in 0_u64..1000) {
        let partition = RulePartition::new(PartitionConfig::default()).unwrap();
        let bounds = TsOptionController::parameter_box(TsMode::BlockPoint, 64, 10).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let params: Vec<f64> = (0..bounds.len())
            .map(|i| {
                use rand::RngExt;
                bounds.lo[i] + (bounds.hi[i] - bounds.lo[i]) * rng.random::<f64>()
            })
            .collect();
        let ts = TsOptionController::from_params(TsMode::BlockPoint, 64, 10, params.clone()).unwrap();
        let activation = partition.activate(&features_of(v)).unwrap();
        let (standoff, lateral) = ts.block_point(&activation).unwrap();
        let total: f64 = activation.iter().map(|(_, w)| w).sum();
        let mean = |k: usize| activation.iter().map(|(r, w)| w * params[2 * r + k]).sum::<f64>() / total;
        prop_assert!((standoff - mean(0)).abs() < 1e-12);
        prop_assert!((lateral - mean(1)).abs() < 1e-12);
        prop_assert!((0.0..=1.0).contains(&standoff) && (-0.5..=0.5).contains(&lateral));
    }

    #[test]
    fn preferences_choose_the_best_weighted_option(
        v in feature_values(),
        params in params_in(&TsOptionController::parameter_box(TsMode::Preferences, 64, 10).unwrap()),
    ) {
        let partition = RulePartition::new(PartitionConfig::default()).unwrap();
        let ts = TsOptionController::from_params(TsMode::Preferences, 64, 10, params.clone()).unwrap();
        let activation = partition.activate(&features_of(v)).unwrap();
        let choice = ts.decide(&activation, &OptionSet::default()).unwrap();
        let score = |o: usize| activation.iter().map(|(r, w)| w * params[10 * r + o]).sum::<f64>();
        for o in 0..10 {
            prop_assert!(score(choice.option) >= score(o) - 1e-12);
        }
        prop_assert_eq!(choice.play, OptionSet::default().options()[choice.option]);
    }
}

#[test]
fn ties_go_to_the_lowest_index_the_interceptor() {
    let ts = TsOptionController::from_params(TsMode::Preferences, 2, 3, vec![0.5; 6]).unwrap();
    let activation = SparseActivation::from(vec![(0, 0.3), (1, 0.7)]);
    let set = OptionSet::new(vec![
        BlockerOption::INTERCEPTOR,
        BlockerOption::Push,
        BlockerOption::Hold,
    ])
    .unwrap();
    assert_eq!(ts.decide(&activation, &set).unwrap().option, 0);
    let push = TsOptionController::from_params(
        TsMode::Preferences,
        2,
        3,
        vec![0.0, 0.2, 0.2, 0.0, 0.2, 0.2],
    )
    .unwrap();
    assert_eq!(push.decide(&activation, &set).unwrap().option, 1);
    // Agreeing rules give their value exactly, whatever the strengths.
    let same =
        TsOptionController::from_params(TsMode::BlockPoint, 2, 3, vec![0.37, 0.11, 0.37, 0.11])
            .unwrap();
    let odd = SparseActivation::from(vec![(0, 0.1), (1, 0.2)]);
    assert_eq!(same.block_point(&odd).unwrap(), (0.37, 0.11));
    let choice = same.decide(&odd, &set).unwrap();
    assert_eq!(
        choice.play,
        BlockerOption::Block {
            standoff: 0.37,
            lateral: 0.11
        }
    );
}

#[test]
fn bad_controller_parameters_are_refused() {
    let p =
        |mode, params: Vec<f64>| TsOptionController::from_params(mode, 2, 3, params).unwrap_err();
    assert!(matches!(
        p(TsMode::Preferences, vec![0.0; 5]),
        StrategyError::WrongLength { .. }
    ));
    assert!(matches!(
        p(TsMode::BlockPoint, vec![0.45; 6]),
        StrategyError::WrongLength { .. }
    ));
    let mut nan = vec![0.0; 6];
    nan[3] = f64::NAN;
    assert!(matches!(
        p(TsMode::Preferences, nan),
        StrategyError::InvalidParameter { .. }
    ));
    assert!(matches!(
        p(TsMode::Preferences, vec![1.5; 6]),
        StrategyError::InvalidParameter { .. }
    ));
    assert!(matches!(
        p(TsMode::BlockPoint, vec![0.45, 0.0, 1.2, 0.0]),
        StrategyError::InvalidParameter { .. }
    ));
    assert!(matches!(
        TsOptionController::from_params(TsMode::Preferences, 0, 3, vec![]),
        Err(StrategyError::ZeroCount { .. })
    ));
    let ts = TsOptionController::interceptor(TsMode::Preferences, 2, 3).unwrap();
    assert!(matches!(
        ts.preferences(&SparseActivation::new()),
        Err(StrategyError::Empty { .. })
    ));
    let outside = SparseActivation::from(vec![(2, 1.0)]);
    assert!(matches!(
        ts.preferences(&outside),
        Err(StrategyError::ActionOutOfRange { .. })
    ));
}

#[test]
fn parameter_boxes_are_checked_and_clamp() {
    assert!(matches!(
        ParameterBox::new(vec![], vec![]),
        Err(StrategyError::Empty { .. })
    ));
    assert!(matches!(
        ParameterBox::new(vec![0.0], vec![]),
        Err(StrategyError::LengthMismatch { .. })
    ));
    assert!(ParameterBox::new(vec![1.0], vec![0.0]).is_err());
    assert!(ParameterBox::new(vec![f64::NAN], vec![0.0]).is_err());
    let b = ParameterBox::new(vec![0.0, -1.0], vec![1.0, 1.0]).unwrap();
    assert!(b.contains(&[0.5, -1.0]));
    assert!(!b.contains(&[0.5, 1.5]) && !b.contains(&[0.5]) && !b.contains(&[f64::NAN, 0.0]));
    assert_eq!(b.clamp(&[2.0, f64::NAN]).unwrap(), vec![1.0, -1.0]);
    assert!(b.clamp(&[0.0]).is_err());
    let block = TsOptionController::parameter_box(TsMode::BlockPoint, 3, 10).unwrap();
    assert_eq!(block.lo, vec![0.0, -0.5, 0.0, -0.5, 0.0, -0.5]);
    assert_eq!(block.hi, vec![1.0, 0.5, 1.0, 0.5, 1.0, 0.5]);
}

fn sample_policy() -> OptionsPolicy {
    let game = GameConfig::default();
    let mut policy =
        OptionsPolicy::interceptor(OptionsConfig::default(), TsMode::Preferences, &game).unwrap();
    let mut params = policy.controller.params().to_vec();
    params[10 * 5 + 5] = 0.9;
    policy.controller =
        TsOptionController::from_params(TsMode::Preferences, 64, 10, params).unwrap();
    policy
}

#[test]
fn options_policies_round_trip_through_bytes_and_files() {
    let policy = sample_policy();
    let bytes = policy.to_bytes().unwrap();
    assert_eq!(&bytes[..8], &OPTIONS_POLICY_FILE_KIND.magic);
    assert_eq!(OptionsPolicy::from_bytes(&bytes).unwrap(), policy);
    let dir = std::env::temp_dir().join(format!("fishpolo-options-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("options.bin");
    policy.save(&path).unwrap();
    assert_eq!(OptionsPolicy::load(&path).unwrap(), policy);
    assert!(
        policy
            .summary()
            .contains("10 options every 10 steps, 64 rules")
    );
    // The loaded policy plays what the saved one plays.
    let game = GameConfig::default();
    let a = run_trial(&game, &mut policy.brain(&game).unwrap(), 3, false).unwrap();
    let b = run_trial(
        &game,
        &mut OptionsPolicy::load(&path).unwrap().brain(&game).unwrap(),
        3,
        false,
    )
    .unwrap();
    assert_eq!(
        (a.outcome, a.steps, a.events),
        (b.outcome, b.steps, b.events)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

fn rl_root(err: &StrategyError) -> &RlError {
    match err.root() {
        StrategyError::Rl(e) => e.root(),
        other => panic!("not a file error: {other}"),
    }
}

#[test]
fn corrupt_truncated_and_foreign_options_policies_are_typed_errors() {
    let bytes = sample_policy().to_bytes().unwrap();
    let mut flipped = bytes.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 0x40;
    let err = OptionsPolicy::from_bytes(&flipped).unwrap_err();
    assert!(matches!(rl_root(&err), RlError::Corrupt(_)), "{err}");
    let err = OptionsPolicy::from_bytes(&bytes[..bytes.len() - 5]).unwrap_err();
    assert!(matches!(rl_root(&err), RlError::Truncated { .. }), "{err}");
    let err = OptionsPolicy::from_bytes(&bytes[..4]).unwrap_err();
    assert!(
        matches!(
            rl_root(&err),
            RlError::Truncated { .. } | RlError::Corrupt(_)
        ),
        "{err}"
    );
    let newer = rl::checked::FileKind {
        version: 2,
        ..OPTIONS_POLICY_FILE_KIND
    };
    let future = rl::checked::encode(&newer, &sample_policy()).unwrap();
    let err = OptionsPolicy::from_bytes(&future).unwrap_err();
    assert!(
        matches!(rl_root(&err), RlError::WrongVersion { found: 2, .. }),
        "{err}"
    );
    // A blocker policy file is not an options policy file.
    let other =
        rl::checked::encode(&strategies::blocker::POLICY_FILE_KIND, &sample_policy()).unwrap();
    assert!(OptionsPolicy::from_bytes(&other).is_err());
    // Valid bytes with invalid contents: a controller that does not fit the partition.
    let mut misfit = sample_policy();
    misfit.config.partition = PartitionConfig {
        terms: [2, 2, 2, 2, 2, 0, 0],
    };
    let err = OptionsPolicy::from_bytes(&misfit.to_bytes().unwrap()).unwrap_err();
    assert!(matches!(err, StrategyError::WrongLength { .. }), "{err}");
    let missing =
        OptionsPolicy::load(std::path::Path::new("/nonexistent/options.bin")).unwrap_err();
    assert!(
        matches!(rl_root(&missing), RlError::FileMissing { .. }),
        "{missing}"
    );
}

#[test]
fn a_policy_for_another_gate_is_refused() {
    let mut policy = sample_policy();
    policy.gate.x = -policy.gate.x;
    let err = policy.brain(&GameConfig::default()).unwrap_err();
    assert!(matches!(err, StrategyError::GateMismatch { .. }), "{err}");
}

#[test]
fn options_kinds_parse_and_build_their_brains() {
    use strategies::blocker::options::OptionsKind;
    let game = GameConfig::default();
    for kind in [
        OptionsKind::Fixed(0),
        OptionsKind::Fixed(9),
        OptionsKind::Policy,
    ] {
        assert_eq!(kind.name().parse::<OptionsKind>().unwrap(), kind);
    }
    for bad in ["option:", "option:x", "policy", "option:-1"] {
        assert!(
            matches!(
                bad.parse::<OptionsKind>(),
                Err(StrategyError::UnknownChoice { .. })
            ),
            "{bad}"
        );
    }
    assert!(matches!(
        OptionsKind::Policy.brain(None, &game),
        Err(StrategyError::PolicyMissing { .. })
    ));
    assert!(OptionsKind::Fixed(10).brain(None, &game).is_err());
    // option:0 and the policy's interceptor start are the interceptor.
    let policy =
        OptionsPolicy::interceptor(OptionsConfig::default(), TsMode::BlockPoint, &game).unwrap();
    for kind in [OptionsKind::Fixed(0), OptionsKind::Policy] {
        let mut brain = kind.brain(Some(&policy), &game).unwrap();
        let a = run_trial(&game, brain.as_mut(), 11, true).unwrap();
        assert_same_trial(&a, &interceptor_trial(&game, 11), &kind.name());
    }
}

/// What a learning chooser would see, shared with the test.
#[derive(Default)]
struct Seen {
    choices: Vec<OptionFeatures>,
    ended: Vec<(
        strategies::blocker::DecisionRecord,
        OptionFeatures,
        Option<strategies::TrialEnd>,
    )>,
    steps: u32,
    trials_ended: u32,
}

struct Spy {
    seen: std::sync::Arc<std::sync::Mutex<Seen>>,
    next: usize,
}

impl strategies::blocker::OptionChooser for Spy {
    fn choose(
        &mut self,
        features: &OptionFeatures,
        _activation: &SparseActivation,
        options: &OptionSet,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<strategies::blocker::Choice, StrategyError> {
        self.seen.lock().unwrap().choices.push(*features);
        // Cycle through the interceptor and PUSH, so decisions differ.
        self.next = (self.next + 5) % 10;
        Ok(strategies::blocker::Choice {
            option: self.next,
            play: options.get(self.next)?,
        })
    }

    fn step_feedback(&mut self, _step: &strategies::StepFeedback<'_>) -> Result<(), StrategyError> {
        self.seen.lock().unwrap().steps += 1;
        Ok(())
    }

    fn decision_ended(
        &mut self,
        record: &strategies::blocker::DecisionRecord,
        next: &OptionFeatures,
        end: Option<strategies::TrialEnd>,
    ) -> Result<(), StrategyError> {
        self.seen.lock().unwrap().ended.push((*record, *next, end));
        Ok(())
    }

    fn end_trial(&mut self) {
        self.seen.lock().unwrap().trials_ended += 1;
    }
}

#[test]
fn a_learning_chooser_sees_every_decision_end_with_the_next_features() {
    let game = GameConfig::default();
    let seen = std::sync::Arc::new(std::sync::Mutex::new(Seen::default()));
    let spy = Spy {
        seen: seen.clone(),
        next: 0,
    };
    let config = OptionsConfig {
        decision_steps: 7,
        ..OptionsConfig::default()
    };
    let mut brain = OptionsBlocker::new(config, Box::new(spy), &game).unwrap();
    let report = run_trial(&game, &mut brain, 5, false).unwrap();
    let log = brain.last_trial_decisions().to_vec();
    let seen = seen.lock().unwrap();
    assert_eq!(seen.steps, report.steps);
    assert_eq!(seen.trials_ended, 1);
    assert_eq!(log.len() as u32, report.steps.div_ceil(7));
    assert_eq!(seen.ended.len(), log.len());
    assert_eq!(seen.choices.len(), log.len());
    for (i, (record, next, end)) in seen.ended.iter().enumerate() {
        assert_eq!(*record, log[i]);
        assert_eq!(record.choice.option, if i % 2 == 0 { 5 } else { 0 });
        if i + 1 < log.len() {
            assert_eq!(*end, None);
            assert_eq!(*next, log[i + 1].features);
            assert_eq!(record.duration, 7);
        } else {
            let expected = if report.outcome.is_goal() {
                strategies::TrialEnd::Goal
            } else {
                strategies::TrialEnd::TimeLimit
            };
            assert_eq!(*end, Some(expected));
        }
    }
}

/// The cost of the options machinery, for `docs/blocker.md`: plays seeds 1..=N (N from
/// `FISHPOLO_OPTIONS_TRIALS`, default 2) with the blocker named by `FISHPOLO_OPTIONS_BRAIN`
/// (`interceptor`, `fixed`, `preferences`, `blockpoint`; all four play the same trajectories) and
/// prints their steps. Run under `valgrind --tool=callgrind` with N = 1 and N = 2: the difference is
/// the second trial alone (set-up excluded), and its difference from `interceptor`, over the trial's
/// decisions, is the cost of one decision.
#[test]
#[ignore = "measurement, run under callgrind"]
fn options_overhead_probe() {
    let game = GameConfig::default();
    let which = std::env::var("FISHPOLO_OPTIONS_BRAIN").unwrap_or_else(|_| "interceptor".into());
    let mut brain: Box<dyn strategies::player::BlockerBrain> = match which.as_str() {
        "interceptor" => Box::new(InterceptorBlocker::new(InterceptorConfig::default()).unwrap()),
        "fixed" => Box::new(options_blocker(FixedOption(INTERCEPTOR_OPTION))),
        mode => {
            let mode = if mode == "preferences" {
                TsMode::Preferences
            } else {
                TsMode::BlockPoint
            };
            let policy = OptionsPolicy::interceptor(OptionsConfig::default(), mode, &game).unwrap();
            policy.boxed_brain(&game).unwrap()
        }
    };
    let trials: u64 = std::env::var("FISHPOLO_OPTIONS_TRIALS").map_or(2, |n| n.parse().unwrap());
    let steps: Vec<u32> = (1..=trials)
        .map(|seed| run_trial(&game, brain.as_mut(), seed, false).unwrap().steps)
        .collect();
    println!("{which}: steps {steps:?}");
}

fn pose_in_tank() -> impl Strategy<Value = Pose> {
    (-1.5..1.5_f64, -1.0..1.0_f64, -10.0..10.0_f64).prop_map(|(x, y, h)| Pose::new(x, y, h))
}

proptest! {
    #[test]
    fn features_of_poses_in_the_tank_lie_in_their_ranges(
        a in pose_in_tank(),
        b in pose_in_tank(),
        d in pose_in_tank(),
        disk in (-1.5..1.5_f64, -1.0..1.0_f64).prop_map(|(x, y)| Vec2::new(x, y)),
    ) {
        let f = OptionFeatures::from_observation(&observation(a, b, d, disk), Vec2::new(1.5, 0.0)).unwrap();
        for (i, (v, (lo, hi))) in f.to_array().iter().zip(FEATURE_RANGES).enumerate() {
            prop_assert!(lo <= *v && *v <= hi, "feature {i} = {v} outside [{lo}, {hi}]");
        }
        prop_assert!(f.defender_heading_to_disk > -PI);
    }
}

/// A policy of the 2 x 2 partition the policy searches use, with rule-major preferences `params`.
fn searched_policy(params: Vec<f64>) -> OptionsPolicy {
    let game = GameConfig::default();
    let config = OptionsConfig {
        partition: PartitionConfig {
            terms: [2, 2, 0, 0, 0, 0, 0],
        },
        ..OptionsConfig::default()
    };
    let mut policy = OptionsPolicy::interceptor(config, TsMode::Preferences, &game).unwrap();
    policy.controller =
        TsOptionController::from_params(TsMode::Preferences, 4, 10, params).unwrap();
    policy
}

/// The trial `policy` plays from `seed`, and its decisions.
fn played(
    policy: &OptionsPolicy,
    seed: u64,
) -> (
    TrialReport,
    Vec<strategies::blocker::options::DecisionRecord>,
) {
    let game = GameConfig::default();
    let mut brain = policy.brain(&game).unwrap();
    let report = run_trial(&game, &mut brain, seed, true).unwrap();
    (report, brain.last_trial_decisions().to_vec())
}

#[test]
fn a_policy_that_replays_a_trials_decisions_plays_that_trial() {
    let interceptor = searched_policy(
        (0..40)
            .map(|i| {
                if i % 10 == INTERCEPTOR_OPTION {
                    1.0
                } else {
                    0.0
                }
            })
            .collect(),
    );
    // PUSH where the defender is far from the disk (the two rules of its high term), BLOCK +0.1 m in
    // the rule of the disk near the gate with the defender near: switches inside some trials only.
    let mut mixed = interceptor.controller.params().to_vec();
    for rule in [2, 3] {
        mixed[rule * 10 + 5] = 0.9;
        mixed[rule * 10] = -0.5;
    }
    mixed[3] = 0.6;
    let mixed = searched_policy(mixed);
    let centres: Vec<usize> = mixed
        .rule_centre_choices()
        .unwrap()
        .iter()
        .map(|c| c.option)
        .collect();
    assert_eq!(centres, [INTERCEPTOR_OPTION, INTERCEPTOR_OPTION, 5, 5]);
    assert!(
        mixed
            .summary()
            .ends_with("; at the rule centres: block 0.45 +0 x2, push x2"),
        "{}",
        mixed.summary()
    );
    // The same choices everywhere: halved preferences keep every argmax.
    let halved = searched_policy(
        interceptor
            .controller
            .params()
            .iter()
            .map(|p| p * 0.5)
            .collect(),
    );
    let always_push = searched_policy(
        (0..40)
            .map(|i| if i % 10 == 5 { 1.0 } else { 0.0 })
            .collect(),
    );
    let (mut replayed, mut not_replayed) = (0, 0);
    for seed in identity_seeds() {
        let (trial, decisions) = played(&interceptor, seed);
        assert!(!decisions.is_empty());
        assert!(halved.replays(&decisions).unwrap());
        assert!(!always_push.replays(&decisions).unwrap());
        assert!(interceptor.replays(&decisions).unwrap());
        for other in [&halved, &mixed, &always_push] {
            let (other_trial, other_decisions) = played(other, seed);
            if other.replays(&decisions).unwrap() {
                replayed += 1;
                assert_same_trial(&trial, &other_trial, "a policy replaying the decisions");
                assert_eq!(decisions, other_decisions);
            } else {
                not_replayed += 1;
                // Its own trial it replays, from its own decisions.
                assert!(other.replays(&other_decisions).unwrap());
            }
        }
    }
    // Both sides were exercised, the mixed policy on both.
    assert!(replayed > identity_seeds().len() && not_replayed > identity_seeds().len());
}
