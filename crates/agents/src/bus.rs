//! The bus: numbers each sender's messages, expands broadcasts to the registered agents and
//! hands one delivery per recipient to the transport, or each envelope whole to a transport
//! that routes by itself (a network).

use std::sync::Arc;

use serde::Serialize;

use crate::id::{AgentId, Recipient};
use crate::message::{Envelope, Message, SharedEnvelope};
use crate::transport::{Delivery, Presence, Routing, Transport};

/// A delivery the transport dropped, for the trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Dropped {
    /// Sender.
    pub from: AgentId,
    /// Sender's sequence number.
    pub sequence: u64,
    /// The recipient that will not get it.
    pub to: AgentId,
}

/// Routing over a [`Transport`].
pub struct Bus {
    transport: Box<dyn Transport>,
    agents: Vec<AgentId>,
    sequences: Vec<u64>,
}

impl Bus {
    /// A bus over `transport` with no agents yet.
    pub fn new(transport: Box<dyn Transport>) -> Self {
        Self {
            transport,
            agents: Vec::new(),
            sequences: Vec::new(),
        }
    }

    /// Registers an agent (kept sorted); false if it was already there.
    pub fn register(&mut self, id: AgentId) -> bool {
        match self.agents.binary_search(&id) {
            Ok(_) => false,
            Err(k) => {
                self.agents.insert(k, id);
                self.sequences.insert(k, 0);
                true
            }
        }
    }

    /// The registered agents, in order.
    pub fn agents(&self) -> &[AgentId] {
        &self.agents
    }

    /// Sends `message` from `from` in `cycle` at `time`: numbers it, expands broadcasts,
    /// submits one delivery per recipient due at `cycle + 1`. Pushes the deliveries the
    /// transport dropped, and the recipients that are not registered, to `dropped`.
    pub fn post(
        &mut self,
        from: AgentId,
        to: Recipient,
        message: Message,
        cycle: u64,
        time: f64,
        dropped: &mut Vec<Dropped>,
    ) -> SharedEnvelope {
        let sequence = match self.agents.binary_search(&from) {
            Ok(k) => {
                let s = self.sequences[k];
                self.sequences[k] += 1;
                s
            }
            Err(_) => 0,
        };
        let envelope = Arc::new(Envelope {
            from,
            to,
            sent_cycle: cycle,
            sent_time: time,
            sequence,
            message,
        });
        if self.transport.routing() == Routing::WholeEnvelope {
            if !self.transport.submit_envelope(Arc::clone(&envelope))
                && let Recipient::One(agent) = to
            {
                dropped.push(Dropped {
                    from,
                    sequence,
                    to: agent,
                });
            }
            return envelope;
        }
        let mut submit = |agent: AgentId, transport: &mut Box<dyn Transport>| {
            let delivered = transport.submit(Delivery {
                to: agent,
                due_cycle: cycle + 1,
                envelope: Arc::clone(&envelope),
            });
            if !delivered {
                dropped.push(Dropped {
                    from,
                    sequence,
                    to: agent,
                });
            }
        };
        match to {
            Recipient::One(agent) => {
                if self.agents.binary_search(&agent).is_ok() {
                    submit(agent, &mut self.transport);
                } else {
                    dropped.push(Dropped {
                        from,
                        sequence,
                        to: agent,
                    });
                }
            }
            Recipient::Broadcast(kind) => {
                for &agent in &self.agents {
                    if agent.kind() == kind && agent != from {
                        submit(agent, &mut self.transport);
                    }
                }
            }
        }
        envelope
    }

    /// Appends to `inbox` the messages due for `to` by `cycle`, in delivery order.
    pub fn collect(&mut self, to: AgentId, cycle: u64, inbox: &mut Vec<SharedEnvelope>) {
        self.transport.collect(to, cycle, inbox);
    }

    /// Appends to `out` the presence changes the transport saw for `to`.
    pub fn presence(&mut self, to: AgentId, out: &mut Vec<Presence>) {
        self.transport.presence(to, out);
    }
}
