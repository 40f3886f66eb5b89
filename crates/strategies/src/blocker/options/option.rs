//! The blocker's options: parameterised hand-written reactive behaviours, one of which plays between
//! two decisions (the macro-actions of a semi-Markov decision process).

use serde::{Deserialize, Serialize};

use crate::blocker::blocking_point::STEERING_BLOCK_AHEAD;
use crate::error::StrategyError;

/// Largest standoff (m) of a BLOCK option: two and a half body lengths ahead of the defender's centre,
/// beyond which the point no longer lies in the defender's way.
pub const MAX_STANDOFF: f64 = 1.0;

/// Largest lateral shift (m, either sign) of a BLOCK option: more than a body length beside the
/// defender's path is no longer blocking it.
pub const MAX_LATERAL: f64 = 0.5;

/// Largest distance (m) a SCREEN option stands from the attacker's lane.
pub const MAX_SCREEN_OFFSET: f64 = 1.0;

/// The segment a SHADOW option stands on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ShadowLine {
    /// From the defender's centre (fraction 0) to the gate mouth's centre (fraction 1): the defender's
    /// way back to its gate.
    DefenderToGate,
    /// From the gate mouth's centre (fraction 0) to the disk's centre (fraction 1): the line the
    /// defender must cross to reach the disk from its gate.
    GateToDisk,
}

/// One option: a behaviour the blocker plays every control step until the next decision, reacting to
/// each observation. Every target is swum to by point-to-point swimming (action 0,
/// [`swim_to`](crate::swim_to)) with the interceptor's settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum BlockerOption {
    /// Swim to the defender's blocking point: `standoff` ahead of its centre along its heading, shifted
    /// `lateral` perpendicular to it toward the side the disk is on (negative: away from it).
    /// `Block { standoff: 0.45, lateral: 0.0 }` is the hand-coded interceptor exactly.
    Block {
        /// Distance of the point ahead of the defender's centre, m, in `[0, MAX_STANDOFF]`.
        standoff: f64,
        /// Shift toward the disk's side of the defender's heading line, m, in `[-MAX_LATERAL, MAX_LATERAL]`.
        lateral: f64,
    },
    /// Push the disk toward the gate as a second attacker (the game's attacker strategy).
    Push,
    /// Stand on a segment at a fraction of its length.
    Shadow {
        /// Which segment.
        line: ShadowLine,
        /// Where on it, `[0, 1]` from its first end.
        fraction: f64,
    },
    /// Stand between the defender and the attacker's lane (the segment disk -> gate): at the lane's point
    /// nearest the defender, moved `offset` toward the defender (never past it).
    Screen {
        /// Distance from the lane toward the defender, m, in `[0, MAX_SCREEN_OFFSET]`.
        offset: f64,
    },
    /// Keep still, tail at rest.
    Hold,
}

impl BlockerOption {
    /// The hand-coded interceptor: BLOCK at the 0.45 m standoff, no lateral shift.
    pub const INTERCEPTOR: Self = Self::Block {
        standoff: STEERING_BLOCK_AHEAD,
        lateral: 0.0,
    };

    /// Checks every parameter's range.
    ///
    /// # Errors
    /// [`StrategyError::InvalidParameter`] naming the parameter.
    pub fn validate(&self) -> Result<(), StrategyError> {
        let check = |name, value: f64, lo: f64, hi: f64, expected| {
            if value.is_finite() && (lo..=hi).contains(&value) {
                Ok(())
            } else {
                Err(StrategyError::parameter(name, value, expected))
            }
        };
        match *self {
            Self::Block { standoff, lateral } => {
                check("block standoff", standoff, 0.0, MAX_STANDOFF, "in [0, 1] m")?;
                check(
                    "block lateral",
                    lateral,
                    -MAX_LATERAL,
                    MAX_LATERAL,
                    "in [-0.5, 0.5] m",
                )
            }
            Self::Shadow { fraction, .. } => {
                check("shadow fraction", fraction, 0.0, 1.0, "in [0, 1]")
            }
            Self::Screen { offset } => check(
                "screen offset",
                offset,
                0.0,
                MAX_SCREEN_OFFSET,
                "in [0, 1] m",
            ),
            Self::Push | Self::Hold => Ok(()),
        }
    }

    /// A short name for tables, for example `block 0.45 +0`, `push`, `shadow defender-gate 0.5`.
    pub fn name(&self) -> String {
        match *self {
            Self::Block { standoff, lateral } => format!("block {standoff} {lateral:+}"),
            Self::Push => "push".to_owned(),
            Self::Shadow { line, fraction } => {
                let line = match line {
                    ShadowLine::DefenderToGate => "defender-gate",
                    ShadowLine::GateToDisk => "gate-disk",
                };
                format!("shadow {line} {fraction}")
            }
            Self::Screen { offset } => format!("screen {offset}"),
            Self::Hold => "hold".to_owned(),
        }
    }
}
