//! The context a runtime hands an agent for one cycle: the clock, its robot's percept, and
//! where its messages, decisions and wheel command go.

use crate::id::Recipient;
use crate::message::Message;
use crate::percept::Percept;
use crate::wheels::WheelSpeeds;

/// The clock of one control cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// The control cycle number.
    pub cycle: u64,
    /// The runtime's clock at the start of the cycle, seconds.
    pub time: f64,
    /// The control period, seconds.
    pub dt: f64,
}

/// What an agent produced in one cycle, for the runtime to post, trace and apply.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CycleOutput {
    /// Messages to send, in order.
    pub outbox: Vec<(Recipient, Message)>,
    /// Decisions taken, in words, for the trace.
    pub decisions: Vec<String>,
    /// The wheel command set (actuator agents).
    pub wheels: Option<WheelSpeeds>,
}

/// One agent's view of one cycle: the clock, its robot's percept, and where its messages,
/// decisions and wheel command go.
pub struct Context<'a> {
    clock: Clock,
    percept: Option<&'a Percept>,
    output: &'a mut CycleOutput,
}

impl<'a> Context<'a> {
    /// A context for one cycle writing into `output`; runtimes build these, tests may too.
    pub fn new(clock: Clock, percept: Option<&'a Percept>, output: &'a mut CycleOutput) -> Self {
        Self {
            clock,
            percept,
            output,
        }
    }

    /// The control cycle number.
    pub fn cycle(&self) -> u64 {
        self.clock.cycle
    }

    /// The runtime's clock at the start of the cycle, seconds.
    pub fn time(&self) -> f64 {
        self.clock.time
    }

    /// The control period, seconds.
    pub fn dt(&self) -> f64 {
        self.clock.dt
    }

    /// This robot's percept (none for the master, or when the robot is not in the world).
    pub fn percept(&self) -> Option<&Percept> {
        self.percept
    }

    /// Sends `message`; it is delivered at the start of the next cycle at the earliest.
    pub fn send(&mut self, to: Recipient, message: Message) {
        self.output.outbox.push((to, message));
    }

    /// Records a decision in the trace, in words.
    pub fn decide(&mut self, decision: impl Into<String>) {
        self.output.decisions.push(decision.into());
    }

    /// Sets this cycle's wheel command (actuator agents).
    pub fn actuate(&mut self, wheels: WheelSpeeds) {
        self.output.wheels = Some(wheels);
    }
}
