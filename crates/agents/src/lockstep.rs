//! The lockstep runtime: simulated time, one cycle at a time, bit-for-bit reproducible
//! whatever the number of threads.

use rayon::prelude::*;

use crate::agent::Agent;
use crate::bus::{Bus, Dropped};
use crate::check::check_range;
use crate::context::{Clock, Context, CycleOutput};
use crate::error::{Error, Result};
use crate::id::{AgentId, RobotId};
use crate::message::SharedEnvelope;
use crate::percept::Percept;
use crate::trace::{AgentRecord, CycleRecord, RECORD_VERSION};
use crate::transport::{Presence, Transport};
use crate::wheels::WheelSpeeds;
use crate::world::World;

struct Slot {
    id: AgentId,
    agent: Box<dyn Agent>,
    alive: bool,
    robot: Option<usize>,
    inbox: Vec<SharedEnvelope>,
    presence: Vec<Presence>,
    output: CycleOutput,
}

impl Slot {
    fn run(&mut self, clock: Clock, percepts: &[Percept], sensed: &[bool]) {
        if !self.alive {
            return;
        }
        let percept = self.robot.filter(|&r| sensed[r]).map(|r| &percepts[r]);
        let mut ctx = Context::new(clock, percept, &mut self.output);
        for change in &self.presence {
            self.agent.on_presence(change, &mut ctx);
        }
        for envelope in &self.inbox {
            self.agent.on_message(envelope, &mut ctx);
        }
        self.agent.on_tick(&mut ctx);
    }
}

/// Runs agents in lockstep with a world. Cycle k, at time k * dt: every live agent gets the
/// messages due (those sent in cycle k - 1, or earlier with injected latency) in
/// (sent cycle, sender, sequence) order, then ticks; agents run in parallel on the worker
/// threads but see nothing of each other's cycle k. Their outboxes are then posted in agent
/// order (so sequence numbers and the transport's random draws do not depend on threads),
/// the actuators' wheel commands go to the world, and the world steps by dt.
pub struct Lockstep<W: World> {
    world: W,
    bus: Bus,
    dt: f64,
    cycle: u64,
    slots: Vec<Slot>,
    robots: Vec<RobotId>,
    percepts: Vec<Percept>,
    sensed: Vec<bool>,
    pool: Option<rayon::ThreadPool>,
    record: CycleRecord,
    dropped: Vec<Dropped>,
}

impl<W: World> Lockstep<W> {
    /// A runtime over `world` and `transport` with control period `dt` seconds, running
    /// agents on `threads` threads (1: on the caller's thread, no pool).
    pub fn new(world: W, transport: Box<dyn Transport>, dt: f64, threads: usize) -> Result<Self> {
        check_range("dt", dt, 1e-6, 10.0, "a control period in (0, 10] seconds")?;
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| Error::ThreadPool(e.to_string()))?,
            )
        } else {
            None
        };
        Ok(Self {
            world,
            bus: Bus::new(transport),
            dt,
            cycle: 0,
            slots: Vec::new(),
            robots: Vec::new(),
            percepts: Vec::new(),
            sensed: Vec::new(),
            pool,
            record: CycleRecord {
                version: RECORD_VERSION,
                ..CycleRecord::default()
            },
            dropped: Vec::new(),
        })
    }

    /// Adds an agent; fails if one with the same address is there.
    pub fn add(&mut self, agent: Box<dyn Agent>) -> Result<()> {
        let id = agent.id();
        if !self.bus.register(id) {
            return Err(Error::DuplicateAgent(id.to_string()));
        }
        let robot = id.robot().map(|r| match self.robots.binary_search(&r) {
            Ok(k) => k,
            Err(k) => {
                self.robots.insert(k, r);
                self.percepts.insert(k, Percept::default());
                self.sensed.insert(k, false);
                for slot in &mut self.slots {
                    if let Some(j) = &mut slot.robot
                        && *j >= k
                    {
                        *j += 1;
                    }
                }
                k
            }
        });
        let slot = Slot {
            id,
            agent,
            alive: true,
            robot,
            inbox: Vec::new(),
            presence: Vec::new(),
            output: CycleOutput::default(),
        };
        let at = self.slots.partition_point(|s| s.id < id);
        self.slots.insert(at, slot);
        Ok(())
    }

    /// Stops agent `id`: it neither receives nor ticks until revived; messages for it are
    /// lost meanwhile. A killed actuator's wheels are stopped.
    pub fn kill(&mut self, id: AgentId) {
        if let Some(slot) = self.slots.iter_mut().find(|s| s.id == id) {
            slot.alive = false;
        }
        if let AgentId::Actuator(robot) = id {
            self.world.actuate(robot, WheelSpeeds::ZERO);
        }
    }

    /// Kills both agents of `robot` (a breakdown).
    pub fn kill_robot(&mut self, robot: RobotId) {
        self.kill(AgentId::Reasoning(robot));
        self.kill(AgentId::Actuator(robot));
    }

    /// Brings agent `id` back with the state it had.
    pub fn revive(&mut self, id: AgentId) {
        if let Some(slot) = self.slots.iter_mut().find(|s| s.id == id) {
            slot.alive = true;
        }
    }

    /// The next cycle's number.
    pub fn cycle(&self) -> u64 {
        self.cycle
    }

    /// The control period, seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The world.
    pub fn world(&self) -> &W {
        &self.world
    }

    /// The world, to change it between cycles.
    pub fn world_mut(&mut self) -> &mut W {
        &mut self.world
    }

    /// Runs one cycle and returns its record.
    pub fn step(&mut self) -> &CycleRecord {
        let clock = Clock {
            cycle: self.cycle,
            time: self.cycle as f64 * self.dt,
            dt: self.dt,
        };
        self.deliver_and_sense(clock.cycle);
        self.run_agents(clock);
        self.post_outputs(clock);
        self.world.step(clock.dt);
        self.cycle += 1;
        &self.record
    }

    /// Fills every inbox with the messages due (a dead agent's are lost) and senses every
    /// robot.
    fn deliver_and_sense(&mut self, cycle: u64) {
        for slot in &mut self.slots {
            slot.inbox.clear();
            slot.presence.clear();
            self.bus.collect(slot.id, cycle, &mut slot.inbox);
            self.bus.presence(slot.id, &mut slot.presence);
            if !slot.alive {
                slot.inbox.clear();
                slot.presence.clear();
            }
        }
        for (k, &robot) in self.robots.iter().enumerate() {
            self.sensed[k] = self.world.sense(robot, &mut self.percepts[k]);
        }
    }

    fn run_agents(&mut self, clock: Clock) {
        let (percepts, sensed) = (&self.percepts, &self.sensed);
        match &self.pool {
            Some(pool) => pool.install(|| {
                self.slots
                    .par_iter_mut()
                    .for_each(|s| s.run(clock, percepts, sensed));
            }),
            None => {
                for s in &mut self.slots {
                    s.run(clock, percepts, sensed);
                }
            }
        }
    }

    /// In agent order: posts each outbox, applies each wheel command and records each agent.
    fn post_outputs(&mut self, clock: Clock) {
        let record = &mut self.record;
        record.cycle = clock.cycle;
        record.time = clock.time;
        record.messages.clear();
        self.dropped.clear();
        record.agents.resize_with(self.slots.len(), || {
            AgentRecord::new(AgentId::Master, false)
        });
        for (slot, r) in self.slots.iter_mut().zip(&mut record.agents) {
            let output = &mut slot.output;
            for (to, message) in output.outbox.drain(..) {
                let envelope = self.bus.post(
                    slot.id,
                    to,
                    message,
                    clock.cycle,
                    clock.time,
                    &mut self.dropped,
                );
                record.messages.push(envelope);
            }
            if let (Some(w), Some(robot)) = (output.wheels.take(), slot.id.robot()) {
                self.world.actuate(robot, w);
            }
            r.reset(slot.id, slot.alive);
            r.received = slot.inbox.len();
            r.decisions.append(&mut output.decisions);
            if slot.alive {
                r.kind = slot.agent.record();
            }
        }
        record.dropped.clone_from(&self.dropped);
    }

    /// Runs `cycles` cycles, passing each record to `each`.
    pub fn run(&mut self, cycles: u64, mut each: impl FnMut(&CycleRecord)) {
        for _ in 0..cycles {
            each(self.step());
        }
    }
}
