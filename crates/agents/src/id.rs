//! Who is who on the bus: robots, agents and recipients.

use serde::{Deserialize, Serialize};

/// A robot's number, unique in a team. A robot is a reasoning agent plus an actuator agent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct RobotId(pub u32);

impl std::fmt::Display for RobotId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "r{}", self.0)
    }
}

/// The three kinds of agent of Fig. 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AgentKind {
    /// The team's master agent (global knowledge, roles).
    Master,
    /// A robot's reasoning agent (dynamic knowledge, reasoning, path planning).
    Reasoning,
    /// A robot's actuator agent (controller, reflexes).
    Actuator,
}

/// An agent's address. The order (master, then reasoning agents by robot, then actuators by
/// robot) is the order in which the lockstep runtime merges outboxes and delivers messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AgentId {
    /// The master agent (one per team).
    Master,
    /// The reasoning agent of a robot.
    Reasoning(RobotId),
    /// The actuator agent of a robot.
    Actuator(RobotId),
}

impl AgentId {
    /// The agent's kind.
    pub fn kind(self) -> AgentKind {
        match self {
            Self::Master => AgentKind::Master,
            Self::Reasoning(_) => AgentKind::Reasoning,
            Self::Actuator(_) => AgentKind::Actuator,
        }
    }

    /// The robot the agent belongs to (none for the master).
    pub fn robot(self) -> Option<RobotId> {
        match self {
            Self::Master => None,
            Self::Reasoning(r) | Self::Actuator(r) => Some(r),
        }
    }
}

impl std::fmt::Display for AgentId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Master => write!(f, "master"),
            Self::Reasoning(r) => write!(f, "reasoning/{r}"),
            Self::Actuator(r) => write!(f, "actuator/{r}"),
        }
    }
}

/// Where a message goes: one agent, or every agent of a kind except the sender.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Recipient {
    /// One agent.
    One(AgentId),
    /// Every registered agent of this kind but the sender.
    Broadcast(AgentKind),
}
