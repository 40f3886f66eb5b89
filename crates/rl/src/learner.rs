//! A learner: table, update rule, exploration and schedules together.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, RngExt, SeedableRng};

use crate::action::Action;
use crate::activation::Activation;
use crate::double_q::double_q_update;
use crate::error::{Result, RlError};
use crate::fuzzy_q::{fuzzy_q_update_with, fuzzy_state_value};
use crate::learner_config::{Algorithm, LearnerConfig, Traces};
use crate::q_learning::{apply_step, q_learning_td_error};
use crate::q_table::QTable;
use crate::sarsa::{expected_sarsa_td_error, sarsa_td_error};
use crate::selection::greedy_index;
use crate::semi_markov::discount_over;
use crate::stats::LearnerStats;
use crate::traces::EligibilityTraces;
use crate::transition::Transition;

/// A tabular learner: `act` picks actions, `learn` updates from transitions, `end_episode` advances
/// the episode clock of the schedules.
///
/// The schedules are evaluated on the learner's clock: alpha at `(episodes, steps, visits(s, a))`,
/// gamma at `(episodes, steps, 0)`, the exploration parameter at `(episodes, steps, visits(s))`, with
/// `episodes` and `steps` from [`LearnerStats`] before the call.
///
/// Crisp algorithms given a fuzzy activation use its most-activated state (the paper's crisp
/// variant); [`Algorithm::FuzzyQ`] uses every active state.
#[derive(Debug, Clone)]
pub struct Learner {
    pub(crate) config: LearnerConfig,
    pub(crate) q: QTable,
    /// Second table of double Q-learning.
    pub(crate) q_b: Option<QTable>,
    pub(crate) stats: LearnerStats,
    /// Coin of double Q-learning.
    pub(crate) rng: Xoshiro256PlusPlus,
    /// Per-action scratch row (sums of the double-Q tables, expected-SARSA policy).
    scratch: Vec<f64>,
    /// Eligibility traces of Watkins's Q(lambda); empty at every episode boundary, so never saved.
    traces: EligibilityTraces,
}

/// Equal when configuration, tables, statistics and random stream are equal (scratch space aside).
impl PartialEq for Learner {
    fn eq(&self, other: &Self) -> bool {
        self.config == other.config
            && self.q == other.q
            && self.q_b == other.q_b
            && self.stats == other.stats
            && self.rng == other.rng
    }
}

impl Learner {
    /// A fresh learner with every table entry at `config.initial_q`.
    ///
    /// # Errors
    /// Those of [`LearnerConfig::validate`].
    pub fn new(config: LearnerConfig) -> Result<Self> {
        config.validate()?;
        let q = QTable::filled(config.states, config.actions, config.initial_q)?;
        let q_b = (config.algorithm == Algorithm::DoubleQ).then(|| q.clone());
        Ok(Self::from_parts(
            config,
            q,
            q_b,
            LearnerStats::default(),
            Xoshiro256PlusPlus::seed_from_u64(config.seed),
        ))
    }

    /// Reassembles a learner whose parts were checked by the caller.
    pub(crate) fn from_parts(
        config: LearnerConfig,
        q: QTable,
        q_b: Option<QTable>,
        stats: LearnerStats,
        rng: Xoshiro256PlusPlus,
    ) -> Self {
        Self {
            scratch: vec![0.0; config.actions],
            traces: EligibilityTraces::default(),
            config,
            q,
            q_b,
            stats,
            rng,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &LearnerConfig {
        &self.config
    }

    /// The action-value table (table A for double Q-learning).
    pub fn q_table(&self) -> &QTable {
        &self.q
    }

    /// The second table of double Q-learning; `None` for the other algorithms.
    pub fn q_table_b(&self) -> Option<&QTable> {
        self.q_b.as_ref()
    }

    /// Mutable access to the table, e.g. to seed prior knowledge (values stay finite: `set` checks).
    pub fn q_table_mut(&mut self) -> &mut QTable {
        &mut self.q
    }

    /// Counters and TD-error statistics.
    pub fn stats(&self) -> &LearnerStats {
        &self.stats
    }

    /// Chooses an action in `state` with the exploration rule: `Action::Crisp` for crisp algorithms (on
    /// the most-activated state), `Action::Local` (one action per active state) for fuzzy Q.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn act<R: Rng + ?Sized>(&mut self, state: &Activation, rng: &mut R) -> Result<Action> {
        state.check_states(self.config.states)?;
        if self.config.algorithm == Algorithm::FuzzyQ {
            let mut local = Vec::with_capacity(state.len());
            for (i, _) in state {
                local.push(self.select_in(i, rng)?);
            }
            Ok(Action::Local(local))
        } else {
            let s = state.most_activated();
            let action = self.select_in(s, rng)?;
            if action != self.greedy_in(s) {
                // Watkins: the return after an exploratory action is not the greedy policy's.
                self.traces.clear();
            }
            Ok(Action::Crisp(action))
        }
    }

    /// The greedy action to execute in `state` (no exploration, no randomness): the greedy action of
    /// the most-activated state for crisp algorithms (on the sum of both tables for double Q), the
    /// weighted vote of the local greedy actions for fuzzy Q (see [`Action::dominant`]).
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn greedy_action(&self, state: &Activation) -> Result<usize> {
        self.greedy_local_actions(state)?
            .dominant(state, self.config.actions)
    }

    /// The greedy action in the same form `act` returns (local actions for fuzzy Q).
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn greedy_local_actions(&self, state: &Activation) -> Result<Action> {
        state.check_states(self.config.states)?;
        if self.config.algorithm == Algorithm::FuzzyQ {
            Ok(Action::Local(
                state.iter().map(|(i, _)| self.greedy_in(i)).collect(),
            ))
        } else {
            Ok(Action::Crisp(self.greedy_in(state.most_activated())))
        }
    }

    /// The learned value of `state`: `sum_i phi_i max_a Q(i, a)` for fuzzy Q, `max_a Q(s, a)` of the
    /// most-activated state otherwise (mean of both tables for double Q).
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn state_value(&self, state: &Activation) -> Result<f64> {
        state.check_states(self.config.states)?;
        match (&self.config.algorithm, &self.q_b) {
            (Algorithm::FuzzyQ, _) => fuzzy_state_value(&self.q, state),
            (_, Some(b)) => {
                let s = state.most_activated();
                let sums = self.q.row_of(s).iter().zip(b.row_of(s)).map(|(x, y)| x + y);
                Ok(0.5 * sums.fold(f64::NEG_INFINITY, f64::max))
            }
            _ => Ok(self.q.max_of(state.most_activated())),
        }
    }

    /// Learns from one transition and returns its TD error. On error nothing changes (table, counters).
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`] / [`RlError::ActionOutOfRange`], [`RlError::ActionMismatch`] (local
    /// actions given to a crisp algorithm, or not one per active state),
    /// [`RlError::MissingNextAction`] (SARSA), [`RlError::InvalidParameter`] (non-finite reward),
    /// [`RlError::NonFiniteUpdate`].
    pub fn learn(&mut self, transition: &Transition) -> Result<f64> {
        transition.state.check_states(self.config.states)?;
        transition.next_state.check_states(self.config.states)?;
        let gamma = self
            .config
            .gamma
            .value(self.stats.episodes, self.stats.steps, 0);
        // A semi-Markov transition of k steps bootstraps with gamma^k (k = 1: gamma itself).
        let gamma = discount_over(gamma, transition.duration)?;
        let delta = match self.config.algorithm {
            Algorithm::FuzzyQ => self.learn_fuzzy(transition, gamma)?,
            _ => self.learn_crisp(transition, gamma)?,
        };
        self.record(transition.reward, delta);
        Ok(delta)
    }

    /// Ends the current episode: advances the episode clock and rolls the per-episode statistics.
    pub fn end_episode(&mut self) {
        self.traces.clear();
        let stats = &mut self.stats;
        stats.episodes += 1;
        stats.last_episode_steps = stats.episode_steps;
        stats.last_episode_return = stats.episode_return;
        stats.last_episode_td_error = stats.episode_td_error;
        stats.episode_steps = 0;
        stats.episode_return = 0.0;
        stats.episode_td_error = Default::default();
    }

    /// The learning rate the next update of `(state, action)` would use.
    ///
    /// # Errors
    /// Index errors.
    pub fn alpha_now(&self, state: usize, action: usize) -> Result<f64> {
        let visits = self.q.visits(state, action)?;
        Ok(self.alpha_for(visits))
    }

    /// The discount factor the next update would use.
    pub fn gamma_now(&self) -> f64 {
        self.config
            .gamma
            .value(self.stats.episodes, self.stats.steps, 0)
    }

    /// The exploration parameter (epsilon or temperature) `act` would use in `state`; `None` if greedy.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn exploration_now(&self, state: usize) -> Result<Option<f64>> {
        self.q.check_state(state)?;
        let visits = self.state_visits_of(state);
        Ok(self
            .config
            .exploration
            .parameter(self.stats.episodes, self.stats.steps, visits))
    }

    /// Updates of the already-checked state `state`, over both tables for double Q.
    fn state_visits_of(&self, state: usize) -> u64 {
        let b = self.q_b.as_ref().map_or(0, |b| b.state_visits_of(state));
        self.q.state_visits_of(state).saturating_add(b)
    }

    fn alpha_for(&self, visits: u64) -> f64 {
        self.config
            .alpha
            .value(self.stats.episodes, self.stats.steps, visits)
    }

    fn learn_crisp(&mut self, t: &Transition, gamma: f64) -> Result<f64> {
        let Action::Crisp(action) = t.action else {
            return Err(RlError::ActionMismatch(
                "a crisp algorithm needs Action::Crisp".into(),
            ));
        };
        let state = t.state.most_activated();
        let next = (!t.terminal).then(|| t.next_state.most_activated());
        self.q.check_action(action)?;
        let alpha = self.alpha_for(self.q.visits_of(state, action));
        match self.config.algorithm {
            Algorithm::Sarsa => {
                let next = match (next, &t.next_action) {
                    (None, _) => None,
                    (Some(s), Some(Action::Crisp(a))) => Some((s, *a)),
                    (Some(_), Some(Action::Local(_))) => {
                        return Err(RlError::ActionMismatch(
                            "a crisp algorithm needs Action::Crisp".into(),
                        ));
                    }
                    (Some(_), None) => return Err(RlError::MissingNextAction),
                };
                let delta = sarsa_td_error(&self.q, state, action, t.reward, next, gamma)?;
                apply_step(&mut self.q, state, action, alpha, delta)?;
                Ok(delta)
            }
            Algorithm::ExpectedSarsa => {
                let delta = match next {
                    Some(s) => {
                        self.policy_in(s)?;
                        let next = Some((s, self.scratch.as_slice()));
                        expected_sarsa_td_error(&self.q, state, action, t.reward, next, gamma)?
                    }
                    None => expected_sarsa_td_error(&self.q, state, action, t.reward, None, gamma)?,
                };
                apply_step(&mut self.q, state, action, alpha, delta)?;
                Ok(delta)
            }
            Algorithm::DoubleQ => self.learn_double(state, action, t.reward, next, gamma),
            Algorithm::QLearning | Algorithm::FuzzyQ => {
                let delta = q_learning_td_error(&self.q, state, action, t.reward, next, gamma)?;
                match self.config.traces {
                    Traces::None => apply_step(&mut self.q, state, action, alpha, delta)?,
                    Traces::Watkins { lambda } => {
                        self.apply_traced(state, action, delta, gamma * lambda, next.is_none())?
                    }
                }
                Ok(delta)
            }
        }
    }

    /// Watkins's Q(lambda) step: the visited entry's trace is replaced by 1, every traced entry moves by
    /// `alpha(visits) * delta * e`, then the traces decay by `decay` (= gamma^k lambda), or vanish at
    /// a terminal transition. Only the visited entry counts a visit. On error nothing changes.
    fn apply_traced(
        &mut self,
        state: usize,
        action: usize,
        delta: f64,
        decay: f64,
        terminal: bool,
    ) -> Result<()> {
        self.traces.replace(state, action);
        let (alpha, episodes, steps) = (self.config.alpha, self.stats.episodes, self.stats.steps);
        let q = &self.q;
        let step_of = |s: usize, a: usize, e: f64| {
            alpha.value(episodes, steps, q.visits_of(s, a)) * delta * e
        };
        for (s, a, e) in self.traces.iter() {
            if !(q.value_of(s, a) + step_of(s, a, e)).is_finite() {
                return Err(RlError::NonFiniteUpdate { td_error: delta });
            }
        }
        let steps_now: Vec<(usize, usize, f64)> = self
            .traces
            .iter()
            .map(|(s, a, e)| (s, a, step_of(s, a, e)))
            .collect();
        for (s, a, step) in steps_now {
            if (s, a) == (state, action) {
                self.q.add_checked(s, a, step);
            } else {
                self.q.add_unvisited(s, a, step);
            }
        }
        if terminal {
            self.traces.clear();
        } else {
            self.traces.decay(decay);
        }
        Ok(())
    }

    /// The eligibility traces (Watkins's Q(lambda)): `(state, action, trace)` in insertion order.
    pub fn traces(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        self.traces.iter()
    }

    fn learn_double(
        &mut self,
        state: usize,
        action: usize,
        reward: f64,
        next: Option<usize>,
        gamma: f64,
    ) -> Result<f64> {
        let Some(b) = self.q_b.as_mut() else {
            return Err(RlError::Corrupt(
                "double Q-learning without its second table".into(),
            ));
        };
        // Draw before updating so that a rejected transition does not consume the coin either.
        let mut coin = self.rng.clone();
        let update_a = coin.random::<bool>();
        let (update, evaluate) = if update_a {
            (&mut self.q, &*b)
        } else {
            (b, &self.q)
        };
        let visits = update.visits_of(state, action);
        let alpha = self
            .config
            .alpha
            .value(self.stats.episodes, self.stats.steps, visits);
        let delta = double_q_update(update, evaluate, state, action, reward, next, alpha, gamma)?;
        self.rng = coin;
        Ok(delta)
    }

    fn learn_fuzzy(&mut self, t: &Transition, gamma: f64) -> Result<f64> {
        let uniform;
        let local = match &t.action {
            Action::Local(u) => u.as_slice(),
            Action::Crisp(a) => {
                uniform = vec![*a; t.state.len()];
                uniform.as_slice()
            }
        };
        let next = (!t.terminal).then_some(&t.next_state);
        let (alpha, episodes, steps) = (self.config.alpha, self.stats.episodes, self.stats.steps);
        fuzzy_q_update_with(
            &mut self.q,
            &t.state,
            local,
            t.reward,
            next,
            gamma,
            |q, i, a| alpha.value(episodes, steps, q.visits_of(i, a)),
        )
    }

    fn record(&mut self, reward: f64, delta: f64) {
        let stats = &mut self.stats;
        stats.steps += 1;
        stats.episode_steps += 1;
        stats.episode_return += reward;
        stats.td_error.push(delta);
        stats.episode_td_error.push(delta);
    }

    /// The exploration rule's current parameter (epsilon or temperature) in the already-checked state
    /// `state`; 0 for rules without one.
    fn exploration_parameter(&self, state: usize) -> f64 {
        self.config
            .exploration
            .parameter(
                self.stats.episodes,
                self.stats.steps,
                self.state_visits_of(state),
            )
            .unwrap_or(0.0)
    }

    /// Exploration-rule choice in the already-checked state `state`.
    fn select_in<R: Rng + ?Sized>(&mut self, state: usize, rng: &mut R) -> Result<usize> {
        let parameter = self.exploration_parameter(state);
        let exploration = self.config.exploration;
        match &self.q_b {
            Some(b) => {
                // The mean keeps the temperature in the unit of Q.
                let sums = self.q.row_of(state).iter().zip(b.row_of(state));
                for (out, (x, y)) in self.scratch.iter_mut().zip(sums) {
                    *out = 0.5 * (x + y);
                }
                exploration.select(&self.scratch, parameter, rng)
            }
            None => exploration.select(self.q.row_of(state), parameter, rng),
        }
    }

    /// Greedy action in the already-checked state `state` (sum of both tables for double Q).
    fn greedy_in(&self, state: usize) -> usize {
        match &self.q_b {
            Some(b) => {
                let sums = self.q.row_of(state).iter().zip(b.row_of(state));
                let mut best = (0, f64::NEG_INFINITY);
                for (a, (x, y)) in sums.enumerate() {
                    if x + y > best.1 {
                        best = (a, x + y);
                    }
                }
                best.0
            }
            None => greedy_index(self.q.row_of(state)),
        }
    }

    /// Writes the exploration policy of the already-checked state `state` into the scratch row.
    fn policy_in(&mut self, state: usize) -> Result<()> {
        let parameter = self.exploration_parameter(state);
        self.config
            .exploration
            .probabilities(self.q.row_of(state), parameter, &mut self.scratch)
    }
}
