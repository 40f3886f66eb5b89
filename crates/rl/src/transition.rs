//! One step of experience.

use serde::{Deserialize, Serialize};

use crate::action::Action;
use crate::activation::Activation;

/// One step of experience `(x, U, r, x')` handed to [`Learner::learn`](crate::Learner::learn).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    /// State in which the action was taken.
    pub state: Activation,
    /// The action taken (as returned by `act`, or chosen by the caller).
    pub action: Action,
    /// Reward received for the step (any finite value).
    pub reward: f64,
    /// State reached.
    pub next_state: Activation,
    /// `true` if `next_state` ends the episode (win, loss): no bootstrapping from it. A time limit is
    /// *not* terminal: pass `false` and call `end_episode`.
    pub terminal: bool,
    /// The action that will be taken in `next_state`; required by SARSA for non-terminal steps, ignored
    /// by the other algorithms.
    pub next_action: Option<Action>,
    /// Primitive time steps the transition spans, `>= 1` (default 1). A decision held for `k` steps is
    /// one semi-Markov transition: its `reward` is the reward summed over the hold with per-step
    /// discount (see [`HoldReturn`](crate::HoldReturn)) and the learner bootstraps with `gamma^k`.
    #[serde(default = "one_step")]
    pub duration: u32,
}

fn one_step() -> u32 {
    1
}

impl Transition {
    /// A transition without a next action (everything but SARSA).
    pub fn new(
        state: Activation,
        action: Action,
        reward: f64,
        next_state: Activation,
        terminal: bool,
    ) -> Self {
        Self {
            state,
            action,
            reward,
            next_state,
            terminal,
            next_action: None,
            duration: 1,
        }
    }

    /// Sets the number of primitive steps the transition spans (semi-Markov decisions, n-step returns).
    pub fn with_duration(mut self, duration: u32) -> Self {
        self.duration = duration;
        self
    }

    /// Sets the next action (for SARSA).
    pub fn with_next_action(mut self, next_action: Action) -> Self {
        self.next_action = Some(next_action);
        self
    }
}
