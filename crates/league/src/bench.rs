//! Workloads that time the server, for `hymas bench serve`: the chase of
//! `hymas_sim::bench` played by a client of the wire protocol against the server in
//! lockstep over loopback UDP, and the same chase through an [`Arena`] in process (the
//! messages without the sockets), each as simulated seconds per wall second.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use hymas_sim::bench::drive_toward;
use hymas_sim::{League, Lineup, PlayerId, Pose, SimConfig, SimError, Team, World};
use serde::Serialize;

use crate::arena::{Arena, ArenaConfig, ArenaError, FIRASIM_WHEEL_RADIUS, RefereeMode};
use crate::fira::{Command, Commands, Environment, Packet};
use crate::flow::FlowTimings;
use crate::serve::{Endpoints, Mode, ServeOptions, listen, serve};
use crate::{WireError, decode_environment, encode};

/// Why a workload could not run: its sentence is the failing part's own.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The arena refused its settings.
    #[error(transparent)]
    Arena(#[from] ArenaError),
    /// The simulator refused its settings or a step.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A socket could not be opened, or a frame did not come in time.
    #[error(transparent)]
    Socket(#[from] std::io::Error),
    /// A message that could not be written or read.
    #[error(transparent)]
    Wire(#[from] WireError),
}

/// One timed run.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Timing {
    /// Simulated seconds per wall second.
    pub realtime_factor: f64,
    /// From a command sent to the frame of its step received (µs), median.
    pub round_trip_p50_us: f64,
    /// The same, 99th percentile.
    pub round_trip_p99_us: f64,
}

/// The chase's commands for every robot of a frame, in rad/s, both teams in one packet.
fn chase(env: &Environment, top_speed: f64, track: f64) -> Packet {
    let frame = env.frame.clone().unwrap_or_default();
    let ball = frame.ball.map_or([0.0, 0.0], |b| [b.x, b.y]);
    let commands = [(false, &frame.robots_blue), (true, &frame.robots_yellow)]
        .into_iter()
        .flat_map(|(yellow, robots)| {
            robots.iter().map(move |r| {
                let pose = Pose::new(r.x, r.y, r.orientation);
                let wheels = drive_toward(pose, ball, top_speed, track);
                Command {
                    id: r.robot_id,
                    yellowteam: yellow,
                    wheel_left: wheels.left / FIRASIM_WHEEL_RADIUS,
                    wheel_right: wheels.right / FIRASIM_WHEEL_RADIUS,
                }
            })
        })
        .collect();
    Packet {
        cmd: Some(Commands {
            robot_commands: commands,
        }),
        replace: None,
    }
}

fn arena(
    sim: &SimConfig,
    league: League,
    team_size: usize,
    seconds: f64,
) -> Result<Arena, BenchError> {
    Arena::new(ArenaConfig {
        sim: sim.clone(),
        league,
        team_size,
        seed: 1,
        wheel_radius: FIRASIM_WHEEL_RADIUS,
        duration: seconds + 1.0,
        referee: RefereeMode::Off,
        timings: FlowTimings::LOCKSTEP,
        replacements: crate::arena::Replacements::Any,
    })
    .map_err(BenchError::from)
}

/// The robots' top speed and track (m/s, m), from the league's robot type.
fn robot(sim: &SimConfig, league: League) -> Result<(f64, f64), BenchError> {
    let world = World::new(sim, league, &Lineup::uniform(1), 1)?;
    let spec = world.robot_type(PlayerId::new(Team::Blue, 0))?;
    Ok((spec.max_wheel_speed, spec.track_width))
}

/// The chase through an arena in process: each step's frame built, the packet of the
/// chase applied, as the server does, without sockets.
///
/// # Errors
///
/// An arena the configuration does not allow.
pub fn in_process(
    sim: &SimConfig,
    league: League,
    team_size: usize,
    seconds: f64,
) -> Result<f64, BenchError> {
    let (top, track) = robot(sim, league)?;
    let mut arena = arena(sim, league, team_size, seconds)?;
    let steps = (seconds * sim.physics.control_hz).round() as u64;
    let started = Instant::now();
    let mut env = arena.environment();
    for _ in 0..steps {
        arena.apply(&chase(&env, top, track));
        env = arena.step()?;
    }
    Ok(seconds / started.elapsed().as_secs_f64())
}

/// The chase played over loopback UDP against the server in lockstep, on ports `base` to
/// `base + 3`: one client sends both teams' commands each frame and waits for the next.
///
/// # Errors
///
/// A socket that cannot be opened, or a frame that does not come within 5 s.
pub fn over_udp(
    sim: &SimConfig,
    league: League,
    team_size: usize,
    seconds: f64,
    base: u16,
) -> Result<Timing, BenchError> {
    let (top, track) = robot(sim, league)?;
    let arena = arena(sim, league, team_size, seconds)?;
    let local = Ipv4Addr::LOCALHOST;
    let endpoints = Endpoints {
        vision: SocketAddrV4::new(Ipv4Addr::new(224, 0, 0, 1), base),
        vision_unicast: Vec::new(),
        commands: SocketAddr::from((local, base + 1)),
        referee: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base + 2),
        placements: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base + 3),
        interface: local,
    };
    let vision = listen(endpoints.vision, local)?;
    vision.set_read_timeout(Some(Duration::from_secs(5)))?;
    let options = ServeOptions {
        mode: Mode::Lockstep,
        speed: 1.0,
        lockstep_timeout: Duration::from_secs(5),
        wait_for_teams: 1,
        referee_on_wire: false,
        endpoints: endpoints.clone(),
    };
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let server = std::thread::spawn(move || serve(arena, &options, &flag, &mut |_| {}, None));
    let client = UdpSocket::bind((local, 0))?;
    let mut buffer = vec![0; 2048];
    let mut receive = || -> Result<Environment, BenchError> {
        let n = vision.recv(&mut buffer)?;
        Ok(decode_environment(&buffer[..n])?)
    };
    let mut env = receive()?;
    let steps = (seconds * sim.physics.control_hz).round() as u64;
    let mut trips = Vec::with_capacity(steps as usize);
    let started = Instant::now();
    for _ in 0..steps {
        let bytes = encode(&chase(&env, top, track))?;
        let sent = Instant::now();
        client.send_to(&bytes, endpoints.commands)?;
        let before = env.step;
        while env.step <= before {
            env = receive()?;
        }
        trips.push(sent.elapsed().as_secs_f64() * 1e6);
    }
    let elapsed = started.elapsed().as_secs_f64();
    stop.store(true, Ordering::SeqCst);
    let _ = server.join();
    trips.sort_by(f64::total_cmp);
    let at = |q: f64| trips[((trips.len() - 1) as f64 * q).round() as usize];
    Ok(Timing {
        realtime_factor: seconds / elapsed,
        round_trip_p50_us: at(0.5),
        round_trip_p99_us: at(0.99),
    })
}
