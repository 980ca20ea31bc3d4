//! The agent abstraction: a state machine driven by messages and ticks, unaware of the
//! runtime that drives it, and the context a runtime hands it for one cycle.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point, Pose, WheelSpeeds};
use crate::id::{AgentId, Recipient, RobotId};
use crate::message::{Envelope, Message};
use crate::trace::AgentRecord;

/// An agent of the architecture. A runtime calls, once per control cycle, [`Agent::on_message`]
/// for every message delivered that cycle (in (sent cycle, sender, sequence) order) and then
/// [`Agent::on_tick`]. Agents never read a clock or a random source: time, percepts and the
/// outbox come through the [`Context`], so the same agent runs under any runtime.
pub trait Agent: Send {
    /// The agent's address.
    fn id(&self) -> AgentId;

    /// One delivered message.
    fn on_message(&mut self, envelope: &Envelope, ctx: &mut Context<'_>);

    /// The cycle's own work, after the messages.
    fn on_tick(&mut self, ctx: &mut Context<'_>);

    /// Fills the agent's part of the cycle record (role, stage, targets...). The runtime
    /// has already set `id`, `alive` and the decisions of the cycle.
    fn record(&self, record: &mut AgentRecord);
}

/// What a robot senses in one cycle (the sensor level's input): its pose and the nearby
/// things it could touch.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Percept {
    /// The robot's pose.
    pub pose: Pose,
    /// Obstacles within sensing range.
    pub contacts: Vec<Contact>,
}

/// An obstacle near a robot: a wall's nearest point (radius 0) or another robot's centre
/// and radius.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// World-frame point, metres.
    pub point: Point,
    /// Radius around `point`, metres.
    pub radius: f64,
    /// What it is.
    pub kind: ContactKind,
}

/// The kind of an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactKind {
    /// A wall or other fixed obstacle.
    Wall,
    /// Another robot.
    Robot(RobotId),
}

/// One agent's view of one cycle: the clock, its robot's percept, and where its messages,
/// decisions and wheel command go.
pub struct Context<'a> {
    cycle: u64,
    time: f64,
    dt: f64,
    percept: Option<&'a Percept>,
    outbox: &'a mut Vec<(Recipient, Message)>,
    decisions: &'a mut Vec<String>,
    wheels: &'a mut Option<WheelSpeeds>,
}

impl<'a> Context<'a> {
    /// A context for one cycle; runtimes build these, tests may too.
    pub fn new(
        cycle: u64,
        time: f64,
        dt: f64,
        percept: Option<&'a Percept>,
        outbox: &'a mut Vec<(Recipient, Message)>,
        decisions: &'a mut Vec<String>,
        wheels: &'a mut Option<WheelSpeeds>,
    ) -> Self {
        Self {
            cycle,
            time,
            dt,
            percept,
            outbox,
            decisions,
            wheels,
        }
    }

    /// The control cycle number.
    pub fn cycle(&self) -> u64 {
        self.cycle
    }

    /// The runtime's clock at the start of the cycle, seconds.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The control period, seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// This robot's percept (none for the master, or when the robot is not in the world).
    pub fn percept(&self) -> Option<&Percept> {
        self.percept
    }

    /// Sends `message`; it is delivered at the start of the next cycle at the earliest.
    pub fn send(&mut self, to: Recipient, message: Message) {
        self.outbox.push((to, message));
    }

    /// Records a decision in the trace, in words.
    pub fn decide(&mut self, decision: impl Into<String>) {
        self.decisions.push(decision.into());
    }

    /// Sets this cycle's wheel command (actuator agents).
    pub fn actuate(&mut self, wheels: WheelSpeeds) {
        *self.wheels = Some(wheels);
    }
}
