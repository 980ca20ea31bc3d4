//! [`ZenohTransport`]: the agents' [`Transport`] over a zenoh session. Each envelope is put
//! once on the key of its recipient (a broadcast on its kind's), in the agents' own wire
//! format, with `CongestionControl::Drop` so a hung peer never blocks a sender; every local
//! agent subscribes to its own key and its kind's broadcasts and gets what arrived at its
//! next cycle. Every local agent holds a liveliness token; the tokens of the team that
//! appear and vanish reach the local agents as [`Presence`] changes. An envelope whose
//! payload names another sender or recipient than the key it came on, or a direction its
//! sender cannot send (a reasoning agent commanding another robot's actuator), is dropped
//! and counted as forged: zenoh's access control checks the key, this the payload.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use hymas_agents::message::{Envelope, Message};
use hymas_agents::{
    AgentId, AgentKind, Delivery, Presence, Recipient, Routing, SharedEnvelope, Transport, Wire,
};
use serde::Serialize;
use zenoh::Wait;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::Subscriber;
use zenoh::qos::CongestionControl;
use zenoh::sample::SampleKind;

use crate::error::{NetError, Result};
use crate::keys;

/// What a transport has counted.
#[derive(Debug, Default)]
struct Counters {
    sent: AtomicU64,
    send_failed: AtomicU64,
    received: AtomicU64,
    undecodable: AtomicU64,
    forged: AtomicU64,
}

/// A snapshot of a transport's counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct TransportCounts {
    /// Envelopes put.
    pub sent: u64,
    /// Envelopes zenoh refused to put.
    pub send_failed: u64,
    /// Envelopes received for local agents.
    pub received: u64,
    /// Samples on an agent's key that were not an envelope (dropped).
    pub undecodable: u64,
    /// Envelopes whose payload's sender, recipient or direction the key they came on
    /// belies (dropped, never acted on).
    pub forged: u64,
}

#[derive(Default)]
struct Queues {
    messages: Mutex<HashMap<AgentId, Vec<SharedEnvelope>>>,
    presence: Mutex<HashMap<AgentId, Vec<Presence>>>,
    counters: Counters,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The agents of one process on a zenoh session.
pub struct ZenohTransport {
    team: String,
    session: zenoh::Session,
    queues: Arc<Queues>,
    _subscribers: Vec<Subscriber<()>>,
    _tokens: Vec<LivelinessToken>,
}

fn declare_error(what: impl Into<String>) -> impl FnOnce(zenoh::Error) -> NetError {
    let what = what.into();
    move |e| NetError::Declare {
        what,
        reason: e.to_string(),
    }
}

impl ZenohTransport {
    /// The transport of `local` (this process's agents) in `team` on `session`: their
    /// subscriptions, their liveliness tokens, and a watch on the team's tokens.
    ///
    /// # Errors
    ///
    /// A team name that cannot be a key, or a declaration zenoh refuses.
    pub fn new(session: &zenoh::Session, team: &str, local: &[AgentId]) -> Result<Self> {
        if !keys::valid_team(team) {
            return Err(NetError::TeamName(team.to_owned()));
        }
        let queues = Arc::new(Queues::default());
        let mut subscribers = Vec::new();
        for &agent in local {
            lock(&queues.messages).entry(agent).or_default();
            for key in keys::inbox_keys(team, agent) {
                let sink = Arc::clone(&queues);
                let team_name = team.to_owned();
                let subscriber = session
                    .declare_subscriber(&key)
                    .callback(move |sample| {
                        let bytes = sample.payload().to_bytes();
                        match Envelope::decode(&bytes) {
                            Ok(envelope)
                                if !genuine(&team_name, sample.key_expr().as_str(), &envelope) =>
                            {
                                sink.counters.forged.fetch_add(1, Ordering::Relaxed);
                            }
                            // A broadcast comes back to its sender too.
                            Ok(envelope) if envelope.from != agent => {
                                sink.counters.received.fetch_add(1, Ordering::Relaxed);
                                lock(&sink.messages)
                                    .entry(agent)
                                    .or_default()
                                    .push(Arc::new(envelope));
                            }
                            Ok(_) => {}
                            Err(_) => {
                                sink.counters.undecodable.fetch_add(1, Ordering::Relaxed);
                            }
                        }
                    })
                    .wait()
                    .map_err(declare_error(format!("a subscriber on {key}")))?;
                subscribers.push(subscriber);
            }
        }
        subscribers.push(watch_tokens(session, team, local, &queues)?);
        let mut tokens = Vec::new();
        for &agent in local {
            let key = keys::token_key(team, agent);
            let token = session
                .liveliness()
                .declare_token(&key)
                .wait()
                .map_err(declare_error(format!("the liveliness token {key}")))?;
            tokens.push(token);
        }
        Ok(Self {
            team: team.to_owned(),
            session: session.clone(),
            queues,
            _subscribers: subscribers,
            _tokens: tokens,
        })
    }

    /// What the transport has counted so far.
    pub fn counts(&self) -> TransportCounts {
        self.counts_handle().snapshot()
    }

    /// A handle on the counts that outlives the transport (a runtime takes the transport).
    pub fn counts_handle(&self) -> CountsHandle {
        CountsHandle(Arc::clone(&self.queues))
    }
}

/// The counts of a transport handed to a runtime.
pub struct CountsHandle(Arc<Queues>);

impl CountsHandle {
    /// The counts now.
    pub fn snapshot(&self) -> TransportCounts {
        let c = &self.0.counters;
        TransportCounts {
            sent: c.sent.load(Ordering::Relaxed),
            send_failed: c.send_failed.load(Ordering::Relaxed),
            received: c.received.load(Ordering::Relaxed),
            undecodable: c.undecodable.load(Ordering::Relaxed),
            forged: c.forged.load(Ordering::Relaxed),
        }
    }
}

/// Whether `envelope`, which came on `key`, is what its key says: the key its own sender
/// and recipient give, and a direction that sender may send to that recipient.
fn genuine(team: &str, key: &str, envelope: &Envelope) -> bool {
    let (from, to) = (envelope.from, envelope.to);
    let to_kind = match to {
        Recipient::One(agent) => agent.kind(),
        Recipient::Broadcast(kind) => kind,
    };
    let same_robot = matches!(to, Recipient::One(agent) if agent.robot() == from.robot());
    let direction = match &envelope.message {
        Message::MasterToReasoning(_) => from == AgentId::Master && to_kind == AgentKind::Reasoning,
        Message::ReasoningToMaster(_) => {
            from.kind() == AgentKind::Reasoning && to == Recipient::One(AgentId::Master)
        }
        Message::ReasoningToReasoning(_) => {
            from.kind() == AgentKind::Reasoning && to_kind == AgentKind::Reasoning
        }
        Message::ReasoningToActuator(_) => {
            from.kind() == AgentKind::Reasoning && to_kind == AgentKind::Actuator && same_robot
        }
        Message::ActuatorToReasoning(_) => {
            from.kind() == AgentKind::Actuator && to_kind == AgentKind::Reasoning && same_robot
        }
    };
    direction && key == keys::message_key(team, to, from)
}

/// Subscribes to the team's liveliness tokens (those already there included) and queues
/// each change for every local agent but the one it is about.
fn watch_tokens(
    session: &zenoh::Session,
    team: &str,
    local: &[AgentId],
    queues: &Arc<Queues>,
) -> Result<Subscriber<()>> {
    let sink = Arc::clone(queues);
    let local = local.to_vec();
    let team_name = team.to_owned();
    let key = keys::tokens_of(team);
    session
        .liveliness()
        .declare_subscriber(&key)
        .history(true)
        .callback(move |sample| {
            let Some(agent) = keys::agent_of_token(&team_name, sample.key_expr().as_str()) else {
                return;
            };
            let change = Presence {
                agent,
                alive: sample.kind() == SampleKind::Put,
            };
            let mut presence = lock(&sink.presence);
            for &to in local.iter().filter(|a| **a != agent) {
                presence.entry(to).or_default().push(change);
            }
        })
        .wait()
        .map_err(declare_error(format!("a liveliness subscriber on {key}")))
}

impl Transport for ZenohTransport {
    fn routing(&self) -> Routing {
        Routing::WholeEnvelope
    }

    fn submit(&mut self, delivery: Delivery) -> bool {
        // Not used with whole-envelope routing; sent as an envelope all the same.
        self.submit_envelope(delivery.envelope)
    }

    fn submit_envelope(&mut self, envelope: SharedEnvelope) -> bool {
        let key = keys::message_key(&self.team, envelope.to, envelope.from);
        let sent = self
            .session
            .put(&key, envelope.encode())
            .congestion_control(CongestionControl::Drop)
            .wait()
            .is_ok();
        let counter = if sent {
            &self.queues.counters.sent
        } else {
            &self.queues.counters.send_failed
        };
        counter.fetch_add(1, Ordering::Relaxed);
        sent
    }

    fn collect(&mut self, to: AgentId, _cycle: u64, inbox: &mut Vec<SharedEnvelope>) {
        let mut messages = lock(&self.queues.messages);
        let Some(queue) = messages.get_mut(&to) else {
            return;
        };
        let start = inbox.len();
        inbox.append(queue);
        drop(messages);
        inbox[start..].sort_by_key(|e| e.order_key());
    }

    fn presence(&mut self, to: AgentId, out: &mut Vec<Presence>) {
        if let Some(queue) = lock(&self.queues.presence).get_mut(&to) {
            out.append(queue);
        }
    }
}
