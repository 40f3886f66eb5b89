//! The few continuous features the blocker's options are chosen from, computed from what players see
//! (the noisy [`Observation`]), never from the true state.
//!
//! Each feature has a fixed range `[lo, hi]` chosen from the tank's geometry before anything was
//! played: a distance between two points of the 3 m x 2 m tank is at most its diagonal, 3.61 m; the
//! blocking point lies up to 0.45 m outside the tank; an angle is in (-pi, pi]; the disk's side is
//! within the tank's half-width. The fuzzy partition of [`partition`](super::partition) spreads its
//! terms uniformly over these ranges, so no result chose where a term sits.

use std::f64::consts::PI;

use polo_sim::Observation;

use crate::blocker::blocking_point::{STEERING_BLOCK_AHEAD, blocking_point};
use crate::error::StrategyError;
use crate::frame::{Vec2, wrap_angle};
use crate::player::{ATTACKER, BLOCKER, DEFENDER};

/// Number of option features.
pub const FEATURE_COUNT: usize = 7;

/// The longest distance (m) between two points of the default 3 m x 2 m tank, rounded up: its diagonal.
pub const TANK_DIAGONAL: f64 = 3.61;

/// The features' names, in [`OptionFeatures::to_array`] order.
pub const FEATURE_NAMES: [&str; FEATURE_COUNT] = [
    "defender_disk",
    "disk_gate",
    "attacker_disk",
    "blocker_defender",
    "defender_heading_to_disk",
    "blocker_blocking_point",
    "disk_side",
];

/// The fixed range `[lo, hi]` of each feature, in its SI unit (m, or rad for the heading), in
/// [`OptionFeatures::to_array`] order. Values outside are legal; a partition treats them as the nearest
/// end.
pub const FEATURE_RANGES: [(f64, f64); FEATURE_COUNT] = [
    (0.0, TANK_DIAGONAL),
    (0.0, TANK_DIAGONAL),
    (0.0, TANK_DIAGONAL),
    (0.0, TANK_DIAGONAL),
    (-PI, PI),
    (0.0, TANK_DIAGONAL + STEERING_BLOCK_AHEAD),
    (-1.0, 1.0),
];

/// Index of the defender's heading relative to the disk in [`OptionFeatures::to_array`]: the one angle,
/// partitioned on the circle.
pub const HEADING_FEATURE: usize = 4;

/// What the blocker's option choice looks at, from one observation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OptionFeatures {
    /// Distance from the defender's centre to the disk's (m): how close the defender is to stealing it.
    pub defender_disk: f64,
    /// Distance from the disk's centre to the gate mouth's centre (m): how close the offence is to a goal.
    pub disk_gate: f64,
    /// Distance from the attacker's centre to the disk's (m): whether the attacker is pushing.
    pub attacker_disk: f64,
    /// Distance from the blocker's centre to the defender's (m).
    pub blocker_defender: f64,
    /// The defender's heading relative to its bearing to the disk (rad, wrapped to (-pi, pi]): 0 when it
    /// faces the disk, positive when the disk is on its left.
    pub defender_heading_to_disk: f64,
    /// Distance from the blocker's centre to the defender's blocking point, 0.45 m ahead of its nose (m):
    /// how far the blocker is from the interceptor's spot.
    pub blocker_blocking_point: f64,
    /// The disk's lateral offset from the gate's axis (m, +y positive): which side of the tank it is on.
    pub disk_side: f64,
}

impl OptionFeatures {
    /// The features of `obs` for an offence attacking the gate mouth centred at `gate` (m, world frame).
    ///
    /// # Errors
    /// [`StrategyError::NonFinite`] when a pose, the disk or the gate is not finite.
    pub fn from_observation(obs: &Observation, gate: Vec2) -> Result<Self, StrategyError> {
        let attacker = obs.fish[ATTACKER];
        let blocker = obs.fish[BLOCKER];
        let defender = obs.fish[DEFENDER];
        let to_disk = obs.disk - defender.position;
        let point = blocking_point(defender.position, defender.heading, STEERING_BLOCK_AHEAD);
        let features = Self {
            defender_disk: to_disk.length(),
            disk_gate: (gate - obs.disk).length(),
            attacker_disk: (obs.disk - attacker.position).length(),
            blocker_defender: (defender.position - blocker.position).length(),
            defender_heading_to_disk: wrap_angle(to_disk.y.atan2(to_disk.x) - defender.heading),
            blocker_blocking_point: (point - blocker.position).length(),
            disk_side: obs.disk.y - gate.y,
        };
        let values = features.to_array();
        if values.iter().all(|v| v.is_finite()) {
            Ok(features)
        } else {
            Err(StrategyError::non_finite("option features", values))
        }
    }

    /// The features in [`FEATURE_NAMES`] order.
    pub fn to_array(&self) -> [f64; FEATURE_COUNT] {
        [
            self.defender_disk,
            self.disk_gate,
            self.attacker_disk,
            self.blocker_defender,
            self.defender_heading_to_disk,
            self.blocker_blocking_point,
            self.disk_side,
        ]
    }
}
