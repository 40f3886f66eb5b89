//! How each option turns an observation into the blocker's gait command, every control step.
//!
//! The steering is the workspace's own: point-to-point swimming ([`swim_to`]) with the interceptor's
//! settings, the blocking point and its shift of [`blocking_point`](mod@crate::blocker::blocking_point), and for PUSH the
//! game's attacker strategy, as the support mode plays it.

use polo_sim::math::closest_on_segment;
use polo_sim::{FishCommand, Observation, World};

use crate::actions::{ActionConfig, swim_to};
use crate::attacker::Attacker;
use crate::blocker::blocking_point::{blocking_point, toward_disk_side};
use crate::blocker::options::option::{BlockerOption, ShadowLine};
use crate::error::StrategyError;
use crate::frame::Vec2;
use crate::game::GameConfig;
use crate::player::{BLOCKER, DEFENDER};

/// The game-specific parts every option needs: the gate, the swimming settings and the pusher.
#[derive(Clone, Debug)]
pub struct OptionPlayer {
    gate: Vec2,
    swim: ActionConfig,
    fresh_pusher: Attacker,
    pusher: Attacker,
    pushing: bool,
}

impl OptionPlayer {
    /// The options' player for `game`: its gate, and its attacker strategy for PUSH, kept inside its
    /// tank; swimming with the interceptor's settings.
    ///
    /// # Errors
    /// An invalid world or attacker configuration.
    pub fn for_game(game: &GameConfig) -> Result<Self, StrategyError> {
        let world = World::new(game.world.clone())?;
        let tank = world.config().tank;
        let gate = world.gate_mouth_center();
        let pusher = Attacker::in_tank(&game.attacker, gate, tank.length, tank.width)?;
        Ok(Self {
            gate,
            swim: ActionConfig::default(),
            fresh_pusher: pusher.clone(),
            pusher,
            pushing: false,
        })
    }

    /// Centre of the gate mouth the offence attacks (m, world frame).
    pub fn gate(&self) -> Vec2 {
        self.gate
    }

    /// The blocker's command under `option` at `obs`. A PUSH that follows another option starts its
    /// attacker strategy afresh, so a push never resumes a phase left behind before another option
    /// played; consecutive PUSH steps continue it.
    ///
    /// # Errors
    /// An error of the attacker strategy (non-finite input).
    pub fn command(
        &mut self,
        option: &BlockerOption,
        obs: &Observation,
    ) -> Result<FishCommand, StrategyError> {
        let blocker = obs.fish[BLOCKER];
        let defender = obs.fish[DEFENDER];
        let target = match *option {
            BlockerOption::Block { standoff, lateral } => {
                let mut point = blocking_point(defender.position, defender.heading, standoff);
                // Adding a zero shift could still round; the interceptor never adds one.
                if lateral != 0.0 {
                    point += toward_disk_side(&defender, obs.disk, lateral);
                }
                Some(point)
            }
            BlockerOption::Push => return self.push(obs),
            BlockerOption::Shadow { line, fraction } => {
                let (from, to) = match line {
                    ShadowLine::DefenderToGate => (defender.position, self.gate),
                    ShadowLine::GateToDisk => (self.gate, obs.disk),
                };
                Some(from + (to - from) * fraction)
            }
            BlockerOption::Screen { offset } => {
                let lane = closest_on_segment(obs.disk, self.gate, defender.position);
                let near = obs.disk + (self.gate - obs.disk) * lane;
                let away = defender.position - near;
                Some(near + away.normalize_or_zero() * offset.min(away.length()))
            }
            BlockerOption::Hold => None,
        };
        self.pushing = false;
        Ok(target.map_or(FishCommand::STOP, |t| swim_to(&blocker, t, &self.swim)))
    }

    fn push(&mut self, obs: &Observation) -> Result<FishCommand, StrategyError> {
        if !self.pushing {
            self.pusher = self.fresh_pusher.clone();
        }
        self.pushing = true;
        Ok(self.pusher.act(&obs.fish[BLOCKER], obs.disk)?.command)
    }

    /// Starts the next trial: the pusher as built.
    pub fn reset(&mut self) {
        self.pusher = self.fresh_pusher.clone();
        self.pushing = false;
    }
}
