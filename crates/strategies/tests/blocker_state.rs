//! The blocker's state encoding, action mapping, Mamdani controller and policy files.

use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec2;
use polo_sim::Pose;
use proptest::prelude::*;
use strategies::blocker::{
    BLOCKER_ACTIONS, BlockerController, BlockerKind, HeadingAction, HeadingActionConfig,
    JOINT_STATES, Policy, ROBOT_STATES, StateConfig, StateEncoder,
};
use strategies::frame::DiskFrame;

fn encoder() -> StateEncoder {
    StateEncoder::new(StateConfig::default()).unwrap()
}

fn inputs_strategy() -> impl Strategy<Value = [f64; 6]> {
    (
        -2.0..2.0f64,
        -2.0..2.0f64,
        -4.0..4.0f64,
        -2.0..2.0f64,
        -2.0..2.0f64,
        -4.0..4.0f64,
    )
        .prop_map(|(a, b, c, d, e, f)| [a, b, c, d, e, f])
}

proptest! {
    #[test]
    fn activations_sum_to_one_and_stay_sparse(inputs in inputs_strategy()) {
        let act = encoder().activate(&inputs).unwrap();
        prop_assert!(!act.is_empty());
        prop_assert!(act.len() <= 64);
        let total: f64 = act.iter().map(|(_, d)| d).sum();
        prop_assert!((total - 1.0).abs() < 1e-12, "total {}", total);
        let mut blockers: Vec<usize> = act.iter().map(|(i, _)| i / ROBOT_STATES).collect();
        let mut defenders: Vec<usize> = act.iter().map(|(i, _)| i % ROBOT_STATES).collect();
        blockers.sort_unstable();
        blockers.dedup();
        defenders.sort_unstable();
        defenders.dedup();
        // 2 x-terms x 2 y-terms x 2 heading terms at most per robot.
        prop_assert!(blockers.len() <= 8 && defenders.len() <= 8);
        for (i, d) in act.iter() {
            prop_assert!(i < JOINT_STATES);
            prop_assert!(d > 0.0 && d <= 1.0);
        }
    }

    #[test]
    fn controller_output_stays_within_the_action_range(inputs in inputs_strategy(), pattern in 0u64..1000) {
        let greedy: Vec<Option<u8>> = (0..JOINT_STATES)
            .map(|s| Some(((s as u64 * 7 + pattern) % BLOCKER_ACTIONS as u64) as u8))
            .collect();
        let controller = BlockerController::new(&encoder(), &greedy).unwrap();
        let out = controller.heading_change(&inputs).unwrap();
        prop_assert!(out.is_finite());
        prop_assert!((-FRAC_PI_2 - 1e-12..=FRAC_PI_2 + 1e-12).contains(&out));
    }
}

#[test]
fn a_robot_on_the_peaks_activates_one_state_fully() {
    let enc = encoder();
    // Blocker FRONT (x = 0.5) MIDDLE (y = 0) facing FORWARD (0); defender BEHIND (x = -0.5) LEFT
    // (y = 0.5) facing LEFT (pi/2).
    let act = enc
        .activate(&[0.5, 0.0, 0.0, -0.5, 0.5, FRAC_PI_2])
        .unwrap();
    assert_eq!(act.len(), 1);
    let blocker = StateEncoder::robot_index(2, 1, 0);
    let defender = StateEncoder::robot_index(0, 2, 2);
    let (index, degree) = act.iter().next().unwrap();
    assert_eq!(index, StateEncoder::joint_index(blocker, defender));
    assert_eq!(degree, 1.0);
    let name = StateEncoder::describe(index).unwrap();
    assert_eq!(name.blocker.position, "MIDDLE-FRONT");
    assert_eq!(name.blocker.orientation, "FORWARD");
    assert_eq!(name.defender.position, "LEFT-BEHIND");
    assert_eq!(name.defender.orientation, "LEFT");
}

#[test]
fn inputs_are_taken_in_the_disk_frame() {
    // Disk at (1, 1) attacking a gate straight up: the frame's +x is world +y.
    let frame = DiskFrame::new(DVec2::new(1.0, 1.0), DVec2::new(1.0, 3.0)).unwrap();
    let blocker = Pose {
        position: DVec2::new(1.0, 1.5),
        heading: FRAC_PI_2,
    };
    let defender = Pose {
        position: DVec2::new(0.5, 1.0),
        heading: -FRAC_PI_2,
    };
    let inputs = StateEncoder::inputs(&frame, blocker, defender);
    let expected = [0.5, 0.0, 0.0, 0.0, 0.5, PI];
    for (got, want) in inputs.iter().zip(expected) {
        assert!((got - want).abs() < 1e-12, "{inputs:?}");
    }
}

#[test]
fn nan_inputs_are_an_error() {
    assert!(
        encoder()
            .activate(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0])
            .is_err()
    );
}

#[test]
fn bad_peaks_are_an_error() {
    let cfg = StateConfig {
        x_peaks: [0.0, 0.0, 1.0],
        ..StateConfig::default()
    };
    assert!(StateEncoder::new(cfg).is_err());
}

#[test]
fn controller_gives_the_greedy_heading_change_when_one_state_is_fully_active() {
    let enc = encoder();
    let inputs = [0.5, 0.0, 0.0, -0.5, 0.5, FRAC_PI_2];
    let (state, _) = enc.activate(&inputs).unwrap().argmax().unwrap();
    for action in HeadingAction::ALL {
        // Every other state holds a different action, so only the fully active state can explain the output.
        let other = HeadingAction::ALL[(action.index() + 2) % BLOCKER_ACTIONS].index() as u8;
        let mut greedy = vec![Some(other); JOINT_STATES];
        greedy[state] = Some(action.index() as u8);
        let controller = BlockerController::new(&enc, &greedy).unwrap();
        let out = controller.heading_change(&inputs).unwrap();
        assert!(
            (out - action.heading_change()).abs() < 1e-12,
            "{action:?}: {out}"
        );
    }
}

#[test]
fn controller_interpolates_between_states() {
    let enc = encoder();
    // Blocker heading halfway between FORWARD (0) and FORWARD-LEFT (pi/4): two states, equal degrees.
    let inputs = [0.5, 0.0, PI / 8.0, -0.5, 0.5, FRAC_PI_2];
    let act = enc.activate(&inputs).unwrap();
    assert_eq!(act.len(), 2);
    let mut greedy = vec![None; JOINT_STATES];
    let cells: Vec<usize> = act.iter().map(|(i, _)| i).collect();
    greedy[cells[0]] = Some(HeadingAction::Forward.index() as u8);
    greedy[cells[1]] = Some(HeadingAction::Left.index() as u8);
    let out = BlockerController::new(&enc, &greedy)
        .unwrap()
        .heading_change(&inputs)
        .unwrap();
    // Equal clips of two symmetric neighbouring triangles: the centroid is exactly between their centres.
    assert!((out - PI / 8.0).abs() < 1e-9, "{out}");
}

#[test]
fn controller_without_rules_keeps_the_heading() {
    let enc = encoder();
    let controller = BlockerController::new(&enc, &vec![None; JOINT_STATES]).unwrap();
    assert_eq!(
        controller
            .heading_change(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
            .unwrap(),
        0.0
    );
}

#[test]
fn controller_rejects_bad_tables() {
    let enc = encoder();
    assert!(BlockerController::new(&enc, &[Some(0)]).is_err());
    assert!(BlockerController::new(&enc, &vec![Some(5); JOINT_STATES]).is_err());
}

#[test]
fn actions_map_to_documented_turn_levels() {
    let cfg = HeadingActionConfig::default();
    let levels: Vec<u8> = HeadingAction::ALL
        .iter()
        .map(|a| cfg.turn_level(a.heading_change()))
        .collect();
    assert_eq!(levels, vec![0, 3, 7, 11, 14]);
    // Beyond the sharpest change the level saturates; NaN goes straight.
    assert_eq!(cfg.turn_level(3.0), 0);
    assert_eq!(cfg.turn_level(-3.0), 14);
    assert_eq!(cfg.turn_level(f64::NAN), 7);
    // Monotone: more left, lower level.
    let mut last = u8::MAX;
    for i in 0..=40 {
        let change = -FRAC_PI_2 + PI * f64::from(i) / 40.0;
        let level = cfg.turn_level(change);
        assert!(level <= last);
        last = level;
    }
}

#[test]
fn blocker_kinds_parse() {
    for kind in BlockerKind::ALL {
        assert_eq!(kind.name().parse::<BlockerKind>().unwrap(), kind);
    }
    assert!("goalie".parse::<BlockerKind>().is_err());
}

fn sample_policy() -> Policy {
    Policy {
        greedy: (0..JOINT_STATES)
            .map(|s| (s % 3 != 0).then_some((s % BLOCKER_ACTIONS) as u8))
            .collect(),
        state: StateConfig::default(),
        heading: HeadingActionConfig::default(),
        gate: DVec2::new(1.5, 0.0),
        support: None,
        block_lateral: 0.0,
    }
}

#[test]
fn policy_round_trips_through_a_file() {
    let dir = std::env::temp_dir().join(format!("fishpolo-policy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("policy.bin");
    let policy = sample_policy();
    policy.save(&path).unwrap();
    assert_eq!(Policy::load(&path).unwrap(), policy);
    let bytes = std::fs::read(&path).unwrap();
    // Truncations and byte flips are errors, never a wrong policy.
    for cut in [0, 5, 27, 28, bytes.len() / 2, bytes.len() - 1] {
        std::fs::write(&path, &bytes[..cut]).unwrap();
        assert!(Policy::load(&path).is_err(), "cut at {cut}");
    }
    for at in [0, 9, 13, 21, 40, bytes.len() - 1] {
        let mut flipped = bytes.clone();
        flipped[at] ^= 0x5a;
        std::fs::write(&path, &flipped).unwrap();
        assert!(Policy::load(&path).is_err(), "flip at {at}");
    }
    assert!(Policy::load(&dir.join("missing.bin")).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn invalid_policies_are_rejected() {
    let mut p = sample_policy();
    p.greedy.pop();
    assert!(p.validate().is_err());
    let mut p = sample_policy();
    p.greedy[0] = Some(9);
    assert!(p.validate().is_err());
    let mut p = sample_policy();
    p.gate = DVec2::new(f64::NAN, 0.0);
    assert!(p.validate().is_err());
}

#[test]
fn the_defender_frame_option_measures_the_blocker_from_the_defender() {
    use strategies::blocker::BlockerFrame;
    let frame = DiskFrame::new(DVec2::ZERO, DVec2::new(1.5, 0.0)).unwrap();
    // Defender at (1, 0) heading pi (toward the disk); blocker 0.5 m ahead of it, facing it.
    let defender = Pose {
        position: DVec2::new(1.0, 0.0),
        heading: PI,
    };
    let blocker = Pose {
        position: DVec2::new(0.5, 0.0),
        heading: 0.0,
    };
    let paper = encoder();
    let own = StateEncoder::new(StateConfig {
        frame: BlockerFrame::Defender,
        ..StateConfig::default()
    })
    .unwrap();
    let disk_inputs = paper.inputs_in_frame(&frame, blocker, defender);
    assert_eq!(disk_inputs, StateEncoder::inputs(&frame, blocker, defender));
    let inputs = own.inputs_in_frame(&frame, blocker, defender);
    let expected = [0.5, 0.0, PI, 1.0, 0.0, PI];
    for (got, want) in inputs.iter().zip(expected) {
        assert!((got.abs() - want.abs()).abs() < 1e-12, "{inputs:?}");
    }
    // The defender's half is the paper's in both.
    assert_eq!(inputs[3..], disk_inputs[3..]);
    // Blocker MIDDLE-FRONT of the defender: fully one blocker state.
    let act = own.activate(&inputs).unwrap();
    let (cell, degree) = act.argmax().unwrap();
    // sin(pi) is not exactly 0, so a neighbour may get a degree of order 1e-16.
    assert!(degree > 1.0 - 1e-12, "{degree}");
    assert_eq!(
        StateEncoder::describe(cell).unwrap().blocker.position,
        "MIDDLE-FRONT"
    );
}
