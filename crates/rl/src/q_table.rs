//! Dense action-value table with visit counts.

use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError};
use crate::selection::greedy_index;

/// Largest number of entries (states x actions) a table may hold: 2^32 f64 values, i.e. 32 GiB.
pub const MAX_TABLE_ENTRIES: usize = 1 << 32;

/// A dense `states x actions` table of action values `Q(s, a)` (f64, row-major) with a count of how many
/// times each `(s, a)` entry was updated.
///
/// Every accessor checks its indices and returns [`RlError::StateOutOfRange`] /
/// [`RlError::ActionOutOfRange`] instead of panicking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "QTableData")]
pub struct QTable {
    states: usize,
    actions: usize,
    values: Vec<f64>,
    visits: Vec<u64>,
}

/// The serialised form of a [`QTable`], validated on the way back in.
#[derive(Deserialize)]
struct QTableData {
    states: usize,
    actions: usize,
    values: Vec<f64>,
    visits: Vec<u64>,
}

impl TryFrom<QTableData> for QTable {
    type Error = RlError;

    fn try_from(data: QTableData) -> Result<Self> {
        let entries = check_shape(data.states, data.actions)?;
        if data.values.len() != entries || data.visits.len() != entries {
            return Err(RlError::Corrupt(format!(
                "table of {} x {} holds {} values and {} visit counts",
                data.states,
                data.actions,
                data.values.len(),
                data.visits.len()
            )));
        }
        if let Some(bad) = data.values.iter().find(|v| !v.is_finite()) {
            return Err(RlError::Corrupt(format!("non-finite table value {bad}")));
        }
        Ok(Self {
            states: data.states,
            actions: data.actions,
            values: data.values,
            visits: data.visits,
        })
    }
}

/// Checks a table shape and returns its number of entries.
pub(crate) fn check_shape(states: usize, actions: usize) -> Result<usize> {
    if states == 0 || actions == 0 {
        return Err(RlError::InvalidShape {
            states,
            actions,
            reason: "states and actions must be at least 1",
        });
    }
    match states.checked_mul(actions) {
        Some(entries) if entries <= MAX_TABLE_ENTRIES => Ok(entries),
        _ => Err(RlError::InvalidShape {
            states,
            actions,
            reason: "more than MAX_TABLE_ENTRIES entries",
        }),
    }
}

impl QTable {
    /// A table of zeros.
    ///
    /// # Errors
    /// [`RlError::InvalidShape`] if `states` or `actions` is 0 or the table would exceed
    /// [`MAX_TABLE_ENTRIES`].
    pub fn new(states: usize, actions: usize) -> Result<Self> {
        Self::filled(states, actions, 0.0)
    }

    /// A table with every entry set to `initial` (optimistic initial values encourage exploration).
    ///
    /// # Errors
    /// As [`QTable::new`], plus [`RlError::InvalidParameter`] if `initial` is not finite.
    pub fn filled(states: usize, actions: usize, initial: f64) -> Result<Self> {
        let entries = check_shape(states, actions)?;
        crate::error::check_range("initial_q", initial, f64::MIN, f64::MAX, "must be finite")?;
        Ok(Self {
            states,
            actions,
            values: vec![initial; entries],
            visits: vec![0; entries],
        })
    }

    /// Number of states (rows).
    pub fn states(&self) -> usize {
        self.states
    }

    /// Number of actions (columns).
    pub fn actions(&self) -> usize {
        self.actions
    }

    /// `Q(state, action)`.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`] / [`RlError::ActionOutOfRange`].
    pub fn get(&self, state: usize, action: usize) -> Result<f64> {
        Ok(self.values[self.entry(state, action)?])
    }

    /// Sets `Q(state, action)`; does not count as a visit.
    ///
    /// # Errors
    /// Index errors as [`QTable::get`], [`RlError::InvalidParameter`] if `value` is not finite.
    pub fn set(&mut self, state: usize, action: usize, value: f64) -> Result<()> {
        let entry = self.entry(state, action)?;
        crate::error::check_range("q value", value, f64::MIN, f64::MAX, "must be finite")?;
        self.values[entry] = value;
        Ok(())
    }

    /// The action values of `state`, indexed by action.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn row(&self, state: usize) -> Result<&[f64]> {
        self.check_state(state)?;
        Ok(self.row_of(state))
    }

    /// How many times `(state, action)` has been updated.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`] / [`RlError::ActionOutOfRange`].
    pub fn visits(&self, state: usize, action: usize) -> Result<u64> {
        Ok(self.visits[self.entry(state, action)?])
    }

    /// How many updates touched `state`, over all actions.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn state_visits(&self, state: usize) -> Result<u64> {
        self.check_state(state)?;
        Ok(self.state_visits_of(state))
    }

    /// Total number of updates over the whole table.
    pub fn total_visits(&self) -> u64 {
        saturating_sum(&self.visits)
    }

    /// The greedy action of `state`: the largest value, ties broken toward the lowest action index.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn greedy(&self, state: usize) -> Result<usize> {
        Ok(greedy_index(self.row(state)?))
    }

    /// `max_a Q(state, a)`.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn max_value(&self, state: usize) -> Result<f64> {
        self.check_state(state)?;
        Ok(self.max_of(state))
    }

    /// All values, row-major (`values()[s * actions + a]`).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// All visit counts, row-major like [`QTable::values`].
    pub fn visit_counts(&self) -> &[u64] {
        &self.visits
    }

    /// Adds `step` to `Q(state, action)` and counts one visit.
    ///
    /// # Errors
    /// Index errors as [`QTable::get`]; [`RlError::NonFiniteUpdate`] (table unchanged) if the new value
    /// would not be finite.
    pub fn add(&mut self, state: usize, action: usize, step: f64) -> Result<()> {
        self.entry(state, action)?;
        if !(self.value_of(state, action) + step).is_finite() {
            return Err(RlError::NonFiniteUpdate { td_error: step });
        }
        self.add_checked(state, action, step);
        Ok(())
    }

    /// Checks a state index.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`].
    pub fn check_state(&self, state: usize) -> Result<()> {
        if state < self.states {
            Ok(())
        } else {
            Err(RlError::StateOutOfRange {
                index: state,
                states: self.states,
            })
        }
    }

    /// Checks an action index.
    ///
    /// # Errors
    /// [`RlError::ActionOutOfRange`].
    pub fn check_action(&self, action: usize) -> Result<()> {
        if action < self.actions {
            Ok(())
        } else {
            Err(RlError::ActionOutOfRange {
                index: action,
                actions: self.actions,
            })
        }
    }

    fn entry(&self, state: usize, action: usize) -> Result<usize> {
        self.check_state(state)?;
        self.check_action(action)?;
        Ok(state * self.actions + action)
    }

    /// Row of an already-checked state.
    pub(crate) fn row_of(&self, state: usize) -> &[f64] {
        let start = state * self.actions;
        &self.values[start..start + self.actions]
    }

    /// `max_a Q(state, a)` of an already-checked state.
    pub(crate) fn max_of(&self, state: usize) -> f64 {
        // Values are finite, so a plain comparison (one `maxsd`) replaces `f64::max`'s NaN handling.
        let larger = |x: f64, y: f64| if x > y { x } else { y };
        let row = self.row_of(state);
        // The paper's 5 actions get a fixed-size tree: no loop overhead, shorter dependency chain
        // (`V(x')` of fuzzy Q-learning reads one row maximum per active state).
        if let [a, b, c, d, e] = *row {
            return larger(larger(larger(a, b), larger(c, d)), e);
        }
        let mut max = row[0];
        for &v in &row[1..] {
            max = larger(max, v);
        }
        max
    }

    /// Value of an already-checked entry.
    pub(crate) fn value_of(&self, state: usize, action: usize) -> f64 {
        self.values[state * self.actions + action]
    }

    /// Visit count of an already-checked entry.
    pub(crate) fn visits_of(&self, state: usize, action: usize) -> u64 {
        self.visits[state * self.actions + action]
    }

    /// Visit count of an already-checked state.
    pub(crate) fn state_visits_of(&self, state: usize) -> u64 {
        let start = state * self.actions;
        saturating_sum(&self.visits[start..start + self.actions])
    }

    /// Adds `step` to an already-checked entry whose result is known to be finite, counting a visit.
    pub(crate) fn add_checked(&mut self, state: usize, action: usize, step: f64) {
        let entry = state * self.actions + action;
        // Skipping a zero step keeps the entry's bits (e.g. -0.0) untouched when alpha = 0.
        if step != 0.0 {
            self.values[entry] += step;
        }
        self.visits[entry] = self.visits[entry].saturating_add(1);
    }
}

impl QTable {
    /// Adds `step` to an already-checked entry without counting a visit (eligibility-trace updates of
    /// entries other than the one visited).
    pub(crate) fn add_unvisited(&mut self, state: usize, action: usize, step: f64) {
        if step != 0.0 {
            self.values[state * self.actions + action] += step;
        }
    }
}

fn saturating_sum(counts: &[u64]) -> u64 {
    counts.iter().fold(0u64, |acc, &n| acc.saturating_add(n))
}
