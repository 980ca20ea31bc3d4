//! The team's agents, built one at a time: the master with the soccer knowledge, and each
//! robot's reasoning and actuator agents, over a [`SharedView`]. The in-process side builds
//! them all into one runtime; `hymas-net`'s processes build one or a few each.

use std::sync::Arc;

use hymas_agents::{
    ActuatorAgent, ActuatorConfig, Contact, ContactKind, MasterAgent, MasterConfig, Percept, Point,
    ReasoningAgent, ReasoningConfig, TeamKnowledge,
};
use hymas_geom::distance;
use hymas_sim::{Pose, RobotType, Team};

use crate::action::{DriveLimits, SoccerController};
use crate::convert::agent_id;
use crate::decision::SoccerPolicy;
use crate::error::Result;
use crate::master::{
    SoccerBenefit, SoccerFacts, ability_rows, attack_ability_matrices, soccer_abilities,
    soccer_tasks,
};
use crate::matches::TeamConfig;
use crate::perception::{SharedView, WorldModel};
use crate::planning::FieldPlanner;
use crate::shooting::ShotDecision;

/// The master agent of a team whose founding members are `members` (number, type), with
/// the knowledge `team` gives it: each member's type as claimed
/// ([`TeamConfig::believed_type`]), its ball control in attack
/// ([`TeamConfig::attacker_ball_control_of`]), and the strategies and rules of
/// [`TeamConfig::rule_book`].
///
/// # Errors
///
/// A robot type whose abilities do not fit the soccer tasks, or rules that do not read.
pub fn master_agent(
    members: &[(u8, RobotType)],
    config: MasterConfig,
    team: &TeamConfig,
    view: &SharedView,
) -> Result<MasterAgent> {
    let members = members
        .iter()
        .map(|(k, robot_type)| {
            let believed = team.believed_type(*k, robot_type);
            let attacking = team.attacker_ball_control_of(*k, robot_type);
            Ok((agent_id(*k), attack_ability_matrices(&believed, attacking)?))
        })
        .collect::<Result<Vec<_>>>()?;
    let knowledge = TeamKnowledge {
        abilities: soccer_abilities()?,
        tasks: soccer_tasks()?,
        members,
    };
    let master = MasterAgent::new(
        knowledge,
        team.rule_book()?,
        config,
        Box::new(SoccerBenefit::new(view.clone())),
    )?
    .with_fact_source(Box::new(SoccerFacts::new(view.clone())));
    Ok(master)
}

/// Robot `number`'s reasoning agent (a `candidate` asks the master to join) and actuator
/// agent; its attacker shoots with `shot` within `shooting_range` (m) of the goal.
///
/// # Errors
///
/// A robot type the agents refuse (a size or speed out of range).
pub fn robot_agents(
    number: u8,
    robot_type: &RobotType,
    view: &SharedView,
    (shot, shooting_range): (&Arc<dyn ShotDecision>, f64),
    candidate: bool,
) -> Result<(ReasoningAgent, ActuatorAgent)> {
    let policy =
        SoccerPolicy::new(view.clone(), number, shot.clone()).with_shooting_range(shooting_range);
    robot_agents_with(number, robot_type, view, policy, candidate)
}

/// [`robot_agents`] with the decision level `policy`.
///
/// # Errors
///
/// A robot type the agents refuse (a size or speed out of range).
pub fn robot_agents_with(
    number: u8,
    robot_type: &RobotType,
    view: &SharedView,
    policy: SoccerPolicy,
    candidate: bool,
) -> Result<(ReasoningAgent, ActuatorAgent)> {
    let robot = agent_id(number);
    let limits = DriveLimits::of(robot_type);
    let radius = robot_type.size / 2.0 * std::f64::consts::SQRT_2;
    let reasoning_config = ReasoningConfig {
        radius,
        // Soccer robots cross a metre in a second: look 0.6 s ahead, not the default 2 s,
        // or every teammate's path conflicts with every other.
        horizon: 0.6,
        ..ReasoningConfig::default()
    };
    let mut reasoning = ReasoningAgent::new(
        robot,
        reasoning_config,
        Box::new(policy),
        Box::new(FieldPlanner::new(view.clone(), number)),
    )?;
    if candidate {
        reasoning = reasoning.as_candidate(ability_rows(robot_type));
    }
    let actuator_config = ActuatorConfig {
        radius,
        track: robot_type.track_width,
        max_wheel_speed: robot_type.max_wheel_speed,
        // Walls: the ball is often against one and must still be played.
        reflex_walls: false,
        reflex_robots: true,
        reflex_time: 0.08,
        reflex_margin: 0.005,
        ..ActuatorConfig::default()
    };
    let actuator = ActuatorAgent::new(
        robot,
        actuator_config,
        Box::new(SoccerController { limits }),
    )?;
    Ok((reasoning, actuator))
}

/// What each robot of `team` senses, from the world model: its pose, and the teammates
/// within 0.3 m as contacts. (number, percept), by number.
pub fn team_percepts(model: &WorldModel, team: Team) -> Vec<(u8, Percept)> {
    let mates: Vec<(u8, Pose)> = model
        .robots()
        .filter(|(id, _)| id.team == team)
        .map(|(id, e)| (id.number, e.pose))
        .collect();
    mates
        .iter()
        .map(|&(k, pose)| {
            let contacts = mates
                .iter()
                .filter(|(j, p)| *j != k && distance(p.position(), pose.position()) < 0.3)
                .map(|&(j, p)| Contact {
                    point: Point::new(p.x, p.y),
                    radius: 0.05,
                    kind: ContactKind::Robot(agent_id(j)),
                })
                .collect();
            (k, Percept { pose, contacts })
        })
        .collect()
}
