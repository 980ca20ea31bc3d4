//! Tracing: the per-cycle record of every agent and every message, which tests and the
//! viewer read. Its JSON shape is versioned by [`RECORD_VERSION`].

use serde::Serialize;

use crate::bus::Dropped;
use crate::geometry::{Pose, WheelSpeeds};
use crate::id::{AgentId, RobotId};
use crate::message::SharedEnvelope;

/// The version of [`CycleRecord`]'s serialised shape; bumped on any change of its fields.
pub const RECORD_VERSION: u32 = 1;

/// One control cycle: each agent's state and decisions, every message sent and every
/// delivery dropped.
///
/// Serialised as JSON (one object per cycle, one line each in a `.jsonl` trace):
/// `{"version": 1, "cycle", "time", "agents": [AgentRecord...], "messages": [Envelope...],
/// "dropped": [{"from", "sequence", "to"}...]}`. Messages are those sent in this cycle,
/// in send order; they are delivered in a later cycle.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CycleRecord {
    /// [`RECORD_VERSION`].
    pub version: u32,
    /// The cycle number.
    pub cycle: u64,
    /// The clock at the start of the cycle, seconds.
    pub time: f64,
    /// One record per agent, in agent order.
    pub agents: Vec<AgentRecord>,
    /// The messages sent in the cycle.
    pub messages: Vec<SharedEnvelope>,
    /// Deliveries lost in transport (or addressed to no registered agent).
    pub dropped: Vec<Dropped>,
}

impl CycleRecord {
    /// The record of agent `id`.
    pub fn agent(&self, id: AgentId) -> Option<&AgentRecord> {
        self.agents.iter().find(|a| a.id == id)
    }

    /// The record as one line of JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// One agent in one cycle. Fields an agent kind does not use stay empty (and are left out
/// of the JSON).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AgentRecord {
    /// The agent.
    pub id: AgentId,
    /// False once the agent is killed (it then neither receives nor ticks).
    pub alive: bool,
    /// Messages it received this cycle.
    pub received: usize,
    /// Decisions taken this cycle, in words.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub decisions: Vec<String>,
    /// Reasoning: the role it plays.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub role: Option<String>,
    /// Reasoning: the stage within the role.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stage: Option<usize>,
    /// Reasoning: the skill chosen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skill: Option<String>,
    /// Reasoning: the skill's target; actuator: the command's target.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<Pose>,
    /// Reasoning: the robot it gives way to.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub yielding_to: Option<RobotId>,
    /// Actuator: the wheel speeds sent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheels: Option<WheelSpeeds>,
    /// Actuator: the reflex overriding the command.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex: Option<String>,
    /// Master: the strategy in force.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strategy: Option<String>,
    /// Master: the role of every assigned robot.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub assignment: Vec<(RobotId, String)>,
    /// Master: robots currently considered lost.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub lost: Vec<RobotId>,
}

impl AgentRecord {
    /// An empty record for agent `id`.
    pub fn new(id: AgentId, alive: bool) -> Self {
        Self {
            id,
            alive,
            received: 0,
            decisions: Vec::new(),
            role: None,
            stage: None,
            skill: None,
            target: None,
            yielding_to: None,
            wheels: None,
            reflex: None,
            strategy: None,
            assignment: Vec::new(),
            lost: Vec::new(),
        }
    }

    /// Empties the record for agent `id`, keeping its allocations.
    pub fn reset(&mut self, id: AgentId, alive: bool) {
        self.id = id;
        self.alive = alive;
        self.received = 0;
        self.decisions.clear();
        self.role = None;
        self.stage = None;
        self.skill = None;
        self.target = None;
        self.yielding_to = None;
        self.wheels = None;
        self.reflex = None;
        self.strategy = None;
        self.assignment.clear();
        self.lost.clear();
    }
}
