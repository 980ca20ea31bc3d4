//! `hymas play`: a team as a client of any FIRASim-compatible simulator. Frames in, wheel
//! commands out, once per frame received, with time taken from the frame's `step` (so a
//! lockstep run repeats); the referee's commands obeyed: robots stand on STOP and HALT and
//! during a set piece, whose placement the team sends for its own robots, and play on
//! GAME_ON.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use hymas_sim::{PlayerId, Pose, RobotObservation, Team, VisionFrame};
use hymas_team::matches::RemoteTeam;
use serde::Serialize;

use crate::fira::{Command, Commands, Environment, Packet};
use crate::referee::{Color, Foul, Frame, Robot, VssRefCommand, VssRefPlacement};
use crate::serve::{listen, sender};
use crate::{decode_command, decode_environment, encode};

/// Where the client listens and sends.
#[derive(Debug, Clone)]
pub struct ClientEndpoints {
    /// Vision in: FIRASim's 224.0.0.1:10002.
    pub vision: SocketAddrV4,
    /// Commands out: the simulator's port.
    pub commands: SocketAddr,
    /// Referee commands in: 224.5.23.2:10003.
    pub referee: SocketAddrV4,
    /// Placements out: 224.5.23.2:10004.
    pub placements: SocketAddrV4,
    /// The interface multicast is joined and sent on.
    pub interface: Ipv4Addr,
}

impl Default for ClientEndpoints {
    fn default() -> Self {
        Self {
            vision: SocketAddrV4::new(Ipv4Addr::new(224, 0, 0, 1), 10002),
            commands: SocketAddr::from(([127, 0, 0, 1], 20011)),
            referee: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), 10003),
            placements: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), 10004),
            interface: Ipv4Addr::LOCALHOST,
        }
    }
}

/// How the client plays.
#[derive(Debug, Clone)]
pub struct PlayOptions {
    /// The team's colour.
    pub colour: Team,
    /// The sockets.
    pub endpoints: ClientEndpoints,
    /// Stop once a frame's time reaches this (s), if given.
    pub seconds: Option<f64>,
    /// Wheel radius (m) turning rim speeds into the rad/s sent.
    pub wheel_radius: f64,
    /// Stop after this long without a frame.
    pub silence: Duration,
}

/// Why the client stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Ended {
    /// A frame's time reached `seconds`.
    Seconds,
    /// No frame for `silence`.
    Silence,
    /// A signal.
    Interrupted,
}

/// What the client says at the end.
#[derive(Debug, Clone, Serialize)]
pub struct PlayReport {
    /// Frames played (one command packet each).
    pub frames: u64,
    /// The last frame's `step` (ms).
    pub last_step_ms: u32,
    /// The last frame's goals for blue.
    pub goals_blue: u32,
    /// The last frame's goals for yellow.
    pub goals_yellow: u32,
    /// Referee commands received.
    pub referee_calls: u64,
    /// Placements sent.
    pub placements_sent: u64,
    /// Datagrams that did not decode.
    pub dropped: u64,
    /// Why it stopped.
    pub ended: Ended,
}

/// What the referee last said.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Play {
    On,
    Stand,
}

/// A frame as hymas's world model takes it: true positions, time from `step` (ms), frame
/// number `number`.
pub fn vision_frame(env: &Environment, number: u64) -> VisionFrame {
    let frame = env.frame.clone().unwrap_or_default();
    let mut robots = Vec::new();
    for (team, list) in [
        (Team::Blue, &frame.robots_blue),
        (Team::Yellow, &frame.robots_yellow),
    ] {
        for r in list {
            if let Ok(id) = u8::try_from(r.robot_id) {
                robots.push(RobotObservation {
                    id: PlayerId::new(team, id),
                    pose: Pose::new(r.x, r.y, r.orientation),
                });
            }
        }
    }
    VisionFrame {
        frame_number: number,
        time: f64::from(env.step) / 1000.0,
        ball: frame.ball.map_or([0.0, 0.0], |b| [b.x, b.y]),
        robots,
    }
}

/// A client's sockets and state.
struct Client<'a> {
    team: &'a mut RemoteTeam,
    options: &'a PlayOptions,
    referee: UdpSocket,
    out: UdpSocket,
    play: Play,
    /// The referee's calls seen, to count a call sent again once.
    calls: Vec<VssRefCommand>,
    /// The half and time of the newest call obeyed.
    latest: Option<(i32, f64)>,
    report: PlayReport,
}

/// Plays `team` until `seconds` pass, the frames stop or `stop` is set.
///
/// # Errors
///
/// A socket that cannot be opened (the address in the message), or a failure of the
/// team's agents.
pub fn play(
    team: &mut RemoteTeam,
    options: &PlayOptions,
    stop: &AtomicBool,
) -> io::Result<PlayReport> {
    let e = &options.endpoints;
    let named = |err: io::Error, what: &str, at: SocketAddrV4| {
        io::Error::new(
            err.kind(),
            format!("cannot listen for {what} on {at}: {err}"),
        )
    };
    let vision = listen(e.vision, e.interface).map_err(|err| named(err, "vision", e.vision))?;
    vision.set_read_timeout(Some(Duration::from_millis(50)))?;
    let referee =
        listen(e.referee, e.interface).map_err(|err| named(err, "the referee", e.referee))?;
    // Read when each frame arrives, not on a thread: the server sends a step's calls before
    // its frame, so on loopback they are waiting here by then, and a run repeats.
    referee.set_nonblocking(true)?;
    let mut client = Client {
        team,
        options,
        referee,
        out: sender(e.interface)?,
        play: Play::On,
        calls: Vec::new(),
        latest: None,
        report: PlayReport {
            frames: 0,
            last_step_ms: 0,
            goals_blue: 0,
            goals_yellow: 0,
            referee_calls: 0,
            placements_sent: 0,
            dropped: 0,
            ended: Ended::Silence,
        },
    };
    let mut buffer = vec![0; 65_536];
    let mut last_frame = Instant::now();
    let mut last_step = None;
    loop {
        if stop.load(Ordering::SeqCst) {
            client.report.ended = Ended::Interrupted;
            break;
        }
        let Ok(n) = vision.recv(&mut buffer) else {
            if last_frame.elapsed() > options.silence {
                client.report.ended = Ended::Silence;
                break;
            }
            continue;
        };
        let Ok(env) = decode_environment(&buffer[..n]) else {
            client.report.dropped += 1;
            continue;
        };
        last_frame = Instant::now();
        // Idle repeats and answers to replacements carry a step already played.
        if last_step == Some(env.step) {
            continue;
        }
        last_step = Some(env.step);
        client.obey_referee();
        let time = client.answer(&env)?;
        if options.seconds.is_some_and(|s| time >= s) {
            client.report.ended = Ended::Seconds;
            break;
        }
    }
    Ok(client.report)
}

impl Client<'_> {
    fn yellow(&self) -> bool {
        self.options.colour == Team::Yellow
    }

    /// Takes in the referee's commands: stand on STOP, HALT and set pieces (sending the
    /// team's placement for a set piece), play on GAME_ON.
    fn obey_referee(&mut self) {
        let mut buffer = [0; 2048];
        while let Ok(n) = self.referee.recv(&mut buffer) {
            let Ok(call) = decode_command(&buffer[..n]) else {
                self.report.dropped += 1;
                continue;
            };
            let Ok(foul) = Foul::try_from(call.foul) else {
                // A foul this client does not know is dropped, not obeyed: not a call.
                self.report.dropped += 1;
                continue;
            };
            // The server sends a late client the calls it missed, with their own times: one
            // seen before is not counted again, and one older than the last obeyed is only
            // counted.
            if self.calls.contains(&call) {
                continue;
            }
            self.report.referee_calls += 1;
            let when = (call.game_half, call.timestamp);
            self.calls.push(call);
            if self.latest.is_some_and(|latest| when < latest) {
                continue;
            }
            self.latest = Some(when);
            match foul {
                Foul::GameOn => self.play = Play::On,
                Foul::Stop | Foul::Halt => self.play = Play::Stand,
                _ => {
                    self.play = Play::Stand;
                    if let Ok(bytes) = encode(&placement(self.team, self.yellow())) {
                        let _ = self.out.send_to(&bytes, self.options.endpoints.placements);
                        self.report.placements_sent += 1;
                    }
                }
            }
        }
    }

    /// Plays one frame and sends the commands; returns the frame's time (s).
    fn answer(&mut self, env: &Environment) -> io::Result<f64> {
        self.report.frames += 1;
        self.report.last_step_ms = env.step;
        self.report.goals_blue = env.goals_blue;
        self.report.goals_yellow = env.goals_yellow;
        let time = f64::from(env.step) / 1000.0;
        let yellow = self.yellow();
        let score = if yellow {
            (env.goals_yellow, env.goals_blue)
        } else {
            (env.goals_blue, env.goals_yellow)
        };
        let wheels = self
            .team
            .cycle(time, &vision_frame(env, self.report.frames), score)
            .map_err(io::Error::other)?;
        let scale = if self.play == Play::On {
            1.0 / self.options.wheel_radius
        } else {
            0.0
        };
        let packet = Packet {
            cmd: Some(Commands {
                robot_commands: wheels
                    .iter()
                    .map(|&(id, w)| Command {
                        id: u32::from(id),
                        yellowteam: yellow,
                        wheel_left: w.left * scale,
                        wheel_right: w.right * scale,
                    })
                    .collect(),
            }),
            replace: None,
        };
        if let Ok(bytes) = encode(&packet) {
            // A lost datagram is what UDP allows; the next frame brings another.
            let _ = self.out.send_to(&bytes, self.options.endpoints.commands);
        }
        Ok(time)
    }
}

/// The team's kick-off places, as a placement (orientation in degrees).
fn placement(team: &RemoteTeam, yellow: bool) -> VssRefPlacement {
    VssRefPlacement {
        world: Some(Frame {
            team_color: if yellow { Color::Yellow } else { Color::Blue } as i32,
            robots: team
                .kickoff_poses()
                .into_iter()
                .map(|(id, pose)| Robot {
                    robot_id: u32::from(id),
                    x: pose.x,
                    y: pose.y,
                    orientation: pose.theta.to_degrees(),
                })
                .collect(),
        }),
    }
}
