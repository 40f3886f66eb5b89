//! SMDP Sarsa(lambda) with linear features over options: [`LinearSarsa`] (design in its docs).

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::checked::FileKind;
use crate::error::{Result, RlError, check_range};
use crate::exploration::Exploration;
use crate::schedule::Schedule;
use crate::semi_markov::{HoldReturn, discount_over};
use crate::traces::TRACE_CUTOFF;

/// Largest `features x actions` weight count.
pub const MAX_LINEAR_WEIGHTS: usize = 1 << 30;

/// The kind of a [`LinearSarsa`] file for [`checked::write`](crate::checked::write) and
/// [`checked::read`](crate::checked::read).
pub const LINEAR_SARSA_FILE: FileKind = FileKind {
    magic: *b"FPRLLSA\0",
    version: 1,
    max_len: 1 << 34,
    what: "linear Sarsa learner",
};

/// How eligibility traces grow when a feature is active again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum TraceRule {
    /// `e[a][i] += phi_i`.
    Accumulating,
    /// `e[a][i] = max(e[a][i], phi_i)`, and `e[b][i] = 0` for the other options `b`.
    #[default]
    Replacing,
}

/// The parameters of [`LinearSarsa`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearSarsaConfig {
    /// Number of features (indices of the activations are `< features`), `>= 1`.
    pub features: usize,
    /// Number of options (actions), `>= 1`.
    pub actions: usize,
    /// Normalised step size in `[0, 1]`: the fraction of the TD error by which one update moves the
    /// value updated. Its clock counts episodes or decisions; the `n` of
    /// [`Schedule::VisitPower`] counts decisions (shared features have no per-entry visit count).
    pub alpha: Schedule,
    /// Discount per primitive step, in `[0, 1]`; an option of `tau` steps bootstraps with `gamma^tau`.
    pub gamma: f64,
    /// Trace decay per decision, in `[0, 1]` (0: one-step SMDP Sarsa).
    pub lambda: f64,
    /// Accumulating or replacing traces.
    pub traces: TraceRule,
    /// How options are chosen by [`LinearSarsa::act`]; its clock counts episodes or decisions (and
    /// a visit count, decisions).
    pub exploration: Exploration,
    /// Initial value of every weight of each option (one per option, finite): the initial
    /// `Q(phi, a)` when the activation's weights sum to 1.
    pub initial_values: Vec<f64>,
}

impl LinearSarsaConfig {
    /// Checks every field.
    ///
    /// # Errors
    /// [`RlError::InvalidShape`] for zero features or options or too many weights,
    /// [`RlError::InvalidParameter`] for a parameter out of range, [`RlError::LengthMismatch`] when
    /// `initial_values` does not hold one value per option.
    pub fn validate(&self) -> Result<()> {
        let weights = self.features.checked_mul(self.actions);
        if self.features == 0 || self.actions == 0 || weights.is_none_or(|w| w > MAX_LINEAR_WEIGHTS)
        {
            return Err(RlError::InvalidShape {
                states: self.features,
                actions: self.actions,
                reason: "need >= 1 feature and option, at most MAX_LINEAR_WEIGHTS weights",
            });
        }
        self.alpha
            .validate_within("alpha", 0.0, 1.0, "must be in [0, 1]")?;
        check_range("gamma", self.gamma, 0.0, 1.0, "must be in [0, 1]")?;
        check_range("lambda", self.lambda, 0.0, 1.0, "must be in [0, 1]")?;
        self.exploration.validate()?;
        if self.initial_values.len() != self.actions {
            return Err(RlError::LengthMismatch {
                what: "initial values (one per option)",
                expected: self.actions,
                found: self.initial_values.len(),
            });
        }
        for &value in &self.initial_values {
            check_range(
                "initial_values",
                value,
                f64::MIN,
                f64::MAX,
                "must be finite",
            )?;
        }
        Ok(())
    }
}

/// How the option being learned from ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OptionEnd<'a> {
    /// The episode goes on in `next`, where option `next_action` was chosen.
    Continue {
        /// Features of the state where the option ended.
        next: &'a Activation,
        /// The option chosen there (Sarsa bootstraps on it).
        next_action: usize,
    },
    /// The task ended: no bootstrap. Ends the episode.
    Terminal,
    /// A time limit stopped the episode in `last`, which has a future: bootstrap on option `action`
    /// there (the one the policy would take), as [`OptionEnd::Continue`] would. Ends the episode.
    Truncated {
        /// Features of the state where the episode was cut off.
        last: &'a Activation,
        /// The option the policy would take there.
        action: usize,
    },
}

/// SMDP Sarsa(lambda) with linear function approximation over sparse features, one weight vector per
/// option.
///
/// The value of option `a` in a state with features `phi` (an [`Activation`]: binary tiles of weight
/// `1 / tilings`, fuzzy firing strengths, or one crisp index) is `Q(phi, a) = sum_i w[a][i] phi_i`.
/// An option started in `phi`, held for `tau` primitive steps with rewards `r_0 .. r_(tau-1)`
/// ([`HoldReturn`]: `R = sum_j gamma^j r_j`), and followed by option `a'` in `phi'`, gives the SMDP
/// Sarsa TD error (Sutton, Precup and Singh, "Between MDPs and semi-MDPs", Artificial Intelligence
/// 1999; the learner of Keepaway, Stone, Sutton and Kuhlmann, Adaptive Behavior 2005)
///
/// `delta = R + gamma^tau Q(phi', a') - Q(phi, a)`,
///
/// and every weight moves by `alpha_n delta e`, `e` the eligibility traces (Sutton and Barto,
/// *Reinforcement Learning: An Introduction*, 2nd ed. 2018, section 12.7). Traces of option `a` grow
/// by `phi` when `a` is taken in `phi` (accumulating) or are raised to `phi` with the other options'
/// traces of those features cleared (replacing, Singh and Sutton 1996), and decay by
/// `gamma^tau lambda` per decision, so a decision `m` steps and `n` decisions back is credited with
/// `gamma^m lambda^n`.
///
/// The step size is normalised: `alpha_n = alpha / ||phi||^2`, so that one update moves `Q(phi, a)`
/// by the fraction `alpha` of the TD error whatever the features (Sutton and Barto section 9.6,
/// eq. 9.19: `alpha = (tau E[x^T x])^-1`). With tile coding this is the textbook `alpha / tilings`
/// per tile.
///
/// How an episode ends matters ([`OptionEnd`]):
/// - **Terminal**: the task ended (goal, loss); nothing follows, the target is `R`.
/// - **Truncated**: a time limit stopped the episode in a state that has a future. The target
///   bootstraps from that state as a continuing transition would (`R + gamma^tau Q(phi', a')`),
///   then the traces are cleared. Treating the cap as terminal would teach that running out of time
///   is worth 0 (Pardo, Tavakoli, Levdik and Kormushev, "Time limits in reinforcement learning",
///   ICML 2018; Sutton and Barto section 3.4 on episodes cut off for practical reasons).
///
/// Weights start at a caller-chosen value per option ([`LinearSarsaConfig::initial_values`]): with
/// features summing to 1 every state then starts with `Q(phi, a) = initial_values[a]`, so a learner can
/// start from a known-good option (a bonus on it) instead of from indifference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "LinearSarsaData", into = "LinearSarsaData")]
pub struct LinearSarsa {
    config: LinearSarsaConfig,
    /// `weights[a * features + i]`.
    weights: Vec<f64>,
    /// Dense traces, same layout; non-zero only at the indices in `traced`.
    traces: Vec<f64>,
    /// Indices with a non-zero trace, in first-trace order (deterministic).
    traced: Vec<usize>,
    episodes: u64,
    decisions: u64,
}

/// The serialised form of a [`LinearSarsa`]: traces as a sparse list, validated on the way back in.
#[derive(Clone, Serialize, Deserialize)]
struct LinearSarsaData {
    config: LinearSarsaConfig,
    weights: Vec<f64>,
    traces: Vec<(usize, f64)>,
    episodes: u64,
    decisions: u64,
}

impl From<LinearSarsa> for LinearSarsaData {
    fn from(learner: LinearSarsa) -> Self {
        let traces = learner
            .traced
            .iter()
            .map(|&k| (k, learner.traces[k]))
            .collect();
        Self {
            config: learner.config,
            weights: learner.weights,
            traces,
            episodes: learner.episodes,
            decisions: learner.decisions,
        }
    }
}

impl TryFrom<LinearSarsaData> for LinearSarsa {
    type Error = RlError;

    fn try_from(data: LinearSarsaData) -> Result<Self> {
        let corrupt = |what: &str| RlError::Corrupt(format!("linear Sarsa learner: {what}"));
        data.config
            .validate()
            .map_err(|e| corrupt(&e.to_string()))?;
        let len = data.config.features * data.config.actions;
        if data.weights.len() != len || data.weights.iter().any(|w| !w.is_finite()) {
            return Err(corrupt("weights of the wrong count or not finite"));
        }
        let mut traces = vec![0.0; len];
        let mut traced = Vec::with_capacity(data.traces.len());
        for &(k, e) in &data.traces {
            if k >= len || !(e.is_finite() && e > 0.0) || traces[k] != 0.0 {
                return Err(corrupt("trace out of range, not positive, or repeated"));
            }
            traces[k] = e;
            traced.push(k);
        }
        Ok(Self {
            config: data.config,
            weights: data.weights,
            traces,
            traced,
            episodes: data.episodes,
            decisions: data.decisions,
        })
    }
}

impl LinearSarsa {
    /// A learner with every weight of option `a` at `config.initial_values[a]` and no traces.
    ///
    /// # Errors
    /// Those of [`LinearSarsaConfig::validate`].
    pub fn new(config: LinearSarsaConfig) -> Result<Self> {
        config.validate()?;
        let features = config.features;
        let weights = config
            .initial_values
            .iter()
            .flat_map(|&v| std::iter::repeat_n(v, features))
            .collect::<Vec<_>>();
        let len = weights.len();
        Ok(Self {
            config,
            weights,
            traces: vec![0.0; len],
            traced: Vec::new(),
            episodes: 0,
            decisions: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &LinearSarsaConfig {
        &self.config
    }

    /// Episodes ended (by [`OptionEnd::Terminal`], [`OptionEnd::Truncated`] or
    /// [`LinearSarsa::end_episode`]).
    pub fn episodes(&self) -> u64 {
        self.episodes
    }

    /// Decisions learned from.
    pub fn decisions(&self) -> u64 {
        self.decisions
    }

    /// The weight of feature `feature` for option `action` (`None` out of range).
    pub fn weight(&self, action: usize, feature: usize) -> Option<f64> {
        (action < self.config.actions && feature < self.config.features)
            .then(|| self.weights[action * self.config.features + feature])
    }

    /// Number of non-zero eligibility traces.
    pub fn active_traces(&self) -> usize {
        self.traced.len()
    }

    /// `Q(phi, action)`.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`] for a feature index `>= features`, [`RlError::ActionOutOfRange`].
    pub fn value(&self, phi: &Activation, action: usize) -> Result<f64> {
        self.check(phi, action)?;
        Ok(self.value_unchecked(phi, action))
    }

    /// `Q(phi, a)` for every option `a`.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`] for a feature index `>= features`.
    pub fn values(&self, phi: &Activation) -> Result<Vec<f64>> {
        phi.check_states(self.config.features)?;
        Ok((0..self.config.actions)
            .map(|a| self.value_unchecked(phi, a))
            .collect())
    }

    /// The greedy option in `phi` (ties to the lowest index).
    ///
    /// # Errors
    /// As [`LinearSarsa::values`].
    pub fn greedy(&self, phi: &Activation) -> Result<usize> {
        Ok(crate::selection::greedy_index(&self.values(phi)?))
    }

    /// An option for `phi` chosen by the exploration rule at the current episode and decision count.
    ///
    /// # Errors
    /// As [`LinearSarsa::values`], and those of the selection rules.
    pub fn act<R: Rng + ?Sized>(&self, phi: &Activation, rng: &mut R) -> Result<usize> {
        let values = self.values(phi)?;
        let parameter = self
            .config
            .exploration
            .parameter(self.episodes, self.decisions, self.decisions)
            .unwrap_or(0.0);
        self.config.exploration.select(&values, parameter, rng)
    }

    /// Learns from option `action` taken in `phi` and held for `hold` (its discounted rewards and
    /// steps, accumulated with this learner's `gamma`), which ended as `end`. Returns the TD error.
    /// On error nothing changes.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`] / [`RlError::ActionOutOfRange`] for bad indices (here or in
    /// `end`), [`RlError::InvalidParameter`] for a hold of zero steps or one accumulated with another
    /// gamma (its discount is not `gamma^steps`), [`RlError::NonFiniteUpdate`]
    /// when the update would make a weight non-finite.
    pub fn learn(
        &mut self,
        phi: &Activation,
        action: usize,
        hold: &HoldReturn,
        end: OptionEnd<'_>,
    ) -> Result<f64> {
        self.check(phi, action)?;
        let discount = discount_over(self.config.gamma, hold.steps())?;
        // A hold accumulated with another gamma would discount its rewards and its bootstrap
        // inconsistently; the product of gammas and the power differ only by rounding.
        if (hold.bootstrap_discount() - discount).abs() > 1e-9 * discount + 1e-300 {
            return Err(RlError::InvalidParameter {
                name: "hold gamma",
                value: hold.bootstrap_discount(),
                reason: "the hold was accumulated with another gamma than the learner's",
            });
        }
        let bootstrap = match end {
            OptionEnd::Continue {
                next: state,
                next_action: a,
            }
            | OptionEnd::Truncated {
                last: state,
                action: a,
            } => {
                self.check(state, a)?;
                discount * self.value_unchecked(state, a)
            }
            OptionEnd::Terminal => 0.0,
        };
        let delta = hold.reward() + bootstrap - self.value_unchecked(phi, action);
        let norm: f64 = phi.iter().map(|(_, w)| w * w).sum();
        let alpha = self
            .config
            .alpha
            .value(self.episodes, self.decisions, self.decisions);
        let step = if norm > 0.0 { alpha / norm } else { 0.0 } * delta;
        if !step.is_finite() {
            return Err(RlError::NonFiniteUpdate { td_error: delta });
        }
        if !self.update_stays_finite(phi, action, step) {
            return Err(RlError::NonFiniteUpdate { td_error: delta });
        }
        self.mark_traces(phi, action);
        for &k in &self.traced {
            self.weights[k] += step * self.traces[k];
        }
        self.decisions += 1;
        match end {
            OptionEnd::Continue { .. } => self.decay_traces(discount * self.config.lambda),
            OptionEnd::Terminal | OptionEnd::Truncated { .. } => self.end_episode(),
        }
        Ok(delta)
    }

    /// Ends an episode without learning (e.g. after an aborted one): clears the traces and counts it.
    pub fn end_episode(&mut self) {
        for &k in &self.traced {
            self.traces[k] = 0.0;
        }
        self.traced.clear();
        self.episodes += 1;
    }

    fn check(&self, phi: &Activation, action: usize) -> Result<()> {
        phi.check_states(self.config.features)?;
        if action >= self.config.actions {
            return Err(RlError::ActionOutOfRange {
                index: action,
                actions: self.config.actions,
            });
        }
        Ok(())
    }

    fn value_unchecked(&self, phi: &Activation, action: usize) -> f64 {
        let row = &self.weights[action * self.config.features..][..self.config.features];
        phi.iter().map(|(i, w)| row[i] * w).sum()
    }

    /// Whether every weight stays finite when moved by `step` times its trace, the traces of
    /// `action` at `phi` grown first (traces only grow there, and are cleared or kept elsewhere).
    fn update_stays_finite(&self, phi: &Activation, action: usize, step: f64) -> bool {
        let grown = phi.iter().all(|(i, w)| {
            let k = action * self.config.features + i;
            let e = match self.config.traces {
                TraceRule::Accumulating => self.traces[k] + w,
                TraceRule::Replacing => self.traces[k].max(w),
            };
            (self.weights[k] + step * e).is_finite()
        });
        grown
            && self
                .traced
                .iter()
                .all(|&k| (self.weights[k] + step * self.traces[k]).is_finite())
    }

    /// Grows the traces of `action` at the features of `phi` by the configured rule.
    fn mark_traces(&mut self, phi: &Activation, action: usize) {
        let features = self.config.features;
        for (i, w) in phi.iter() {
            if self.config.traces == TraceRule::Replacing {
                for other in (0..self.config.actions).filter(|&b| b != action) {
                    self.traces[other * features + i] = 0.0;
                }
            }
            let k = action * features + i;
            let before = self.traces[k];
            self.traces[k] = match self.config.traces {
                TraceRule::Accumulating => before + w,
                TraceRule::Replacing => before.max(w),
            };
            if before == 0.0 && self.traces[k] > 0.0 {
                self.traced.push(k);
            }
        }
        let traces = &self.traces;
        self.traced.retain(|&k| traces[k] > 0.0);
    }

    /// Multiplies every trace by `factor`, dropping those under [`TRACE_CUTOFF`].
    fn decay_traces(&mut self, factor: f64) {
        let traces = &mut self.traces;
        self.traced.retain(|&k| {
            traces[k] *= factor;
            if traces[k] < TRACE_CUTOFF {
                traces[k] = 0.0;
                false
            } else {
                true
            }
        });
    }
}
