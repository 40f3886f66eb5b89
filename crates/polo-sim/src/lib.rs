//! `polo-sim`: the underwater water-polo world of the paper (section II, Fig. 2): a tank with a gate,
//! a disk (the polo) and three robot fish with calibrated hydrodynamics and contacts.
//!
//! - [`World`]: `new`, `reset`, `reset_to`, `step`, `snapshot`; Clone and serde for save / replay.
//! - [`WorldConfig`]: every parameter with units and documented defaults.
//! - Fish: rigid head and fore-body plus a 3-link tail driven by `fishbody`'s gait table; thrust from
//!   Lighthill's estimate; surge / sway / yaw with added mass and drag, calibrated to Table I
//!   (see `docs/model.md`).
//! - Contacts: capsules and circles, sequential impulses with restitution and friction, speculative
//!   contacts against tunnelling.
//! - [`Recording`]: compact per-step samples for replays.
//!
//! World frame: origin at the tank centre, +x toward the defender's (right) wall and its gate, +y
//! up; angles counter-clockwise from +x in `(-pi, pi]`. Fish 0 attacker, 1 blocker, 2 defender.
#![warn(missing_docs)]

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

pub mod math;

mod arena;
mod command;
mod config;
mod contact;
mod deflection;
mod disk;
mod disturbance;
mod error;
mod event;
mod fish;
mod hydro;
mod model;
mod narrowphase;
mod recording;
mod state;
mod substep;
mod tail;
mod world;

pub use arena::{Arena, Wall};
pub use command::FishCommand;
pub use config::{
    ContactConfig, DiskConfig, DisturbanceConfig, FishShapeConfig, GateConfig, HydroConfig,
    MAX_SUBSTEPS, PhysicsConfig, Rect, StartRegion, StartRegions, TankConfig, WorldConfig,
};
pub use error::SimError;
pub use event::{Event, Segment};
pub use fish::FishGeometry;
pub use hydro::{FishCoefficients, SteadyState};
pub use recording::{RecordedFish, RecordedStep, Recording};
pub use state::{DiskState, FishState, Observation, Pose, Snapshot, StartState};
pub use world::{StepOutcome, World};
