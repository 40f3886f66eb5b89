//! The blocker's five fuzzy actions: heading changes (paper section IV-A, Fig. 9), and how a heading
//! change becomes a gait command.
//!
//! The output variable is the heading change `dtheta` (rad, counter-clockwise positive, so positive
//! turns left as everywhere in fishpolo) on the universe `[-3 pi / 4, 3 pi / 4]`. Its five terms are
//! symmetric triangles of half-width pi/4 centred at
//! SHARP-LEFT = +pi/2, LEFT = +pi/4, FORWARD = 0, RIGHT = -pi/4, SHARP-RIGHT = -pi/2.
//! Because every term is symmetric, a rule fired alone defuzzifies (centroid) to exactly its centre.
//!
//! What the heading change is an offset from is [`HeadingActionConfig::reference`]:
//! - [`ActionReference::BlockingPoint`] (default): the offset rotates the defender's blocking point
//!   (`block_ahead` ahead of its nose) about the blocker, and point-to-point swimming goes to the rotated
//!   point every control step (`crate::blocker::command_toward`); FORWARD is then exactly the hand-coded
//!   interceptor.
//! - [`ActionReference::OwnHeading`] (the literal reading): from the blocker's own heading; the turn level
//!   is proportional to it, `turn = 7 - round(7 dtheta / (pi/2))` clamped to 0..=14 (0 = sharpest left,
//!   7 = straight), so SHARP-LEFT -> 0, LEFT -> 3, FORWARD -> 7, RIGHT -> 11, SHARP-RIGHT -> 14, at
//!   [`HeadingActionConfig::speed_level`]. The yaw rate lags its command (~1 s), so a sharp turn must be
//!   repeated to turn far.
//!
//! Either way a decision is held for [`HeadingActionConfig::hold_steps`] control steps (learning, random
//! and learned brains alike).

use polo_sim::FishCommand;
use serde::{Deserialize, Serialize};

use super::blocking_point::STEERING_BLOCK_AHEAD;
use crate::error::StrategyError;

/// Number of blocker actions.
pub const BLOCKER_ACTIONS: usize = 5;

/// One of the five fuzzy heading changes of Fig. 9.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum HeadingAction {
    /// Turn hard left, heading change +pi/2.
    SharpLeft,
    /// Turn left, +pi/4.
    Left,
    /// Keep the heading, 0.
    Forward,
    /// Turn right, -pi/4.
    Right,
    /// Turn hard right, -pi/2.
    SharpRight,
}

impl HeadingAction {
    /// All actions in table order (action index 0..5).
    pub const ALL: [HeadingAction; BLOCKER_ACTIONS] = [
        Self::SharpLeft,
        Self::Left,
        Self::Forward,
        Self::Right,
        Self::SharpRight,
    ];

    /// The action of table column `index`, if any.
    pub fn from_index(index: usize) -> Option<Self> {
        Self::ALL.get(index).copied()
    }

    /// Table column of the action.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Centre of the action's term: its heading change, rad (positive = left).
    pub fn heading_change(self) -> f64 {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
        match self {
            Self::SharpLeft => FRAC_PI_2,
            Self::Left => FRAC_PI_4,
            Self::Forward => 0.0,
            Self::Right => -FRAC_PI_4,
            Self::SharpRight => -FRAC_PI_2,
        }
    }

    /// Upper-case name as in the paper.
    pub fn name(self) -> &'static str {
        match self {
            Self::SharpLeft => "SHARP-LEFT",
            Self::Left => "LEFT",
            Self::Forward => "FORWARD",
            Self::Right => "RIGHT",
            Self::SharpRight => "SHARP-RIGHT",
        }
    }
}

/// Half-width (rad) of each action term, and spacing of their centres.
pub const ACTION_TERM_HALF_WIDTH: f64 = std::f64::consts::FRAC_PI_4;
/// Bounds (rad) of the heading-change universe.
pub const HEADING_CHANGE_RANGE: (f64, f64) = (
    -3.0 * std::f64::consts::FRAC_PI_4,
    3.0 * std::f64::consts::FRAC_PI_4,
);

/// What the five heading changes are offsets from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum ActionReference {
    /// The default, a measured deviation from the literal reading (`docs/blocker.md`): the offset
    /// rotates the defender's blocking point (`block_ahead` ahead of its nose) about the blocker, and
    /// point-to-point swimming (`actions::swim_to`) goes to the rotated point every control step.
    /// FORWARD everywhere is then exactly the hand-coded interceptor; learning chooses which side to pass
    /// and when to cut across (the paper's Fig. 3: reactive steering hand-coded, the deliberative choice
    /// learned).
    #[default]
    BlockingPoint,
    /// The literal reading: offsets from the blocker's own heading, mapped to a turn level
    /// ([`HeadingActionConfig::turn_level`]) and held as a command.
    OwnHeading,
}

/// How a heading change becomes a gait command.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeadingActionConfig {
    /// What the heading changes are offsets from. Default [`ActionReference::BlockingPoint`].
    #[serde(default)]
    pub reference: ActionReference,
    /// Distance (m) of the blocking point ahead of the defender's centre along its heading (for
    /// [`ActionReference::BlockingPoint`]). Default 0.45 m, the hand-coded interceptor's standoff.
    #[serde(default = "default_block_ahead")]
    pub block_ahead: f64,
    /// Heading-controller and point-to-point settings used with [`ActionReference::BlockingPoint`].
    #[serde(default)]
    pub steering: crate::actions::ActionConfig,
    /// Speed level (0..=15) of the blocker whatever it turns, with [`ActionReference::OwnHeading`]. Default 15, full speed: the blocker must
    /// reach the defender before the defender reaches the disk, and turning authority grows with speed.
    pub speed_level: u8,
    /// Heading change (rad) that maps to the sharpest turn level. Default pi/2, the SHARP terms' centre.
    pub sharpest_change: f64,
    /// Control steps (0.1 s each) a decision is held before the next one, >= 1. Default 15 (1.5 s): longer
    /// than the fish's yaw-rate lag (0.5-1 s, docs/model.md), so one decision's effect on the blocker's path
    /// shows up inside its own transition. With 5 (0.5 s) the Q entries of a state differed by only ~0.05
    /// per decision and one-step Q-learning never separated FORWARD from the other actions (training-time
    /// win rate flat); with 15 the training-time win rate rises (docs/blocker.md, "Decision hold").
    pub hold_steps: u32,
}

fn default_block_ahead() -> f64 {
    STEERING_BLOCK_AHEAD
}

impl Default for HeadingActionConfig {
    fn default() -> Self {
        Self {
            reference: ActionReference::BlockingPoint,
            block_ahead: default_block_ahead(),
            steering: crate::actions::ActionConfig::default(),
            speed_level: FishCommand::MAX_SPEED,
            sharpest_change: std::f64::consts::FRAC_PI_2,
            hold_steps: 15,
        }
    }
}

impl HeadingActionConfig {
    /// Checks the speed level and that the sharpest change is finite and positive.
    pub fn validate(&self) -> Result<(), StrategyError> {
        if self.speed_level > FishCommand::MAX_SPEED {
            return Err(StrategyError::LevelTooHigh {
                name: "blocker speed_level",
                value: self.speed_level,
                max: FishCommand::MAX_SPEED,
            });
        }
        if !(self.sharpest_change.is_finite() && self.sharpest_change > 0.0) {
            return Err(StrategyError::parameter(
                "blocker sharpest_change",
                self.sharpest_change,
                "finite and > 0 rad",
            ));
        }
        if !(self.block_ahead.is_finite() && self.block_ahead >= 0.0) {
            return Err(StrategyError::parameter(
                "blocker block_ahead",
                self.block_ahead,
                "finite and >= 0 m",
            ));
        }
        self.steering.validate()?;
        if self.hold_steps == 0 {
            return Err(StrategyError::ZeroCount {
                name: "blocker hold_steps",
            });
        }
        Ok(())
    }

    /// Turn level (0 = sharpest left .. 14 = sharpest right) for a heading change (rad, left positive).
    /// A non-finite change gives straight ahead.
    pub fn turn_level(&self, heading_change: f64) -> u8 {
        if !heading_change.is_finite() {
            return FishCommand::STRAIGHT_TURN;
        }
        let straight = f64::from(FishCommand::STRAIGHT_TURN);
        let level = straight - (straight * heading_change / self.sharpest_change).round();
        level.clamp(0.0, f64::from(FishCommand::SHARPEST_RIGHT)) as u8
    }
}
