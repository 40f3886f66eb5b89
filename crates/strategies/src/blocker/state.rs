//! The blocker's fuzzy state (paper section IV-A, Figs. 5-8).
//!
//! Both the blocker and the defender are described in the disk frame (origin at the disk, +x from the
//! disk toward the gate, Fig. 5). Each robot's position is fuzzified by a 3 x 3 Ruspini partition
//! (x: BEHIND, MIDDLE, FRONT; y: RIGHT, MIDDLE, LEFT; Fig. 6), its heading by a circular partition of
//! 8 terms (FORWARD, FORWARD-LEFT, LEFT, BACKWARD-LEFT, BACKWARD, BACKWARD-RIGHT, RIGHT, FORWARD-RIGHT,
//! counter-clockwise from +x; Fig. 7): 9 x 8 = 72 states per robot and 72 x 72 = 5184 joint states
//! (Fig. 8).
//!
//! The six inputs are, in order, blocker x, y (m), heading (rad), defender x, y (m), heading (rad), all in
//! the disk frame. Cells are numbered row-major over these inputs (`fuzzy::ProductPartition`), so
//! `joint = blocker_state * 72 + defender_state` and `robot_state = (ix * 3 + iy) * 8 + iheading`.
//! Degrees are combined by the product T-norm, so the at most 2^6 = 64 active joint states carry degrees
//! summing to 1, which is what fuzzy Q-learning needs.

use fuzzy::{
    CircularPartition, Partition, ProductPartition, RuspiniPartition, SparseActivation, TNorm,
};
use polo_sim::Pose;
use serde::{Deserialize, Serialize};

use crate::error::StrategyError;
use crate::frame::{DiskFrame, Vec2};

/// Number of position states per robot (3 x 3, Fig. 6).
pub const POSITION_STATES: usize = 9;
/// Number of orientation states per robot (Fig. 7).
pub const ORIENTATION_STATES: usize = 8;
/// Number of states per robot: 9 x 8 = 72.
pub const ROBOT_STATES: usize = POSITION_STATES * ORIENTATION_STATES;
/// Number of joint (blocker, defender) states: 72 x 72 = 5184.
pub const JOINT_STATES: usize = ROBOT_STATES * ROBOT_STATES;
/// Number of inputs of the encoder: blocker x, y, heading, defender x, y, heading.
pub const STATE_INPUTS: usize = 6;

/// Where the position terms peak (Fig. 6), in the disk frame.
///
/// The paper does not print the breakpoints. The defaults put MIDDLE at the disk and the outer peaks at
/// +/- 0.5 m (a little more than a body length, 0.40 m): a robot within half a metre of the disk is
/// partly MIDDLE, one beyond it is fully FRONT/BEHIND or LEFT/RIGHT (shoulders). On the 3 m x 2 m field
/// this separates "at the disk" from "on its way" on either side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateConfig {
    /// Frame of the blocker's three inputs. Default [`BlockerFrame::Disk`], the paper's.
    #[serde(default)]
    pub frame: BlockerFrame,
    /// Peaks (m) of BEHIND, MIDDLE, FRONT along the disk-frame x axis; strictly increasing.
    pub x_peaks: [f64; 3],
    /// Peaks (m) of RIGHT, MIDDLE, LEFT along the disk-frame y axis; strictly increasing.
    pub y_peaks: [f64; 3],
}

impl Default for StateConfig {
    fn default() -> Self {
        Self {
            frame: BlockerFrame::Disk,
            x_peaks: [-0.5, 0.0, 0.5],
            y_peaks: [-0.5, 0.0, 0.5],
        }
    }
}

/// The frame the blocker's position and heading are measured in. The defender's inputs are always in the
/// disk frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum BlockerFrame {
    /// The paper's (section IV-A, Fig. 5): the disk frame, like the defender.
    #[default]
    Disk,
    /// Not the paper's: origin at the defender, +x along the defender's heading. MIDDLE-FRONT is then
    /// "just ahead of the defender's nose", the place a blocker must reach (see `docs/blocker.md`), which
    /// the disk frame cannot express when both robots are more than half a metre from the disk.
    Defender,
}

/// Fuzzifies (blocker, defender) into the 5184 joint states.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateEncoder {
    config: StateConfig,
    partition: ProductPartition,
}

impl StateEncoder {
    /// Builds the encoder; errors if the peaks are not finite and strictly increasing.
    pub fn new(config: StateConfig) -> Result<Self, StrategyError> {
        let x = RuspiniPartition::from_peaks(config.x_peaks.to_vec())?;
        let y = RuspiniPartition::from_peaks(config.y_peaks.to_vec())?;
        let heading = CircularPartition::new(ORIENTATION_STATES)?;
        let robot = [
            Partition::from(x),
            Partition::from(y),
            Partition::from(heading),
        ];
        let parts: Vec<Partition> = robot.iter().chain(robot.iter()).cloned().collect();
        let partition = ProductPartition::new(parts)?;
        debug_assert_eq!(partition.len(), JOINT_STATES);
        Ok(Self { config, partition })
    }

    /// The configuration this encoder was built from.
    pub fn config(&self) -> &StateConfig {
        &self.config
    }

    /// The underlying product partition (6 variables, 5184 cells).
    pub fn partition(&self) -> &ProductPartition {
        &self.partition
    }

    /// The six disk-frame inputs (m, m, rad, m, m, rad) of a blocker and a defender.
    pub fn inputs(frame: &DiskFrame, blocker: Pose, defender: Pose) -> [f64; STATE_INPUTS] {
        let b = frame.to_local(blocker.position);
        let d = frame.to_local(defender.position);
        [
            b.x,
            b.y,
            frame.heading_to_local(blocker.heading),
            d.x,
            d.y,
            frame.heading_to_local(defender.heading),
        ]
    }

    /// The six inputs for this encoder's [`BlockerFrame`]: as [`StateEncoder::inputs`], with the
    /// blocker's three taken in the defender's frame when the configuration asks for it.
    pub fn inputs_in_frame(
        &self,
        frame: &DiskFrame,
        blocker: Pose,
        defender: Pose,
    ) -> [f64; STATE_INPUTS] {
        let mut inputs = Self::inputs(frame, blocker, defender);
        if self.config.frame == BlockerFrame::Defender {
            let axis = Vec2::from_angle(defender.heading);
            let offset = blocker.position - defender.position;
            inputs[0] = offset.dot(axis);
            inputs[1] = offset.dot(axis.perp());
            inputs[2] = crate::frame::wrap_angle(blocker.heading - defender.heading);
        }
        inputs
    }

    /// The active joint states at `inputs`, degrees by the product T-norm (summing to 1).
    ///
    /// Errors on a NaN input instead of returning an empty activation.
    pub fn activate(
        &self,
        inputs: &[f64; STATE_INPUTS],
    ) -> Result<SparseActivation, StrategyError> {
        if let Some(i) = inputs.iter().position(|v| !v.is_finite()) {
            return Err(StrategyError::non_finite(
                "blocker state input",
                (i, inputs[i]),
            ));
        }
        Ok(self.partition.try_activate(inputs, TNorm::Product)?)
    }

    /// Fills `out` with the active joint states at `inputs` (reuses its buffer); `inputs` must be finite.
    pub fn activate_into(&self, inputs: &[f64; STATE_INPUTS], out: &mut SparseActivation) {
        self.partition.activate_into(inputs, TNorm::Product, out);
    }

    /// Joint state index of a (blocker state, defender state) pair, each in `0..72`.
    pub fn joint_index(blocker_state: usize, defender_state: usize) -> usize {
        blocker_state * ROBOT_STATES + defender_state
    }

    /// Robot state index of position term (`ix` along x, `iy` along y, each 0..3) and heading term (0..8).
    pub fn robot_index(ix: usize, iy: usize, heading: usize) -> usize {
        (ix * 3 + iy) * ORIENTATION_STATES + heading
    }

    /// Names of a joint state, e.g. `("FRONT-LEFT", "FORWARD", "MIDDLE-MIDDLE", "BACKWARD")`.
    pub fn describe(joint: usize) -> Option<JointStateName> {
        if joint >= JOINT_STATES {
            return None;
        }
        let robot = |s: usize| {
            let position = s / ORIENTATION_STATES;
            RobotStateName {
                position: format!("{}-{}", Y_NAMES[position % 3], X_NAMES[position / 3]),
                orientation: HEADING_NAMES[s % ORIENTATION_STATES],
            }
        };
        Some(JointStateName {
            blocker: robot(joint / ROBOT_STATES),
            defender: robot(joint % ROBOT_STATES),
        })
    }
}

const X_NAMES: [&str; 3] = ["BEHIND", "MIDDLE", "FRONT"];
const Y_NAMES: [&str; 3] = ["RIGHT", "MIDDLE", "LEFT"];
const HEADING_NAMES: [&str; ORIENTATION_STATES] = [
    "FORWARD",
    "FORWARD-LEFT",
    "LEFT",
    "BACKWARD-LEFT",
    "BACKWARD",
    "BACKWARD-RIGHT",
    "RIGHT",
    "FORWARD-RIGHT",
];

/// Linguistic name of one robot's state (paper Figs. 6 and 7).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RobotStateName {
    /// Position term, `"<LEFT|MIDDLE|RIGHT>-<FRONT|MIDDLE|BEHIND>"`.
    pub position: String,
    /// Orientation term, e.g. `"FORWARD-RIGHT"`.
    pub orientation: &'static str,
}

/// Linguistic name of a joint state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JointStateName {
    /// The blocker's part.
    pub blocker: RobotStateName,
    /// The defender's part.
    pub defender: RobotStateName,
}
