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

/// Sutton & Barto's cliff walking (*Reinforcement Learning: An Introduction*, 2nd ed., Example 6.6).
///
/// A 4 x 12 grid, row 0 at the top; the start is the bottom-left cell and the goal the bottom-right one,
/// with the cliff between them. Every move costs 1; a move into the cliff costs 100 and puts the agent
/// back on the start without ending the episode; a move off the grid leaves it in place. The shortest
/// path hugs the cliff edge: up, 11 times right, down, 13 steps.
pub mod cliff {
    /// Rows of the grid.
    pub const ROWS: usize = 4;
    /// Columns of the grid.
    pub const COLS: usize = 12;
    /// States (cells), row-major.
    pub const STATES: usize = ROWS * COLS;
    /// Actions: up, right, down, left.
    pub const ACTIONS: usize = 4;
    /// The bottom-left cell.
    pub const START: usize = (ROWS - 1) * COLS;
    /// The bottom-right cell.
    pub const GOAL: usize = ROWS * COLS - 1;
    /// Length of the shortest path from start to goal.
    pub const OPTIMAL_STEPS: usize = 13;

    /// True for the cells of the bottom row between start and goal.
    pub fn is_cliff(state: usize) -> bool {
        state > START && state < GOAL
    }

    /// `(next state, reward, terminal)` of `action` in `state`.
    pub fn step(state: usize, action: usize) -> (usize, f64, bool) {
        let (row, col) = (state / COLS, state % COLS);
        let (row, col) = match action {
            0 => (row.saturating_sub(1), col),
            1 => (row, (col + 1).min(COLS - 1)),
            2 => ((row + 1).min(ROWS - 1), col),
            _ => (row, col.saturating_sub(1)),
        };
        let next = row * COLS + col;
        if is_cliff(next) {
            (START, -100.0, false)
        } else {
            (next, -1.0, next == GOAL)
        }
    }
}
