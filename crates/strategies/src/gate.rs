//! Where the defender's gate is: the point the blocker's policy, the reward's shaping and the
//! match's observation measure from.

use crate::frame::Vec2;
use crate::game::GameConfig;

/// Centre of the defender's gate in a game (m, world frame): the arena's gate mouth.
pub fn gate_centre(game: &GameConfig) -> Vec2 {
    polo_sim::Arena::new(&game.world).gate_mouth_center()
}
