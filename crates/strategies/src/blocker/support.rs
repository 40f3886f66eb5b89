//! The support mode: while the defender is far from the disk, the blocker leaves the defender alone and
//! pushes the disk as a second attacker.
//!
//! Why a second mode: no steering change of the interceptor beats it (`cargo xtask probe`,
//! docs/blocker.md), and the five heading offsets can only express steering changes. Pushing while the
//! defender is away is the one change measured to help. Whether a policy pushes, and beyond which
//! distance, is chosen at the end of training by `polo-lab`'s policy selection.

use polo_sim::FishCommand;
use serde::{Deserialize, Serialize};

use crate::attacker::{Attacker, AttackerConfig};
use crate::error::{StrategyError, check_each};
use crate::frame::Vec2;
use crate::game::GameConfig;

/// How far (m) a policy's tank may differ from the game's before its support mode is refused.
const TANK_TOLERANCE: f64 = 1e-9;

/// A learned support mode, stored in the policy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SupportMode {
    /// Distance (m) from the defender's centre to the disk's beyond which the blocker pushes the disk.
    pub beyond: f64,
    /// The attacker strategy the blocker plays while it pushes (the game's attacker's settings).
    pub attacker: AttackerConfig,
    /// Length and width (m) of the tank the strategy keeps its waypoints inside.
    pub tank: [f64; 2],
}

impl SupportMode {
    /// Pushing beyond `beyond` metres, with the attacker strategy and tank of `game`.
    pub fn for_game(beyond: f64, game: &GameConfig) -> Result<Self, StrategyError> {
        let tank = game.world.tank;
        let mode = Self {
            beyond,
            attacker: game.attacker,
            tank: [tank.length, tank.width],
        };
        mode.validate()?;
        Ok(mode)
    }

    /// Checks the distance (finite, > 0 m) and the tank (finite, > 0 m).
    pub fn validate(&self) -> Result<(), StrategyError> {
        if !(self.beyond.is_finite() && self.beyond > 0.0) {
            return Err(StrategyError::parameter(
                "support beyond",
                self.beyond,
                "finite and > 0 m",
            ));
        }
        check_each(
            &[
                ("support tank length", self.tank[0]),
                ("support tank width", self.tank[1]),
            ],
            |v| v > 0.0,
            "finite and > 0 m",
        )
    }

    /// Checks that the mode was learned in the tank of `game`.
    pub fn validate_for(&self, game: &GameConfig) -> Result<(), StrategyError> {
        let tank = game.world.tank;
        let same = (self.tank[0] - tank.length).abs() <= TANK_TOLERANCE
            && (self.tank[1] - tank.width).abs() <= TANK_TOLERANCE;
        if same {
            Ok(())
        } else {
            Err(StrategyError::parameter(
                "support tank length",
                self.tank[0],
                "the policy's support mode was learned in another tank",
            ))
        }
    }
}

/// The support mode while it plays: when to push, and the attacker strategy that pushes.
#[derive(Clone, Debug)]
pub(crate) struct Supporter {
    beyond: f64,
    fresh: Attacker,
    playing: Attacker,
}

impl Supporter {
    /// The player of `mode` for an offence attacking the gate mouth `gate` (m, world frame).
    pub(crate) fn new(mode: &SupportMode, gate: Vec2) -> Result<Self, StrategyError> {
        mode.validate()?;
        let attacker = Attacker::in_tank(&mode.attacker, gate, mode.tank[0], mode.tank[1])?;
        Ok(Self {
            beyond: mode.beyond,
            fresh: attacker.clone(),
            playing: attacker,
        })
    }

    /// The push command when the defender is farther than the mode's distance from the disk, else
    /// `None` (the blocker blocks).
    pub(crate) fn command(
        &mut self,
        obs: &polo_sim::Observation,
    ) -> Result<Option<FishCommand>, StrategyError> {
        if !self.pushes(obs) {
            return Ok(None);
        }
        let blocker = obs.fish[crate::player::BLOCKER];
        Ok(Some(self.playing.act(&blocker, obs.disk)?.command))
    }

    /// Whether the blocker pushes at `obs`: the defender is farther than the mode's distance from the
    /// disk.
    pub(crate) fn pushes(&self, obs: &polo_sim::Observation) -> bool {
        let defender = obs.fish[crate::player::DEFENDER];
        // Written as "not near" so that a non-finite distance counts as far, as the mode always has.
        let near = (defender.position - obs.disk).length() <= self.beyond;
        !near
    }

    /// The push command of an optional support mode at `obs`: `None` without a mode or while the
    /// blocker blocks.
    pub(crate) fn push_of(
        support: &mut Option<Self>,
        obs: &polo_sim::Observation,
    ) -> Result<Option<FishCommand>, StrategyError> {
        support.as_mut().map_or(Ok(None), |s| s.command(obs))
    }

    /// Starts the next trial with the strategy as built.
    pub(crate) fn reset(&mut self) {
        self.playing = self.fresh.clone();
    }
}
