//! Compact per-step samples of a trial, enough to draw a replay with undulating tails.

use serde::{Deserialize, Serialize};

use crate::event::Event;
use crate::world::{StepOutcome, World};

/// One fish in a [`RecordedStep`] (m, rad; `f32` is sub-millimetre on a 3 m tank).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RecordedFish {
    /// Centre of the rigid part (m).
    pub position: [f32; 2],
    /// Heading (rad).
    pub heading: f32,
    /// Nose tip (m).
    pub nose: [f32; 2],
    /// Tail joint points, first joint to tail tip (m).
    pub tail: [[f32; 2]; 4],
}

/// The world after one control step.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RecordedStep {
    /// Control step (0 is the start).
    pub step: u32,
    /// Simulated time (s).
    pub time: f32,
    /// Fish 0 (attacker), 1 (blocker), 2 (defender).
    pub fish: [RecordedFish; 3],
    /// Disk centre (m).
    pub disk: [f32; 2],
    /// Events of the step that led to this state.
    pub events: Vec<Event>,
}

/// A replay: the static scene once, then one [`RecordedStep`] per control step.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Recording {
    /// Time between recorded steps (s): the control period.
    pub step_period: f64,
    /// Tank extents along x and y (m); origin at the centre.
    pub tank: [f64; 2],
    /// Gate opening width, pocket depth and post radius (m).
    pub gate: [f64; 3],
    /// Disk radius (m).
    pub disk_radius: f64,
    /// Capsule radii of the head and the three links (m), for drawing the bodies.
    pub fish_radii: [f64; 4],
    /// The recorded steps, in step order.
    pub steps: Vec<RecordedStep>,
}

impl Recording {
    /// An empty recording of `world`'s scene, with its current state as the first recorded step.
    pub fn new(world: &World) -> Self {
        let c = world.config();
        let g = world.fish_geometry();
        let mut recording = Self {
            step_period: c.physics.control_period,
            tank: [c.tank.length, c.tank.width],
            gate: [c.gate.width, c.gate.depth, c.gate.post_radius],
            disk_radius: c.disk.radius,
            fish_radii: [
                g.head_radius,
                g.link_radii[0],
                g.link_radii[1],
                g.link_radii[2],
            ],
            steps: Vec::new(),
        };
        recording.push_step(world, &[]);
        recording
    }

    /// Appends `world`'s state after a step with its `outcome`.
    pub fn record(&mut self, world: &World, outcome: &StepOutcome) {
        self.push_step(world, &outcome.events);
    }

    /// Appends `world`'s state with `events`.
    pub fn push_step(&mut self, world: &World, events: &[Event]) {
        let s = world.snapshot();
        let v = |p: crate::math::Vec2| [p.x as f32, p.y as f32];
        let fish = s.fish.map(|f| RecordedFish {
            position: v(f.pose.position),
            heading: f.pose.heading as f32,
            nose: v(f.nose),
            tail: f.tail.map(v),
        });
        self.steps.push(RecordedStep {
            step: s.step,
            time: s.time as f32,
            fish,
            disk: v(s.disk.position),
            events: events.to_vec(),
        });
    }

    /// Number of recorded steps.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// `true` without recorded steps.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }
}
