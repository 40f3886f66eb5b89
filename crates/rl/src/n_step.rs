//! n-step returns (Sutton & Barto 2018, section 7.1) over decisions that may themselves span several
//! primitive steps.
//!
//! [`NStepBuffer`] keeps the last `n` decisions and, once it holds `n`, emits a [`Transition`] for the
//! oldest whose reward is `R_t + g^(k_t) R_(t+1) + ... ` over the `n` decisions (each `R` already a
//! per-step discounted hold reward) and whose duration is the sum of their durations, so the learner
//! bootstraps with `gamma^(k_t + ... + k_(t+n-1))` on the state reached after the `n`-th. At the end of an
//! episode [`NStepBuffer::flush`] emits the remaining, shorter returns. With `n = 1` every transition
//! passes through unchanged.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::action::Action;
use crate::activation::Activation;
use crate::error::{Result, RlError, check_range};
use crate::semi_markov::discount_over;
use crate::transition::Transition;

/// One decision waiting for its n-step return.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Pending {
    state: Activation,
    action: Action,
    reward: f64,
    duration: u32,
}

/// Decisions room is made for up front; a larger `n` (up to a whole episode) grows the buffer as
/// decisions arrive instead of reserving `n` slots at once.
const PREALLOCATED: usize = 64;

/// The last `n` decisions of an episode, turned into n-step transitions.
///
/// Deserialisation checks the buffer as [`NStepBuffer::new`] and [`NStepBuffer::push`] would, and
/// rejects anything else with [`RlError::Corrupt`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "NStepBufferData")]
pub struct NStepBuffer {
    n: usize,
    pending: VecDeque<Pending>,
}

/// The serialised form of an [`NStepBuffer`], validated on the way back in.
#[derive(Deserialize)]
struct NStepBufferData {
    n: usize,
    pending: VecDeque<Pending>,
}

impl TryFrom<NStepBufferData> for NStepBuffer {
    type Error = RlError;

    fn try_from(data: NStepBufferData) -> Result<Self> {
        // `push` emits once `n` decisions wait, so at rest fewer than `n` do.
        if data.n == 0 || data.pending.len() >= data.n {
            return Err(RlError::Corrupt(format!(
                "n-step buffer of n = {} holding {} decisions",
                data.n,
                data.pending.len()
            )));
        }
        if let Some(p) = data
            .pending
            .iter()
            .find(|p| !p.reward.is_finite() || p.duration == 0)
        {
            return Err(RlError::Corrupt(format!(
                "n-step decision with reward {} and duration {}",
                p.reward, p.duration
            )));
        }
        Ok(Self {
            n: data.n,
            pending: data.pending,
        })
    }
}

impl NStepBuffer {
    /// A buffer of `n >= 1` decisions.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`] for `n == 0`.
    pub fn new(n: usize) -> Result<Self> {
        if n == 0 {
            return Err(RlError::InvalidParameter {
                name: "n",
                value: 0.0,
                reason: "an n-step return needs n >= 1",
            });
        }
        Ok(Self {
            n,
            pending: VecDeque::with_capacity(n.min(PREALLOCATED)),
        })
    }

    /// Decisions per return.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Decisions waiting.
    pub fn len(&self) -> usize {
        self.pending.len()
    }

    /// True when no decision waits.
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// Records a decision (`state`, `action`, its hold reward and duration) that led to `next_state`;
    /// returns the n-step transition of the oldest decision once `n` are waiting. `gamma` is the
    /// per-step discount. A `terminal` next state flushes the whole buffer: use [`Self::flush`] then.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`] for a non-finite reward, a zero duration or gamma outside `[0, 1]`;
    /// [`RlError::NonFiniteUpdate`] if the n-step return overflows. On error nothing changes.
    pub fn push(
        &mut self,
        state: Activation,
        action: Action,
        reward: f64,
        duration: u32,
        next_state: &Activation,
        gamma: f64,
    ) -> Result<Option<Transition>> {
        check_range("reward", reward, f64::MIN, f64::MAX, "must be finite")?;
        discount_over(gamma, duration)?;
        self.pending.push_back(Pending {
            state,
            action,
            reward,
            duration,
        });
        if self.pending.len() < self.n {
            return Ok(None);
        }
        match self.return_from(0, next_state, false, gamma) {
            Ok(transition) => {
                self.pending.pop_front();
                Ok(Some(transition))
            }
            Err(e) => {
                self.pending.pop_back();
                Err(e)
            }
        }
    }

    /// Ends the episode at `last_state`: the transitions of every waiting decision, oldest first, each
    /// with the return up to the end (terminal when `terminal`, else bootstrapping on `last_state`).
    ///
    /// # Errors
    /// As [`Self::push`]. On error nothing changes.
    pub fn flush(
        &mut self,
        last_state: &Activation,
        terminal: bool,
        gamma: f64,
    ) -> Result<Vec<Transition>> {
        let out = (0..self.pending.len())
            .map(|start| self.return_from(start, last_state, terminal, gamma))
            .collect::<Result<Vec<_>>>()?;
        self.pending.clear();
        Ok(out)
    }

    /// Forgets every waiting decision (an aborted episode).
    pub fn clear(&mut self) {
        self.pending.clear();
    }

    /// The transition of waiting decision `start` with the return over it and every later one.
    fn return_from(
        &self,
        start: usize,
        next_state: &Activation,
        terminal: bool,
        gamma: f64,
    ) -> Result<Transition> {
        let mut reward = 0.0;
        let mut discount = 1.0;
        let mut duration: u32 = 0;
        for p in self.pending.range(start..) {
            reward += discount * p.reward;
            discount *= discount_over(gamma, p.duration)?;
            duration = duration.saturating_add(p.duration);
        }
        // Finite rewards can still sum past f64::MAX; the learner would refuse the transition.
        if !reward.is_finite() {
            return Err(RlError::NonFiniteUpdate { td_error: reward });
        }
        let oldest = &self.pending[start];
        Ok(Transition::new(
            oldest.state.clone(),
            oldest.action.clone(),
            reward,
            next_state.clone(),
            terminal,
        )
        .with_duration(duration))
    }
}
