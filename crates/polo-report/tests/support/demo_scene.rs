//! Test fixture: a small synthetic replay scene, shared by the unit tests (included from `src/lib.rs`
//! under `cfg(test)`) and the browser test (`tests/report_chromium.rs`). Not part of the public API.
//!
//! The including module's parent must have `ReplayFish`, `FishStyle`, `ReplayEvent`, `ReplayStep` and
//! `ReplayScene` in scope.

use super::{FishStyle, ReplayEvent, ReplayFish, ReplayScene, ReplayStep};

/// A small synthetic scene (three fish swimming with waving tails, a drifting disk), for tests and demos.
pub fn demo_scene(steps: u32) -> ReplayScene {
    let steps: Vec<ReplayStep> = (0..steps)
        .map(|step| {
            let t = f64::from(step) * 0.1;
            let fish = (0..3)
                .map(|i| {
                    let fi = f64::from(i);
                    let heading = 0.3 * (0.2 * t + fi).sin();
                    let position = [-1.0 + 0.05 * t + 0.6 * fi, -0.5 + 0.5 * fi];
                    let tail = (1..=4)
                        .map(|k| {
                            let along = 0.05 * f64::from(k);
                            let wave = 0.012
                                * f64::from(k)
                                * (2.0 * std::f64::consts::PI * (t - 0.1 * f64::from(k))).sin();
                            [
                                position[0] - along * heading.cos() - wave * heading.sin(),
                                position[1] - along * heading.sin() + wave * heading.cos(),
                            ]
                        })
                        .collect();
                    ReplayFish {
                        position,
                        heading,
                        tail,
                    }
                })
                .collect();
            ReplayStep {
                step,
                disk: [0.02 * t, 0.1 * (0.1 * t).sin()],
                fish,
            }
        })
        .collect();
    let last = steps.last().map_or(0, |f| f.step);
    ReplayScene {
        title: "fishpolo demo replay".into(),
        tank_half_extents: [1.5, 1.0],
        gate: [1.5, -0.2, 1.65, 0.2],
        disk_radius: 0.058,
        dt: 0.1,
        fish: vec![
            FishStyle {
                label: "A".into(),
                colour: "#d62728".into(),
                nose: 0.1,
                width: 0.045,
            },
            FishStyle {
                label: "B".into(),
                colour: "#1f77b4".into(),
                nose: 0.1,
                width: 0.045,
            },
            FishStyle {
                label: "D".into(),
                colour: "#2ca02c".into(),
                nose: 0.1,
                width: 0.045,
            },
        ],
        steps,
        events: vec![
            ReplayEvent {
                step: 1,
                text: "attacker touches the disk".into(),
            },
            ReplayEvent {
                step: last,
                text: "end <of> demo".into(),
            },
        ],
        result: "demo".into(),
        autoplay: true,
    }
}
