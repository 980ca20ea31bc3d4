//! Tracing: the per-cycle record of every agent and every message, which tests and the
//! viewer read. Its JSON shape is versioned by [`RECORD_VERSION`].

use hymas_geom::Pose;
use serde::Serialize;

use crate::bus::Dropped;
use crate::id::{AgentId, AgentKind, RobotId};
use crate::message::SharedEnvelope;
use crate::wheels::WheelSpeeds;

/// The version of [`CycleRecord`]'s serialised shape; bumped on any change of its fields.
pub const RECORD_VERSION: u32 = 2;

/// One control cycle: each agent's state and decisions, every message sent and every
/// delivery dropped.
///
/// Serialised as JSON (one object per cycle, one line each in a `.jsonl` trace):
/// `{"version": 2, "cycle", "time", "agents": [AgentRecord...], "messages": [Envelope...],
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

/// One agent in one cycle: what every agent has, and what its kind reports.
///
/// Serialised flat: `{"id", "alive", "received", "decisions", "kind", ...}` followed by the
/// fields of its kind's record ([`MasterRecord`], [`ReasoningRecord`] or
/// [`ActuatorRecord`]); empty fields are left out.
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
    /// What its kind reports; empty while the agent is not alive.
    #[serde(flatten)]
    pub kind: KindRecord,
}

/// What an agent reports of its own state, by kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum KindRecord {
    /// The master agent.
    Master(MasterRecord),
    /// A reasoning agent.
    Reasoning(ReasoningRecord),
    /// An actuator agent.
    Actuator(ActuatorRecord),
}

/// The master's state in one cycle.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MasterRecord {
    /// The strategy in force.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub strategy: String,
    /// The role of every assigned robot.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub assignment: Vec<(RobotId, String)>,
    /// Robots currently considered lost.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub lost: Vec<RobotId>,
    /// The version of the last model it shared.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_version: Option<u32>,
}

/// A reasoning agent's state in one cycle.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ReasoningRecord {
    /// The role it plays.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub role: Option<String>,
    /// The stage within the role.
    pub stage: usize,
    /// The skill chosen, once it has deliberated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skill: Option<String>,
    /// The skill's target, once it has deliberated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<Pose>,
    /// The robot it gives way to.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub yielding_to: Option<RobotId>,
}

/// An actuator agent's state in one cycle.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ActuatorRecord {
    /// The wheel speeds sent.
    pub wheels: WheelSpeeds,
    /// The reflex overriding the command.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex: Option<String>,
    /// The target of the command executed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<Pose>,
}

impl KindRecord {
    /// The empty record of an agent of `kind`.
    pub fn empty(kind: AgentKind) -> Self {
        match kind {
            AgentKind::Master => Self::Master(MasterRecord::default()),
            AgentKind::Reasoning => Self::Reasoning(ReasoningRecord::default()),
            AgentKind::Actuator => Self::Actuator(ActuatorRecord::default()),
        }
    }
}

impl AgentRecord {
    /// An empty record for agent `id`.
    pub fn new(id: AgentId, alive: bool) -> Self {
        Self {
            id,
            alive,
            received: 0,
            decisions: Vec::new(),
            kind: KindRecord::empty(id.kind()),
        }
    }

    /// Empties the record for agent `id`, keeping the decisions' allocation.
    pub fn reset(&mut self, id: AgentId, alive: bool) {
        self.id = id;
        self.alive = alive;
        self.received = 0;
        self.decisions.clear();
        self.kind = KindRecord::empty(id.kind());
    }

    /// The master's record, if this is the master's.
    pub fn master(&self) -> Option<&MasterRecord> {
        match &self.kind {
            KindRecord::Master(master) => Some(master),
            _ => None,
        }
    }

    /// The reasoning agent's record, if this is a reasoning agent's.
    pub fn reasoning(&self) -> Option<&ReasoningRecord> {
        match &self.kind {
            KindRecord::Reasoning(reasoning) => Some(reasoning),
            _ => None,
        }
    }

    /// The actuator's record, if this is an actuator's.
    pub fn actuator(&self) -> Option<&ActuatorRecord> {
        match &self.kind {
            KindRecord::Actuator(actuator) => Some(actuator),
            _ => None,
        }
    }

    /// Reasoning: the role it plays.
    pub fn role(&self) -> Option<&str> {
        self.reasoning()?.role.as_deref()
    }

    /// Reasoning: the skill chosen.
    pub fn skill(&self) -> Option<&str> {
        self.reasoning()?.skill.as_deref()
    }

    /// Reasoning: the skill's target; actuator: the command's target.
    pub fn target(&self) -> Option<Pose> {
        match &self.kind {
            KindRecord::Reasoning(reasoning) => reasoning.target,
            KindRecord::Actuator(actuator) => actuator.target,
            KindRecord::Master(_) => None,
        }
    }

    /// Actuator: the wheel speeds sent.
    pub fn wheels(&self) -> Option<WheelSpeeds> {
        self.actuator().map(|actuator| actuator.wheels)
    }

    /// Actuator: the reflex overriding the command.
    pub fn reflex(&self) -> Option<&str> {
        self.actuator()?.reflex.as_deref()
    }

    /// Master: the role of every assigned robot (empty for other agents).
    pub fn assignment(&self) -> &[(RobotId, String)] {
        self.master().map_or(&[], |master| &master.assignment)
    }

    /// Master: robots currently considered lost (empty for other agents).
    pub fn lost(&self) -> &[RobotId] {
        self.master().map_or(&[], |master| &master.lost)
    }

    /// Master: the version of the last model it shared (none for other agents).
    pub fn model_version(&self) -> Option<u32> {
        self.master().and_then(|master| master.model_version)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_agent_record_serialises_flat_with_its_kind_and_without_empty_fields() {
        let mut record = AgentRecord::new(AgentId::Reasoning(RobotId(2)), true);
        record.kind = KindRecord::Reasoning(ReasoningRecord {
            role: Some("keeper".into()),
            stage: 1,
            ..ReasoningRecord::default()
        });
        assert_eq!(
            serde_json::to_string(&record).unwrap(),
            r#"{"id":{"reasoning":2},"alive":true,"received":0,"kind":"reasoning","role":"keeper","stage":1}"#
        );
        assert_eq!(record.role(), Some("keeper"));
        assert_eq!(record.assignment(), &[]);
        let master = AgentRecord::new(AgentId::Master, false);
        assert_eq!(
            serde_json::to_string(&master).unwrap(),
            r#"{"id":"master","alive":false,"received":0,"kind":"master"}"#
        );
    }
}
