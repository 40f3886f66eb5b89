//! Replay recordings carry undulating tails, the disk and the events, and survive serde.

use polo_sim::{Event, FishCommand, Recording, World, WorldConfig};

#[test]
fn recording_holds_one_frame_per_step_with_moving_tails() {
    let mut world = World::new(WorldConfig::default()).unwrap();
    world.reset(21);
    let mut recording = Recording::new(&world);
    let commands = [
        FishCommand::straight(15),
        FishCommand::new(10, 3),
        FishCommand::new(6, 12),
    ];
    let mut events = Vec::<Event>::new();
    for _ in 0..50 {
        let outcome = world.step(&commands);
        events.extend(outcome.events.iter().copied());
        recording.record(&world, &outcome);
    }
    assert_eq!(recording.len(), 51);
    assert_eq!(recording.steps[0].step, 0);
    assert_eq!(recording.steps[50].step, 50);
    assert_eq!(recording.step_period, 0.1);
    let recorded: Vec<Event> = recording
        .steps
        .iter()
        .flat_map(|f| f.events.iter().copied())
        .collect();
    assert_eq!(recorded, events);
    // The tail tip swings relative to the head from frame to frame: the undulation is drawable.
    let lateral = |f: &polo_sim::RecordedStep| {
        let fish = &f.fish[0];
        let (s, c) = (fish.heading as f64).sin_cos();
        let tip = fish.tail[3];
        let d = [
            tip[0] as f64 - fish.position[0] as f64,
            tip[1] as f64 - fish.position[1] as f64,
        ];
        -s * d[0] + c * d[1]
    };
    let swings: Vec<f64> = recording.steps[10..].iter().map(lateral).collect();
    let max = swings.iter().copied().fold(f64::MIN, f64::max);
    let min = swings.iter().copied().fold(f64::MAX, f64::min);
    assert!(
        max > 0.01 && min < -0.01,
        "tail tip lateral range {min}..{max} m"
    );
    // Frames match the world's state to f32 precision.
    let last = recording.steps.last().unwrap();
    let s = world.snapshot();
    assert!((last.disk[0] as f64 - s.disk.position.x).abs() < 1e-6);
    assert!((last.fish[2].nose[1] as f64 - s.fish[2].nose.y).abs() < 1e-6);
    let bytes = bincode::serde::encode_to_vec(&recording, bincode::config::standard()).unwrap();
    let (back, _): (Recording, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    assert_eq!(back, recording);
}
