//! Configuration of a [`Learner`](crate::Learner).

use serde::{Deserialize, Serialize};

use crate::error::{Result, check_range};
use crate::exploration::Exploration;
use crate::q_table::check_shape;
use crate::schedule::{Clock, Schedule};

/// The update rule of a learner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Algorithm {
    /// One-step Q-learning, paper eq. 6 (off-policy). With a fuzzy activation it learns on the
    /// most-activated state only: the paper's crisp variant.
    #[default]
    QLearning,
    /// SARSA(0) (on-policy); transitions must carry `next_action` unless terminal.
    Sarsa,
    /// Expected SARSA: bootstraps on the exploration policy's expectation in the next state.
    ExpectedSarsa,
    /// Double Q-learning: two tables, a seeded coin picks which one each step updates; actions are chosen
    /// on their mean.
    DoubleQ,
    /// Fuzzy Q-learning (Glorennec & Jouffe) over every active state, with local actions.
    FuzzyQ,
}

/// Eligibility traces of a learner.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum Traces {
    /// No traces: each transition updates its own entry only.
    #[default]
    None,
    /// Watkins's Q(lambda) (Watkins 1989; Sutton & Barto 2018, section 12.10) with replacing traces:
    /// every update also moves each recently visited entry by `alpha * delta * e`, where `e` is 1 for the
    /// entry just updated and decays by `gamma^k lambda` per transition of `k` steps; traces are cut
    /// when an exploratory (non-greedy) action is chosen and at the end of an episode. Only with
    /// [`Algorithm::QLearning`].
    ///
    /// The cut happens in [`Learner::act`](crate::Learner::act), so learn each transition before
    /// choosing the next action: in Watkins's algorithm an exploratory next action stops the traces
    /// for the updates after it, not for the update of the transition that led to it.
    Watkins {
        /// Trace decay lambda in `[0, 1]`; 0 is one-step Q-learning.
        lambda: f64,
    },
}

/// Everything that defines a learner. `Default` is the paper's blocker (section IV): 5184 states
/// (72 blocker x 72 defender fuzzy states), 5 actions (sharp-left .. sharp-right), Q-learning with
/// Boltzmann exploration, alpha shrinking and gamma growing over trials. The paper gives no numbers for
/// the schedules; the defaults are conventional starting points, documented field by field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LearnerConfig {
    /// Number of states (table rows), `>= 1`. Default 5184.
    pub states: usize,
    /// Number of actions (table columns), `>= 1`. Default 5.
    pub actions: usize,
    /// Update rule. Default [`Algorithm::QLearning`] (the paper's eq. 6).
    pub algorithm: Algorithm,
    /// Action selection. Default Boltzmann (eq. 7) with the temperature decaying from 1.0 by 0.5 % per
    /// episode down to 0.05: near-uniform at first for rewards of order 1, near-greedy after ~600 trials.
    pub exploration: Exploration,
    /// Learning rate, values in `[0, 1]`, evaluated per `(state, action)` with its visit count.
    /// Default: 0.5 decaying by 0.2 % per episode to a floor of 0.05 ("alpha large at first, then
    /// smaller"); the floor keeps tracking the non-stationary opponent.
    pub alpha: Schedule,
    /// Discount factor, values in `[0, 1]`. Default: linear ramp from 0.5 to 0.95 over 500 episodes
    /// ("gamma small at first, increasing").
    pub gamma: Schedule,
    /// Initial value of every table entry (same unit as rewards). Default 0.
    pub initial_q: f64,
    /// Eligibility traces. Default none (the paper's one-step update).
    #[serde(default)]
    pub traces: Traces,
    /// Seed of the learner's own random stream (double-Q coin flips only; action selection uses the
    /// caller's RNG). Default 0.
    pub seed: u64,
}

impl Default for LearnerConfig {
    fn default() -> Self {
        Self {
            states: 5184,
            actions: 5,
            algorithm: Algorithm::QLearning,
            exploration: Exploration::Boltzmann {
                temperature: Schedule::ExponentialDecay {
                    initial: 1.0,
                    decay: 0.995,
                    floor: 0.05,
                    clock: Clock::Episode,
                },
            },
            alpha: Schedule::ExponentialDecay {
                initial: 0.5,
                decay: 0.998,
                floor: 0.05,
                clock: Clock::Episode,
            },
            gamma: Schedule::LinearRamp {
                initial: 0.5,
                target: 0.95,
                duration: 500.0,
                clock: Clock::Episode,
            },
            initial_q: 0.0,
            traces: Traces::None,
            seed: 0,
        }
    }
}

impl LearnerConfig {
    /// Checks shape, schedules (alpha and gamma in `[0, 1]`, exploration parameter in range) and
    /// `initial_q` (finite).
    ///
    /// # Errors
    /// [`RlError::InvalidShape`](crate::RlError::InvalidShape) or
    /// [`RlError::InvalidParameter`](crate::RlError::InvalidParameter).
    pub fn validate(&self) -> Result<()> {
        check_shape(self.states, self.actions)?;
        self.alpha
            .validate_within("alpha", 0.0, 1.0, "must be in [0, 1]")?;
        self.gamma
            .validate_within("gamma", 0.0, 1.0, "must be in [0, 1]")?;
        self.exploration.validate()?;
        check_range(
            "initial_q",
            self.initial_q,
            f64::MIN,
            f64::MAX,
            "must be finite",
        )?;
        self.validate_traces()
    }

    fn validate_traces(&self) -> Result<()> {
        let Traces::Watkins { lambda } = self.traces else {
            return Ok(());
        };
        check_range("lambda", lambda, 0.0, 1.0, "must be in [0, 1]")?;
        if self.algorithm != Algorithm::QLearning {
            return Err(crate::RlError::InvalidParameter {
                name: "traces",
                value: lambda,
                reason: "Watkins's Q(lambda) traces need Algorithm::QLearning",
            });
        }
        Ok(())
    }
}
