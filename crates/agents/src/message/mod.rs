//! Typed messages, one module per direction (after dora's message crate), and the envelope
//! every message travels in. Every message type and the envelope (for a network transport)
//! have one [`Wire`] `encode`/`decode` pair, so a wire format can change in one place.

pub mod learning;
pub mod master_reasoning;
pub mod reasoning_actuator;
pub mod reasoning_reasoning;
mod wire;

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::id::{AgentId, Recipient};

pub use learning::{Experience, ModelUpdate};
pub use master_reasoning::{MasterToReasoning, ReasoningToMaster};
pub use reasoning_actuator::{ActuatorToReasoning, MotionCommand, ReasoningToActuator};
pub use reasoning_reasoning::{Claim, Intention, ReasoningToReasoning};
pub use wire::Wire;

/// Any message of the architecture, tagged by direction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Message {
    /// Master to a reasoning agent.
    MasterToReasoning(MasterToReasoning),
    /// A reasoning agent to the master.
    ReasoningToMaster(ReasoningToMaster),
    /// Between reasoning agents (intentions, negotiation).
    ReasoningToReasoning(ReasoningToReasoning),
    /// A reasoning agent to its actuator.
    ReasoningToActuator(ReasoningToActuator),
    /// An actuator to its reasoning agent.
    ActuatorToReasoning(ActuatorToReasoning),
}

/// A message with its routing data. `sequence` counts the sender's messages from 0, so
/// (`sent_cycle`, `from`, `sequence`) identifies a message and orders deliveries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Envelope {
    /// The sender.
    pub from: AgentId,
    /// The addressee(s).
    pub to: Recipient,
    /// The control cycle in which it was sent.
    pub sent_cycle: u64,
    /// The sender's clock when sent, seconds (simulated time in lockstep).
    pub sent_time: f64,
    /// The sender's message counter.
    pub sequence: u64,
    /// The payload.
    pub message: Message,
}

impl Envelope {
    /// The delivery order key: (sent cycle, sender, sequence).
    pub fn order_key(&self) -> (u64, AgentId, u64) {
        (self.sent_cycle, self.from, self.sequence)
    }
}

// Every message type, and the envelope, in the default (JSON) wire format, named for
// decoding errors.
wire::named! {
    MasterToReasoning => "master-to-reasoning message",
    ReasoningToMaster => "reasoning-to-master message",
    ReasoningToReasoning => "reasoning-to-reasoning message",
    ReasoningToActuator => "reasoning-to-actuator message",
    ActuatorToReasoning => "actuator-to-reasoning message",
    Experience => "experience report",
    ModelUpdate => "model update",
    Envelope => "envelope",
}

/// An envelope shared by its recipients and the trace.
pub type SharedEnvelope = Arc<Envelope>;

#[cfg(test)]
mod tests {
    use hymas_geom::Pose;

    use super::*;
    use crate::error::Error;
    use crate::id::{AgentKind, RobotId};

    #[test]
    fn envelope_round_trips_through_bytes() {
        let envelope = Envelope {
            from: AgentId::Reasoning(RobotId(3)),
            to: Recipient::Broadcast(AgentKind::Reasoning),
            sent_cycle: 7,
            sent_time: 0.125,
            sequence: 2,
            message: Message::ReasoningToActuator(ReasoningToActuator::Command(
                MotionCommand::Target {
                    pose: Pose::new(1.0, -0.5, 0.25),
                    speed: 0.8,
                },
            )),
        };
        assert_eq!(Envelope::decode(&envelope.encode()).unwrap(), envelope);
    }

    #[test]
    fn garbage_bytes_are_a_decode_error_not_a_panic() {
        assert!(matches!(
            Envelope::decode(b"{not json"),
            Err(Error::Decode { .. })
        ));
    }
}
