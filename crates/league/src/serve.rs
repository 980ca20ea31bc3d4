//! `hymas sim serve`: an [`Arena`] behind FIRASim's sockets. Vision goes out as
//! `Environment` datagrams (multicast, TTL 1, on the interface chosen), `Packet`s come in on
//! one port for both teams, the referee's commands go out and team placements come in on
//! VSSReferee's groups. Three ways to keep time: the wall clock (FIRASim), a step that
//! waits for commands up to ten ticks (FIRASim's SyncWithPython), and lockstep, where a step
//! runs as soon as every connected team has sent its commands for it.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use hymas_sim::Team;
use serde::Serialize;
use socket2::{Domain, Protocol, Socket, Type};

use crate::arena::{Arena, Dropped};
use crate::referee::Color;
use crate::{decode_packet, decode_placement, encode};

/// How the server keeps time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// 60 steps a second of wall time (times `speed`), whatever the teams do: FIRASim.
    Realtime,
    /// Each tick steps only when a command arrived since the last step, or after ten ticks
    /// without one: FIRASim's SyncWithPython.
    Sync,
    /// A step runs once every connected team's commands for it have arrived, and its frame
    /// goes out at once.
    Lockstep,
}

hymas_sim::text_form!(Mode, "mode", [
    Realtime => "realtime",
    Sync => "sync",
    Lockstep => "lockstep",
]);

/// Where the server listens and sends.
#[derive(Debug, Clone)]
pub struct Endpoints {
    /// Vision out: FIRASim's 224.0.0.1:10002.
    pub vision: SocketAddrV4,
    /// Copies of each frame sent to these addresses too.
    pub vision_unicast: Vec<SocketAddr>,
    /// Commands and replacements in: FIRASim's port 20011.
    pub commands: SocketAddr,
    /// Referee commands out: VSSReferee's 224.5.23.2:10003.
    pub referee: SocketAddrV4,
    /// Team placements in: VSSReferee's 224.5.23.2:10004.
    pub placements: SocketAddrV4,
    /// The interface multicast goes out on and is joined on.
    pub interface: Ipv4Addr,
}

impl Default for Endpoints {
    fn default() -> Self {
        Self {
            vision: SocketAddrV4::new(Ipv4Addr::new(224, 0, 0, 1), 10002),
            vision_unicast: Vec::new(),
            commands: SocketAddr::from(([0, 0, 0, 0], 20011)),
            referee: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), 10003),
            placements: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), 10004),
            interface: Ipv4Addr::LOCALHOST,
        }
    }
}

/// How the server runs.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// How it keeps time.
    pub mode: Mode,
    /// Real-time and sync modes: simulated seconds per wall second.
    pub speed: f64,
    /// Lockstep: a team silent this long is no longer waited for (its robots stand).
    pub lockstep_timeout: Duration,
    /// Lockstep: the first step waits until this many teams have sent commands (2 makes
    /// a run repeat whichever client starts first).
    pub wait_for_teams: usize,
    /// Whether the referee's commands go out and placements are taken.
    pub referee_on_wire: bool,
    /// The sockets.
    pub endpoints: Endpoints,
}

/// What the server says at the end.
#[derive(Debug, Clone, Serialize)]
pub struct ServeReport {
    /// Simulator steps run.
    pub steps: u64,
    /// Goals scored by blue.
    pub goals_blue: u32,
    /// Goals scored by yellow.
    pub goals_yellow: u32,
    /// Datagrams and entries dropped, by reason.
    pub dropped: Dropped,
    /// What hymas's referee called.
    pub referee: crate::flow::Calls,
    /// Wall time (s).
    pub wall_seconds: f64,
    /// Simulated time (s).
    pub sim_seconds: f64,
    /// Where the ball lay at the end (m).
    pub final_ball: [f64; 2],
    /// Whether a signal ended it before the match's end.
    pub interrupted: bool,
    /// Why the recording stopped before the end (a full disk), the match served on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record_error: Option<String>,
}

/// What the status line shows, about once a second.
#[derive(Debug, Clone, Copy)]
pub struct Status {
    /// Simulated time (s).
    pub sim_seconds: f64,
    /// Steps run.
    pub steps: u64,
    /// Goals (blue, yellow).
    pub goals: [u32; 2],
    /// Drops so far.
    pub dropped: u64,
    /// Simulated seconds per wall second since the start.
    pub speed: f64,
}

/// Opens a UDP socket for multicast: address reuse (several listeners may share a group's
/// port), TTL 1, looped back, sent and joined on `interface` only.
fn multicast_socket(bind: SocketAddr, interface: Ipv4Addr) -> io::Result<UdpSocket> {
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))?;
    socket.set_reuse_address(true)?;
    socket.set_reuse_port(true)?;
    socket.set_multicast_if_v4(&interface)?;
    socket.set_multicast_ttl_v4(1)?;
    socket.set_multicast_loop_v4(true)?;
    socket.bind(&bind.into())?;
    Ok(socket.into())
}

/// A socket that receives `group`'s datagrams on `interface` (or unicast ones, when
/// `group` is not a multicast address).
pub fn listen(group: SocketAddrV4, interface: Ipv4Addr) -> io::Result<UdpSocket> {
    let bind = if group.ip().is_multicast() {
        SocketAddr::from(([0, 0, 0, 0], group.port()))
    } else {
        SocketAddr::V4(group)
    };
    let socket = multicast_socket(bind, interface)?;
    if group.ip().is_multicast() {
        socket.join_multicast_v4(group.ip(), &interface)?;
    }
    Ok(socket)
}

/// A socket that sends to multicast groups on `interface`.
pub fn sender(interface: Ipv4Addr) -> io::Result<UdpSocket> {
    multicast_socket(SocketAddr::from(([0, 0, 0, 0], 0)), interface)
}

/// Teams as lockstep sees them.
#[derive(Debug, Clone, Copy, Default)]
struct Connection {
    last_seen: Option<Instant>,
    arrived: bool,
}

struct Server<'a, 'r> {
    arena: Arena,
    record: Option<Recorder<'r>>,
    /// The first error of `record`; recording stops there, the match goes on, and the
    /// report says why.
    record_error: Option<io::Error>,
    options: &'a ServeOptions,
    commands: UdpSocket,
    out: UdpSocket,
    placements: Option<mpsc::Receiver<Vec<u8>>>,
    buffer: Vec<u8>,
    teams: [Connection; 2],
    /// Whether each team (blue, yellow) has been heard from yet.
    heard: [bool; 2],
    /// The referee's calls each team has not been heard from since, to send again, with
    /// their own timestamps, when it is: a client started after the opening KICKOFF.
    missed: [Vec<Vec<u8>>; 2],
    started: Instant,
    last_status: Instant,
}

/// What is told of each step: its replay frame, for `--record`.
pub type Recorder<'a> = &'a mut dyn FnMut(&hymas_sim::ReplayFrame) -> io::Result<()>;

/// Runs `arena` until its match ends or `stop` is set, telling `status` about once a
/// second and `record`, when given, of every step.
///
/// # Errors
///
/// A socket that cannot be opened or a first frame that cannot be sent, with the address
/// in the message.
pub fn serve(
    arena: Arena,
    options: &ServeOptions,
    stop: &AtomicBool,
    status: &mut dyn FnMut(&Status),
    record: Option<Recorder<'_>>,
) -> io::Result<ServeReport> {
    let e = &options.endpoints;
    // No address reuse here: a second server on the port is an error, not half the traffic.
    let commands = UdpSocket::bind(e.commands).map_err(|err| {
        named(
            err,
            &format!("cannot listen for commands on {}", e.commands),
        )
    })?;
    let out = sender(e.interface)
        .map_err(|err| named(err, &format!("cannot open a socket on {}", e.interface)))?;
    let placements = if options.referee_on_wire {
        let socket = listen(e.placements, e.interface).map_err(|err| {
            named(
                err,
                &format!("cannot listen for placements on {}", e.placements),
            )
        })?;
        Some(forward(socket))
    } else {
        None
    };
    let now = Instant::now();
    let mut server = Server {
        arena,
        record,
        record_error: None,
        options,
        commands,
        out,
        placements,
        buffer: vec![0; 65_536],
        teams: [Connection::default(); 2],
        heard: [false; 2],
        missed: [Vec::new(), Vec::new()],
        started: now,
        last_status: now,
    };
    server.send_calls();
    server.send_frame()?;
    match options.mode {
        Mode::Lockstep => server.lockstep(stop, status),
        Mode::Realtime | Mode::Sync => server.ticking(stop, status),
    }
    Ok(server.report(stop.load(Ordering::SeqCst)))
}

fn named(error: io::Error, what: &str) -> io::Error {
    io::Error::new(error.kind(), format!("{what}: {error}"))
}

/// Reads `socket` on a thread of its own and passes each datagram on.
fn forward(socket: UdpSocket) -> mpsc::Receiver<Vec<u8>> {
    let (send, receive) = mpsc::channel();
    std::thread::spawn(move || {
        let mut buffer = vec![0; 65_536];
        while let Ok(n) = socket.recv(&mut buffer) {
            if send.send(buffer[..n].to_vec()).is_err() {
                break;
            }
        }
    });
    receive
}

impl Server<'_, '_> {
    fn report(&self, interrupted: bool) -> ServeReport {
        let [goals_blue, goals_yellow] = self.arena.goals();
        ServeReport {
            steps: self.arena.steps(),
            goals_blue,
            goals_yellow,
            dropped: self.arena.dropped,
            referee: self.arena.referee_calls(),
            wall_seconds: self.started.elapsed().as_secs_f64(),
            sim_seconds: self.arena.world().time(),
            final_ball: self.arena.world().state().ball.position,
            interrupted: interrupted && !self.arena.is_over(),
            record_error: self.record_error.as_ref().map(io::Error::to_string),
        }
    }

    fn status(&mut self, status: &mut dyn FnMut(&Status)) {
        if self.last_status.elapsed() < Duration::from_secs(1) {
            return;
        }
        self.last_status = Instant::now();
        let sim_seconds = self.arena.world().time();
        status(&Status {
            sim_seconds,
            steps: self.arena.steps(),
            goals: self.arena.goals(),
            dropped: self.arena.dropped.total(),
            speed: sim_seconds / self.started.elapsed().as_secs_f64().max(1e-9),
        });
    }

    /// Sends the current frame to the vision group and every unicast address.
    fn send_frame(&mut self) -> io::Result<()> {
        let bytes = encode(&self.arena.environment()).map_err(io::Error::other)?;
        let e = &self.options.endpoints;
        self.out.send_to(&bytes, e.vision).map_err(|err| {
            let what = format!(
                "cannot send vision to {} on {} (multicast on loopback may need `ip link set lo \
                 multicast on`)",
                e.vision, e.interface
            );
            named(err, &what)
        })?;
        for to in &e.vision_unicast {
            self.out.send_to(&bytes, to).map_err(|err| {
                named(
                    err,
                    &format!("cannot send vision to {to} (--vision-unicast)"),
                )
            })?;
        }
        Ok(())
    }

    /// Sends the referee's new commands.
    fn send_calls(&mut self) {
        let calls = self.arena.take_calls();
        if !self.options.referee_on_wire {
            return;
        }
        for call in calls {
            if let Ok(bytes) = encode(&call) {
                // A lost datagram is what UDP allows; the next call follows.
                let _ = self.out.send_to(&bytes, self.options.endpoints.referee);
                for (heard, missed) in self.heard.iter().zip(&mut self.missed) {
                    if !heard {
                        missed.push(bytes.clone());
                    }
                }
            }
        }
    }

    /// Marks the teams of `sent` (blue, yellow) heard from, sending each the calls it
    /// missed. Both teams share the group: a client counts a call it has seen once.
    fn heard_from(&mut self, sent: [bool; 2]) {
        let referee = self.options.endpoints.referee;
        for ((sent, heard), missed) in sent.into_iter().zip(&mut self.heard).zip(&mut self.missed) {
            if sent && !*heard {
                *heard = true;
                for bytes in std::mem::take(missed) {
                    let _ = self.out.send_to(&bytes, referee);
                }
            }
        }
    }

    /// One step, its frame and its calls out.
    fn step(&mut self) {
        if self.arena.step().is_ok() {
            // Calls before the frame: on loopback a client that reads the referee's socket
            // when a frame arrives then knows every call up to that frame's step.
            self.send_calls();
            let _ = self.send_frame();
            if let (Some(record), Some(frame)) = (&mut self.record, self.arena.replay_frame())
                && let Err(error) = record(&frame)
            {
                self.record = None;
                self.record_error = Some(error);
            }
        }
    }

    /// Takes in every placement waiting.
    fn drain_placements(&mut self) {
        let Some(receiver) = &self.placements else {
            return;
        };
        let waiting: Vec<Vec<u8>> = receiver.try_iter().collect();
        for bytes in waiting {
            match decode_placement(&bytes) {
                Ok(placement) => {
                    // Outside lockstep a team may speak first with a placement.
                    let colour = placement.world.as_ref().map(|w| w.team_color);
                    if self.options.mode != Mode::Lockstep {
                        let of = |c: Color| colour == Some(c as i32);
                        self.heard_from([of(Color::Blue), of(Color::Yellow)]);
                    }
                    self.arena.take_placement(&placement);
                }
                Err(error) => self.arena.dropped.count(&error),
            }
        }
    }

    /// Waits up to `timeout` for one datagram on the command port and applies it; returns
    /// the teams it commanded.
    fn receive(&mut self, timeout: Duration) -> [bool; 2] {
        let timeout = timeout.max(Duration::from_micros(50));
        if self.commands.set_read_timeout(Some(timeout)).is_err() {
            return [false; 2];
        }
        let Ok(n) = self.commands.recv(&mut self.buffer) else {
            return [false; 2];
        };
        let packet = match decode_packet(&self.buffer[..n]) {
            Ok(packet) => packet,
            Err(error) => {
                self.arena.dropped.count(&error);
                return [false; 2];
            }
        };
        let applied = self.arena.apply(&packet);
        self.heard_from([applied.blue, applied.yellow]);
        if applied.replaced {
            // rSoccer's reset sends a replacement and waits for a frame of it.
            let _ = self.send_frame();
        }
        [applied.blue, applied.yellow]
    }

    fn lockstep(&mut self, stop: &AtomicBool, status: &mut dyn FnMut(&Status)) {
        let silence = self.options.lockstep_timeout;
        let mut idle_frame = Instant::now();
        while !stop.load(Ordering::SeqCst) && !self.arena.is_over() {
            let now = Instant::now();
            let wait = self
                .teams
                .iter()
                .filter(|t| !t.arrived)
                .filter_map(|t| {
                    t.last_seen
                        .map(|seen| (seen + silence).saturating_duration_since(now))
                })
                .min()
                .unwrap_or(Duration::from_millis(100))
                .min(Duration::from_millis(100));
            let commanded = self.receive(wait);
            let now = Instant::now();
            for (team, sent) in self.teams.iter_mut().zip(commanded) {
                if sent {
                    team.last_seen = Some(now);
                    team.arrived = true;
                }
            }
            self.drain_placements();
            // A team waiting for the step is not silent; one that owes commands may be.
            for (k, team) in self.teams.iter_mut().enumerate() {
                if !team.arrived && team.last_seen.is_some_and(|seen| now - seen > silence) {
                    *team = Connection::default();
                    self.arena
                        .stand(if k == 0 { Team::Blue } else { Team::Yellow });
                }
            }
            let connected: Vec<&Connection> = self
                .teams
                .iter()
                .filter(|t| t.last_seen.is_some())
                .collect();
            let enough = self.arena.steps() > 0 || connected.len() >= self.options.wait_for_teams;
            if enough && !connected.is_empty() && connected.iter().all(|t| t.arrived) {
                self.step();
                self.teams.iter_mut().for_each(|t| t.arrived = false);
            } else if (!enough || connected.is_empty())
                && idle_frame.elapsed() > Duration::from_millis(100)
            {
                // Nobody is playing yet: show the scene to clients that wait for a frame.
                let _ = self.send_frame();
                idle_frame = Instant::now();
            }
            self.status(status);
        }
    }

    fn ticking(&mut self, stop: &AtomicBool, status: &mut dyn FnMut(&Status)) {
        let period =
            Duration::from_secs_f64(self.arena.world().config().control_dt() / self.options.speed);
        let mut next = Instant::now() + period;
        let mut commanded = false;
        let mut skipped = 0;
        while !stop.load(Ordering::SeqCst) && !self.arena.is_over() {
            let now = Instant::now();
            if now < next {
                let teams = self.receive(next - now);
                commanded |= teams[0] || teams[1];
                self.drain_placements();
                continue;
            }
            let waits = self.options.mode == Mode::Sync && !commanded && skipped < 10;
            if waits {
                skipped += 1;
            } else {
                self.step();
                skipped = 0;
                commanded = false;
            }
            next += period;
            if now > next + period * 10 {
                // Far behind (a slow machine): start counting again rather than race.
                next = now + period;
            }
            self.status(status);
        }
    }
}
