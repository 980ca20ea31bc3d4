//! How messages travel: the [`Transport`] trait and the in-process transport, which can
//! inject seeded latency, loss and reordering for fault tests.

use std::collections::HashMap;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::check::check_range;
use crate::error::Result;
use crate::id::AgentId;
use crate::message::SharedEnvelope;

/// One copy of a message for one recipient, due at the start of `due_cycle` at the earliest.
#[derive(Debug, Clone)]
pub struct Delivery {
    /// The recipient.
    pub to: AgentId,
    /// The first cycle it may be delivered in (send cycle + 1 before any injected latency).
    pub due_cycle: u64,
    /// The message.
    pub envelope: SharedEnvelope,
}

/// An agent that appeared on or vanished from the network, as a network transport sees it
/// (a process started, or its process died and its connection closed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Presence {
    /// The agent.
    pub agent: AgentId,
    /// Whether it is there now.
    pub alive: bool,
}

/// How a transport wants messages from the bus.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Routing {
    /// One [`Delivery`] per registered recipient: the bus expands broadcasts to the agents
    /// it knows and drops messages for agents it does not ([`InProcess`]).
    PerRecipient,
    /// Each envelope once, with its recipient: the transport reaches agents in other
    /// processes that the bus does not know, and delivers at the receiver's next cycle.
    WholeEnvelope,
}

/// Carries deliveries from the bus to recipients. Agents never see it, so a network
/// transport replaces this one without any change to agent code.
pub trait Transport: Send {
    /// How the bus should hand it messages.
    fn routing(&self) -> Routing {
        Routing::PerRecipient
    }

    /// Takes one delivery ([`Routing::PerRecipient`]); returns false when the transport
    /// dropped it (loss).
    fn submit(&mut self, delivery: Delivery) -> bool;

    /// Takes one envelope for all its recipients ([`Routing::WholeEnvelope`]); returns
    /// false when it could not be sent.
    fn submit_envelope(&mut self, envelope: SharedEnvelope) -> bool {
        let _ = envelope;
        false
    }

    /// Appends to `inbox` every message for `to` due at or before `cycle`, in
    /// (sent cycle, sender, sequence) order, and forgets them.
    fn collect(&mut self, to: AgentId, cycle: u64, inbox: &mut Vec<SharedEnvelope>);

    /// Appends to `out` the presence changes seen since the last call for `to`, oldest
    /// first. A transport within one process has none.
    fn presence(&mut self, to: AgentId, out: &mut Vec<Presence>) {
        let _ = (to, out);
    }
}

/// Faults the in-process transport injects, drawn from a ChaCha8 stream seeded by `seed`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinkFaults {
    /// Probability in [0, 1] that a delivery is lost.
    pub loss: f64,
    /// Extra latency in whole cycles, drawn uniformly from `[min, max]`.
    pub latency_cycles: [u32; 2],
    /// Probability in [0, 1] that a delivery is held back 1 to 3 more cycles, so that later
    /// messages overtake it.
    pub reorder: f64,
    /// The seed of the fault stream.
    pub seed: u64,
}

impl Default for LinkFaults {
    fn default() -> Self {
        Self {
            loss: 0.0,
            latency_cycles: [0, 0],
            reorder: 0.0,
            seed: 0,
        }
    }
}

impl LinkFaults {
    /// A perfect link.
    pub fn none() -> Self {
        Self::default()
    }

    /// A link losing each delivery with probability `loss`.
    pub fn lossy(loss: f64, seed: u64) -> Self {
        Self {
            loss,
            seed,
            ..Self::default()
        }
    }

    /// Checks the probabilities and the latency range.
    pub fn check(&self) -> Result<()> {
        check_range("loss", self.loss, 0.0, 1.0, "a probability in [0, 1]")?;
        check_range("reorder", self.reorder, 0.0, 1.0, "a probability in [0, 1]")?;
        let [min, max] = self.latency_cycles.map(f64::from);
        check_range("latency_cycles", min, 0.0, max, "min <= max")?;
        Ok(())
    }
}

/// Queues per recipient in memory. With [`LinkFaults::none`] it never draws a random
/// number and delivers everything exactly one cycle after it was sent.
#[derive(Debug)]
pub struct InProcess {
    faults: LinkFaults,
    rng: ChaCha8Rng,
    queues: HashMap<AgentId, Vec<Delivery>>,
    due: Vec<Delivery>,
}

impl InProcess {
    /// A perfect in-process link.
    pub fn new() -> Self {
        Self::with_faults(LinkFaults::none()).expect("no faults are valid faults")
    }

    /// An in-process link with injected faults.
    pub fn with_faults(faults: LinkFaults) -> Result<Self> {
        faults.check()?;
        Ok(Self {
            faults,
            rng: ChaCha8Rng::seed_from_u64(faults.seed),
            queues: HashMap::new(),
            due: Vec::new(),
        })
    }
}

impl Default for InProcess {
    fn default() -> Self {
        Self::new()
    }
}

impl Transport for InProcess {
    fn submit(&mut self, mut delivery: Delivery) -> bool {
        let f = self.faults;
        if f.loss > 0.0 && self.rng.random::<f64>() < f.loss {
            return false;
        }
        let [lo, hi] = f.latency_cycles;
        if hi > 0 {
            delivery.due_cycle += u64::from(self.rng.random_range(lo..=hi));
        }
        if f.reorder > 0.0 && self.rng.random::<f64>() < f.reorder {
            delivery.due_cycle += self.rng.random_range(1..=3u64);
        }
        self.queues.entry(delivery.to).or_default().push(delivery);
        true
    }

    fn collect(&mut self, to: AgentId, cycle: u64, inbox: &mut Vec<SharedEnvelope>) {
        let Some(queue) = self.queues.get_mut(&to) else {
            return;
        };
        if queue.iter().all(|d| d.due_cycle > cycle) {
            return;
        }
        self.due.clear();
        let mut k = 0;
        while k < queue.len() {
            if queue[k].due_cycle <= cycle {
                self.due.push(queue.swap_remove(k));
            } else {
                k += 1;
            }
        }
        self.due.sort_by_key(|d| d.envelope.order_key());
        inbox.extend(self.due.drain(..).map(|d| d.envelope));
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::id::{Recipient, RobotId};
    use crate::message::{Envelope, Message, MotionCommand, ReasoningToActuator};

    fn delivery(from: u32, cycle: u64, sequence: u64) -> Delivery {
        Delivery {
            to: AgentId::Master,
            due_cycle: cycle + 1,
            envelope: Arc::new(Envelope {
                from: AgentId::Reasoning(RobotId(from)),
                to: Recipient::One(AgentId::Master),
                sent_cycle: cycle,
                sent_time: 0.0,
                sequence,
                message: Message::ReasoningToActuator(ReasoningToActuator::Command(
                    MotionCommand::Stop,
                )),
            }),
        }
    }

    #[test]
    fn messages_arrive_next_cycle_in_cycle_sender_sequence_order() {
        let mut t = InProcess::new();
        for d in [delivery(2, 0, 0), delivery(1, 0, 1), delivery(1, 0, 0)] {
            assert!(t.submit(d));
        }
        let mut inbox = Vec::new();
        t.collect(AgentId::Master, 0, &mut inbox);
        assert!(inbox.is_empty());
        t.collect(AgentId::Master, 1, &mut inbox);
        let keys: Vec<_> = inbox.iter().map(|e| e.order_key()).collect();
        let mut sorted = keys.clone();
        sorted.sort();
        assert_eq!(keys, sorted);
        assert_eq!(keys.len(), 3);
    }

    #[test]
    fn injected_loss_drops_about_its_share_and_is_seeded() {
        let run = || {
            let mut t = InProcess::with_faults(LinkFaults::lossy(0.2, 9)).unwrap();
            (0..1000)
                .map(|k| t.submit(delivery(1, k, k)))
                .collect::<Vec<_>>()
        };
        let a = run();
        assert_eq!(a, run());
        let lost = a.iter().filter(|ok| !**ok).count();
        assert!((150..250).contains(&lost), "{lost}");
    }

    #[test]
    fn bad_fault_parameters_are_an_error() {
        assert!(InProcess::with_faults(LinkFaults::lossy(f64::NAN, 0)).is_err());
        assert!(InProcess::with_faults(LinkFaults::lossy(1.5, 0)).is_err());
    }
}
