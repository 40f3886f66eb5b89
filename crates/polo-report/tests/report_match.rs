//! A recorded match through the report writers: scene, play-by-play, HTML replay and trajectory SVG.

use polo_lab::evaluation::HELD_OUT_SEED_BASE;
use polo_report::{
    play_by_play, recording_events, replay_html, scene_from_recording, trajectory_svg,
};
use strategies::blocker::{BlockerKind, make_brain};
use strategies::game::{GameConfig, run_trial};

const STEPS: u32 = 400;

fn recorded_match() -> strategies::game::TrialReport {
    let game = GameConfig {
        max_steps: STEPS,
        ..GameConfig::default()
    };
    let mut brain = make_brain(BlockerKind::HandCoded, None).unwrap();
    run_trial(&game, brain.as_mut(), HELD_OUT_SEED_BASE, true).unwrap()
}

#[test]
fn scene_has_one_frame_per_recorded_step() {
    let report = recorded_match();
    let recording = report.recording.as_ref().unwrap();
    let scene = scene_from_recording(recording, "test", "result").unwrap();
    assert_eq!(scene.steps.len(), recording.steps.len());
    assert_eq!(
        scene.steps.len(),
        report.steps as usize + 1,
        "start frame plus one per step"
    );
    assert_eq!(scene.fish.len(), 3);
    for (frame, rec) in scene.steps.iter().zip(&recording.steps) {
        assert_eq!(frame.step, rec.step);
        assert_eq!(frame.fish.len(), 3);
        for fish in &frame.fish {
            assert_eq!(fish.tail.len(), 4, "first joint plus three link ends");
        }
    }
    // The tank and the gate come from the recording's world: the gate lies beyond the right wall.
    assert!((scene.tank_half_extents[0] - 0.5 * recording.tank[0]).abs() < 1e-12);
    assert!(scene.gate[0] >= scene.tank_half_extents[0] - 1e-12);
    assert!(scene.gate[2] > scene.gate[0]);
}

#[test]
fn tails_undulate_over_time() {
    let report = recorded_match();
    let recording = report.recording.as_ref().unwrap();
    let scene = scene_from_recording(recording, "test", "result").unwrap();
    // The attacker swims from the start, so its tail tip moves sideways relative to its body over time.
    let lateral: Vec<f64> = scene
        .steps
        .iter()
        .map(|f| {
            let fish = &f.fish[0];
            let tip = fish.tail[3];
            let (s, c) = fish.heading.sin_cos();
            let d = [tip[0] - fish.position[0], tip[1] - fish.position[1]];
            -s * d[0] + c * d[1]
        })
        .collect();
    let min = lateral.iter().copied().fold(f64::INFINITY, f64::min);
    let max = lateral.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(max - min > 0.01, "tail tip swings {min}..{max} m");
}

#[test]
fn play_by_play_agrees_with_the_recording() {
    let report = recorded_match();
    let recording = report.recording.as_ref().unwrap();
    assert_eq!(
        play_by_play(&report.events),
        play_by_play(&recording_events(recording))
    );
}

#[test]
fn replay_files_embed_the_match() {
    let report = recorded_match();
    let recording = report.recording.as_ref().unwrap();
    let scene = scene_from_recording(recording, "match <1>", "done").unwrap();
    let html = replay_html(&scene).unwrap();
    let lower = html.to_lowercase();
    assert!(!lower.contains("http://") && !lower.contains("https://"));
    assert!(!lower.contains("<script src"));
    assert!(html.contains("match &lt;1&gt;"));
    let frames_start = html.find("\"frames\":[\n").unwrap();
    let frames_end = html[frames_start..].find("\n]}").unwrap() + frames_start;
    assert_eq!(
        html[frames_start..frames_end].lines().skip(1).count(),
        scene.steps.len()
    );
    let svg = trajectory_svg(&scene).unwrap();
    assert_eq!(svg.matches("class=\"path\"").count(), 4);
}
