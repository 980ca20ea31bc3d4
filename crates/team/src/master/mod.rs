//! The master agent of Fig. 1 and its global knowledge base (Sec. 2, Sec. 3): the ability
//! set, the soccer [`Role`]s with their stage requirement matrices (eq. (3)), each robot
//! type's ability matrices (eq. (4)), the strategies and the [`SOCCER_RULES`] that choose
//! them, and f(rewd) and f(cost) ([`SoccerBenefit`]); and the roster that builds the
//! master and each robot's reasoning and actuator agents over a [`SharedView`](crate::perception::SharedView).

mod knowledge;
mod role;
mod roster;

pub use knowledge::{
    ABILITIES, ROLES, RoleSpec, SOCCER_RULES, SoccerBenefit, SoccerFacts, ability_matrices,
    ability_rows, attack_ability_matrices, attacker_ball_control_needed, robot_abilities,
    role_cost, role_spec, rules_from, soccer_abilities, soccer_rules, soccer_tasks,
};
pub use role::Role;
pub use roster::{master_agent, robot_agents, robot_agents_with, team_percepts};
