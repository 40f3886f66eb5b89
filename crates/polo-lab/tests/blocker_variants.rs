//! The interceptor's family of hand-written variants (`cargo xtask probe`): the default member is the
//! interceptor exactly, every parameter is checked and takes effect, and the support mode plays the
//! attacker's strategy.

use polo_lab::evaluation::{play, play_brains};
use polo_sim::{Observation, Pose};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use strategies::actions::ActionConfig;
use strategies::blocker::{
    BlockerKind, InterceptorBlocker, InterceptorConfig, InterceptorVariant, VariantBlocker,
};
use strategies::game::{GameConfig, run_trial};
use strategies::player::BlockerBrain;
use strategies::{Attacker, Vec2};

fn observation(defender: Pose, disk: Vec2) -> Observation {
    Observation {
        fish: [
            Pose::new(-0.8, 0.1, 0.0),
            Pose::new(-0.2, -0.6, 0.3),
            defender,
        ],
        disk,
    }
}

#[test]
fn the_default_variant_is_the_interceptor_step_for_step() {
    let game = GameConfig::default();
    for seed in [3_u64, 17, 1_000_123] {
        let mut variant = VariantBlocker::new(InterceptorVariant::default(), &game).unwrap();
        let mut interceptor = InterceptorBlocker::new(InterceptorConfig::default()).unwrap();
        let a = run_trial(&game, &mut variant, seed, false).unwrap();
        let b = run_trial(&game, &mut interceptor, seed, false).unwrap();
        assert_eq!(
            (a.outcome, a.steps, &a.events),
            (b.outcome, b.steps, &b.events),
            "seed {seed}"
        );
    }
    let seeds = 2_000_000..2_000_012;
    let as_variant = play_brains(&game, seeds.clone(), 2, &|| {
        Ok(Box::new(VariantBlocker::new(
            InterceptorVariant::default(),
            &game,
        )?))
    })
    .unwrap();
    assert_eq!(
        as_variant,
        play(&game, BlockerKind::HandCoded, None, seeds, 1).unwrap()
    );
}

#[test]
fn out_of_range_parameters_are_typed_errors() {
    let base = InterceptorVariant::default();
    let bad = [
        InterceptorVariant {
            standoff: f64::NAN,
            ..base
        },
        InterceptorVariant {
            standoff: -0.1,
            ..base
        },
        InterceptorVariant {
            lateral: 1.5,
            ..base
        },
        InterceptorVariant { lead: -1.0, ..base },
        InterceptorVariant {
            toward_disk: 1.2,
            ..base
        },
        InterceptorVariant {
            smoothing: 1.0,
            ..base
        },
        InterceptorVariant {
            support_beyond: Some(0.0),
            ..base
        },
        InterceptorVariant {
            swim: ActionConfig {
                slow_radius: -1.0,
                ..base.swim
            },
            ..base
        },
    ];
    for v in bad {
        assert!(v.validate().is_err(), "{v:?}");
        assert!(VariantBlocker::new(v, &GameConfig::default()).is_err());
    }
    for (name, v) in InterceptorVariant::family() {
        assert!(v.validate().is_ok(), "{name}");
    }
}

#[test]
fn the_family_starts_at_the_interceptor_and_every_member_differs() {
    let family = InterceptorVariant::family();
    assert_eq!(family[0].1, InterceptorVariant::default());
    let game = GameConfig::default();
    // Every change moves the blocker somewhere along a trial: the trial differs from the interceptor's.
    let reference = run_trial(
        &game,
        &mut VariantBlocker::new(family[0].1, &game).unwrap(),
        5,
        false,
    )
    .unwrap();
    let mut names: Vec<&str> = family.iter().map(|(n, _)| n.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), family.len(), "names are unique");
    for (name, v) in &family[1..] {
        let report = run_trial(
            &game,
            &mut VariantBlocker::new(*v, &game).unwrap(),
            5,
            false,
        )
        .unwrap();
        assert!(
            (report.steps, &report.events) != (reference.steps, &reference.events),
            "{name} plays like the interceptor"
        );
    }
}

#[test]
fn lateral_shifts_toward_the_side_of_the_disk() {
    let game = GameConfig::default();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
    let defender = Pose::new(0.5, 0.0, 0.0);
    let mut command = |lateral: f64, disk: Vec2| {
        let v = InterceptorVariant {
            lateral,
            ..InterceptorVariant::default()
        };
        let mut brain = VariantBlocker::new(v, &game).unwrap();
        brain.act(&observation(defender, disk), &mut rng).unwrap()
    };
    // The blocker (heading 0.3 rad) sees the plain target (0.95, 0) about 0.18 rad to its left: turn
    // level 3 (lower levels turn left). Shifted 0.3 m toward a disk on the defender's left, the target
    // is 0.37 rad left (the sharpest left, level 0); toward a disk on the right, 0.05 rad right (8).
    let plain = command(0.0, Vec2::new(1.0, 0.4));
    assert_eq!(plain.turn_level, 3);
    assert_eq!(command(0.3, Vec2::new(1.0, 0.4)).turn_level, 0);
    assert_eq!(command(0.3, Vec2::new(1.0, -0.4)).turn_level, 8);
}

#[test]
fn support_mode_plays_the_attacker_when_the_defender_is_far() {
    let game = GameConfig::default();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
    let v = InterceptorVariant {
        support_beyond: Some(0.5),
        ..InterceptorVariant::default()
    };
    let obs = observation(
        Pose::new(1.2, 0.0, std::f64::consts::PI),
        Vec2::new(-0.3, 0.2),
    );
    let mut brain = VariantBlocker::new(v, &game).unwrap();
    let world = polo_sim::World::new(game.world.clone()).unwrap();
    let tank = world.config().tank;
    let mut attacker = Attacker::in_tank(
        &game.attacker,
        world.gate_mouth_center(),
        tank.length,
        tank.width,
    )
    .unwrap();
    let expected = attacker.act(&obs.fish[1], obs.disk).unwrap().command;
    assert_eq!(brain.act(&obs, &mut rng).unwrap(), expected);
    // Defender close to the disk: back to intercepting.
    let near = observation(
        Pose::new(-0.1, 0.2, std::f64::consts::PI),
        Vec2::new(-0.3, 0.2),
    );
    let mut plain = VariantBlocker::new(InterceptorVariant::default(), &game).unwrap();
    let mut brain = VariantBlocker::new(v, &game).unwrap();
    assert_eq!(
        brain.act(&near, &mut rng).unwrap(),
        plain.act(&near, &mut rng).unwrap()
    );
}

#[test]
fn probe_pairs_every_member_with_the_first_on_the_same_seeds() {
    use polo_lab::study::probe;
    let game = GameConfig::default();
    let base = InterceptorVariant::default();
    let family = vec![
        ("interceptor".to_string(), base),
        (
            "standoff 0.25 m".to_string(),
            InterceptorVariant {
                standoff: 0.25,
                ..base
            },
        ),
    ];
    let seeds = 1_000_000..1_000_006;
    let named = std::cell::RefCell::new(Vec::new());
    let rows = probe(&game, &family, seeds.clone(), 2, &|name| {
        named.borrow_mut().push(name.to_string())
    })
    .unwrap();
    assert_eq!(*named.borrow(), ["interceptor", "standoff 0.25 m"]);
    assert_eq!(rows.len(), 2);
    // The reference against itself: no discordant seed.
    assert_eq!(
        rows[0].vs_interceptor.first_only + rows[0].vs_interceptor.second_only,
        0
    );
    assert_eq!(rows[0].row.wins, rows[0].vs_interceptor.both);
    // The second member's row and pairing agree with playing it directly.
    let direct = play_brains(&game, seeds, 1, &|| {
        Ok(Box::new(VariantBlocker::new(family[1].1, &game)?))
    })
    .unwrap();
    let wins = direct.iter().filter(|r| r.won()).count() as u64;
    assert_eq!(rows[1].row.wins, wins);
    assert_eq!(
        rows[1].vs_interceptor.both + rows[1].vs_interceptor.first_only,
        wins
    );
    assert!(probe(&game, &[], 0..3, 1, &|_| {}).is_err());
}

#[test]
fn the_combinations_start_at_the_interceptor_and_each_pushes() {
    let combos = InterceptorVariant::combinations();
    assert_eq!(combos[0].1, InterceptorVariant::default());
    assert_eq!(combos.len(), 1 + 3 * 2 * 2);
    let mut names: Vec<&str> = combos.iter().map(|(n, _)| n.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), combos.len(), "names are unique");
    for (name, v) in &combos[1..] {
        assert!(v.validate().is_ok(), "{name}");
        assert!(v.support_beyond.is_some(), "{name}");
    }
    assert!(
        combos
            .iter()
            .any(|(_, v)| v.lateral == 0.1 && v.standoff == 0.45)
    );
}
