//! Hand-written alternatives to the interceptor: a small parametric family around it, for measuring
//! how much better a blocker in reach of simple changes can be (`cargo xtask probe`,
//! `docs/blocker.md`, "How far the interceptor is from its neighbours").
//!
//! Every variant swims (action 0, [`swim_to`]) to a target built from the defender's observed pose;
//! [`InterceptorVariant::default`] is the hand-coded interceptor exactly.

use polo_sim::{FishCommand, Observation, Pose, World};
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::actions::{ActionConfig, swim_to};
use crate::attacker::Attacker;
use crate::blocker::blocking_point::{STEERING_BLOCK_AHEAD, blocking_point, toward_disk_side};
use crate::error::StrategyError;
use crate::frame::{Vec2, wrap_angle};
use crate::game::GameConfig;
use crate::player::{BLOCKER, BlockerBrain, DEFENDER};

/// Weight of the newest finite difference in the defender's smoothed velocity (per control step).
const VELOCITY_SMOOTHING: f64 = 0.3;

/// One member of the family; each field at its default leaves the interceptor unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InterceptorVariant {
    /// Distance of the target ahead of the defender's centre, m. Default 0.45 m (the interceptor's).
    pub standoff: f64,
    /// Shift of the target perpendicular to the defender's heading, toward the side the disk is on, m
    /// (negative: away from it). Default 0.
    pub lateral: f64,
    /// The defender's position is extrapolated this far ahead with its smoothed observed velocity, s.
    /// Default 0.
    pub lead: f64,
    /// Fraction (0..=1) by which the target's bearing from the defender turns from its heading toward
    /// the disk. Default 0 (along the heading); 1 puts the target on the segment defender -> disk.
    pub toward_disk: f64,
    /// Exponential smoothing of the target per control step, 0..1: the weight of the previous target.
    /// Default 0 (no smoothing).
    pub smoothing: f64,
    /// When set, the blocker plays the attacker's strategy (a second pusher) whenever the defender is
    /// farther than this from the disk, m. Default `None`.
    pub support_beyond: Option<f64>,
    /// Point-to-point swimming settings. Default the interceptor's.
    pub swim: ActionConfig,
}

impl Default for InterceptorVariant {
    fn default() -> Self {
        Self {
            standoff: STEERING_BLOCK_AHEAD,
            lateral: 0.0,
            lead: 0.0,
            toward_disk: 0.0,
            smoothing: 0.0,
            support_beyond: None,
            swim: ActionConfig::default(),
        }
    }
}

impl InterceptorVariant {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<(), StrategyError> {
        let checks = [
            (
                "standoff",
                self.standoff,
                self.standoff >= 0.0,
                "finite and >= 0 m",
            ),
            (
                "lateral",
                self.lateral,
                self.lateral.abs() <= 1.0,
                "finite, within +-1 m",
            ),
            (
                "lead",
                self.lead,
                (0.0..=5.0).contains(&self.lead),
                "in [0, 5] s",
            ),
            (
                "toward_disk",
                self.toward_disk,
                (0.0..=1.0).contains(&self.toward_disk),
                "in [0, 1]",
            ),
            (
                "smoothing",
                self.smoothing,
                (0.0..1.0).contains(&self.smoothing),
                "in [0, 1)",
            ),
            (
                "support_beyond",
                self.support_beyond.unwrap_or(1.0),
                self.support_beyond.is_none_or(|r| r > 0.0),
                "finite and > 0 m",
            ),
        ];
        for (name, value, in_range, expected) in checks {
            if !(value.is_finite() && in_range) {
                return Err(StrategyError::InvalidParameter {
                    name,
                    value,
                    expected,
                });
            }
        }
        self.swim.validate()
    }

    /// The family `cargo xtask probe` measures: the interceptor first, then one change at a time.
    pub fn family() -> Vec<(String, InterceptorVariant)> {
        let base = Self::default();
        let mut family = vec![("interceptor".to_string(), base)];
        let mut add = |name: String, v: InterceptorVariant| family.push((name, v));
        for standoff in [0.25, 0.35, 0.55, 0.7] {
            add(format!("standoff {standoff} m"), Self { standoff, ..base });
        }
        for lateral in [-0.15, 0.05, 0.1, 0.2] {
            add(format!("lateral {lateral:+} m"), Self { lateral, ..base });
        }
        for lead in [0.3, 0.6, 1.0] {
            add(format!("lead {lead} s"), Self { lead, ..base });
        }
        for toward_disk in [0.25, 0.5, 1.0] {
            add(
                format!("toward disk {toward_disk}"),
                Self {
                    toward_disk,
                    ..base
                },
            );
        }
        for smoothing in [0.3, 0.6] {
            add(format!("smoothing {smoothing}"), Self { smoothing, ..base });
        }
        for radius in [0.8, 1.2, 1.6] {
            let support_beyond = Some(radius);
            add(
                format!("support beyond {radius} m"),
                Self {
                    support_beyond,
                    ..base
                },
            );
        }
        for (name, swim) in [
            (
                "slow radius 0.6 m",
                ActionConfig {
                    slow_radius: 0.6,
                    ..base.swim
                },
            ),
            (
                "heading gain 10",
                ActionConfig {
                    heading_gain: 10.0,
                    ..base.swim
                },
            ),
            (
                "heading gain 40",
                ActionConfig {
                    heading_gain: 40.0,
                    ..base.swim
                },
            ),
        ] {
            add(name.to_string(), Self { swim, ..base });
        }
        family
    }

    /// The combinations `cargo xtask probe --family combinations` measures: the interceptor first,
    /// then pushing beyond 0.6, 0.8 and 1.0 m, each with the blocking point shifted 0 or 0.1 m toward
    /// the disk's side and a standoff of 0.45 or 0.55 m: the two changes of [`family`](Self::family)
    /// that gain, together, and the standoff nearest to the interceptor's that did not lose.
    pub fn combinations() -> Vec<(String, InterceptorVariant)> {
        let base = Self::default();
        let mut family = vec![("interceptor".to_string(), base)];
        for radius in [0.6, 0.8, 1.0] {
            for lateral in [0.0, 0.1] {
                for standoff in [0.45, 0.55] {
                    family.push((
                        format!("support beyond {radius} m, lateral {lateral:+} m, standoff {standoff} m"),
                        Self {
                            support_beyond: Some(radius),
                            lateral,
                            standoff,
                            ..base
                        },
                    ));
                }
            }
        }
        family
    }
}

/// A blocker playing an [`InterceptorVariant`].
#[derive(Clone, Debug)]
pub struct VariantBlocker {
    variant: InterceptorVariant,
    /// The support mode's attacker strategy as built, and the one playing this trial.
    support: Option<(Attacker, Attacker)>,
    /// Control period of the game, s.
    period: f64,
    previous_defender: Option<Vec2>,
    defender_velocity: Vec2,
    previous_target: Option<Vec2>,
}

impl VariantBlocker {
    /// A blocker for `variant` in `game`'s tank (the support mode plays `game`'s attacker strategy).
    pub fn new(variant: InterceptorVariant, game: &GameConfig) -> Result<Self, StrategyError> {
        variant.validate()?;
        let support = match variant.support_beyond {
            Some(_) => {
                let world = World::new(game.world.clone())?;
                let tank = world.config().tank;
                let gate = world.gate_mouth_center();
                let attacker = Attacker::in_tank(&game.attacker, gate, tank.length, tank.width)?;
                Some((attacker.clone(), attacker))
            }
            None => None,
        };
        Ok(Self {
            variant,
            support,
            period: game.world.physics.control_period,
            previous_defender: None,
            defender_velocity: Vec2::ZERO,
            previous_target: None,
        })
    }

    fn track_defender(&mut self, defender: &Pose, dt: f64) {
        if let Some(previous) = self.previous_defender {
            let step = (defender.position - previous) / dt;
            self.defender_velocity =
                self.defender_velocity * (1.0 - VELOCITY_SMOOTHING) + step * VELOCITY_SMOOTHING;
        }
        self.previous_defender = Some(defender.position);
    }

    fn target(&mut self, obs: &Observation) -> Vec2 {
        let v = &self.variant;
        let defender = obs.fish[DEFENDER];
        let to_disk = obs.disk - defender.position;
        let disk_bearing = wrap_angle(to_disk.y.atan2(to_disk.x) - defender.heading);
        let bearing = defender.heading + v.toward_disk * disk_bearing;
        let origin = defender.position + self.defender_velocity * v.lead;
        let mut target = blocking_point(origin, bearing, v.standoff);
        if v.lateral != 0.0 {
            target += toward_disk_side(&defender, obs.disk, v.lateral);
        }
        if let Some(previous) = self.previous_target {
            target = previous * v.smoothing + target * (1.0 - v.smoothing);
        }
        self.previous_target = Some(target);
        target
    }
}

impl BlockerBrain for VariantBlocker {
    fn boxed_clone(&self) -> Option<Box<dyn BlockerBrain + Send>> {
        Some(Box::new(self.clone()))
    }

    fn act(
        &mut self,
        obs: &Observation,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        let defender = obs.fish[DEFENDER];
        let blocker = obs.fish[BLOCKER];
        self.track_defender(&defender, self.period);
        if let (Some(radius), Some((_, support))) = (self.variant.support_beyond, &mut self.support)
            && (defender.position - obs.disk).length() > radius
        {
            return Ok(support.act(&blocker, obs.disk)?.command);
        }
        let target = self.target(obs);
        Ok(swim_to(&blocker, target, &self.variant.swim))
    }

    fn end_trial(&mut self) {
        self.previous_defender = None;
        self.defender_velocity = Vec2::ZERO;
        self.previous_target = None;
        if let Some((fresh, playing)) = &mut self.support {
            *playing = fresh.clone();
        }
    }
}
