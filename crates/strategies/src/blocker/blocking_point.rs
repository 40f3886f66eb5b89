//! The defender's blocking point: the spot just ahead of its nose where a fish in the way makes it turn.
//!
//! The one place it is computed: the reward's shaping term, the heading actions' reference
//! ([`ActionReference::BlockingPoint`](super::ActionReference::BlockingPoint)) and the hand-coded
//! interceptor all call [`blocking_point`], each with its own distance.

use polo_sim::Pose;

use crate::frame::Vec2;

/// Distance (m) of the blocking point ahead of the defender's centre used by the reward's shaping term
/// ([`RewardConfig::block_ahead`](super::RewardConfig::block_ahead)): 0.4 m, one body length (paper
/// Table I), just outside the defender's nose.
pub const REWARD_BLOCK_AHEAD: f64 = 0.4;

/// Distance (m) of the blocking point ahead of the defender's centre the blocker steers for: the heading
/// actions' reference ([`HeadingActionConfig::block_ahead`](super::HeadingActionConfig::block_ahead))
/// and the hand-coded interceptor's standoff
/// ([`InterceptorConfig::standoff`](super::InterceptorConfig::standoff)). 0.45 m, a little more than one
/// body length, just beyond the defender's nose (the standoff's documentation says how it was chosen).
pub const STEERING_BLOCK_AHEAD: f64 = 0.45;

/// The point `ahead` metres in front of a defender at `position` (m, world frame) facing `heading` (rad).
pub fn blocking_point(position: Vec2, heading: f64, ahead: f64) -> Vec2 {
    position + Vec2::from_angle(heading) * ahead
}

/// The shift (m, world frame) of `lateral` metres perpendicular to the `defender`'s heading, toward the
/// side of its heading line the `disk` (m, world frame) is on (negative `lateral`: away from it): the
/// side the defender will turn to. A disk on the line counts as on the left.
pub fn toward_disk_side(defender: &Pose, disk: Vec2, lateral: f64) -> Vec2 {
    let left = Vec2::from_angle(defender.heading).perp();
    let side = if (disk - defender.position).dot(left) >= 0.0 {
        1.0
    } else {
        -1.0
    };
    left * (side * lateral)
}
