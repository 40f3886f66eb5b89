//! The blocker brains: baselines, decision holding and the learned controller brain.

use glam::DVec2;
use polo_sim::{FishCommand, Observation, Pose};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use strategies::blocker::{
    ActionReference, BlockerKind, HeadingAction, HeadingActionConfig, InterceptorBlocker,
    InterceptorConfig, JOINT_STATES, Policy, RandomBlocker, StateConfig, command_toward,
    make_brain,
};

fn observation() -> Observation {
    Observation {
        fish: [
            Pose::new(-0.8, 0.1, 0.0),
            Pose::new(-0.6, -0.4, 0.3),
            Pose::new(1.0, 0.2, 3.0),
        ],
        disk: DVec2::new(0.2, 0.0),
    }
}

#[test]
fn the_idle_blocker_keeps_still() {
    let mut brain = make_brain(BlockerKind::None, None).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
    for _ in 0..10 {
        assert_eq!(
            brain.act(&observation(), &mut rng).unwrap(),
            FishCommand::STOP
        );
    }
}

#[test]
fn the_random_blocker_holds_each_decision() {
    // The literal reading: offsets from the blocker's own heading, one turn level per action.
    let heading = HeadingActionConfig {
        reference: ActionReference::OwnHeading,
        ..HeadingActionConfig::default()
    };
    let hold = heading.hold_steps as usize;
    let mut brain = RandomBlocker::new(heading.clone()).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let obs = observation();
    let commands: Vec<FishCommand> = (0..hold * 40)
        .map(|_| strategies::game::BlockerBrain::act(&mut brain, &obs, &mut rng).unwrap())
        .collect();
    for block in commands.chunks(hold) {
        assert!(block.iter().all(|c| *c == block[0]), "{block:?}");
        assert_eq!(block[0].speed_level, heading.speed_level);
    }
    let levels: std::collections::BTreeSet<u8> = commands.iter().map(|c| c.turn_level).collect();
    assert_eq!(
        levels.into_iter().collect::<Vec<_>>(),
        vec![0, 3, 7, 11, 14],
        "all five actions appear"
    );
}

#[test]
fn the_random_blocker_is_reproducible_from_its_stream() {
    let run = |seed| {
        let mut brain = make_brain(BlockerKind::Random, None).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        (0..100)
            .map(|_| brain.act(&observation(), &mut rng).unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

#[test]
fn the_interceptor_aims_between_defender_and_disk() {
    let brain = InterceptorBlocker::new(InterceptorConfig::default()).unwrap();
    let obs = observation();
    // The defender at (1.0, 0.2) heads 3.0 rad, toward the disk at (0.2, 0): 0.45 m ahead of it.
    let expected = DVec2::new(1.0, 0.2) + DVec2::from_angle(3.0) * 0.45;
    assert!((brain.target(&obs) - expected).length() < 1e-12);
    // Between the defender and the disk: closer to the disk than the defender is, near the segment.
    let target = brain.target(&obs);
    assert!(target.distance(obs.disk) < obs.fish[2].position.distance(obs.disk));
    assert!(
        InterceptorBlocker::new(InterceptorConfig {
            standoff: -0.1,
            ..InterceptorConfig::default()
        })
        .is_err()
    );
}

#[test]
fn the_interceptor_turns_toward_its_target() {
    let mut brain = make_brain(BlockerKind::HandCoded, None).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
    // Blocker at (-0.6, -0.4) heading 0.3 rad; the target (0.6, 0.1) is at about 0.39 rad: a slight left.
    let command = brain.act(&observation(), &mut rng).unwrap();
    assert!(command.turn_level <= 7, "{command:?}");
    assert!(command.speed_level > 0);
}

#[test]
fn the_learned_brain_needs_a_policy_and_follows_it() {
    assert!(make_brain(BlockerKind::Learned, None).is_err());
    for action in HeadingAction::ALL {
        let policy = Policy {
            greedy: vec![Some(action.index() as u8); JOINT_STATES],
            state: StateConfig::default(),
            heading: HeadingActionConfig {
                reference: ActionReference::OwnHeading,
                ..HeadingActionConfig::default()
            },
            gate: DVec2::new(1.5, 0.0),
            support: None,
            block_lateral: 0.0,
        };
        let mut brain = make_brain(BlockerKind::Learned, Some(&policy)).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
        let command = brain.act(&observation(), &mut rng).unwrap();
        let expected = policy.heading.turn_level(action.heading_change());
        assert_eq!(command.turn_level, expected, "{action:?}");
    }
}

fn forward_policy() -> Policy {
    Policy {
        greedy: vec![Some(HeadingAction::Forward.index() as u8); JOINT_STATES],
        state: StateConfig::default(),
        heading: HeadingActionConfig::default(),
        gate: DVec2::new(1.5, 0.0),
        support: None,
        block_lateral: 0.0,
    }
}

#[test]
fn forward_relative_to_the_blocking_point_is_the_hand_coded_interceptor() {
    let policy = forward_policy();
    assert_eq!(policy.heading.reference, ActionReference::BlockingPoint);
    assert_eq!(
        policy.heading.block_ahead,
        InterceptorConfig::default().standoff
    );
    let mut learned = make_brain(BlockerKind::Learned, Some(&policy)).unwrap();
    let mut interceptor = make_brain(BlockerKind::HandCoded, None).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
    let mut obs = observation();
    // The defender moves every step: the command follows it, not a held command.
    for step in 0..12 {
        obs.fish[2].position.y = 0.2 + 0.05 * f64::from(step);
        obs.fish[2].heading = 3.0 - 0.1 * f64::from(step);
        assert_eq!(
            learned.act(&obs, &mut rng).unwrap(),
            interceptor.act(&obs, &mut rng).unwrap(),
            "step {step}"
        );
    }
}

#[test]
fn offsets_turn_the_blocker_off_the_blocking_point_bearing() {
    // From the blocker at (-0.6, -0.4) heading 0.3, the blocking point lies at a bearing near 0.39 rad:
    // FORWARD turns slightly left, SHARP-LEFT (bearing + pi/2) sharply left, SHARP-RIGHT sharply right.
    let obs = observation();
    let cfg = HeadingActionConfig::default();
    let forward = command_toward(&cfg, &obs, HeadingAction::Forward.heading_change());
    let left = command_toward(&cfg, &obs, HeadingAction::SharpLeft.heading_change());
    let right = command_toward(&cfg, &obs, HeadingAction::SharpRight.heading_change());
    assert!(left.turn_level < forward.turn_level, "{left:?} {forward:?}");
    assert!(
        right.turn_level > forward.turn_level,
        "{right:?} {forward:?}"
    );
    assert_eq!(left.turn_level, 0);
    assert_eq!(right.turn_level, 14);
}
