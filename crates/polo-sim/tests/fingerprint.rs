//! A fingerprint of the physics: the exact bits of 20 scripted trials.
//!
//! Every learning result in the workspace stands on these trajectories, so a speed-up of the
//! simulator must leave them bit for bit unchanged, and a deliberate change of the physics must
//! update the fingerprint here (and re-measure the learning figures in docs/reproduction.md).
//!
//! The trajectories use library `sin`/`cos` once per control step, whose last bit may differ between
//! C libraries, so the fingerprint is pinned for the platform CI runs on (x86-64 Linux, glibc).
//! Elsewhere the test still checks that two runs agree.

use polo_sim::{FishCommand, World, WorldConfig};

/// Varied commands: every speed level, sharp and gentle turns, stops.
fn commands(step: u32) -> [FishCommand; 3] {
    [
        FishCommand::new((step % 16) as u8, (step / 7 % 15) as u8),
        FishCommand::new(15, (step % 15) as u8),
        FishCommand::new(((step / 3) % 16) as u8, 7),
    ]
}

/// FNV-1a over the bits of every fish pose and disk position after every control step of seeds
/// 0..20 (default disturbances and vision noise included).
fn fingerprint() -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut mix = |value: f64| {
        hash = (hash ^ value.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
    };
    let mut world = World::new(WorldConfig::default()).expect("default config is valid");
    for seed in 0..20 {
        world.reset(seed);
        for step in 0..3000 {
            world.step(&commands(step));
            for fish in world.snapshot().fish {
                mix(fish.pose.position.x);
                mix(fish.pose.position.y);
                mix(fish.pose.heading);
            }
            let disk = world.disk_state();
            mix(disk.position.x);
            mix(disk.position.y);
            if world.is_done() {
                break;
            }
        }
    }
    hash
}

#[test]
fn scripted_trials_keep_their_exact_trajectories() {
    let first = fingerprint();
    assert_eq!(first, fingerprint(), "two runs of the same trials differ");
    if cfg!(all(
        target_arch = "x86_64",
        target_os = "linux",
        target_env = "gnu"
    )) {
        assert_eq!(
            first, 0x6b7e_7aff_7d9b_b64c,
            "the physics changed: if deliberately, update this fingerprint and re-measure the \
             learning figures; a speed-up must not change it"
        );
    }
}
