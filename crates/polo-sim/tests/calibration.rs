//! Calibration of the fish and disk against Table I of the paper (section II-A) and the figures of
//! URWPGSim2D, the robot-fish water polo competition simulator. Each test runs the full simulation, not the model's
//! closed-form predictions.

use polo_sim::math::Vec2;
use polo_sim::{FishCommand, Pose, StartState, TankConfig, World, WorldConfig};

/// A calm world in a tank large enough that straight runs never reach a wall.
fn open_water() -> World {
    let config = WorldConfig {
        tank: TankConfig {
            length: 40.0,
            width: 20.0,
        },
        ..WorldConfig::calm()
    };
    World::new(config).expect("valid config")
}

/// Fish 0 at `pose`, the others and the disk parked far away.
fn start_alone(world: &mut World, pose: Pose) {
    let start = StartState {
        fish: [
            pose,
            Pose::new(-19.0, 9.0, 0.0),
            Pose::new(-19.0, -9.0, 0.0),
        ],
        disk: Vec2::new(19.0, 9.0),
    };
    world.reset_to(&start, 1).expect("valid start");
}

fn run(world: &mut World, command: FishCommand, steps: usize) -> Vec<f64> {
    let commands = [command, FishCommand::STOP, FishCommand::STOP];
    (0..steps)
        .map(|_| {
            world.step(&commands);
            world.snapshot().fish[0].velocity.length()
        })
        .collect()
}

/// Steady straight speed (m/s) at `level` from rest: 60 s of swimming, mean of the last 5 s.
fn steady_speed(world: &mut World, level: u8) -> f64 {
    start_alone(world, Pose::new(-19.5, 0.0, 0.0));
    let speeds = run(world, FishCommand::straight(level), 600);
    speeds[550..].iter().sum::<f64>() / 50.0
}

#[test]
fn straight_at_top_frequency_settles_at_table_one_speed() {
    let mut world = open_water();
    assert_eq!(world.gait_table().frequency(15), 2.0);
    let v = steady_speed(&mut world, 15);
    assert!((v - 0.42).abs() <= 0.02, "steady speed at f_max = {v} m/s");
}

#[test]
fn steady_speed_rises_with_every_speed_level() {
    let mut world = open_water();
    let speeds: Vec<f64> = (0..=15)
        .map(|level| steady_speed(&mut world, level))
        .collect();
    assert!(
        speeds[0] < 1e-9,
        "a still tail does not swim: {}",
        speeds[0]
    );
    for (level, pair) in speeds.windows(2).enumerate() {
        assert!(
            pair[1] > pair[0],
            "level {} -> {}: {:?}",
            level,
            level + 1,
            pair
        );
    }
}

/// Radius (m) of the circle the fish's centre swims: centroid of one revolution and the mean
/// distance to it, after 20 s of settling.
fn turning_circle(world: &mut World, command: FishCommand) -> (f64, f64) {
    start_alone(world, Pose::new(0.0, 0.0, 0.0));
    run(world, command, 200);
    let yaw_rate = world.snapshot().fish[0].yaw_rate;
    let period = std::f64::consts::TAU / yaw_rate.abs();
    let steps = (period / 0.1).round() as usize;
    let commands = [command, FishCommand::STOP, FishCommand::STOP];
    let points: Vec<Vec2> = (0..steps)
        .map(|_| {
            world.step(&commands);
            world.snapshot().fish[0].pose.position
        })
        .collect();
    let center = points.iter().copied().sum::<Vec2>() / points.len() as f64;
    let radius = points.iter().map(|p| p.distance(center)).sum::<f64>() / points.len() as f64;
    let spread = points
        .iter()
        .map(|p| (p.distance(center) - radius).abs())
        .fold(0.0, f64::max);
    (radius, spread + yaw_rate.signum() * 0.0)
}

#[test]
fn sharpest_turn_at_top_speed_level_swims_a_table_one_circle() {
    let mut world = open_water();
    for turn in [FishCommand::SHARPEST_LEFT, FishCommand::SHARPEST_RIGHT] {
        let (radius, spread) = turning_circle(&mut world, FishCommand::new(15, turn));
        assert!(
            (radius - 0.20).abs() <= 0.03,
            "turn level {turn}: radius {radius} m"
        );
        assert!(
            spread < 0.01,
            "turn level {turn}: not a steady circle (spread {spread} m)"
        );
    }
}

#[test]
fn turn_levels_turn_the_documented_way_and_milder_levels_turn_wider() {
    let mut world = open_water();
    let mut previous = 0.0;
    for turn in 0..7 {
        start_alone(&mut world, Pose::new(0.0, 0.0, 0.0));
        run(&mut world, FishCommand::new(15, turn), 100);
        let left = world.snapshot().fish[0].yaw_rate;
        start_alone(&mut world, Pose::new(0.0, 0.0, 0.0));
        run(&mut world, FishCommand::new(15, 14 - turn), 100);
        let right = world.snapshot().fish[0].yaw_rate;
        assert!(left > 0.0 && right < 0.0, "level {turn}: {left} / {right}");
        assert!(
            (left + right).abs() < 1e-9,
            "left and right mirror each other"
        );
        if turn > 0 {
            assert!(
                left < previous,
                "level {turn} should turn slower than level {}",
                turn - 1
            );
        }
        previous = left;
    }
    start_alone(&mut world, Pose::new(0.0, 0.0, 0.0));
    run(&mut world, FishCommand::straight(15), 100);
    assert_eq!(world.snapshot().fish[0].yaw_rate, 0.0);
}

/// Time (s) for the speed to cover 63% of the change from the steady speed at `from` to the
/// steady speed at `to`, interpolated between control steps.
fn rise_time(world: &mut World, from: u8, to: u8) -> f64 {
    start_alone(world, Pose::new(-19.5, 0.0, 0.0));
    let before = *run(world, FishCommand::straight(from), 400).last().unwrap();
    let speeds = run(world, FishCommand::straight(to), 400);
    let after = *speeds.last().unwrap();
    let goal = before + 0.632 * (after - before);
    let reached = |v: f64| (v - goal) * (after - before) >= 0.0;
    let k = speeds
        .iter()
        .position(|&v| reached(v))
        .expect("the change completes");
    let previous = if k == 0 { before } else { speeds[k - 1] };
    let fraction = (goal - previous) / (speeds[k] - previous);
    0.1 * (k as f64 + fraction)
}

#[test]
fn speed_changes_take_half_a_second_to_a_second_to_cover_63_percent() {
    let mut world = open_water();
    for (from, to) in [(0, 15), (15, 8), (8, 15), (15, 12)] {
        let t = rise_time(&mut world, from, to);
        assert!(
            (0.5..=1.0).contains(&t),
            "speed level {from} -> {to}: 63% after {t} s"
        );
    }
}

#[test]
fn disk_coasts_with_the_competition_deceleration_and_stops() {
    // A nose push launches the disk; then it coasts freely.
    let mut world = World::new(WorldConfig::calm()).unwrap();
    let start = StartState {
        fish: [
            Pose::new(-1.2, 0.0, 0.0),
            Pose::new(-1.2, 0.7, 0.0),
            Pose::new(-1.2, -0.7, 0.0),
        ],
        disk: Vec2::new(-0.7, 0.0),
    };
    world.reset_to(&start, 1).unwrap();
    let push = [
        FishCommand::straight(15),
        FishCommand::STOP,
        FishCommand::STOP,
    ];
    while world.snapshot().disk.velocity.x < 0.3 {
        world.step(&push);
        assert!(world.step_count() < 100, "the push never happened");
    }
    let stop = [FishCommand::STOP; 3];
    // Measure the deceleration around 0.3 m/s and near rest from the free coast.
    let mut previous = world.snapshot().disk.velocity.length();
    let mut decel_fast = None;
    let mut decel_slow = None;
    let x0 = world.snapshot().disk.position.x;
    for _ in 0..600 {
        world.step(&stop);
        let v = world.snapshot().disk.velocity.length();
        let a = (previous - v) / 0.1;
        if decel_fast.is_none() && v < 0.3 {
            decel_fast = Some(a);
        }
        if decel_slow.is_none() && v < 0.01 {
            decel_slow = Some(a);
        }
        previous = v;
    }
    let fast = decel_fast.unwrap();
    let slow = decel_slow.unwrap();
    assert!(
        (0.18..=0.32).contains(&fast),
        "deceleration at 0.3 m/s: {fast} m/s^2"
    );
    assert!(
        (0.003..=0.012).contains(&slow),
        "deceleration near rest: {slow} m/s^2"
    );
    assert!(previous < 1e-3, "the disk comes to rest: {previous} m/s");
    let travelled = world.snapshot().disk.position.x - x0;
    println!("deceleration {fast:.3} at 0.3 m/s, {slow:.4} near rest, coasted {travelled:.3} m");
    assert!((0.3..=1.0).contains(&travelled), "coasted {travelled} m");
}

#[test]
fn nose_push_sends_a_resting_disk_off_faster_than_the_fish() {
    for level in [6_u8, 10, 15] {
        let mut world = World::new(WorldConfig::calm()).unwrap();
        let start = StartState {
            fish: [
                Pose::new(-1.2, 0.0, 0.0),
                Pose::new(-1.2, 0.7, 0.0),
                Pose::new(-1.2, -0.7, 0.0),
            ],
            disk: Vec2::new(0.2, 0.0),
        };
        world.reset_to(&start, 1).unwrap();
        let commands = [
            FishCommand::straight(level),
            FishCommand::STOP,
            FishCommand::STOP,
        ];
        // Sub-step resolution: the fish's speed just before the first touch, the disk's just after.
        for _ in 0..1 {
            world.step(&commands);
        }
        let mut fish_speed = 0.0;
        let mut disk_speed = 0.0;
        for _ in 0..5000 {
            fish_speed = world.snapshot().fish[0].velocity.x;
            world.substep();
            disk_speed = world.snapshot().disk.velocity.x;
            if disk_speed > 0.0 {
                break;
            }
        }
        let ratio = disk_speed / fish_speed;
        assert!(fish_speed > 0.05, "level {level}: fish at {fish_speed} m/s");
        assert!(
            (1.0..=1.3).contains(&ratio),
            "level {level}: disk/fish speed ratio {ratio}"
        );
    }
}

#[test]
fn rise_times_for_docs() {
    // Prints the rise times documented in docs/model.md (run with --nocapture); asserts only that
    // lower targets respond more slowly, the signature of quadratic drag.
    let mut world = open_water();
    let mut table = Vec::new();
    for (from, to) in [
        (0, 15),
        (0, 8),
        (0, 4),
        (15, 0),
        (15, 8),
        (8, 15),
        (12, 15),
        (15, 12),
    ] {
        let t = rise_time(&mut world, from, to);
        println!("rise {from:>2} -> {to:>2}: {t:.2} s");
        table.push(t);
    }
    assert!(table[0] < table[1] && table[1] < table[2]);
}
