//! The master's learning: the team's experience in its knowledge base, and the models it
//! learns from it. A team plugs its own [`Learning`] in; the master feeds it the reports of
//! the reasoning agents, shares every model it yields with all of them, and assigns roles
//! from the ability matrices it revises (Sec. 2 (3): the master's knowledge learned from
//! what the robots experienced).

use hymas_roles::Matrix;

use crate::id::RobotId;
use crate::message::{Experience, ModelUpdate};

/// What learns from the team's experience, inside the master.
pub trait Learning: Send {
    /// Takes in one report of `robot`'s reasoning agent.
    fn observe(&mut self, robot: RobotId, experience: &Experience);

    /// Called once every master cycle, after the cycle's messages: the model to share now,
    /// if one is due. A learner that trains in the background may block here until the
    /// model due at `cycle` is ready, so that a lockstep run stays reproducible.
    fn poll(&mut self, cycle: u64, time: f64) -> Option<ModelUpdate>;

    /// Called once every master cycle after [`Learning::poll`]: the members whose ability
    /// matrices (one per task, in the knowledge's task order) the experience has revised
    /// since the last call. The master assigns roles from them from then on.
    fn revised_abilities(&mut self) -> Vec<(RobotId, Vec<Matrix>)> {
        Vec::new()
    }
}
