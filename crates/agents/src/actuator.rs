//! The actuator agent: executes motion commands through a wheel controller, with saturation,
//! keeps executing the last command when reasoning is late, and runs reflexes that need no
//! reasoning.

use hymas_geom::wrap_angle;
use serde::{Deserialize, Serialize};

use crate::agent::Agent;
use crate::check::check_range;
use crate::context::Context;
use crate::error::Result;
use crate::hierarchy::ActionLevel;
use crate::id::{AgentId, Recipient, RobotId};
use crate::message::{ActuatorToReasoning, Envelope, Message, MotionCommand, ReasoningToActuator};
use crate::percept::{ContactKind, Percept};
use crate::trace::{ActuatorRecord, KindRecord};
use crate::wheels::WheelSpeeds;

/// Actuator parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorConfig {
    /// Robot radius, metres (`> 0`).
    pub radius: f64,
    /// Distance between the wheels, metres (`> 0`).
    pub track: f64,
    /// Fastest rim speed of either wheel, m/s (`> 0`); faster commands are scaled down.
    pub max_wheel_speed: f64,
    /// Whether the reflex stops the robot before a wall.
    pub reflex_walls: bool,
    /// Whether the reflex stops the robot before another robot.
    pub reflex_robots: bool,
    /// Look-ahead of the reflex, seconds: it fires when the clearance ahead is less than
    /// the forward speed times this, plus `reflex_margin`.
    pub reflex_time: f64,
    /// Extra clearance kept by the reflex, metres.
    pub reflex_margin: f64,
    /// Half-angle of the cone ahead (or behind, when reversing) the reflex watches, radians.
    pub reflex_cone: f64,
}

impl Default for ActuatorConfig {
    fn default() -> Self {
        Self {
            radius: 0.04,
            track: 0.075,
            max_wheel_speed: 1.2,
            reflex_walls: true,
            reflex_robots: true,
            reflex_time: 0.15,
            reflex_margin: 0.02,
            reflex_cone: 1.2,
        }
    }
}

impl ActuatorConfig {
    /// Checks every parameter's range.
    pub fn check(&self) -> Result<()> {
        let pos = "a finite number > 0";
        check_range("radius", self.radius, 1e-6, 1e3, pos)?;
        check_range("track", self.track, 1e-6, 1e3, pos)?;
        check_range("max_wheel_speed", self.max_wheel_speed, 1e-6, 1e3, pos)?;
        check_range("reflex_time", self.reflex_time, 0.0, 10.0, "0 to 10 s")?;
        check_range("reflex_margin", self.reflex_margin, 0.0, 10.0, "0 to 10 m")?;
        check_range("reflex_cone", self.reflex_cone, 0.0, 3.2, "0 to pi")?;
        Ok(())
    }
}

/// A robot's actuator agent.
pub struct ActuatorAgent {
    robot: RobotId,
    config: ActuatorConfig,
    controller: Box<dyn ActionLevel>,
    command: MotionCommand,
    wheels: WheelSpeeds,
    reflex: Option<&'static str>,
}

impl ActuatorAgent {
    /// An actuator for `robot` using `controller`; it stands still until commanded.
    pub fn new(
        robot: RobotId,
        config: ActuatorConfig,
        controller: Box<dyn ActionLevel>,
    ) -> Result<Self> {
        config.check()?;
        Ok(Self {
            robot,
            config,
            controller,
            command: MotionCommand::Stop,
            wheels: WheelSpeeds::ZERO,
            reflex: None,
        })
    }

    /// The command being executed.
    pub fn command(&self) -> MotionCommand {
        self.command
    }

    /// The reflex that blocks forward (or backward) motion at speed `v`, if any.
    fn reflex_for(&self, percept: &Percept, v: f64) -> Option<&'static str> {
        if v == 0.0 {
            return None;
        }
        let c = &self.config;
        let me = percept.pose.point();
        for contact in &percept.contacts {
            let name = match contact.kind {
                ContactKind::Wall if c.reflex_walls => "stop_before_wall",
                ContactKind::Robot(_) if c.reflex_robots => "stop_before_robot",
                _ => continue,
            };
            let rel = contact.point - me;
            let clearance = rel.norm() - contact.radius - c.radius;
            let bearing = wrap_angle(rel.y.atan2(rel.x) - percept.pose.theta);
            let ahead = if v > 0.0 {
                bearing.abs() < c.reflex_cone
            } else {
                bearing.abs() > std::f64::consts::PI - c.reflex_cone
            };
            if ahead && clearance < v.abs() * c.reflex_time + c.reflex_margin {
                return Some(name);
            }
        }
        None
    }
}

impl Agent for ActuatorAgent {
    fn id(&self) -> AgentId {
        AgentId::Actuator(self.robot)
    }

    fn on_message(&mut self, envelope: &Envelope, _ctx: &mut Context<'_>) {
        if let Message::ReasoningToActuator(ReasoningToActuator::Command(command)) =
            &envelope.message
        {
            self.command = *command;
        }
    }

    fn on_tick(&mut self, ctx: &mut Context<'_>) {
        let Some(percept) = ctx.percept() else {
            ctx.actuate(WheelSpeeds::ZERO);
            return;
        };
        let c = self.config;
        let raw = self
            .controller
            .wheels(percept.pose, &self.command, ctx.dt())
            .saturate(c.max_wheel_speed);
        let (mut v, omega) = raw.to_unicycle(c.track);
        let reflex = self.reflex_for(percept, v);
        if reflex.is_some() {
            // Stop the motion toward the obstacle; turning (away) stays allowed.
            v = 0.0;
        }
        let wheels = WheelSpeeds::from_unicycle(v, omega, c.track).saturate(c.max_wheel_speed);
        self.wheels = wheels;
        ctx.actuate(wheels);
        if reflex != self.reflex {
            match reflex {
                Some(name) => ctx.decide(format!("reflex {name}")),
                None => ctx.decide("reflex released"),
            }
            self.reflex = reflex;
            ctx.send(
                Recipient::One(AgentId::Reasoning(self.robot)),
                Message::ActuatorToReasoning(ActuatorToReasoning::Status {
                    wheels,
                    reflex: reflex.map(str::to_owned),
                }),
            );
        }
    }

    fn record(&self) -> KindRecord {
        let target = match self.command {
            MotionCommand::Target { pose, .. } => Some(pose),
            _ => None,
        };
        KindRecord::Actuator(ActuatorRecord {
            wheels: self.wheels,
            reflex: self.reflex.map(str::to_owned),
            target,
        })
    }
}
