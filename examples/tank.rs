//! `polo-sim` on its own: one robot fish swims straight at the disk and noses it across the tank
//! into the gate.
//!
//! Shows the simulator's Gym-style loop without any strategy: `World::reset_to` a chosen start,
//! `World::step` with one gait command per fish, events and snapshots. Calm water (no currents, no
//! vision noise), so the run is exact and repeatable.
//!
//! ```sh
//! cargo run --release --example tank
//! ```

use polo_sim::math::Vec2;
use polo_sim::{Event, FishCommand, Pose, Segment, StartState, World, WorldConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut world = World::new(WorldConfig::calm())?;
    // Fish 0 one metre behind the disk, facing it (+x); the other two parked out of the way.
    let start = StartState {
        fish: [
            Pose::new(-1.1, 0.0, 0.0),
            Pose::new(-1.1, 0.7, 0.0),
            Pose::new(1.1, -0.7, std::f64::consts::PI),
        ],
        disk: Vec2::new(-0.3, 0.0),
    };
    world.reset_to(&start, 0)?;
    let commands = [
        FishCommand::straight(15),
        FishCommand::STOP,
        FishCommand::STOP,
    ];
    let period = world.config().physics.control_period;
    println!("  time   fish speed   disk speed   disk x");
    let mut first_touch = None;
    for _ in 0..150 {
        let outcome = world.step(&commands);
        let touched_by_nose = outcome.events.iter().any(|e| {
            matches!(
                e,
                Event::DiskTouch {
                    fish: 0,
                    segment: Segment::Head
                }
            )
        });
        let snapshot = world.snapshot();
        if touched_by_nose && first_touch.is_none() {
            first_touch = Some(snapshot.time);
        }
        if outcome.step % 5 == 0 {
            println!(
                "{:5.1} s  {:7.3} m/s  {:7.3} m/s  {:+6.2} m{}",
                snapshot.time,
                snapshot.fish[0].velocity.length(),
                snapshot.disk.velocity.length(),
                snapshot.disk.position.x,
                if touched_by_nose {
                    "  (nose on the disk)"
                } else {
                    ""
                },
            );
        }
        if outcome.events.contains(&Event::Goal) {
            println!("{:5.1} s  goal: the disk is in the pocket", snapshot.time);
        }
        if outcome.terminated || outcome.truncated {
            break;
        }
    }
    match first_touch {
        Some(t) => println!("first nose contact at {t:.1} s (control period {period} s)"),
        None => println!("the fish never reached the disk"),
    }
    Ok(())
}
