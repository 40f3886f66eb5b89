//! Small deterministic MDPs shared by the integration tests.
#![allow(dead_code)]

/// A corridor of `LEN` states. Action 0 moves left (staying at 0), action 1 moves right; stepping right
/// from the last state reaches the goal: reward 1 and the episode ends. Every other step costs
/// `STEP_COST`, so that left and right differ in value everywhere.
pub const LEN: usize = 5;
/// Reward of a non-goal step.
pub const STEP_COST: f64 = -0.05;
/// Discount of the known-answer tests.
pub const GAMMA: f64 = 0.9;

/// `(next state or None if terminal, reward)` of the corridor.
pub fn chain_step(state: usize, action: usize) -> (Option<usize>, f64) {
    match action {
        0 => (Some(state.saturating_sub(1)), STEP_COST),
        _ if state + 1 == LEN => (None, 1.0),
        _ => (Some(state + 1), STEP_COST),
    }
}

/// Q* of the corridor by value iteration, to convergence.
pub fn chain_q_star() -> Vec<[f64; 2]> {
    let mut q = vec![[0.0_f64; 2]; LEN];
    for _ in 0..10_000 {
        let previous = q.clone();
        for (s, row) in q.iter_mut().enumerate() {
            for (a, entry) in row.iter_mut().enumerate() {
                let (next, reward) = chain_step(s, a);
                let future = next.map_or(0.0, |n| previous[n][0].max(previous[n][1]));
                *entry = reward + GAMMA * future;
            }
        }
        if q == previous {
            break;
        }
    }
    q
}

/// V* of the corridor (max over actions of Q*).
pub fn chain_v_star() -> Vec<f64> {
    chain_q_star().iter().map(|r| r[0].max(r[1])).collect()
}
