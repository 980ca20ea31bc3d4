//! The one place where the simulator's ids meet the agents' generic ones: a player (team
//! and number) and the agents' robot id, which names no team. Poses are one type for both
//! (`hymas_geom::Pose`).

use hymas_sim::{PlayerId, Team};

/// The agents' id of robot `number` (the runtime of one team knows no colours).
pub fn agent_id(number: u8) -> hymas_agents::RobotId {
    hymas_agents::RobotId(u32::from(number))
}

/// The robot of `team` that the agents of that team call `id`.
pub fn player_id(team: Team, id: hymas_agents::RobotId) -> PlayerId {
    PlayerId::new(team, id.0 as u8)
}
