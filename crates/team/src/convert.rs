//! The one place where the simulator's types meet the agents' generic ones: a robot's
//! number in its team and the agents' robot id.

use hymas_sim::{RobotId, Team};

/// The agents' id of robot `number` (the runtime of one team knows no colours).
pub fn agent_id(number: u8) -> hymas_agents::RobotId {
    hymas_agents::RobotId(u32::from(number))
}

/// The robot of `team` that the agents of that team call `id`.
pub fn player_id(team: Team, id: hymas_agents::RobotId) -> RobotId {
    RobotId::new(team, id.0 as u8)
}

/// A sim pose as an agents pose.
pub fn to_agents(p: hymas_sim::Pose) -> hymas_agents::Pose {
    hymas_agents::Pose::new(p.x, p.y, p.theta)
}

/// An agents pose as a sim pose.
pub fn to_sim(p: hymas_agents::Pose) -> hymas_sim::Pose {
    hymas_sim::Pose::new(p.x, p.y, p.theta)
}
