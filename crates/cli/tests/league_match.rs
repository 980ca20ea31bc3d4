//! A match over the league's wire protocol, in three processes: `hymas sim serve` in
//! lockstep with hymas's referee, the hymas team as blue and the simple team as yellow,
//! each a `hymas play` client. Loopback multicast only, on ports of this test's own.

use crate::support;

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use support::{fresh_dir, text};

/// `hymas args` with the address flags of ports `base` to `base + 3`, its output piped
/// to this test. Every test has its own `base`, below the kernel's ephemeral range
/// (32768 up) so that no other program's outgoing socket can hold one.
fn spawn(args: &[&str], base: u16) -> Child {
    Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(args)
        .args(["--vision", &format!("224.0.0.1:{base}")])
        .args(["--commands", &format!("127.0.0.1:{}", base + 1)])
        .args(["--referee-addr", &format!("224.5.23.2:{}", base + 2)])
        .args(["--placements-addr", &format!("224.5.23.2:{}", base + 3)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits for `child` at most `limit`, then its JSON report.
fn report(mut child: Child, limit: Duration) -> serde_json::Value {
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > limit {
            let _ = child.kill();
            panic!("still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let output = child.wait_with_output().unwrap();
    let stderr = text(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| panic!("{e}: {stderr}"))
}

/// A two-minute match; the server's report and the two clients'.
fn play_match(base: u16) -> [serde_json::Value; 3] {
    let serve = [
        "sim",
        "serve",
        "--mode",
        "lockstep",
        "--minutes",
        "2",
        "--seed",
        "3",
        "--json",
        "--wait-for-teams",
        "2",
    ];
    let server = spawn(&serve, base);
    let client = |color: &str, team: &str| {
        let play = [
            "play",
            "--color",
            color,
            "--team",
            team,
            "--minutes",
            "2",
            "--json",
        ];
        spawn(&play, base)
    };
    let blue = client("blue", "hymas");
    let yellow = client("yellow", "simple");
    let limit = Duration::from_secs(600);
    [
        report(server, limit),
        report(blue, limit),
        report(yellow, limit),
    ]
}

#[test]
fn hymas_and_simple_play_a_match_through_the_server_to_the_end() {
    let [server, blue, yellow] = play_match(24_100);
    assert_eq!(server["steps"], 7200, "{server}");
    assert_eq!(server["interrupted"], false);
    let goals = server["goals_blue"].as_u64().unwrap() + server["goals_yellow"].as_u64().unwrap();
    let calls = &server["referee"];
    assert_eq!(calls["goals_announced"].as_u64(), Some(goals), "{server}");
    assert_eq!(calls["kickoffs"].as_u64(), Some(2 + goals), "{server}");
    assert_eq!(calls["halts"], 1);
    let made: u64 = ["kickoffs", "free_balls", "stops", "game_ons", "halts"]
        .iter()
        .map(|k| calls[*k].as_u64().unwrap())
        .sum();
    for client in [&blue, &yellow] {
        // The opening KICKOFF too, sent again to a client that came after it.
        assert_eq!(
            client["referee_calls"].as_u64(),
            Some(made),
            "{client} against {server}"
        );
        assert_eq!(client["goals_blue"], server["goals_blue"], "{client}");
        assert_eq!(client["goals_yellow"], server["goals_yellow"], "{client}");
        assert_eq!(client["last_step_ms"], 120_000, "{client}");
        assert!(
            client["placements_sent"].as_u64().unwrap() > goals,
            "{client}"
        );
        assert_eq!(client["ended"], "silence");
    }
    assert_eq!(server["dropped"]["unknown_robot"], 0, "{server}");

    // The same seed again: the same score and the ball in the same place, bit for bit.
    let [again, _, _] = play_match(24_150);
    for key in ["goals_blue", "goals_yellow", "steps", "final_ball"] {
        assert_eq!(again[key], server[key], "{key}: {again} against {server}");
    }
    eprintln!(
        "score {}-{}, ball at {}",
        server["goals_blue"], server["goals_yellow"], server["final_ball"]
    );
}

#[test]
fn a_client_that_sends_nothing_leaves_the_other_team_playing() {
    let base = 24_200;
    let serve = [
        "sim",
        "serve",
        "--mode",
        "lockstep",
        "--minutes",
        "0.5",
        "--json",
        "--referee",
        "off",
        "--lockstep-timeout",
        "0.2",
    ];
    let server = spawn(&serve, base);
    // Yellow sends one command (robot 0, yellowteam) and goes silent: a client that stopped.
    let socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let packet = [0x0a, 0x04, 0x0a, 0x02, 0x10, 0x01];
    std::thread::sleep(Duration::from_millis(300));
    socket.send_to(&packet, ("127.0.0.1", base + 1)).unwrap();
    let blue = spawn(
        &["play", "--color", "blue", "--team", "simple", "--json"],
        base,
    );
    let limit = Duration::from_secs(300);
    let server = report(server, limit);
    let blue = report(blue, limit);
    assert_eq!(server["steps"], 1800, "{server}");
    assert_eq!(blue["last_step_ms"], 30_000, "{blue}");
}

#[test]
fn realtime_keeps_the_wall_clock_and_sync_waits_for_commands() {
    // 36 steps at ten times real time: 0.06 s; sync, with no command ever, steps every
    // eleventh tick: 0.66 s.
    let run = |mode: &str, base: u16| {
        let serve = [
            "sim",
            "serve",
            "--mode",
            mode,
            "--speed",
            "10",
            "--minutes",
            "0.01",
            "--json",
        ];
        report(spawn(&serve, base), Duration::from_secs(60))
    };
    let realtime = run("realtime", 24_300);
    assert_eq!(realtime["steps"], 36, "{realtime}");
    let wall = realtime["wall_seconds"].as_f64().unwrap();
    assert!((0.05..0.5).contains(&wall), "{wall} s");
    let sync = run("sync", 24_400);
    assert_eq!(sync["steps"], 36, "{sync}");
    let wall = sync["wall_seconds"].as_f64().unwrap();
    assert!((0.6..3.0).contains(&wall), "{wall} s");
}

#[test]
fn record_writes_every_step_as_a_replay_and_refuses_another_kind_of_file() {
    let dir = fresh_dir("serve-record");
    let path = dir.join("served.jsonl");
    let serve = |record: &str, base: u16| {
        let args = [
            "sim",
            "serve",
            "--mode",
            "realtime",
            "--speed",
            "10",
            "--minutes",
            "0.01",
            "--json",
            "--record",
            record,
        ];
        spawn(&args, base)
    };
    let report = report(
        serve(path.to_str().unwrap(), 24_500),
        Duration::from_secs(60),
    );
    let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let replay = hymas_sim::Replay::read(file).unwrap();
    assert_eq!(
        replay.frames.len() as u64,
        report["steps"].as_u64().unwrap()
    );
    assert_eq!(replay.header.lineup.blue.len(), 3);
    assert!(!dir.join("served.jsonl.partial").exists());

    let notes = dir.join("notes.txt");
    std::fs::write(&notes, "keep me").unwrap();
    let output = serve(notes.to_str().unwrap(), 24_600)
        .wait_with_output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(
        text(&output.stderr).contains("not a replay"),
        "{}",
        text(&output.stderr)
    );
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "keep me");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// What an external referee sends: blue robot 0 at (-0.5, 0.3) facing 90 degrees, the
/// ball rolling into yellow's goal (positive x) at 1.5 m/s.
fn external_placement() -> hymas_league::fira::Packet {
    use hymas_league::fira::{BallReplacement, Packet, Replacement, Robot, RobotReplacement};
    Packet {
        cmd: None,
        replace: Some(Replacement {
            // Off the centre line, past a goalkeeper standing there.
            ball: Some(BallReplacement {
                x: 0.5,
                y: 0.12,
                vx: 1.5,
                vy: 0.0,
            }),
            robots: vec![RobotReplacement {
                position: Some(Robot {
                    robot_id: 0,
                    x: -0.5,
                    y: 0.3,
                    orientation: 90.0,
                    ..Robot::default()
                }),
                yellowteam: false,
                turnon: true,
            }],
        }),
    }
}

#[test]
fn with_an_external_referee_the_server_takes_its_placements_and_only_counts_goals() {
    use hymas_league::{decode_environment, encode, listen};
    use std::net::{Ipv4Addr, SocketAddrV4};

    let base = 24_700;
    let group = |port| SocketAddrV4::new(Ipv4Addr::new(224, 0, 0, 1), port);
    let vision = listen(group(base), Ipv4Addr::LOCALHOST).unwrap();
    vision
        .set_read_timeout(Some(Duration::from_millis(200)))
        .unwrap();
    let referee_group = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base + 2);
    let referee = listen(referee_group, Ipv4Addr::LOCALHOST).unwrap();
    referee.set_nonblocking(true).unwrap();
    let serve = [
        "sim",
        "serve",
        "--mode",
        "realtime",
        "--minutes",
        "0.1",
        "--json",
        "--referee",
        "external",
    ];
    let server = spawn(&serve, base);
    std::thread::sleep(Duration::from_millis(500));
    let placement = external_placement();
    let socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    socket
        .send_to(&encode(&placement).unwrap(), ("127.0.0.1", base + 1))
        .unwrap();
    let mut placed = None;
    let mut buffer = vec![0; 65_536];
    let started = Instant::now();
    while placed.is_none() && started.elapsed() < Duration::from_secs(3) {
        let Ok(n) = vision.recv(&mut buffer) else {
            continue;
        };
        let Ok(env) = decode_environment(&buffer[..n]) else {
            continue;
        };
        let frame = env.frame.unwrap_or_default();
        placed = frame
            .robots_blue
            .iter()
            .find(|r| r.robot_id == 0 && (r.x + 0.5).abs() < 0.02 && (r.y - 0.3).abs() < 0.02)
            .cloned();
    }
    let placed = placed.expect("robot 0 never seen where the placement put it");
    assert!(
        (placed.orientation - 90f64.to_radians()).abs() < 0.05,
        "{placed:?}"
    );
    let server = report(server, Duration::from_secs(60));
    assert_eq!(server["goals_blue"], 1, "{server}");
    let calls = &server["referee"];
    assert_eq!(calls["kickoffs"], 0, "{server}");
    assert_eq!(calls["goals_announced"], 0, "{server}");
    // Not one referee command from the server: the set pieces are the other program's.
    assert!(
        referee.recv(&mut buffer).is_err(),
        "the server spoke as a referee"
    );
}
