//! One team process: its agents under the real-time runtime on a zenoh transport, its
//! camera, its events file; until a signal or the time given.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant, SystemTime};

use hymas_agents::{Agent, AgentId, AgentKind, RealTime, RobotId};
use hymas_sim::{Side, SimConfig, Team};
use hymas_team::agent_id;
use hymas_team::decision::SoccerPolicy;
use hymas_team::learning::{AttackLearner, AttackMeter};
use hymas_team::master::{master_agent, robot_agents_with};
use hymas_team::matches::{FrameFeed, MatchSetup, ValidTeamConfig};
use hymas_team::shooting::ShotDecision;
use serde::Serialize;
use zenoh::Wait;

use crate::certs::{AgentFiles, Holder, Identity};
use crate::error::{NetError, Result};
use crate::keys;
use crate::process::camera::{Camera, CameraEndpoints};
use crate::process::events::{Event, EventLog, agent_name, unix_ms};
use crate::process::guard;
use crate::session::NetConfig;
use crate::transport::ZenohTransport;

/// Which agents a process runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AgentProcess {
    /// The team's master agent.
    Master,
    /// Robot `number`'s agents: both, or the one of `only`; a `candidate` asks to join.
    Robot {
        /// The robot.
        number: u8,
        /// Reasoning or actuator alone (Fig. 1: the actuator on the robot, reasoning on a
        /// host).
        only: Option<AgentKind>,
        /// Whether it asks the master to join (a robot added or restarted).
        candidate: bool,
    },
}

/// Everything a team process needs.
pub struct ProcessOptions {
    /// The team's key segment (`blue`, `yellow`, or a name of its own).
    pub team_name: String,
    /// Its colour in the simulator.
    pub colour: Team,
    /// The simulator's parameters (robot types, control rate).
    pub sim: SimConfig,
    /// The team's parameters.
    pub team: ValidTeamConfig,
    /// The match (league, team size, length).
    pub setup: MatchSetup,
    /// The zenoh endpoints.
    pub net: NetConfig,
    /// The camera and motors.
    pub camera: CameraEndpoints,
    /// Cycle 0 of every process of the team (now when not given).
    pub epoch: Option<SystemTime>,
    /// Stop after this many wall seconds, if given.
    pub seconds: Option<f64>,
    /// The events file, if any.
    pub events: Option<PathBuf>,
    /// The attackers' shooting decision.
    pub shot: Arc<dyn ShotDecision>,
    /// Told why a start waits (a restart waiting out an old process's token).
    pub notice: fn(&str),
}

/// What a process says at the end.
#[derive(Debug, Clone, Serialize)]
pub struct ProcessReport {
    /// The process, like `blue/r2`.
    pub process: String,
    /// Wall seconds it ran.
    pub seconds: f64,
    /// Cycles run, per agent.
    pub cycles: BTreeMap<String, u64>,
    /// Deadlines missed, per agent.
    pub deadline_misses: BTreeMap<String, u64>,
    /// Camera frames taken in.
    pub frames: u64,
    /// Envelopes sent and received.
    pub transport: crate::TransportCounts,
}

fn process_name(team: &str, which: AgentProcess) -> String {
    match which {
        AgentProcess::Master => format!("{team}/master"),
        AgentProcess::Robot { number, only, .. } => {
            let robot = RobotId(u32::from(number));
            match only {
                None => format!("{team}/{robot}"),
                Some(kind) => agent_name(team, agent_of(kind, robot)),
            }
        }
    }
}

fn agent_of(kind: AgentKind, robot: RobotId) -> AgentId {
    match kind {
        AgentKind::Master => AgentId::Master,
        AgentKind::Reasoning => AgentId::Reasoning(robot),
        AgentKind::Actuator => AgentId::Actuator(robot),
    }
}

/// The agents of `which`, over `feed`'s view.
fn build_agents(
    options: &ProcessOptions,
    feed: &FrameFeed,
    which: AgentProcess,
) -> Result<Vec<Box<dyn Agent>>> {
    let types = feed.robot_types()?;
    match which {
        AgentProcess::Master => {
            let config = options.team.master_config(&options.setup, options.colour);
            let mut master = master_agent(&types, config, &options.team, feed.view())?;
            // The master learns which types attack within the match, from nothing: a launch
            // plays one match.
            if options.team.learning.attackers {
                let learner =
                    AttackLearner::for_team(&options.team, &types, Vec::new(), Arc::default());
                master = master.with_learning(Box::new(learner));
            }
            Ok(vec![Box::new(master)])
        }
        AgentProcess::Robot {
            number,
            only,
            candidate,
        } => {
            let Some((_, robot_type)) = types.iter().find(|(k, _)| *k == number) else {
                return Err(NetError::NoSuchRobot(format!(
                    "robot {number} is not in a team of {} (numbers 0 to {})",
                    types.len(),
                    types.len().saturating_sub(1)
                )));
            };
            let mut policy = SoccerPolicy::new(feed.view().clone(), number, options.shot.clone())
                .with_shooting_range(options.team.attacker_range());
            if options.team.learning.attackers {
                policy = policy.with_attack_meter(AttackMeter::new(number));
            }
            let (reasoning, actuator) =
                robot_agents_with(number, robot_type, feed.view(), policy, candidate)?;
            let mut agents: Vec<Box<dyn Agent>> = Vec::new();
            if only != Some(AgentKind::Actuator) {
                agents.push(Box::new(reasoning));
            }
            if only != Some(AgentKind::Reasoning) {
                agents.push(Box::new(actuator));
            }
            Ok(agents)
        }
    }
}

/// Refuses certificates of another team or agent than the process's own.
fn check_identity(files: &AgentFiles, team: &str, which: AgentProcess) -> Result<()> {
    let wanted = match which {
        AgentProcess::Master => Holder::Master,
        AgentProcess::Robot { number, .. } => Holder::Robot(number),
    };
    let own = Identity {
        team: team.to_owned(),
        holder: wanted,
    };
    if files.identity == own {
        return Ok(());
    }
    let flag = match wanted {
        Holder::Robot(n) => format!("--robot {n}"),
        _ => "--master".to_owned(),
    };
    Err(NetError::Certificate(format!(
        "--tls {}: the certificate is {} ({}), but this process is {own}: issue one with \
         `hymas certs issue --team {team} {flag}`",
        files.dir.display(),
        files.identity,
        files.identity.common_name(),
    )))
}

/// The wall-clock instant of `epoch`.
fn instant_of(epoch: SystemTime) -> Instant {
    let now = Instant::now();
    match SystemTime::now().duration_since(epoch) {
        Ok(ago) => now.checked_sub(ago).unwrap_or(now),
        Err(ahead) => now + ahead.duration(),
    }
}

/// What a process answers while it runs: who holds its agents, and the master's roster or
/// a robot's echo. Dropping it ends them.
struct Answers {
    _names: Vec<zenoh::query::Queryable<()>>,
    _roster: Option<guard::Roster>,
    _echo: Option<zenoh::query::Queryable<()>>,
}

impl Answers {
    fn declare(
        session: &zenoh::Session,
        team: &str,
        ids: &[AgentId],
        name: &str,
        which: AgentProcess,
    ) -> Result<Self> {
        let (roster, echo) = match which {
            AgentProcess::Master => (Some(guard::declare_roster(session, team)?), None),
            AgentProcess::Robot { number, .. } => {
                (None, Some(declare_echo(session, team, number)?))
            }
        };
        Ok(Self {
            _names: guard::declare_names(session, team, ids, name)?,
            _roster: roster,
            _echo: echo,
        })
    }
}

/// Answers round-trip queries on the robot's echo key with their own payload.
fn declare_echo(
    session: &zenoh::Session,
    team: &str,
    number: u8,
) -> Result<zenoh::query::Queryable<()>> {
    let key = keys::echo_key(team, agent_id(number));
    let queryable = session
        .declare_queryable(&key)
        .callback(|query| {
            let payload = query.payload().map(|p| p.to_bytes().into_owned());
            let _ = query
                .reply(query.key_expr().clone(), payload.unwrap_or_default())
                .wait();
        })
        .wait()
        .map_err(|e| NetError::Declare {
            what: format!("the echo on {key}"),
            reason: e.to_string(),
        })?;
    Ok(queryable)
}

/// Every 100 ms, a round trip to each robot process of the team, until `stop`.
fn ping_robots(
    session: zenoh::Session,
    team: String,
    robots: Vec<u8>,
    samples: Arc<Mutex<Vec<f64>>>,
    stop: Arc<AtomicBool>,
) {
    while !stop.load(Ordering::Relaxed) {
        for &number in &robots {
            let key = keys::echo_key(&team, agent_id(number));
            let sent = Instant::now();
            let Ok(replies) = session
                .get(&key)
                .payload(vec![number])
                .timeout(Duration::from_millis(200))
                .wait()
            else {
                continue;
            };
            if let Ok(reply) = replies.recv()
                && reply.result().is_ok()
            {
                let ms = sent.elapsed().as_secs_f64() * 1000.0;
                samples
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .push(ms);
            }
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The process's own world model and game view, fed by the camera.
fn feed_of(options: &ProcessOptions) -> Result<FrameFeed> {
    let defends = match options.colour {
        Team::Blue => Side::Left,
        Team::Yellow => Side::Right,
    };
    Ok(FrameFeed::new(
        &options.sim,
        &options.team,
        &options.setup,
        options.colour,
        defends,
    )?)
}

/// The master's round trips to the robots, measured on a thread of their own.
struct Pinger {
    samples: Arc<Mutex<Vec<f64>>>,
    stop: Arc<AtomicBool>,
    thread: std::thread::JoinHandle<()>,
}

impl Pinger {
    fn start(session: &zenoh::Session, team: &str, team_size: usize) -> Self {
        let samples = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let robots = (0..team_size.min(usize::from(u8::MAX)) as u8).collect();
        let (session, team) = (session.clone(), team.to_owned());
        let (into, until) = (Arc::clone(&samples), Arc::clone(&stop));
        let thread = std::thread::spawn(move || ping_robots(session, team, robots, into, until));
        Self {
            samples,
            stop,
            thread,
        }
    }

    /// The round trips (ms) since the last call.
    fn take(&self) -> Vec<f64> {
        std::mem::take(
            &mut *self
                .samples
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner),
        )
    }

    fn stop(self) {
        self.stop.store(true, Ordering::SeqCst);
        let _ = self.thread.join();
    }
}

/// Runs one team process until `stop` is set or `options.seconds` pass.
///
/// # Errors
///
/// A configuration the team refuses, a socket or session that cannot be opened, an
/// events file that cannot be written.
pub fn run_process(
    options: &ProcessOptions,
    which: AgentProcess,
    stop: &AtomicBool,
) -> Result<ProcessReport> {
    let team = options.team_name.as_str();
    let name = process_name(team, which);
    let feed = feed_of(options)?;
    let dt = feed.control_dt();
    let agents = build_agents(options, &feed, which)?;
    let ids: Vec<AgentId> = agents.iter().map(|a| a.id()).collect();
    let files = options.net.agent_files()?;
    if let Some(files) = &files {
        check_identity(files, team, which)?;
    }
    let mut log = EventLog::open(options.events.as_deref())?;
    let session = options.net.open_with(files.as_ref())?;
    let candidate = matches!(
        which,
        AgentProcess::Robot {
            candidate: true,
            ..
        }
    );
    let tls = files.as_ref().map(|f| (f, options.net.connect.as_slice()));
    guard::refuse_duplicates(&session, team, &ids, candidate, tls, options.notice)?;
    let transport = ZenohTransport::new(&session, team, &ids)?;
    let _answers = Answers::declare(&session, team, &ids, &name, which)?;
    let counts = transport.counts_handle();
    let camera = Camera::open(feed, options.camera.clone())?;
    let epoch = options.epoch.unwrap_or_else(SystemTime::now);
    let runtime = RealTime::start_at(camera, Box::new(transport), dt, agents, instant_of(epoch))?;
    let started = Instant::now();
    log.write(&Event::Started {
        t_ms: unix_ms(SystemTime::now()),
        process: name.clone(),
        pid: std::process::id(),
    })?;
    let pinger = (which == AgentProcess::Master)
        .then(|| Pinger::start(&session, team, options.setup.team_size));
    let mut journal = Journal {
        log,
        counts: &counts,
        team,
        process: &name,
        ids: &ids,
        written: vec![0; ids.len()],
        epoch_ms: unix_ms(epoch),
        dt,
    };
    let mut last_stats = Instant::now();
    loop {
        let done = stop.load(Ordering::SeqCst)
            || options
                .seconds
                .is_some_and(|s| started.elapsed().as_secs_f64() >= s);
        journal.decisions(&runtime)?;
        if done || last_stats.elapsed() >= Duration::from_secs(1) {
            last_stats = Instant::now();
            let round_trips = pinger.as_ref().map(Pinger::take).unwrap_or_default();
            journal.stats(&runtime, round_trips)?;
        }
        if done {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    if let Some(pinger) = pinger {
        pinger.stop();
    }
    let frames = runtime.with_world(Camera::frames);
    let stats = runtime.stop();
    let (cycles, deadline_misses) = split_stats(team, &stats);
    Ok(ProcessReport {
        process: name,
        seconds: started.elapsed().as_secs_f64(),
        cycles,
        deadline_misses,
        frames,
        transport: counts.snapshot(),
    })
}

/// What a process writes to its events file as it runs.
struct Journal<'a> {
    log: EventLog,
    counts: &'a crate::CountsHandle,
    team: &'a str,
    process: &'a str,
    ids: &'a [AgentId],
    /// Decisions of each agent written so far.
    written: Vec<usize>,
    epoch_ms: f64,
    dt: f64,
}

impl Journal<'_> {
    /// The decisions taken since the last call, each at its cycle's time.
    fn decisions(&mut self, runtime: &RealTime<Camera>) -> Result<()> {
        for (k, &id) in self.ids.iter().enumerate() {
            let decisions = runtime.decisions(id);
            for (cycle, text) in decisions.iter().skip(self.written[k]) {
                self.log.write(&Event::Decision {
                    t_ms: self.epoch_ms + *cycle as f64 * self.dt * 1000.0,
                    agent: agent_name(self.team, id),
                    cycle: *cycle,
                    text: text.clone(),
                })?;
            }
            self.written[k] = decisions.len();
        }
        Ok(())
    }

    /// The counts so far and the round trips measured since the last.
    fn stats(&mut self, runtime: &RealTime<Camera>, round_trips_ms: Vec<f64>) -> Result<()> {
        let (cycles, deadline_misses) = split_stats(self.team, &runtime.stats());
        self.log.write(&Event::Stats {
            t_ms: unix_ms(SystemTime::now()),
            process: self.process.to_owned(),
            deadline_misses,
            cycles,
            round_trips_ms,
            frames: runtime.with_world(Camera::frames),
            forged: self.counts.snapshot().forged,
        })?;
        Ok(())
    }
}

type PerAgent = BTreeMap<String, u64>;

fn split_stats(team: &str, stats: &hymas_agents::RealTimeStats) -> (PerAgent, PerAgent) {
    let mut cycles = BTreeMap::new();
    let mut misses = BTreeMap::new();
    for &(id, ran, missed) in &stats.agents {
        cycles.insert(agent_name(team, id), ran);
        misses.insert(agent_name(team, id), missed);
    }
    (cycles, misses)
}
