//! The server over real sockets on loopback: frames on a multicast group, commands and
//! replacements on a UDP port, the referee's calls on its own group. Each test uses ports
//! of its own, so tests running in parallel never hear each other. Some kernels want the
//! MULTICAST flag on `lo` for this (`.ci/run` sets it where it can).

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use hymas_league::fira::{BallReplacement, Command, Commands, Environment, Packet, Replacement};
use hymas_league::referee::{Color, Foul, VssRefCommand};
use hymas_league::{
    Arena, ArenaConfig, Endpoints, FIRASIM_WHEEL_RADIUS, FlowTimings, Mode, RefereeMode,
    ServeOptions, ServeReport, decode_command, decode_environment, encode, listen, serve,
};
use hymas_sim::{League, SimConfig};

const LOOPBACK: Ipv4Addr = Ipv4Addr::LOCALHOST;

/// A server on ports `base` (vision), `base + 1` (commands), `base + 2` (referee) and
/// `base + 3` (placements), running in a thread until its match ends or it is stopped.
struct Running {
    stop: Arc<AtomicBool>,
    thread: JoinHandle<ServeReport>,
    commands: SocketAddr,
    vision: UdpSocket,
    referee: UdpSocket,
    out: UdpSocket,
}

fn endpoints(base: u16) -> Endpoints {
    Endpoints {
        vision: SocketAddrV4::new(Ipv4Addr::new(224, 0, 0, 1), base),
        vision_unicast: Vec::new(),
        commands: SocketAddr::from((LOOPBACK, base + 1)),
        referee: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base + 2),
        placements: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base + 3),
        interface: LOOPBACK,
    }
}

fn start(base: u16, referee: RefereeMode, seconds: f64, timeout: Duration) -> Running {
    let endpoints = endpoints(base);
    // Listen before the server starts, so its first frame is heard.
    let vision = listen(endpoints.vision, LOOPBACK).unwrap();
    vision
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    let referee_socket = listen(endpoints.referee, LOOPBACK).unwrap();
    referee_socket
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    let arena = Arena::new(ArenaConfig {
        sim: SimConfig::default(),
        league: League::Small,
        team_size: 3,
        seed: 5,
        wheel_radius: FIRASIM_WHEEL_RADIUS,
        duration: seconds,
        referee,
        timings: FlowTimings::LOCKSTEP,
        replacements: hymas_league::Replacements::Any,
    })
    .unwrap();
    let options = ServeOptions {
        mode: Mode::Lockstep,
        speed: 1.0,
        lockstep_timeout: timeout,
        wait_for_teams: 1,
        referee_on_wire: referee == RefereeMode::Internal,
        endpoints: endpoints.clone(),
    };
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let thread =
        std::thread::spawn(move || serve(arena, &options, &flag, &mut |_| {}, None).unwrap());
    Running {
        stop,
        thread,
        commands: endpoints.commands,
        vision,
        referee: referee_socket,
        out: UdpSocket::bind((LOOPBACK, 0)).unwrap(),
    }
}

impl Running {
    fn send(&self, packet: &Packet) {
        self.out
            .send_to(&encode(packet).unwrap(), self.commands)
            .unwrap();
    }

    fn send_bytes(&self, bytes: &[u8]) {
        self.out.send_to(bytes, self.commands).unwrap();
    }

    /// The next frame (the server may have sent idle frames before it).
    fn frame(&self) -> Environment {
        let mut buffer = [0; 2048];
        let n = self.vision.recv(&mut buffer).expect("a frame within 5 s");
        assert!(n <= 1024, "{n} bytes");
        decode_environment(&buffer[..n]).unwrap()
    }

    /// The first frame after `step_ms`, skipping repeats.
    fn frame_after(&self, step_ms: u32) -> Environment {
        let started = Instant::now();
        loop {
            assert!(
                started.elapsed() < Duration::from_secs(10),
                "a frame after {step_ms} ms"
            );
            let frame = self.frame();
            if frame.step > step_ms {
                return frame;
            }
        }
    }

    fn call(&self) -> VssRefCommand {
        let mut buffer = [0; 2048];
        let n = self.referee.recv(&mut buffer).expect("a call within 5 s");
        decode_command(&buffer[..n]).unwrap()
    }

    /// The calls already received, without waiting.
    fn calls_waiting(&self) -> Vec<Foul> {
        self.referee.set_nonblocking(true).unwrap();
        let mut calls = Vec::new();
        let mut buffer = [0; 256];
        while let Ok(n) = self.referee.recv(&mut buffer) {
            calls.push(Foul::try_from(decode_command(&buffer[..n]).unwrap().foul).unwrap());
        }
        self.referee.set_nonblocking(false).unwrap();
        calls
    }

    fn finish(self) -> ServeReport {
        self.stop.store(true, Ordering::SeqCst);
        self.thread.join().unwrap()
    }
}

fn drive(yellow: bool, speed: f64) -> Packet {
    Packet {
        cmd: Some(Commands {
            robot_commands: (0..3)
                .map(|id| Command {
                    id,
                    yellowteam: yellow,
                    wheel_left: speed,
                    wheel_right: speed,
                })
                .collect(),
        }),
        replace: None,
    }
}

fn ball_rolling(x: f64, vx: f64) -> Packet {
    Packet {
        cmd: None,
        replace: Some(Replacement {
            // Beside yellow's keeper, who stands on the goal's centre line.
            ball: Some(BallReplacement {
                x,
                y: 0.12,
                vx,
                vy: 0.0,
            }),
            robots: Vec::new(),
        }),
    }
}

#[test]
fn a_replacement_is_answered_at_once_and_a_ball_rolled_into_a_goal_is_counted() {
    let server = start(31_100, RefereeMode::Off, 60.0, Duration::from_secs(5));
    let first = server.frame();
    assert_eq!(first.step, 0);
    assert_eq!(first.frame.as_ref().unwrap().robots_blue.len(), 3);
    assert!((first.field.as_ref().unwrap().length - 1.5).abs() < 1e-9);

    // A replacement alone: a frame of the same step, the ball where it was put.
    server.send(&ball_rolling(0.5, 1.5));
    let placed = loop {
        let frame = server.frame();
        let ball = frame.frame.as_ref().unwrap().ball.clone().unwrap();
        if (ball.x - 0.5).abs() < 1e-6 {
            break frame;
        }
    };
    assert_eq!(placed.step, 0, "a replacement does not step");

    // Blue alone is connected: each of its commands runs one step.
    let mut last = placed;
    for _ in 0..120 {
        server.send(&drive(false, 0.0));
        last = server.frame_after(last.step);
        if last.goals_blue > 0 {
            break;
        }
    }
    assert_eq!(last.goals_blue, 1, "blue attacks the right goal");
    assert_eq!(last.goals_yellow, 0);
    let report = server.finish();
    assert_eq!(report.goals_blue, 1);
    assert!(report.steps < 120);
}

#[test]
fn bad_datagrams_are_counted_and_play_goes_on() {
    let server = start(31_200, RefereeMode::Off, 60.0, Duration::from_secs(5));
    server.frame();
    server.send_bytes(&[0xff; 1500]);
    // Field 1 promises 32 bytes and ends after one: cut short.
    server.send_bytes(&[0x0a, 0x20, 0x0a]);
    // Wire type 7 does not exist: malformed.
    server.send_bytes(&[0x0f, 0x00]);
    let mut nan = drive(false, 1.0);
    nan.cmd.as_mut().unwrap().robot_commands[1].wheel_left = f64::NAN;
    // Sent as a careless client would: prost encodes the NaN, hymas's encoder would not.
    server.send_bytes(&prost::Message::encode_to_vec(&nan));
    let mut unknown = drive(false, 1.0);
    unknown.cmd.as_mut().unwrap().robot_commands[2].id = 9;
    server.send(&unknown);
    let mut last = server.frame_after(0);
    for _ in 0..10 {
        server.send(&drive(false, 10.0));
        last = server.frame_after(last.step);
    }
    let report = server.finish();
    let d = report.dropped;
    assert_eq!(d.oversized, 1, "{d:?}");
    assert_eq!(d.truncated, 1, "{d:?}");
    assert_eq!(d.malformed, 1, "{d:?}");
    assert_eq!(d.non_finite, 1, "{d:?}");
    assert_eq!(d.unknown_robot, 1, "{d:?}");
    assert_eq!(
        report.steps, 11,
        "the unknown robot's packet still drove the others"
    );
}

#[test]
fn a_team_gone_silent_is_no_longer_waited_for() {
    let server = start(31_300, RefereeMode::Off, 60.0, Duration::from_millis(300));
    server.frame();
    server.send(&drive(true, 5.0));
    server.send(&drive(false, 5.0));
    let mut last = server.frame_after(0);
    // Yellow says nothing more; blue's commands step the world once yellow times out.
    let started = Instant::now();
    for _ in 0..30 {
        server.send(&drive(false, 5.0));
        last = server.frame_after(last.step);
    }
    assert!(started.elapsed() < Duration::from_secs(5));
    let yellow = &last.frame.as_ref().unwrap().robots_yellow;
    assert_eq!(yellow.len(), 3);
    let report = server.finish();
    assert_eq!(report.steps, 31);
}

/// A run of 200 lockstep steps with the same commands, as the bytes of its last frame.
fn final_frame(base: u16) -> Vec<u8> {
    let server = start(base, RefereeMode::Internal, 60.0, Duration::from_secs(5));
    server.frame();
    let mut last = server.frame();
    for k in 0..200 {
        let speed = f64::from(k % 40) - 20.0;
        server.send(&drive(false, speed));
        server.send(&drive(true, -speed));
        last = server.frame_after(last.step);
    }
    server.finish();
    encode(&last).unwrap()
}

#[test]
fn the_same_seed_and_commands_give_the_same_frames_bit_for_bit() {
    assert_eq!(final_frame(31_400), final_frame(31_500));
}

#[test]
fn the_referee_calls_a_kickoff_after_a_goal_then_stop_and_game_on() {
    let server = start(31_600, RefereeMode::Internal, 60.0, Duration::from_secs(5));
    let kickoff = server.call();
    assert_eq!(kickoff.foul, Foul::Kickoff as i32);
    assert_eq!(kickoff.teamcolor, Color::Blue as i32);
    let mut last = server.frame();
    let mut calls = Vec::new();
    // Drive through the opening set piece, then roll the ball into yellow's goal.
    let mut rolled = false;
    for _ in 0..400 {
        server.send(&drive(false, 0.0));
        last = server.frame_after(last.step);
        calls.extend(server.calls_waiting());
        if !rolled && calls.last() == Some(&Foul::GameOn) {
            server.send(&ball_rolling(0.55, 1.5));
            rolled = true;
        }
        if calls.iter().filter(|&&f| f == Foul::GameOn).count() == 2 {
            break;
        }
    }
    assert_eq!(
        calls,
        [
            // The opening KICKOFF again: blue was not heard from when it was first sent.
            Foul::Kickoff,
            Foul::Stop,
            Foul::GameOn,
            Foul::Kickoff,
            Foul::Stop,
            Foul::GameOn
        ]
    );
    assert_eq!(last.goals_blue, 1);
    let ball = last.frame.unwrap().ball.unwrap();
    assert!(ball.x.abs() < 0.05, "the ball back on the centre spot");
    server.finish();
}
