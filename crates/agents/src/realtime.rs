//! The real-time runtime: a thread per agent and one for the world, on the wall clock. The
//! same agents as in lockstep; cycle k starts at epoch + k * dt, and an agent that overruns
//! its cycle misses a deadline (counted) and skips to the current cycle.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::agent::Agent;
use crate::bus::{Bus, Dropped};
use crate::check::check_range;
use crate::context::{Clock, Context, CycleOutput};
use crate::error::{Error, Result};
use crate::id::AgentId;
use crate::message::SharedEnvelope;
use crate::percept::Percept;
use crate::trace::AgentRecord;
use crate::transport::Transport;
use crate::wheels::WheelSpeeds;
use crate::world::World;

/// Locks, ignoring poisoning (a panicking agent thread must not take the others down).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

struct Shared<W> {
    bus: Mutex<Bus>,
    world: Mutex<W>,
    trace: Mutex<Vec<SharedEnvelope>>,
    dropped: Mutex<Vec<Dropped>>,
    stop: AtomicBool,
    dt: f64,
    epoch: Instant,
}

struct Cell {
    id: AgentId,
    agent: Mutex<Box<dyn Agent>>,
    alive: AtomicBool,
    record: Mutex<AgentRecord>,
    decisions: Mutex<Vec<(u64, String)>>,
    cycles: AtomicU64,
    misses: AtomicU64,
}

/// Per-agent timing counts of a real-time run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RealTimeStats {
    /// (agent, cycles run, deadlines missed).
    pub agents: Vec<(AgentId, u64, u64)>,
}

/// Agents on their own threads, the world stepped by another, all on the wall clock.
pub struct RealTime<W: World + 'static> {
    shared: Arc<Shared<W>>,
    cells: Vec<Arc<Cell>>,
    threads: Vec<JoinHandle<()>>,
}

impl<W: World + 'static> RealTime<W> {
    /// Starts `agents` and `world` now, with control period `dt` seconds.
    pub fn start(
        world: W,
        transport: Box<dyn Transport>,
        dt: f64,
        agents: Vec<Box<dyn Agent>>,
    ) -> Result<Self> {
        Self::start_at(world, transport, dt, agents, Instant::now())
    }

    /// Starts `agents` and `world` with cycle 0 at `epoch`, which may be in the past: the
    /// processes of one team given the same epoch number their cycles alike. Each agent
    /// starts at the cycle under way.
    pub fn start_at(
        world: W,
        transport: Box<dyn Transport>,
        dt: f64,
        agents: Vec<Box<dyn Agent>>,
        epoch: Instant,
    ) -> Result<Self> {
        check_range(
            "dt",
            dt,
            1e-4,
            10.0,
            "a control period in [0.0001, 10] seconds",
        )?;
        let mut bus = Bus::new(transport);
        for a in &agents {
            if !bus.register(a.id()) {
                return Err(Error::DuplicateAgent(a.id().to_string()));
            }
        }
        let shared = Arc::new(Shared {
            bus: Mutex::new(bus),
            world: Mutex::new(world),
            trace: Mutex::new(Vec::new()),
            dropped: Mutex::new(Vec::new()),
            stop: AtomicBool::new(false),
            dt,
            epoch,
        });
        let cells: Vec<Arc<Cell>> = agents
            .into_iter()
            .map(|agent| {
                let id = agent.id();
                Arc::new(Cell {
                    id,
                    agent: Mutex::new(agent),
                    alive: AtomicBool::new(true),
                    record: Mutex::new(AgentRecord::new(id, true)),
                    decisions: Mutex::new(Vec::new()),
                    cycles: AtomicU64::new(0),
                    misses: AtomicU64::new(0),
                })
            })
            .collect();
        let mut threads = Vec::new();
        let world_shared = Arc::clone(&shared);
        threads.push(
            std::thread::Builder::new()
                .name("hymas-world".into())
                .spawn(move || world_loop(&world_shared))
                .map_err(|e| Error::ThreadPool(e.to_string()))?,
        );
        for cell in &cells {
            let (shared, cell) = (Arc::clone(&shared), Arc::clone(cell));
            threads.push(
                std::thread::Builder::new()
                    .name(format!("hymas-{}", cell.id))
                    .spawn(move || agent_loop(&shared, &cell))
                    .map_err(|e| Error::ThreadPool(e.to_string()))?,
            );
        }
        Ok(Self {
            shared,
            cells,
            threads,
        })
    }

    fn cell(&self, id: AgentId) -> Option<&Arc<Cell>> {
        self.cells.iter().find(|c| c.id == id)
    }

    /// Stops agent `id` (it neither receives nor ticks); a killed actuator's wheels stop.
    pub fn kill(&self, id: AgentId) {
        if let Some(c) = self.cell(id) {
            c.alive.store(false, Ordering::SeqCst);
        }
        if let AgentId::Actuator(robot) = id {
            lock(&self.shared.world).actuate(robot, WheelSpeeds::ZERO);
        }
    }

    /// Kills both agents of `robot`.
    pub fn kill_robot(&self, robot: crate::id::RobotId) {
        self.kill(AgentId::Reasoning(robot));
        self.kill(AgentId::Actuator(robot));
    }

    /// Brings agent `id` back.
    pub fn revive(&self, id: AgentId) {
        if let Some(c) = self.cell(id) {
            c.alive.store(true, Ordering::SeqCst);
        }
    }

    /// The wall-clock cycle now.
    pub fn cycle_now(&self) -> u64 {
        (self.shared.epoch.elapsed().as_secs_f64() / self.shared.dt) as u64
    }

    /// The last record of agent `id`.
    pub fn record(&self, id: AgentId) -> Option<AgentRecord> {
        self.cell(id).map(|c| lock(&c.record).clone())
    }

    /// Every decision of agent `id` so far, with its cycle.
    pub fn decisions(&self, id: AgentId) -> Vec<(u64, String)> {
        self.cell(id)
            .map(|c| lock(&c.decisions).clone())
            .unwrap_or_default()
    }

    /// Runs `f` on the world (briefly: the world thread waits meanwhile).
    pub fn with_world<T>(&self, f: impl FnOnce(&W) -> T) -> T {
        f(&lock(&self.shared.world))
    }

    /// Every message sent so far, in posting order.
    pub fn messages(&self) -> Vec<SharedEnvelope> {
        lock(&self.shared.trace).clone()
    }

    /// Sleeps until `condition` holds of the agents' records, checking every 10 ms, for at
    /// most `timeout`; returns whether it held.
    pub fn wait_until(&self, timeout: Duration, mut condition: impl FnMut(&Self) -> bool) -> bool {
        let end = Instant::now() + timeout;
        loop {
            if condition(self) {
                return true;
            }
            if Instant::now() >= end {
                return false;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Stops every thread and returns the timing counts.
    pub fn stop(mut self) -> RealTimeStats {
        self.shared.stop.store(true, Ordering::SeqCst);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
        self.stats()
    }

    /// The timing counts so far.
    pub fn stats(&self) -> RealTimeStats {
        RealTimeStats {
            agents: self
                .cells
                .iter()
                .map(|c| {
                    (
                        c.id,
                        c.cycles.load(Ordering::SeqCst),
                        c.misses.load(Ordering::SeqCst),
                    )
                })
                .collect(),
        }
    }
}

impl<W: World + 'static> Drop for RealTime<W> {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

fn sleep_until(shared: &Shared<impl World>, at: Instant) {
    while !shared.stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        if now >= at {
            return;
        }
        std::thread::sleep((at - now).min(Duration::from_millis(20)));
    }
}

fn cycle_start<W>(shared: &Shared<W>, k: u64) -> Instant {
    shared.epoch + Duration::from_secs_f64(k as f64 * shared.dt)
}

/// The cycle under way on the wall clock.
fn cycle_under_way<W>(shared: &Shared<W>) -> u64 {
    (shared.epoch.elapsed().as_secs_f64() / shared.dt) as u64
}

fn world_loop<W: World>(shared: &Shared<W>) {
    let mut steps = cycle_under_way(shared);
    while !shared.stop.load(Ordering::Relaxed) {
        sleep_until(shared, cycle_start(shared, steps + 1));
        let due = cycle_under_way(shared);
        let mut world = lock(&shared.world);
        while steps < due {
            world.step(shared.dt);
            steps += 1;
        }
    }
}

fn agent_loop<W: World>(shared: &Shared<W>, cell: &Cell) {
    let dt = shared.dt;
    let robot = cell.id.robot();
    let mut inbox = Vec::new();
    let mut presence = Vec::new();
    let mut output = CycleOutput::default();
    let mut percept = Percept::default();
    let mut k = cycle_under_way(shared);
    while !shared.stop.load(Ordering::Relaxed) {
        sleep_until(shared, cycle_start(shared, k));
        inbox.clear();
        presence.clear();
        {
            let mut bus = lock(&shared.bus);
            bus.presence(cell.id, &mut presence);
            bus.collect(cell.id, k, &mut inbox);
        }
        if cell.alive.load(Ordering::SeqCst) {
            let sensed = robot.is_some_and(|r| lock(&shared.world).sense(r, &mut percept));
            let clock = Clock {
                cycle: k,
                time: k as f64 * dt,
                dt,
            };
            let mut agent = lock(&cell.agent);
            {
                let mut ctx = Context::new(clock, sensed.then_some(&percept), &mut output);
                for change in &presence {
                    agent.on_presence(change, &mut ctx);
                }
                for envelope in &inbox {
                    agent.on_message(envelope, &mut ctx);
                }
                agent.on_tick(&mut ctx);
            }
            post(shared, cell, clock, &mut output);
            let mut record = lock(&cell.record);
            record.reset(cell.id, true);
            record.received = inbox.len();
            record.decisions.clone_from(&output.decisions);
            record.kind = agent.record();
            drop(record);
            lock(&cell.decisions).extend(output.decisions.drain(..).map(|d| (k, d)));
            cell.cycles.fetch_add(1, Ordering::Relaxed);
        } else {
            lock(&cell.record).alive = false;
        }
        let now_cycle = cycle_under_way(shared);
        if now_cycle > k + 1 {
            cell.misses.fetch_add(now_cycle - k - 1, Ordering::Relaxed);
            k = now_cycle;
        } else {
            k += 1;
        }
    }
}

/// Posts an agent's outbox and applies its wheel command, unless it was killed meanwhile.
fn post<W: World>(shared: &Shared<W>, cell: &Cell, clock: Clock, output: &mut CycleOutput) {
    if !output.outbox.is_empty() {
        let mut dropped = Vec::new();
        let mut bus = lock(&shared.bus);
        let mut sent = Vec::with_capacity(output.outbox.len());
        for (to, message) in output.outbox.drain(..) {
            sent.push(bus.post(cell.id, to, message, clock.cycle, clock.time, &mut dropped));
        }
        drop(bus);
        lock(&shared.trace).extend(sent);
        lock(&shared.dropped).extend(dropped);
    }
    if let (Some(w), Some(r)) = (output.wheels.take(), cell.id.robot())
        && cell.alive.load(Ordering::SeqCst)
    {
        lock(&shared.world).actuate(r, w);
    }
}
