//! From a simulator recording to a drawable replay scene, and the play-by-play of a match.

use polo_sim::{Event, Recording, Segment};

use super::{FishStyle, ReplayEvent, ReplayFish, ReplayScene, ReplayStep, ReportError};

/// Player names by fish index (0 attacker, 1 blocker, 2 defender).
pub const PLAYER_NAMES: [&str; 3] = ["attacker", "blocker", "defender"];
/// Labels drawn beside the fish, as in the paper's Fig. 13 (A, B, D).
const PLAYER_LABELS: [&str; 3] = ["A", "B", "D"];
/// Offence red and blue, defence green.
const PLAYER_COLOURS: [&str; 3] = ["#d62728", "#1f77b4", "#2ca02c"];

/// A one-line description of an event, or `None` for events not worth telling.
pub fn describe_event(event: &Event) -> Option<String> {
    let name = |i: usize| PLAYER_NAMES.get(i).copied().unwrap_or("a fish");
    Some(match *event {
        Event::DiskTouch { fish, segment } => {
            let part = match segment {
                Segment::Head => "head".to_string(),
                Segment::Link(i) => format!("tail link {}", i + 1),
            };
            format!("{} touches the disk ({part})", name(fish))
        }
        Event::FishContact { a: 1, b: 2 } | Event::FishContact { a: 2, b: 1 } => {
            "blocker blocks the defender".to_string()
        }
        Event::FishContact { a, b } => format!("{} and {} collide", name(a), name(b)),
        Event::DiskHitPost => "disk hits a gate post".to_string(),
        Event::DiskHitWall => "disk hits a wall".to_string(),
        Event::Goal => "GOAL: the disk is in the gate".to_string(),
    })
}

/// Steps within which a contact that comes back is still the same contact (2 s at 10 Hz): bodies in
/// contact jitter in and out of touch while they push.
pub const CONTACT_MERGE_STEPS: u32 = 20;

/// The play-by-play of a match from its per-step events `(step, event)` in step order: each contact is
/// told once when it starts, and a contact that comes back within [`CONTACT_MERGE_STEPS`] steps of its
/// last occurrence counts as continuing; a goal is always told.
pub fn play_by_play(events: &[(u32, Event)]) -> Vec<ReplayEvent> {
    let mut told = Vec::new();
    // Last step each contact was seen; a handful of kinds, so a small vector beats a map.
    let mut last_seen: Vec<(Event, u32)> = Vec::new();
    for &(step, event) in events {
        let key = contact_key(&event);
        let slot = last_seen.iter_mut().find(|(k, _)| *k == key);
        let continuing = match slot {
            Some((_, last)) => {
                // Same step (another segment of the same fish) or soon after: the same contact.
                let continuing = step.saturating_sub(*last) <= CONTACT_MERGE_STEPS;
                *last = step;
                continuing
            }
            None => {
                last_seen.push((key, step));
                false
            }
        };
        if (!continuing || matches!(event, Event::Goal))
            && let Some(text) = describe_event(&event)
        {
            told.push(ReplayEvent { step, text });
        }
    }
    told
}

/// Touches by different segments of the same fish are the same contact for the play-by-play.
fn contact_key(event: &Event) -> Event {
    match *event {
        Event::DiskTouch { fish, .. } => Event::DiskTouch {
            fish,
            segment: Segment::Head,
        },
        other => other,
    }
}

/// The per-step events of a recording, `(step, event)` in order.
pub fn recording_events(recording: &Recording) -> Vec<(u32, Event)> {
    recording
        .steps
        .iter()
        .flat_map(|f| f.events.iter().map(move |e| (f.step, *e)))
        .collect()
}

/// A replay scene of a three-fish recording: tank and gate from the recording's scene, the fish as
/// A (attacker, red), B (blocker, blue), D (defender, green), the play-by-play from its events.
pub fn scene_from_recording(
    recording: &Recording,
    title: &str,
    result: &str,
) -> Result<ReplayScene, ReportError> {
    let first = recording
        .steps
        .first()
        .ok_or_else(|| ReportError::InvalidInput("the recording has no steps".into()))?;
    let [length, width] = recording.tank;
    let [gate_width, gate_depth, _post_radius] = recording.gate;
    let fish = (0..3)
        .map(|i| {
            let f = &first.fish[i];
            let nose =
                f64::from(f.nose[0] - f.position[0]).hypot(f64::from(f.nose[1] - f.position[1]));
            FishStyle {
                label: PLAYER_LABELS[i].into(),
                colour: PLAYER_COLOURS[i].into(),
                nose,
                width: 2.0 * recording.fish_radii[0],
            }
        })
        .collect();
    let point = |p: [f32; 2]| [f64::from(p[0]), f64::from(p[1])];
    let steps = recording
        .steps
        .iter()
        .map(|frame| ReplayStep {
            step: frame.step,
            disk: point(frame.disk),
            fish: frame
                .fish
                .iter()
                .map(|f| ReplayFish {
                    position: point(f.position),
                    heading: f64::from(f.heading),
                    tail: f.tail.iter().map(|p| point(*p)).collect(),
                })
                .collect(),
        })
        .collect();
    let scene = ReplayScene {
        title: title.into(),
        tank_half_extents: [0.5 * length, 0.5 * width],
        gate: [
            0.5 * length,
            -0.5 * gate_width,
            0.5 * length + gate_depth,
            0.5 * gate_width,
        ],
        disk_radius: recording.disk_radius,
        dt: recording.step_period,
        fish,
        steps,
        events: play_by_play(&recording_events(recording)),
        result: result.into(),
        autoplay: true,
    };
    scene.validate()?;
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn touch(fish: usize, link: u8) -> Event {
        Event::DiskTouch {
            fish,
            segment: Segment::Link(link),
        }
    }

    #[test]
    fn contacts_are_told_once_when_they_start() {
        let events = vec![
            (3, touch(0, 0)),
            (4, touch(0, 1)), // same contact, other segment
            (5, Event::FishContact { a: 1, b: 2 }),
            (15, touch(0, 0)), // back within the merge window: still the same touch
            (40, touch(0, 0)), // 25 steps later: a new touch
            (40, Event::FishContact { a: 1, b: 2 }),
            (40, touch(0, 2)), // same step, same fish: not told twice
            (41, Event::Goal),
        ];
        let told = play_by_play(&events);
        let lines: Vec<(u32, &str)> = told.iter().map(|e| (e.step, e.text.as_str())).collect();
        assert_eq!(
            lines,
            vec![
                (3, "attacker touches the disk (tail link 1)"),
                (5, "blocker blocks the defender"),
                (40, "attacker touches the disk (tail link 1)"),
                (40, "blocker blocks the defender"),
                (41, "GOAL: the disk is in the gate"),
            ]
        );
    }

    #[test]
    fn descriptions() {
        assert_eq!(
            describe_event(&Event::FishContact { a: 0, b: 2 }).unwrap(),
            "attacker and defender collide"
        );
        assert_eq!(
            describe_event(&Event::DiskTouch {
                fish: 2,
                segment: Segment::Head
            })
            .unwrap(),
            "defender touches the disk (head)"
        );
    }

    #[test]
    fn empty_recording_is_an_error() {
        assert!(scene_from_recording(&Recording::default(), "t", "r").is_err());
    }
}
