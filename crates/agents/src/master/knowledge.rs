//! The master's static knowledge of the team.

use hymas_roles::{AbilitySet, Matrix, Task};

use crate::id::RobotId;

/// Static knowledge: the ability set, every task the team knows (with requirement matrices
/// and priority tiers) and the robots known from the start with their ability matrices A_r
/// (one per task, in task order).
#[derive(Debug, Clone)]
pub struct TeamKnowledge {
    /// The ability set C.
    pub abilities: AbilitySet,
    /// The tasks (roles).
    pub tasks: Vec<Task>,
    /// Founding members: robot and A_r per task.
    pub members: Vec<(RobotId, Vec<Matrix>)>,
}
