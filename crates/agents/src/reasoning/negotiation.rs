//! Intention sharing and the negotiation that settles who yields when two planned paths
//! conflict: a robot compares its free plan with every teammate's last intention, proposes
//! an agreement on a predicted conflict, and keeps out of the paths of the robots it yields
//! to until the agreement is released.

use std::collections::BTreeMap;

use hymas_geom::Point;

use super::config::ReasoningConfig;
use super::motion::closest_approach;
use crate::context::Context;
use crate::hierarchy::KeepOut;
use crate::id::{AgentId, Recipient, RobotId};
use crate::message::{Claim, Intention, Message, ReasoningToReasoning};

#[derive(Debug, Clone)]
struct Peer {
    intention: Intention,
    heard: f64,
}

#[derive(Debug, Clone, Copy)]
struct Agreement {
    conflict: u64,
    provisional: RobotId,
    settled: Option<RobotId>,
    proposed_at: f64,
    last_conflict: f64,
}

impl Agreement {
    fn new(conflict: u64, provisional: RobotId, now: f64) -> Self {
        Self {
            conflict,
            provisional,
            settled: None,
            proposed_at: now,
            last_conflict: now,
        }
    }

    fn yielder(&self) -> RobotId {
        self.settled.unwrap_or(self.provisional)
    }
}

/// One robot's side of every negotiation: its teammates' intentions, the agreements in
/// force and the regions it must keep out of.
#[derive(Debug, Clone)]
pub(super) struct Negotiation {
    me: RobotId,
    config: ReasoningConfig,
    /// What this robot claims, from its last decision.
    pub(super) claim: Claim,
    peers: BTreeMap<RobotId, Peer>,
    agreements: BTreeMap<RobotId, Agreement>,
    next_conflict: u64,
    keep_out: Vec<KeepOut>,
    yielding_to: Option<RobotId>,
}

impl Negotiation {
    /// No teammate heard of yet, nothing agreed.
    pub(super) fn new(me: RobotId, config: ReasoningConfig) -> Self {
        Self {
            me,
            config,
            claim: Claim {
                priority: 0,
                benefit: 0.0,
            },
            peers: BTreeMap::new(),
            agreements: BTreeMap::new(),
            next_conflict: 0,
            keep_out: Vec::new(),
            yielding_to: None,
        }
    }

    /// The regions of the paths of the robots this robot yields to, from the last round.
    pub(super) fn keep_out(&self) -> &[KeepOut] {
        &self.keep_out
    }

    /// The robot this robot gives way to, if any.
    pub(super) fn yielding_to(&self) -> Option<RobotId> {
        self.yielding_to
    }

    /// A teammate's intention, proposal or answer.
    pub(super) fn on_message(
        &mut self,
        from: RobotId,
        message: &ReasoningToReasoning,
        ctx: &mut Context<'_>,
    ) {
        let now = ctx.time();
        match message {
            ReasoningToReasoning::Intention(intention) => {
                self.peers.insert(
                    from,
                    Peer {
                        intention: intention.clone(),
                        heard: now,
                    },
                );
            }
            ReasoningToReasoning::Propose { conflict, claim } => {
                if self.config.negotiation {
                    self.answer(from, *conflict, *claim, ctx);
                }
            }
            ReasoningToReasoning::Answer { conflict, yielder } => {
                if let Some(a) = self.agreements.get_mut(&from)
                    && a.conflict == *conflict
                    && a.settled.is_none()
                {
                    a.settled = Some(*yielder);
                    ctx.decide(format!(
                        "negotiation #{conflict} with {from}: {yielder} yields"
                    ));
                }
            }
        }
    }

    /// Answers `from`'s proposal `conflict` and settles the agreement on that answer.
    fn answer(&mut self, from: RobotId, conflict: u64, claim: Claim, ctx: &mut Context<'_>) {
        let now = ctx.time();
        let yielder = Claim::yielder((self.me, self.claim), (from, claim));
        ctx.send(
            Recipient::One(AgentId::Reasoning(from)),
            Message::ReasoningToReasoning(ReasoningToReasoning::Answer { conflict, yielder }),
        );
        ctx.decide(format!(
            "negotiation #{conflict} from {from}: {yielder} yields"
        ));
        let a = self
            .agreements
            .entry(from)
            .or_insert(Agreement::new(conflict, yielder, now));
        a.settled = Some(yielder);
        a.last_conflict = now;
    }

    /// One deliberation's round, for a robot at `position` whose free plan moves it at
    /// `velocity`: forgets the last keep-out regions, then (with negotiation on) opens,
    /// settles, times out and releases agreements and fills the keep-out regions of the
    /// peers this robot yields to. Returns the robot it gave way to before the round.
    pub(super) fn round(
        &mut self,
        position: Point,
        velocity: Point,
        ctx: &mut Context<'_>,
    ) -> Option<RobotId> {
        self.keep_out.clear();
        let was_yielding = self.yielding_to.take();
        if self.config.negotiation {
            self.propose_on_conflicts(position, velocity, ctx);
            self.settle(ctx);
        }
        was_yielding
    }

    /// Compares the free plan with every fresh intention; a predicted conflict with a peer
    /// without an agreement opens one.
    fn propose_on_conflicts(&mut self, p: Point, velocity: Point, ctx: &mut Context<'_>) {
        let (me, now, c) = (self.me, ctx.time(), self.config);
        let safe = 2.0 * c.radius + c.safety_margin;
        for (&peer, info) in &self.peers {
            let age = now - info.heard;
            if age > c.intention_timeout {
                continue;
            }
            let w = info.intention.velocity;
            let q = info.intention.pose.point() + w.scale(age);
            let (t, d) = closest_approach(p, velocity, q, w, c.horizon);
            if d >= safe {
                continue;
            }
            if let Some(a) = self.agreements.get_mut(&peer) {
                a.last_conflict = now;
                continue;
            }
            let conflict = (u64::from(me.0) << 32) | self.next_conflict;
            self.next_conflict += 1;
            let provisional = Claim::yielder((me, self.claim), (peer, info.intention.claim));
            self.agreements
                .insert(peer, Agreement::new(conflict, provisional, now));
            ctx.send(
                Recipient::One(AgentId::Reasoning(peer)),
                Message::ReasoningToReasoning(ReasoningToReasoning::Propose {
                    conflict,
                    claim: self.claim,
                }),
            );
            ctx.decide(format!(
                "path conflict with {peer} in {t:.2} s ({d:.3} m): proposed #{conflict}"
            ));
        }
    }

    /// Times out unanswered proposals (the proposer yields), releases agreements without a
    /// recent conflict and keeps out of the paths of the peers this robot yields to.
    fn settle(&mut self, ctx: &mut Context<'_>) {
        let (me, now, c) = (self.me, ctx.time(), self.config);
        let safe = 2.0 * c.radius + c.safety_margin;
        let mut released = Vec::new();
        for (&peer, a) in &mut self.agreements {
            if a.settled.is_none() && now - a.proposed_at > c.negotiation_timeout {
                a.settled = Some(me);
                ctx.decide(format!(
                    "negotiation #{} with {peer} timed out: {me} yields",
                    a.conflict
                ));
            }
            if now - a.last_conflict > c.release_after {
                released.push(peer);
                continue;
            }
            if a.yielder() == me
                && let Some(info) = self.peers.get(&peer)
            {
                let age = (now - info.heard).min(c.intention_timeout);
                let w = info.intention.velocity;
                let q = info.intention.pose.point() + w.scale(age);
                self.keep_out.push(KeepOut {
                    a: q,
                    b: q + w.scale(c.horizon),
                    radius: safe + c.keep_out_extra,
                });
                self.yielding_to.get_or_insert(peer);
            }
        }
        for peer in released {
            self.agreements.remove(&peer);
            ctx.decide(format!("agreement with {peer} released"));
        }
    }
}
