//! Invalid configurations and start states give typed errors, never panics.

use polo_sim::math::Vec2;
use polo_sim::{Pose, SimError, StartState, World, WorldConfig};

#[test]
fn non_finite_values_are_rejected() {
    let mut c = WorldConfig::default();
    c.disk.radius = f64::NAN;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::NonFinite {
            what: "disk.radius",
            ..
        }
    ));
    let mut c = WorldConfig::default();
    c.physics.dt = f64::INFINITY;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::NonFinite { .. }
    ));
    let mut c = WorldConfig::default();
    c.robot.mass = f64::NAN;
    assert!(matches!(World::new(c).unwrap_err(), SimError::Fishbody(_)));
}

#[test]
fn negative_and_zero_sizes_are_rejected() {
    let mut c = WorldConfig::default();
    c.tank.width = -2.0;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::NonPositive {
            what: "tank.width",
            ..
        }
    ));
    let mut c = WorldConfig::default();
    c.gate.post_radius = -0.01;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::Negative { .. }
    ));
    let mut c = WorldConfig::default();
    c.disk.mass = 0.0;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::NonPositive {
            what: "disk.mass",
            ..
        }
    ));
    let mut c = WorldConfig::default();
    c.disturbance.current_std = -0.1;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::Negative { .. }
    ));
}

#[test]
fn a_gate_wider_than_its_wall_is_rejected() {
    let mut c = WorldConfig::default();
    c.gate.width = 2.5;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::GateWiderThanWall { .. }
    ));
}

#[test]
fn a_pocket_too_small_for_the_disk_is_rejected() {
    let mut c = WorldConfig::default();
    c.gate.depth = 0.1;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::PocketTooSmall { .. }
    ));
}

#[test]
fn timing_must_be_whole_sub_steps() {
    let mut c = WorldConfig::default();
    c.physics.control_period = 0.105;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::ControlPeriodNotMultiple { .. }
    ));
}

#[test]
fn start_regions_outside_the_tank_are_rejected() {
    let mut c = WorldConfig::default();
    c.start.defender.area.max.x = 1.6;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::StartRegionOutsideTank { what: "defender" }
    ));
}

#[test]
fn overlapping_or_outside_start_states_are_rejected_and_leave_the_world_unchanged() {
    let mut world = World::new(WorldConfig::calm()).unwrap();
    world.reset(3);
    let before = world.snapshot();
    let good = StartState {
        fish: [
            Pose::new(-1.0, 0.0, 0.0),
            Pose::new(-1.0, 0.5, 0.0),
            Pose::new(1.0, 0.0, 3.1),
        ],
        disk: Vec2::new(0.0, 0.0),
    };
    let mut overlap = good;
    overlap.fish[1] = Pose::new(-1.0, 0.02, 0.3);
    assert!(matches!(
        world.reset_to(&overlap, 1).unwrap_err(),
        SimError::Overlap { .. }
    ));
    let mut on_disk = good;
    on_disk.disk = Vec2::new(-0.85, 0.0);
    assert!(matches!(
        world.reset_to(&on_disk, 1).unwrap_err(),
        SimError::Overlap { .. }
    ));
    let mut outside = good;
    outside.fish[2] = Pose::new(1.45, 0.0, 0.0);
    assert!(matches!(
        world.reset_to(&outside, 1).unwrap_err(),
        SimError::OutsideTank { .. }
    ));
    let mut nan = good;
    nan.fish[0].heading = f64::NAN;
    assert!(matches!(
        world.reset_to(&nan, 1).unwrap_err(),
        SimError::NonFinite { .. }
    ));
    assert_eq!(world.snapshot(), before);
    world.reset_to(&good, 1).unwrap();
}

#[test]
fn out_of_range_commands_are_clamped_not_fatal() {
    let mut world = World::new(WorldConfig::calm()).unwrap();
    world.reset(2);
    let mut twin = world.clone();
    let wild = polo_sim::FishCommand::new(200, 99);
    let top = polo_sim::FishCommand::new(15, 14);
    for _ in 0..20 {
        world.step(&[wild; 3]);
        twin.step(&[top; 3]);
    }
    assert_eq!(world.snapshot(), twin.snapshot());
}

#[test]
fn random_starts_respect_their_regions() {
    let mut world = World::new(WorldConfig::default()).unwrap();
    let regions = world.config().start;
    for seed in 0..200 {
        world.reset(seed);
        let s = world.snapshot();
        for (fish, region) in
            s.fish
                .iter()
                .zip([regions.attacker, regions.blocker, regions.defender])
        {
            let p = fish.pose.position;
            assert!(p.x >= region.area.min.x && p.x <= region.area.max.x);
            assert!(p.y >= region.area.min.y && p.y <= region.area.max.y);
            let dh = polo_sim::math::wrap_angle(fish.pose.heading - region.heading);
            assert!(dh.abs() <= region.heading_spread + 1e-12);
            assert_eq!(fish.velocity, Vec2::ZERO);
        }
        let d = s.disk.position;
        assert!(d.x >= regions.disk.min.x && d.x <= regions.disk.max.x);
        assert!(d.y >= regions.disk.min.y && d.y <= regions.disk.max.y);
    }
}

#[test]
fn fish_segments_of_a_missing_fish_are_a_typed_error() {
    let mut world = World::new(WorldConfig::calm()).unwrap();
    world.reset(3);
    for i in 0..3 {
        assert_eq!(
            world.checked_fish_segments(i).unwrap(),
            world.fish_segments(i)
        );
    }
    assert_ne!(world.fish_segments(0), world.fish_segments(2));
    assert!(matches!(
        world.checked_fish_segments(3),
        Err(SimError::OutOfRange {
            what: "fish index",
            ..
        })
    ));
}

#[test]
fn sub_step_bounds_and_rounding_tolerant_comparisons() {
    // dt so small that a control step would be billions of sub-steps.
    let mut c = WorldConfig::default();
    c.physics.dt = 1e-12;
    c.contact.speculative_margin = 0.03;
    assert!(matches!(
        World::new(c).unwrap_err(),
        SimError::OutOfRange {
            what: "physics.dt (at most MAX_SUBSTEPS sub-steps per control period)",
            ..
        }
    ));
    // The finest allowed sub-step is accepted.
    let mut c = WorldConfig::default();
    c.physics.dt = c.physics.control_period / f64::from(polo_sim::MAX_SUBSTEPS);
    assert!(c.validate().is_ok());
    // 1.5 m/s * 0.1 s is 0.15000000000000002: a 0.15 margin is enough, a smaller one is not.
    let mut c = WorldConfig::default();
    c.physics.dt = 0.1;
    c.contact.speculative_margin = 0.15;
    assert!(c.validate().is_ok(), "{:?}", c.validate());
    c.contact.speculative_margin = 0.149;
    assert!(matches!(
        c.validate().unwrap_err(),
        SimError::OutOfRange { what, .. } if what.starts_with("contact.speculative_margin")
    ));
}

#[test]
fn noise_spreads_and_currents_beyond_their_ranges_are_errors_not_panics() {
    let out_of_range = |tweak: fn(&mut WorldConfig)| {
        let mut c = WorldConfig::default();
        tweak(&mut c);
        let result = World::new(c).map(|_| ());
        assert!(
            matches!(result, Err(SimError::OutOfRange { .. })),
            "{result:?}"
        );
    };
    // Uniform draws over a range near f64::MAX used to panic inside `rand`.
    out_of_range(|c| c.disturbance.vision_position_noise = 1e308);
    out_of_range(|c| c.disturbance.vision_heading_noise = 1e308);
    out_of_range(|c| c.start.attacker.heading_spread = f64::MAX);
    // Huge currents used to turn the first step into NaN.
    out_of_range(|c| c.disturbance.current_std = 1e308);
    out_of_range(|c| c.disturbance.yaw_current_std = 1e308);
    // So did a sub-step that carries a body across the tank many times over.
    out_of_range(|c| {
        c.physics.dt = 1e300;
        c.physics.control_period = 1e300;
        c.contact.speculative_margin = 1e301;
    });
}

#[test]
fn coefficients_that_overflow_are_a_calibration_error() {
    for tweak in [
        (|c: &mut WorldConfig| c.robot.mass = 1e308) as fn(&mut WorldConfig),
        |c| c.hydro.yaw_drag_coefficient = 1e308,
        |c| c.hydro.sway_drag_coefficient = 1e308,
    ] {
        let mut c = WorldConfig::calm();
        tweak(&mut c);
        let result = World::new(c).map(|_| ());
        assert!(
            matches!(result, Err(SimError::Calibration { .. })),
            "{result:?}"
        );
    }
}

#[test]
fn tables_of_more_than_256_levels_clamp_commands_to_u8_max() {
    let mut c = WorldConfig::calm();
    c.gait.speed_levels = 257;
    let mut world = World::new(c).unwrap();
    world.reset(2);
    let mut twin = world.clone();
    // Level 256 is beyond u8: the clamp is 255, not the wrapped level 0 (a still tail).
    for _ in 0..10 {
        world.step(&[polo_sim::FishCommand::straight(255); 3]);
        twin.step(&[polo_sim::FishCommand::straight(254); 3]);
    }
    let speed = world.snapshot().fish[0].velocity.length();
    assert!(speed > 0.1, "{speed}");
    assert_ne!(world.snapshot(), twin.snapshot());
}

#[test]
fn restored_states_the_simulation_cannot_reach_are_corrupt() {
    let std = bincode::config::standard();
    let mut world = World::new(WorldConfig::default()).unwrap();
    world.reset(4);
    for _ in 0..20 {
        world.step(&[polo_sim::FishCommand::new(15, 3); 3]);
    }
    let bytes = bincode::serde::encode_to_vec(&world, std).unwrap();
    let snapshot = world.snapshot();
    let replace = |old: f64, new: f64| {
        let pattern = old.to_le_bytes();
        let at = bytes
            .windows(8)
            .position(|w| w == pattern)
            .expect("value in the save");
        let mut damaged = bytes.clone();
        damaged[at..at + 8].copy_from_slice(&new.to_le_bytes());
        bincode::serde::decode_from_slice::<World, _>(&damaged, std).map(|(w, _)| w)
    };
    // A finite but enormous speed made the next step NaN.
    let error = replace(snapshot.fish[0].velocity.x, 3e307).unwrap_err();
    assert!(
        error.to_string().contains("beyond what the simulation"),
        "{error}"
    );
    // A NaN observation was handed out by `snapshot` until the next step.
    let error = replace(snapshot.observed.fish[1].position.y, f64::NAN).unwrap_err();
    assert!(
        error.to_string().contains("non-finite observation"),
        "{error}"
    );
}
