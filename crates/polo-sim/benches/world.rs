//! Physics cost: one sub-step with all bodies in contact, one control step of open play, and the
//! heaviest steady case found (three fish pressing the disk into a corner).
//!
//! Batched benches clone the world untimed in batches of [`BATCH`]: a batch that size stays in the
//! caches, as a world stepped in a loop does. Criterion's `SmallInput` would hold thousands of clones
//! (each with its contact buffer) per batch and time cache misses and first-touch page faults of
//! fresh memory instead of the sub-step (about 100 ns of the 600 ns it reported).
//!
//! With `FISHPOLO_COUNT_SUBSTEPS=N` in the environment the binary runs `N` copies of the first bench
//! (restore the crowded scene, one sub-step) outside criterion and exits, so `valgrind --tool=callgrind`
//! can count a fixed workload; `FISHPOLO_COUNT_BASELINE=1` skips the sub-step, leaving the restores,
//! so the difference of the two counts over `N` is the sub-step alone.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group};
use polo_sim::math::Vec2;
use polo_sim::{FishCommand, Pose, StartState, World, WorldConfig};

/// Worlds cloned per timed batch (see the module note).
const BATCH: BatchSize = BatchSize::NumIterations(16);

/// Three fish with their noses on the disk from three sides, tails beating at full speed.
fn crowded_world() -> World {
    let mut world = World::new(WorldConfig::default()).expect("default config is valid");
    let disk = Vec2::new(0.0, 0.0);
    let reach = world.fish_geometry().head_half + world.config().disk.radius + 0.001;
    let fish = [0.0_f64, 2.1, -2.1].map(|angle| {
        let dir = Vec2::new(angle.cos(), angle.sin());
        let p = disk - dir * reach;
        Pose::new(p.x, p.y, angle)
    });
    world
        .reset_to(&StartState { fish, disk }, 3)
        .expect("valid crowded start");
    world.step(&[
        FishCommand::straight(15),
        FishCommand::new(15, 3),
        FishCommand::new(15, 11),
    ]);
    world
}

/// The disk in the lower-left corner with three fish pushing it in at full speed from 0.55 rad
/// apart: all three keep touching it (300 of 300 control steps checked), with disk-wall and fish-wall
/// contacts and active friction, about 6 solved contacts per sub-step. Settled for 2 s.
fn corner_press_world() -> World {
    let mut world = World::new(WorldConfig::default()).expect("default config is valid");
    let r = world.config().disk.radius;
    let half = world.arena().half;
    let disk = Vec2::new(-half.x + r + 0.002, -half.y + r + 0.002);
    let reach = world.fish_geometry().head_half + r + 0.003;
    let into_corner = -0.75 * std::f64::consts::PI;
    let fish = [-0.55, 0.0, 0.55].map(|spread| {
        let angle: f64 = into_corner + spread;
        let p = disk - Vec2::new(angle.cos(), angle.sin()) * reach;
        Pose::new(p.x, p.y, angle)
    });
    world
        .reset_to(&StartState { fish, disk }, 3)
        .expect("valid corner start");
    for _ in 0..20 {
        world.step(&[FishCommand::straight(15); 3]);
    }
    world
}

fn benches(c: &mut Criterion) {
    let crowded = crowded_world();
    c.bench_function("substep_three_fish_and_disk_in_contact", |b| {
        b.iter_batched_ref(|| crowded.clone(), |w| black_box(w.substep()), BATCH)
    });
    let mut open = World::new(WorldConfig::default()).expect("default config is valid");
    open.reset(11);
    let commands = [
        FishCommand::straight(15),
        FishCommand::new(12, 5),
        FishCommand::new(8, 9),
    ];
    c.bench_function("control_step_open_play", |b| {
        b.iter_batched_ref(|| open.clone(), |w| black_box(w.step(&commands)), BATCH)
    });
    let mut running = open.clone();
    let mut seed = 100;
    let mut count = 0_u32;
    c.bench_function("substep_open_play_continuous", |b| {
        b.iter(|| {
            count += 1;
            if count.is_multiple_of(2000) || running.is_done() {
                seed += 1;
                running.reset(seed);
                running.step(&commands);
            }
            black_box(running.substep())
        })
    });
    let pressed = corner_press_world();
    let mut pressing = pressed.clone();
    let mut count = 0_u32;
    c.bench_function("substep_corner_press_continuous", |b| {
        b.iter(|| {
            count += 1;
            // Back to the settled press now and then, so a long run measures the same scene.
            if count.is_multiple_of(10_000) {
                pressing.clone_from(&pressed);
            }
            black_box(pressing.substep())
        })
    });
    c.bench_function("control_step_crowded", |b| {
        b.iter_batched_ref(|| crowded.clone(), |w| black_box(w.step(&commands)), BATCH)
    });
}

criterion_group!(world, benches);

/// The counting mode of the module note.
fn count_substeps(n: u64) {
    let crowded = crowded_world();
    let skip_substep = std::env::var_os("FISHPOLO_COUNT_BASELINE").is_some();
    let mut world = crowded.clone();
    for _ in 0..n {
        world.clone_from(black_box(&crowded));
        if !skip_substep {
            black_box(world.substep());
        }
    }
}

fn main() {
    if let Ok(n) = std::env::var("FISHPOLO_COUNT_SUBSTEPS") {
        count_substeps(
            n.parse()
                .expect("FISHPOLO_COUNT_SUBSTEPS is a sub-step count"),
        );
        return;
    }
    world();
    Criterion::default().configure_from_args().final_summary();
}
