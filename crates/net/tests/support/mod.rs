//! What the transport tests share: free ports, envelopes of each direction, and polling.

#![allow(dead_code)]

use std::net::TcpListener;
use std::sync::Arc;
use std::time::{Duration, Instant};

use hymas_agents::message::{
    Envelope, MasterToReasoning, MotionCommand, ReasoningToActuator, ReasoningToMaster,
    ReasoningToReasoning,
};
use hymas_agents::{AgentId, AgentKind, Message, Recipient, RobotId, SharedEnvelope};

pub fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A message of the direction `from` to `to` (what such a sender sends such a recipient).
pub fn message_for(from: AgentId, to: Recipient) -> Message {
    let to_kind = match to {
        Recipient::One(agent) => agent.kind(),
        Recipient::Broadcast(kind) => kind,
    };
    match (from.kind(), to_kind) {
        (AgentKind::Master, _) => Message::MasterToReasoning(MasterToReasoning::Refused {
            reason: "a test".into(),
        }),
        (_, AgentKind::Master) => Message::ReasoningToMaster(ReasoningToMaster::Fault {
            reason: "a test".into(),
        }),
        (_, AgentKind::Actuator) => {
            Message::ReasoningToActuator(ReasoningToActuator::Command(MotionCommand::Stop))
        }
        _ => Message::ReasoningToReasoning(ReasoningToReasoning::Answer {
            conflict: 0,
            yielder: RobotId(1),
        }),
    }
}

/// An envelope from `from` to `to` with a message of its direction.
pub fn envelope(from: AgentId, to: Recipient, sequence: u64) -> SharedEnvelope {
    with_message(from, to, sequence, message_for(from, to))
}

/// An envelope from `from` to `to` carrying `message`.
pub fn with_message(
    from: AgentId,
    to: Recipient,
    sequence: u64,
    message: Message,
) -> SharedEnvelope {
    Arc::new(Envelope {
        from,
        to,
        sent_cycle: 1,
        sent_time: 0.0,
        sequence,
        message,
    })
}

/// Polls `f` every 5 ms until it gives something, for at most 15 s: links come up in
/// well under a second here, but CI's machine runs the other test binaries beside this one.
pub fn eventually<T>(mut f: impl FnMut() -> Option<T>) -> (T, Duration) {
    let start = Instant::now();
    loop {
        if let Some(v) = f() {
            return (v, start.elapsed());
        }
        assert!(
            start.elapsed() < Duration::from_secs(15),
            "nothing within 15 s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}
