//! The reasoning agent: a robot's dynamic knowledge base, its reasoning policy and path
//! planner (the decision hierarchy's upper levels), intention sharing and the negotiation
//! that settles who yields when two planned paths conflict.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::agent::{Agent, Context, Percept};
use crate::error::{Result, check_range};
use crate::geometry::{Point, Pose};
use crate::hierarchy::{
    Decision, DecisionLevel, KeepOut, PassThrough, Plan, PlanningLevel, SensorLevel,
};
use crate::id::{AgentId, AgentKind, Recipient, RobotId};
use crate::message::{
    ActuatorToReasoning, Claim, Envelope, Intention, MasterToReasoning, Message, MotionCommand,
    ReasoningToActuator, ReasoningToMaster, ReasoningToReasoning,
};
use crate::trace::AgentRecord;

/// Reasoning parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReasoningConfig {
    /// Robot radius, metres (`> 0`).
    pub radius: f64,
    /// Whether conflicting paths are negotiated (off: every robot keeps its own plan).
    pub negotiation: bool,
    /// How far ahead paths are compared, seconds (`> 0`).
    pub horizon: f64,
    /// Two robots closer than two radii plus this margin (metres) conflict.
    pub safety_margin: f64,
    /// The yielder keeps this much farther (metres) from the other's path than the conflict
    /// distance, so that once it waits it no longer conflicts.
    pub keep_out_extra: f64,
    /// A proposal unanswered for this long (seconds) times out: the proposer yields.
    pub negotiation_timeout: f64,
    /// An agreement ends after this long (seconds) without a predicted conflict.
    pub release_after: f64,
    /// A teammate's intention older than this (seconds) is ignored.
    pub intention_timeout: f64,
    /// Send a heartbeat every this many cycles (0: never).
    pub heartbeat_every: u32,
    /// Deliberate every this many cycles (the actuator runs every cycle regardless).
    pub period: u32,
    /// Repeat an unanswered join request after this long, seconds.
    pub join_retry: f64,
    /// The master unheard for this long (seconds) is noted as silent; the robot keeps its
    /// last role.
    pub master_timeout: f64,
}

impl Default for ReasoningConfig {
    fn default() -> Self {
        Self {
            radius: 0.04,
            negotiation: true,
            horizon: 2.0,
            safety_margin: 0.04,
            keep_out_extra: 0.05,
            negotiation_timeout: 0.2,
            release_after: 0.3,
            intention_timeout: 0.5,
            heartbeat_every: 1,
            period: 1,
            join_retry: 0.5,
            master_timeout: 1.0,
        }
    }
}

impl ReasoningConfig {
    /// Checks every parameter's range.
    pub fn check(&self) -> Result<()> {
        let s = "seconds, finite and >= 0";
        check_range("radius", self.radius, 1e-6, 1e3, "metres > 0")?;
        check_range("horizon", self.horizon, 1e-6, 1e3, "seconds > 0")?;
        check_range("safety_margin", self.safety_margin, 0.0, 1e3, "metres >= 0")?;
        check_range(
            "keep_out_extra",
            self.keep_out_extra,
            0.0,
            1e3,
            "metres >= 0",
        )?;
        check_range("negotiation_timeout", self.negotiation_timeout, 0.0, 1e6, s)?;
        check_range("release_after", self.release_after, 0.0, 1e6, s)?;
        check_range("intention_timeout", self.intention_timeout, 0.0, 1e6, s)?;
        check_range("join_retry", self.join_retry, 0.0, 1e6, s)?;
        check_range("master_timeout", self.master_timeout, 0.0, 1e6, s)?;
        if self.period == 0 {
            return Err(crate::Error::Parameter {
                field: "period",
                value: 0.0,
                expected: "a whole number of cycles >= 1",
            });
        }
        Ok(())
    }
}

/// The robot's dynamic knowledge base, which the decision level reads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicKnowledge {
    /// The robot.
    pub robot: RobotId,
    /// The clock, seconds.
    pub time: f64,
    /// The robot's pose, after the sensor level.
    pub pose: Pose,
    /// The sensor level's view.
    pub percept: Percept,
    /// Health in [0, 1].
    pub health: f64,
    /// Own ability matrices A_r, by task name (sent when joining).
    pub abilities: Vec<(String, Vec<Vec<f64>>)>,
    /// The role given by the master.
    pub role: Option<String>,
    /// The stage reached in the role.
    pub stage: usize,
    /// The strategy the master announced.
    pub strategy: Option<String>,
    /// Objectives of its own (targets to reach when it has no role, say).
    pub objectives: Vec<Pose>,
    /// The reflex the actuator reports, if any.
    pub reflex: Option<String>,
}

/// Whether the master counts the robot in.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Membership {
    /// In the team: sends heartbeats, takes roles.
    Member,
    /// Asking to join.
    Candidate,
    /// Refused, with the master's reason; stands still.
    Refused(String),
    /// Reported a fault; stands still until it joins again.
    Faulted(String),
}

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
    fn yielder(&self) -> RobotId {
        self.settled.unwrap_or(self.provisional)
    }
}

/// The time in `[0, horizon]` and the distance of closest approach of two points moving at
/// constant velocities.
pub fn closest_approach(p: Point, v: Point, q: Point, w: Point, horizon: f64) -> (f64, f64) {
    let d = q - p;
    let rel = w - v;
    let speed2 = rel.dot(rel);
    let t = if speed2 > 1e-12 {
        (-d.dot(rel) / speed2).clamp(0.0, horizon)
    } else {
        0.0
    };
    (t, (d + rel.scale(t)).norm())
}

/// The velocity of following `plan` from `pose`: toward the first waypoint at the plan's
/// speed, slowing within 0.5 m (zero without waypoints).
pub fn plan_velocity(pose: Pose, plan: &Plan) -> Point {
    let Some(wp) = plan.waypoints.first() else {
        return Point::default();
    };
    let d = wp.point() - pose.point();
    let dist = d.norm();
    if dist < 0.01 {
        return Point::default();
    }
    d.scale(plan.speed.min(2.0 * dist) / dist)
}

/// A robot's reasoning agent.
pub struct ReasoningAgent {
    kb: DynamicKnowledge,
    config: ReasoningConfig,
    sensor: Box<dyn SensorLevel>,
    policy: Box<dyn DecisionLevel>,
    planner: Box<dyn PlanningLevel>,
    membership: Membership,
    last_join: Option<f64>,
    master_heard: Option<f64>,
    master_silent_noted: bool,
    fault_at: Option<(f64, String)>,
    peers: BTreeMap<RobotId, Peer>,
    agreements: BTreeMap<RobotId, Agreement>,
    next_conflict: u64,
    claim: Claim,
    decision: Option<Decision>,
    free_plan: Plan,
    plan: Plan,
    keep_out: Vec<KeepOut>,
    yielding_to: Option<RobotId>,
    stopped: bool,
}

impl ReasoningAgent {
    /// A founding member's reasoning agent (the master knows it from the start).
    pub fn new(
        robot: RobotId,
        config: ReasoningConfig,
        policy: Box<dyn DecisionLevel>,
        planner: Box<dyn PlanningLevel>,
    ) -> Result<Self> {
        config.check()?;
        Ok(Self {
            kb: DynamicKnowledge {
                robot,
                time: 0.0,
                pose: Pose::default(),
                percept: Percept::default(),
                health: 1.0,
                abilities: Vec::new(),
                role: None,
                stage: 0,
                strategy: None,
                objectives: Vec::new(),
                reflex: None,
            },
            config,
            sensor: Box::new(PassThrough),
            policy,
            planner,
            membership: Membership::Member,
            last_join: None,
            master_heard: None,
            master_silent_noted: false,
            fault_at: None,
            peers: BTreeMap::new(),
            agreements: BTreeMap::new(),
            next_conflict: 0,
            claim: Claim {
                priority: 0,
                benefit: 0.0,
            },
            decision: None,
            free_plan: Plan::default(),
            plan: Plan::default(),
            keep_out: Vec::new(),
            yielding_to: None,
            stopped: false,
        })
    }

    /// The same agent as a newcomer that asks to join with its ability matrices (by task
    /// name, one row per stage).
    pub fn as_candidate(mut self, abilities: Vec<(String, Vec<Vec<f64>>)>) -> Self {
        self.kb.abilities = abilities;
        self.membership = Membership::Candidate;
        self
    }

    /// The same agent with its own objectives.
    pub fn with_objectives(mut self, objectives: Vec<Pose>) -> Self {
        self.kb.objectives = objectives;
        self
    }

    /// The same agent with another sensor level.
    pub fn with_sensor(mut self, sensor: Box<dyn SensorLevel>) -> Self {
        self.sensor = sensor;
        self
    }

    /// Fault injection: the robot detects a fault (`reason`) at time `at` seconds and
    /// reports it to the master.
    pub fn with_fault_at(mut self, at: f64, reason: impl Into<String>) -> Self {
        self.fault_at = Some((at, reason.into()));
        self
    }

    /// The dynamic knowledge base.
    pub fn knowledge(&self) -> &DynamicKnowledge {
        &self.kb
    }

    /// The robot's membership.
    pub fn membership(&self) -> &Membership {
        &self.membership
    }

    fn to_actuator(&self, ctx: &mut Context<'_>, command: MotionCommand) {
        ctx.send(
            Recipient::One(AgentId::Actuator(self.kb.robot)),
            Message::ReasoningToActuator(ReasoningToActuator::Command(command)),
        );
    }

    fn to_master(ctx: &mut Context<'_>, message: ReasoningToMaster) {
        ctx.send(
            Recipient::One(AgentId::Master),
            Message::ReasoningToMaster(message),
        );
    }

    fn on_peer(&mut self, from: RobotId, message: &ReasoningToReasoning, ctx: &mut Context<'_>) {
        let me = self.kb.robot;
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
                if !self.config.negotiation {
                    return;
                }
                let yielder = Claim::yielder((me, self.claim), (from, *claim));
                ctx.send(
                    Recipient::One(AgentId::Reasoning(from)),
                    Message::ReasoningToReasoning(ReasoningToReasoning::Answer {
                        conflict: *conflict,
                        yielder,
                    }),
                );
                ctx.decide(format!(
                    "negotiation #{conflict} from {from}: {yielder} yields"
                ));
                let a = self.agreements.entry(from).or_insert(Agreement {
                    conflict: *conflict,
                    provisional: yielder,
                    settled: None,
                    proposed_at: now,
                    last_conflict: now,
                });
                a.settled = Some(yielder);
                a.last_conflict = now;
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

    /// Compares the free plan with every teammate's intention, opens, settles, times out and
    /// releases agreements, and fills the keep-out regions of the peers this robot yields to.
    fn negotiate(&mut self, ctx: &mut Context<'_>, velocity: Point) {
        let me = self.kb.robot;
        let now = ctx.time();
        let c = self.config;
        let safe = 2.0 * c.radius + c.safety_margin;
        let p = self.kb.pose.point();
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
            self.agreements.insert(
                peer,
                Agreement {
                    conflict,
                    provisional,
                    settled: None,
                    proposed_at: now,
                    last_conflict: now,
                },
            );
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

    fn deliberate(&mut self, ctx: &mut Context<'_>) {
        let decision = self.policy.decide(&self.kb);
        self.kb.stage = decision.stage;
        self.claim = decision.claim;
        self.free_plan.waypoints.clear();
        self.planner
            .plan(self.kb.pose, &decision, &[], &mut self.free_plan);
        let free_velocity = plan_velocity(self.kb.pose, &self.free_plan);
        self.keep_out.clear();
        let was_yielding = self.yielding_to.take();
        if self.config.negotiation {
            self.negotiate(ctx, free_velocity);
        }
        let plan = if self.keep_out.is_empty() {
            &self.free_plan
        } else {
            self.plan.waypoints.clear();
            self.planner
                .plan(self.kb.pose, &decision, &self.keep_out, &mut self.plan);
            &self.plan
        };
        if was_yielding != self.yielding_to
            && let Some(peer) = self.yielding_to
        {
            ctx.decide(format!("replanned: giving way to {peer}"));
        }
        let velocity = plan_velocity(self.kb.pose, plan);
        let command = match plan.waypoints.first() {
            Some(&pose) => MotionCommand::Target {
                pose,
                speed: plan.speed,
            },
            None => MotionCommand::Stop,
        };
        self.to_actuator(ctx, command);
        ctx.send(
            Recipient::Broadcast(AgentKind::Reasoning),
            Message::ReasoningToReasoning(ReasoningToReasoning::Intention(Intention {
                pose: self.kb.pose,
                velocity,
                goal: decision.target.point(),
                claim: self.claim,
                yielding_to: self.yielding_to,
            })),
        );
        self.decision = Some(decision);
    }

    fn stand_still(&mut self, ctx: &mut Context<'_>) {
        if !self.stopped {
            self.to_actuator(ctx, MotionCommand::Stop);
            self.stopped = true;
        }
    }
}

impl Agent for ReasoningAgent {
    fn id(&self) -> AgentId {
        AgentId::Reasoning(self.kb.robot)
    }

    fn on_message(&mut self, envelope: &Envelope, ctx: &mut Context<'_>) {
        match (&envelope.message, envelope.from) {
            (Message::MasterToReasoning(m), AgentId::Master) => {
                self.master_heard = Some(ctx.time());
                self.master_silent_noted = false;
                match m {
                    MasterToReasoning::Roles { strategy, roles } => {
                        if self.membership != Membership::Member {
                            return;
                        }
                        let role = roles
                            .iter()
                            .find(|(r, _)| *r == self.kb.robot)
                            .map(|(_, t)| t);
                        if role != self.kb.role.as_ref() {
                            ctx.decide(format!(
                                "role {} -> {}",
                                self.kb.role.as_deref().unwrap_or("none"),
                                role.map_or("none", String::as_str)
                            ));
                            self.kb.role = role.cloned();
                            self.kb.stage = 0;
                        }
                        if self.kb.strategy.as_ref() != Some(strategy) {
                            self.kb.strategy = Some(strategy.clone());
                        }
                    }
                    MasterToReasoning::Admitted { role } => {
                        if self.membership != Membership::Member {
                            ctx.decide(format!(
                                "admitted as {}",
                                role.as_deref().unwrap_or("none")
                            ));
                            self.membership = Membership::Member;
                            self.kb.role.clone_from(role);
                            self.stopped = false;
                        }
                    }
                    MasterToReasoning::Refused { reason } => {
                        if self.membership == Membership::Candidate {
                            ctx.decide(format!("refused: {reason}"));
                            self.membership = Membership::Refused(reason.clone());
                        }
                    }
                }
            }
            (Message::ReasoningToReasoning(m), AgentId::Reasoning(from)) => {
                self.on_peer(from, m, ctx);
            }
            (Message::ActuatorToReasoning(ActuatorToReasoning::Status { reflex, .. }), _) => {
                self.kb.reflex.clone_from(reflex);
            }
            _ => {}
        }
    }

    fn on_tick(&mut self, ctx: &mut Context<'_>) {
        let now = ctx.time();
        self.kb.time = now;
        if let Some(raw) = ctx.percept() {
            self.sensor.perceive(raw, &mut self.kb.percept);
            self.kb.pose = self.kb.percept.pose;
        }
        if let Some((at, _)) = &self.fault_at
            && now >= *at
            && let Some((_, reason)) = self.fault_at.take()
        {
            ctx.decide(format!("fault detected: {reason}"));
            Self::to_master(
                ctx,
                ReasoningToMaster::Fault {
                    reason: reason.clone(),
                },
            );
            self.membership = Membership::Faulted(reason);
            self.kb.role = None;
        }
        match &self.membership {
            Membership::Member => {
                let every = u64::from(self.config.heartbeat_every);
                if every > 0 && ctx.cycle() % every == 0 {
                    Self::to_master(
                        ctx,
                        ReasoningToMaster::Heartbeat {
                            pose: self.kb.pose,
                            health: self.kb.health,
                            role: self.kb.role.clone(),
                            stage: self.kb.stage,
                        },
                    );
                }
            }
            Membership::Candidate => {
                if self
                    .last_join
                    .is_none_or(|t| now - t >= self.config.join_retry)
                {
                    self.last_join = Some(now);
                    ctx.decide("asking to join");
                    Self::to_master(
                        ctx,
                        ReasoningToMaster::JoinRequest {
                            abilities: self.kb.abilities.clone(),
                            health: self.kb.health,
                            pose: self.kb.pose,
                        },
                    );
                }
                return self.stand_still(ctx);
            }
            Membership::Refused(_) | Membership::Faulted(_) => return self.stand_still(ctx),
        }
        if let Some(heard) = self.master_heard
            && now - heard > self.config.master_timeout
            && !self.master_silent_noted
        {
            self.master_silent_noted = true;
            ctx.decide(format!(
                "master silent for {:.2} s: keeping role {}",
                now - heard,
                self.kb.role.as_deref().unwrap_or("none")
            ));
        }
        if ctx.cycle() % u64::from(self.config.period) == 0 {
            self.deliberate(ctx);
        }
    }

    fn record(&self, record: &mut AgentRecord) {
        record.role.clone_from(&self.kb.role);
        record.stage = Some(self.kb.stage);
        if let Some(d) = &self.decision {
            record.skill = Some(d.skill.clone());
            record.target = Some(d.target);
        }
        record.yielding_to = self.yielding_to;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_robots_approach_closest_at_the_meeting_time() {
        let (t, d) = closest_approach(
            Point::new(-1.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(-1.0, 0.0),
            5.0,
        );
        assert!((t - 1.0).abs() < 1e-12 && d < 1e-12);
    }

    #[test]
    fn diverging_robots_are_closest_now() {
        let (t, d) = closest_approach(
            Point::new(0.0, 0.0),
            Point::new(-1.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 0.0),
            5.0,
        );
        assert_eq!((t, d), (0.0, 1.0));
    }

    #[test]
    fn a_zero_period_is_refused() {
        let config = ReasoningConfig {
            period: 0,
            ..ReasoningConfig::default()
        };
        assert!(config.check().is_err());
    }
}
