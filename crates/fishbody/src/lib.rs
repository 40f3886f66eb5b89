//! `fishbody`: Lighthill travelling-wave kinematics of a carangiform robot fish.
//!
//! - [`RobotSpec`]: the robot of the paper's Table I (0.400 m long, a 0.178 m tail of three servo links).
//! - [`BodyWave`]: the body wave `y(x, t) = (c1 x + c2 x^2) sin(k x - w t)` (eq. 1), its rows (eq. 2),
//!   tail kinematics and Lighthill's elongated-body mean thrust.
//! - [`fit_links`]: the servo angles that put every joint of the rigid-link tail on the curve.
//! - [`GaitTable`]: the fitted joint-angle rows for every speed and turn command, interpolated at any
//!   phase for a simulator's time step.
//!
//! ```
//! use fishbody::{GaitTable, GaitTableConfig, RobotSpec};
//!
//! let table = GaitTable::new(&RobotSpec::default(), &GaitTableConfig::default()).unwrap();
//! let mut angles = [0.0; 3];
//! let mut phase = 0.0;
//! for _ in 0..10 {
//!     phase = table.advance_phase(phase, 15, 0.01); // top speed level, 10 ms step
//!     table.joint_angles_at(table.straight_turn_level(), phase, &mut angles);
//! }
//! assert!(angles.iter().all(|a| a.abs() < 0.5));
//! assert!(table.mean_thrust(15, 0.0, 1000.0) > 0.0);
//! ```
//!
//! Units are SI throughout: m, s, rad, kg, N, Hz; phases are in cycles. See `docs/fishbody.md`.
#![warn(missing_docs)]

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

mod config;
mod error;
mod fit;
mod gait;
mod spec;
mod wave;

pub use config::{GaitTableConfig, MAX_TABLE_ANGLES};
pub use error::FishbodyError;
pub use fit::{LinkFit, fit_links, joint_positions};
pub use gait::{GaitTable, wrap_phase};
pub use spec::RobotSpec;
pub use wave::{BodyWave, TailSample, added_mass_per_length, row_phase};
