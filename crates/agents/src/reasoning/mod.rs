//! The reasoning agent: a robot's dynamic knowledge base, its reasoning policy and path
//! planner (the decision hierarchy's upper levels), its membership of the team, and the
//! negotiation of conflicting paths with its teammates.

mod config;
mod membership;
mod motion;
mod negotiation;

pub use config::ReasoningConfig;
pub use membership::Membership;
pub use motion::{closest_approach, plan_velocity};

use hymas_geom::Pose;

use crate::agent::Agent;
use crate::context::Context;
use crate::error::Result;
use crate::hierarchy::{Decision, DecisionLevel, PassThrough, Plan, PlanningLevel, SensorLevel};
use crate::id::{AgentId, AgentKind, Recipient, RobotId};
use crate::knowledge::DynamicKnowledge;
use crate::message::{
    ActuatorToReasoning, Envelope, Intention, MasterToReasoning, Message, MotionCommand,
    ReasoningToActuator, ReasoningToMaster, ReasoningToReasoning,
};
use crate::trace::{KindRecord, ReasoningRecord};
use crate::transport::Presence;
use negotiation::Negotiation;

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
    master_gone: bool,
    fault_at: Option<(f64, String)>,
    negotiation: Negotiation,
    decision: Option<Decision>,
    free_plan: Plan,
    plan: Plan,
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
            kb: DynamicKnowledge::new(robot),
            config,
            sensor: Box::new(PassThrough),
            policy,
            planner,
            membership: Membership::Member,
            last_join: None,
            master_heard: None,
            master_silent_noted: false,
            master_gone: false,
            fault_at: None,
            negotiation: Negotiation::new(robot, config),
            decision: None,
            free_plan: Plan::default(),
            plan: Plan::default(),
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

    fn on_master(&mut self, message: &MasterToReasoning, ctx: &mut Context<'_>) {
        self.master_heard = Some(ctx.time());
        self.master_silent_noted = false;
        match message {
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
                    ctx.decide(format!("admitted as {}", role.as_deref().unwrap_or("none")));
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
            MasterToReasoning::Model(model) => {
                if self.kb.model_version.is_none_or(|v| v < model.version) {
                    self.policy.learn(model);
                    self.kb.model_version = Some(model.version);
                }
            }
        }
    }

    fn deliberate(&mut self, ctx: &mut Context<'_>) {
        let decision = self.policy.decide(&self.kb);
        self.kb.stage = decision.stage;
        self.negotiation.claim = decision.claim;
        self.free_plan.waypoints.clear();
        self.planner
            .plan(self.kb.pose, &decision, &[], &mut self.free_plan);
        let free_velocity = plan_velocity(self.kb.pose, &self.free_plan);
        let was_yielding = self
            .negotiation
            .round(self.kb.pose.point(), free_velocity, ctx);
        let keep_out = self.negotiation.keep_out();
        let plan = if keep_out.is_empty() {
            &self.free_plan
        } else {
            self.plan.waypoints.clear();
            self.planner
                .plan(self.kb.pose, &decision, keep_out, &mut self.plan);
            &self.plan
        };
        let yielding_to = self.negotiation.yielding_to();
        if was_yielding != yielding_to
            && let Some(peer) = yielding_to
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
                claim: self.negotiation.claim,
                yielding_to,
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

    /// Reports the injected fault once its time has come.
    fn detect_fault(&mut self, ctx: &mut Context<'_>) {
        if let Some((at, _)) = &self.fault_at
            && ctx.time() >= *at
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
    }

    /// A member's heartbeat, a candidate's join request; false when the robot is not a
    /// member and stands still instead of deliberating.
    fn keep_membership(&mut self, ctx: &mut Context<'_>) -> bool {
        let now = ctx.time();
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
                return true;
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
            }
            Membership::Refused(_) | Membership::Faulted(_) => {}
        }
        self.stand_still(ctx);
        false
    }

    /// Notes once that the master has gone silent; the robot keeps its role.
    fn note_master_silence(&mut self, ctx: &mut Context<'_>) {
        let now = ctx.time();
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
    }
}

impl Agent for ReasoningAgent {
    fn id(&self) -> AgentId {
        AgentId::Reasoning(self.kb.robot)
    }

    fn on_message(&mut self, envelope: &Envelope, ctx: &mut Context<'_>) {
        match (&envelope.message, envelope.from) {
            (Message::MasterToReasoning(m), AgentId::Master) => self.on_master(m, ctx),
            (Message::ReasoningToReasoning(m), AgentId::Reasoning(from)) => {
                self.negotiation.on_message(from, m, ctx);
            }
            (Message::ActuatorToReasoning(ActuatorToReasoning::Status { reflex, .. }), _) => {
                self.kb.reflex.clone_from(reflex);
            }
            _ => {}
        }
    }

    /// The master's process vanished: the robot keeps its role, plan and reflexes and says
    /// so; a new master is joined through the heartbeats (or the join request) it hears.
    fn on_presence(&mut self, presence: &Presence, ctx: &mut Context<'_>) {
        if presence.agent != AgentId::Master || presence.alive != self.master_gone {
            return;
        }
        self.master_gone = !presence.alive;
        if self.master_gone {
            ctx.decide(format!(
                "master gone: keeping role {}",
                self.kb.role.as_deref().unwrap_or("none")
            ));
        } else {
            ctx.decide("master back");
            // A candidate asks the new master at once rather than at its next retry.
            self.last_join = None;
        }
    }

    fn on_tick(&mut self, ctx: &mut Context<'_>) {
        self.kb.time = ctx.time();
        if let Some(raw) = ctx.percept() {
            self.sensor.perceive(raw, &mut self.kb.percept);
            self.kb.pose = self.kb.percept.pose;
        }
        self.detect_fault(ctx);
        if !self.keep_membership(ctx) {
            return;
        }
        self.note_master_silence(ctx);
        if ctx.cycle() % u64::from(self.config.period) == 0 {
            self.deliberate(ctx);
        }
        for experience in self.policy.take_experience() {
            Self::to_master(ctx, ReasoningToMaster::Experience(experience));
        }
    }

    fn record(&self) -> KindRecord {
        KindRecord::Reasoning(ReasoningRecord {
            role: self.kb.role.clone(),
            stage: self.kb.stage,
            skill: self.decision.as_ref().map(|d| d.skill.clone()),
            target: self.decision.as_ref().map(|d| d.target),
            yielding_to: self.negotiation.yielding_to(),
        })
    }
}
