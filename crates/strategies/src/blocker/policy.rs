//! A learned blocker policy: the greedy action of every joint state plus the settings needed to replay it.

use std::path::Path;

use serde::{Deserialize, Serialize};

use rl::checked::{self, FileKind};

use crate::blocker::heading::{BLOCKER_ACTIONS, HeadingActionConfig};
use crate::blocker::state::{JOINT_STATES, StateConfig, StateEncoder};
use crate::error::StrategyError;
use crate::frame::Vec2;
use crate::game::GameConfig;

/// The kind of a saved policy file (a policy is about 10 kB; 64 MiB bounds what is read).
pub const POLICY_FILE_KIND: FileKind = FileKind {
    magic: *b"FPBLKPOL",
    version: 1,
    max_len: 64 << 20,
    what: "blocker policy",
};

/// How far (m) a policy's gate may lie from the game's before the policy is refused.
const GATE_TOLERANCE: f64 = 1e-9;

/// What a blocker learned, ready to drive the Mamdani controller (see
/// [`BlockerController`](crate::blocker::BlockerController)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Policy {
    /// Greedy action (0..5, see [`HeadingAction`](crate::blocker::HeadingAction)) of each of the 5184
    /// joint states; `None` for states never visited while learning (no rule).
    pub greedy: Vec<Option<u8>>,
    /// The state encoding the table was learned with.
    pub state: StateConfig,
    /// How heading changes become gait commands.
    pub heading: HeadingActionConfig,
    /// Centre of the gate the offence attacks (m, world frame): the disk frame's x axis points at it.
    pub gate: Vec2,
}

impl Policy {
    /// Checks the table's length and actions and the settings (state encoding and heading actions).
    pub fn validate(&self) -> Result<(), StrategyError> {
        if self.greedy.len() != JOINT_STATES {
            return Err(StrategyError::InvalidConfig(format!(
                "policy has {} states, expected {JOINT_STATES}",
                self.greedy.len()
            )));
        }
        if let Some(a) = self
            .greedy
            .iter()
            .flatten()
            .find(|&&a| usize::from(a) >= BLOCKER_ACTIONS)
        {
            return Err(StrategyError::InvalidConfig(format!(
                "policy action {a} is not one of 0..5"
            )));
        }
        if !self.gate.is_finite() {
            return Err(StrategyError::InvalidConfig(format!(
                "policy gate {} is not finite",
                self.gate
            )));
        }
        StateEncoder::new(self.state.clone())?;
        self.heading.validate()
    }

    /// [`Policy::validate`], then checks that the policy was learned for the tank and gate of `game`:
    /// a policy learned with another tank length or a mirrored gate would steer against the wrong goal.
    pub fn validate_for(&self, game: &GameConfig) -> Result<(), StrategyError> {
        self.validate()?;
        let gate = crate::training::gate_centre(game);
        if !(self.gate - gate)
            .abs()
            .cmple(Vec2::splat(GATE_TOLERANCE))
            .all()
        {
            return Err(StrategyError::InvalidConfig(format!(
                "policy was learned for the gate at {}, but this game's gate is at {gate} (another tank \
                 length or a mirrored gate)",
                self.gate
            )));
        }
        Ok(())
    }

    /// Number of states that have a rule.
    pub fn rules(&self) -> usize {
        self.greedy.iter().flatten().count()
    }

    /// Writes the policy atomically (temp file + rename) with a checksummed header.
    pub fn save(&self, path: &Path) -> Result<(), StrategyError> {
        Ok(checked::write(path, &POLICY_FILE_KIND, self)?)
    }

    /// Reads a policy written by [`Policy::save`] (at most [`POLICY_FILE_KIND`]'s size); typed errors
    /// for missing, too large, truncated, corrupt or wrong-version files and for invalid contents,
    /// each naming the file.
    pub fn load(path: &Path) -> Result<Self, StrategyError> {
        let policy: Self = checked::read(path, &POLICY_FILE_KIND)?;
        policy.validate().map_err(|e| e.in_file(path))?;
        Ok(policy)
    }

    /// [`Policy::load`], then [`Policy::validate_for`] `game`: the policy can drive the blocker of
    /// that game.
    pub fn load_for(path: &Path, game: &GameConfig) -> Result<Self, StrategyError> {
        let policy = Self::load(path)?;
        policy.validate_for(game).map_err(|e| e.in_file(path))?;
        Ok(policy)
    }
}
