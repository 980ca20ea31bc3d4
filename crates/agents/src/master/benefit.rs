//! What a robot earns and costs by doing a task: the team's plug-in for eq. (5).

use hymas_geom::Pose;
use hymas_roles::Task;
use serde::Serialize;

use crate::id::RobotId;

/// What the master knows of a robot when it evaluates cost and reward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RobotView {
    /// The robot.
    pub id: RobotId,
    /// Its last reported pose.
    pub pose: Pose,
    /// Its last reported health in [0, 1].
    pub health: f64,
}

/// f(rewd) and f(cost) of eq. (5) for the team's robots; a team plugs its own in.
pub trait BenefitModel: Send {
    /// What `robot` earns by doing `task`; finite.
    fn reward(&self, robot: &RobotView, task: &Task) -> f64;
    /// What it costs `robot` to do `task`; finite.
    fn cost(&self, robot: &RobotView, task: &Task) -> f64;
}
