//! The hybrid multi-agent runtime of Section 2 and Fig. 1 of the paper, generic (it knows
//! nothing of soccer): a [`MasterAgent`] holding the team's global knowledge (static
//! knowledge, strategies and rational rules from a [`RuleBook`]) that assigns roles through
//! `hymas-roles`, watches heartbeats and admits new robots; per robot, a [`ReasoningAgent`]
//! (dynamic knowledge, a pluggable policy and path planner, intention sharing, negotiation
//! of conflicting paths) and an [`ActuatorAgent`] (wheel controller, saturation, reflexes).
//! Agents are state machines driven by messages ([`Envelope`]s on a [`Bus`] over a
//! [`Transport`]) and ticks; the same agents run under [`Lockstep`] (simulated time,
//! reproducible) or [`RealTime`] (a thread per agent, the wall clock). The four levels of
//! Fig. 2 are the traits [`SensorLevel`], [`DecisionLevel`], [`PlanningLevel`] and
//! [`ActionLevel`]; [`toy`] has small implementations and a toy world.
//!
//! ```
//! use hymas_agents::toy::{GoToPolicy, StraightLinePlanner, ToyWorld, UnicycleController};
//! use hymas_agents::{
//!     ActuatorAgent, ActuatorConfig, AgentId, Claim, InProcess, Lockstep, Pose, ReasoningAgent,
//!     ReasoningConfig, RobotId,
//! };
//!
//! let robot = RobotId(1);
//! let mut world = ToyWorld::new(1.0, 1.0, 0.075, 0.3);
//! world.add_robot(robot, Pose::new(-0.5, 0.0, 0.0), 0.04);
//! let mut runtime = Lockstep::new(world, Box::new(InProcess::new()), 1.0 / 60.0, 1)?;
//! let policy = GoToPolicy { sites: vec![], speed: 0.5, claim: Claim { priority: 0, benefit: 0.0 } };
//! let planner = StraightLinePlanner { stop_margin: 0.02 };
//! let reasoning = ReasoningAgent::new(robot, ReasoningConfig::default(), Box::new(policy), Box::new(planner))?
//!     .with_objectives(vec![Pose::new(0.5, 0.0, 0.0)]);
//! let controller = UnicycleController { track: 0.075, heading_gain: 4.0, tolerance: 0.01 };
//! runtime.add(Box::new(reasoning))?;
//! runtime.add(Box::new(ActuatorAgent::new(robot, ActuatorConfig::default(), Box::new(controller))?))?;
//! let record = runtime.step();
//! assert_eq!(record.agent(AgentId::Reasoning(robot)).unwrap().skill(), Some("go_to_objective"));
//! runtime.run(240, |_| {});
//! let x = runtime.world().robot(robot).unwrap().pose.x;
//! assert!((x - 0.5).abs() < 0.02, "{x}");
//! # Ok::<(), hymas_agents::Error>(())
//! ```
#![deny(missing_docs)]

mod actuator;
mod agent;
mod bus;
mod check;
mod context;
mod error;
mod hierarchy;
mod id;
mod knowledge;
mod lockstep;
mod master;
pub mod message;
mod percept;
mod realtime;
mod reasoning;
mod rules;
mod trace;
mod transport;
mod wheels;
mod world;

pub mod toy;

pub use actuator::{ActuatorAgent, ActuatorConfig};
pub use agent::Agent;
pub use bus::{Bus, Dropped};
pub use context::{Clock, Context, CycleOutput};
pub use error::{Error, Result};
pub use hierarchy::{
    ActionLevel, Decision, DecisionLevel, KeepOut, PassThrough, Plan, PlanningLevel, SensorLevel,
};
pub use hymas_geom::{Point, Pose, wrap_angle};
pub use id::{AgentId, AgentKind, Recipient, RobotId};
pub use knowledge::DynamicKnowledge;
pub use lockstep::Lockstep;
pub use master::{BenefitModel, Learning, MasterAgent, MasterConfig, RobotView, TeamKnowledge};
pub use message::{
    ActuatorToReasoning, Claim, Envelope, Experience, Intention, MasterToReasoning, Message,
    ModelUpdate, MotionCommand, ReasoningToActuator, ReasoningToMaster, ReasoningToReasoning,
    SharedEnvelope, Wire,
};
pub use percept::{Contact, ContactKind, Percept};
pub use realtime::{RealTime, RealTimeStats};
pub use reasoning::{Membership, ReasoningAgent, ReasoningConfig, closest_approach, plan_velocity};
pub use rules::{Action, Condition, FactSource, Facts, Op, Rule, RuleBook, Strategy};
pub use trace::{
    ActuatorRecord, AgentRecord, CycleRecord, KindRecord, MasterRecord, RECORD_VERSION,
    ReasoningRecord,
};
pub use transport::{Delivery, InProcess, LinkFaults, Presence, Routing, Transport};
pub use wheels::WheelSpeeds;
pub use world::World;

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
