//! Sutton & Barto's cliff walking (*Reinforcement Learning: An Introduction*, 2nd ed., Example 6.6):
//! the textbook grid on which Q-learning and SARSA part ways, for testing and teaching tabular learners.

use crate::RlError;

/// One move in a grid world: the cell it lands on, what it pays, and whether the episode ends there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridStep {
    /// The state (cell index) after the move.
    pub next: usize,
    /// The move's reward.
    pub reward: f64,
    /// Whether the move ends the episode.
    pub terminal: bool,
}

/// The cliff-walking grid: 4 rows x 12 columns, cells numbered row-major from the top-left corner
/// (row 0 is the top). The start is the bottom-left cell and the goal the bottom-right one; the cells of
/// the bottom row between them are the cliff.
///
/// Every move costs 1. A move into the cliff costs 100 and puts the walker back on the start without
/// ending the episode; only reaching the goal does. A move off the grid leaves the walker where it is.
/// The shortest path hugs the cliff edge: up, eleven times right, down ([`CliffWalking::OPTIMAL_STEPS`]).
///
/// ```
/// use rl::{CliffWalking as Cliff, GridStep};
///
/// // Right from the start is the cliff: -100, and back to the start.
/// let fall = Cliff::step(Cliff::START, Cliff::RIGHT)?;
/// assert_eq!(fall, GridStep { next: Cliff::START, reward: -100.0, terminal: false });
///
/// // Along the edge: up, 11 x right, down.
/// let path = [Cliff::UP].into_iter().chain([Cliff::RIGHT; 11]).chain([Cliff::DOWN]);
/// let (mut state, mut total) = (Cliff::START, 0.0);
/// for action in path {
///     let step = Cliff::step(state, action)?;
///     (state, total) = (step.next, total + step.reward);
/// }
/// assert_eq!((state, total), (Cliff::GOAL, -13.0));
/// # Ok::<(), rl::RlError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CliffWalking;

impl CliffWalking {
    /// Rows of the grid.
    pub const ROWS: usize = 4;
    /// Columns of the grid.
    pub const COLS: usize = 12;
    /// States (cells).
    pub const STATES: usize = Self::ROWS * Self::COLS;
    /// Actions: [`UP`](Self::UP), [`RIGHT`](Self::RIGHT), [`DOWN`](Self::DOWN), [`LEFT`](Self::LEFT).
    pub const ACTIONS: usize = 4;
    /// Action 0: one row up.
    pub const UP: usize = 0;
    /// Action 1: one column right.
    pub const RIGHT: usize = 1;
    /// Action 2: one row down.
    pub const DOWN: usize = 2;
    /// Action 3: one column left.
    pub const LEFT: usize = 3;
    /// The bottom-left cell.
    pub const START: usize = (Self::ROWS - 1) * Self::COLS;
    /// The bottom-right cell.
    pub const GOAL: usize = Self::STATES - 1;
    /// Moves of the shortest path from the start to the goal.
    pub const OPTIMAL_STEPS: usize = 13;
    /// Reward of every move that does not fall.
    pub const STEP_REWARD: f64 = -1.0;
    /// Reward of a move into the cliff.
    pub const CLIFF_REWARD: f64 = -100.0;

    /// Whether `state` is a cliff cell (the bottom row between the start and the goal).
    pub fn is_cliff(state: usize) -> bool {
        state > Self::START && state < Self::GOAL
    }

    /// The move `action` from `state`.
    ///
    /// # Errors
    /// [`RlError::StateOutOfRange`] for `state >= STATES`, [`RlError::ActionOutOfRange`] for
    /// `action >= ACTIONS`.
    pub fn step(state: usize, action: usize) -> Result<GridStep, RlError> {
        if state >= Self::STATES {
            return Err(RlError::StateOutOfRange {
                index: state,
                states: Self::STATES,
            });
        }
        let (row, col) = (state / Self::COLS, state % Self::COLS);
        let (row, col) = match action {
            Self::UP => (row.saturating_sub(1), col),
            Self::RIGHT => (row, (col + 1).min(Self::COLS - 1)),
            Self::DOWN => ((row + 1).min(Self::ROWS - 1), col),
            Self::LEFT => (row, col.saturating_sub(1)),
            _ => {
                return Err(RlError::ActionOutOfRange {
                    index: action,
                    actions: Self::ACTIONS,
                });
            }
        };
        let next = row * Self::COLS + col;
        Ok(if Self::is_cliff(next) {
            GridStep {
                next: Self::START,
                reward: Self::CLIFF_REWARD,
                terminal: false,
            }
        } else {
            GridStep {
                next,
                reward: Self::STEP_REWARD,
                terminal: next == Self::GOAL,
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::CliffWalking as Cliff;
    use super::*;

    #[test]
    fn walls_keep_the_walker_in_place() {
        let top_left = 0;
        assert_eq!(Cliff::step(top_left, Cliff::UP).unwrap().next, top_left);
        assert_eq!(Cliff::step(top_left, Cliff::LEFT).unwrap().next, top_left);
        let top_right = Cliff::COLS - 1;
        assert_eq!(
            Cliff::step(top_right, Cliff::RIGHT).unwrap().next,
            top_right
        );
        assert_eq!(
            Cliff::step(Cliff::START, Cliff::LEFT).unwrap(),
            GridStep {
                next: Cliff::START,
                reward: -1.0,
                terminal: false
            }
        );
        assert_eq!(
            Cliff::step(Cliff::START, Cliff::DOWN).unwrap().next,
            Cliff::START
        );
    }

    #[test]
    fn every_cliff_cell_sends_the_walker_back_to_the_start() {
        let cliff: Vec<usize> = (0..Cliff::STATES).filter(|&s| Cliff::is_cliff(s)).collect();
        assert_eq!(cliff.len(), Cliff::COLS - 2);
        for cell in cliff {
            let step = Cliff::step(cell - Cliff::COLS, Cliff::DOWN).unwrap();
            assert_eq!(
                (step.next, step.reward, step.terminal),
                (Cliff::START, -100.0, false)
            );
        }
    }

    #[test]
    fn only_the_goal_ends_an_episode() {
        let above_goal = Cliff::GOAL - Cliff::COLS;
        let step = Cliff::step(above_goal, Cliff::DOWN).unwrap();
        assert_eq!(
            (step.next, step.reward, step.terminal),
            (Cliff::GOAL, -1.0, true)
        );
        // The walker is never on a cliff cell (a fall puts it back on the start).
        let terminal_moves = (0..Cliff::STATES)
            .filter(|&s| !Cliff::is_cliff(s))
            .flat_map(|s| (0..Cliff::ACTIONS).map(move |a| Cliff::step(s, a).unwrap()))
            .filter(|step| step.terminal)
            .count();
        // Down from above the goal, and the goal's own moves that stay on it (down and right).
        assert_eq!(terminal_moves, 3);
    }

    #[test]
    fn bad_indices_are_typed_errors() {
        assert!(matches!(
            Cliff::step(Cliff::STATES, Cliff::UP),
            Err(RlError::StateOutOfRange {
                index: 48,
                states: 48
            })
        ));
        assert!(matches!(
            Cliff::step(Cliff::START, 4),
            Err(RlError::ActionOutOfRange {
                index: 4,
                actions: 4
            })
        ));
    }
}
