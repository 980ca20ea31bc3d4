//! Trust between a team's processes, over real processes on loopback: `hymas certs`, the
//! certificates a process refuses, duplicates refused (and a restart after a hang let in
//! once zenoh's lease ends the old token), and a rogue peer holding robot 2's certificate
//! that forges faults, roles and actuator commands in a launched match, to no effect.

#![cfg(feature = "net")]

use crate::support;

use std::net::UdpSocket;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use hymas_agents::message::Envelope;
use hymas_agents::message::{
    MasterToReasoning, MotionCommand, ReasoningToActuator, ReasoningToMaster, Wire,
};
use hymas_agents::{AgentId, AgentKind, Message, Recipient, RobotId};
use hymas_net::launch::{Hosts, LaunchOptions, LaunchPorts, launch};
use hymas_net::process::{Event, EventLog};
use hymas_net::{NetConfig, keys};
use support::{hymas, one_clear_error, text};
use zenoh::Wait;

fn free_udp_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn free_tcp_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// `hymas certs init` for blue in `dir/ca`, and `issue` for each of `who` (`--master`,
/// `--robot N`) in `dir/<name>`.
fn certificates(dir: &Path, who: &[(&str, &[&str])]) {
    certificates_of(dir, "blue", who);
}

/// [`certificates`] of an authority of `team`'s own.
fn certificates_of(dir: &Path, team: &str, who: &[(&str, &[&str])]) {
    let ca = dir.join("ca");
    let init = hymas(&[
        "certs",
        "init",
        "--team",
        team,
        "--out",
        ca.to_str().unwrap(),
    ]);
    assert!(init.status.success(), "{}", text(&init.stderr));
    for (name, flags) in who {
        let out = dir.join(name);
        let mut args = vec![
            "certs",
            "issue",
            "--team",
            team,
            "--ca",
            ca.to_str().unwrap(),
        ];
        args.extend_from_slice(flags);
        args.extend(["--out", out.to_str().unwrap()]);
        let issued = hymas(&args);
        assert!(issued.status.success(), "{}", text(&issued.stderr));
    }
}

/// A team process of the test: its own camera ports, stderr to a file, events to another.
struct Process {
    child: Child,
    err: PathBuf,
    events: PathBuf,
}

impl Process {
    fn start(dir: &Path, name: &str, args: &[&str]) -> Self {
        let err = dir.join(format!("{name}.err"));
        let events = dir.join(format!("{name}.jsonl"));
        let child = Command::new(env!("CARGO_BIN_EXE_hymas"))
            .args(["agent"])
            .args(args)
            .args(["--vision", &format!("224.0.0.1:{}", free_udp_port())])
            .args(["--commands", &format!("127.0.0.1:{}", free_udp_port())])
            .args(["--seconds", "40", "--events", events.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&err).unwrap())
            .spawn()
            .unwrap();
        Self { child, err, events }
    }

    fn stderr(&self) -> String {
        std::fs::read_to_string(&self.err).unwrap_or_default()
    }

    fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Whether it wrote its `started` event (its tokens are declared) within `limit`.
    fn started_within(&self, limit: Duration) -> bool {
        let start = Instant::now();
        while start.elapsed() < limit {
            let events = EventLog::read(&self.events).unwrap_or_default();
            if events.iter().any(|e| matches!(e, Event::Started { .. })) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        false
    }

    /// Blue's master with its certificates in `dir/master`, and `extra` flags.
    fn blue_master(dir: &Path, name: &str, extra: &[&str]) -> Self {
        let tls = dir.join("master").display().to_string();
        let mut args = vec!["master", "--color", "blue", "--tls", &tls];
        args.extend(extra);
        Self::start(dir, name, &args)
    }

    /// Blue's robot 1 with its certificates in `dir/r1`, connecting to `endpoint`.
    fn blue_robot_1(dir: &Path, name: &str, endpoint: &str, extra: &[&str]) -> Self {
        let tls = dir.join("r1").display().to_string();
        let mut args = vec!["robot", "--color", "blue", "--id", "1", "--tls", &tls];
        args.extend(["--connect", endpoint]);
        args.extend(extra);
        Self::start(dir, name, &args)
    }

    /// Itself, once it has started (within 10 s), or the test fails with its stderr.
    fn started(self) -> Self {
        assert!(
            self.started_within(Duration::from_secs(10)),
            "{}",
            self.stderr()
        );
        self
    }

    /// Fails the test, with its stderr, if it exits within `limit`: it plays on.
    fn plays_on(&mut self, limit: Duration) {
        assert!(self.exit_within(limit).is_none(), "{}", self.stderr());
    }

    /// Its exit within `limit`, if it exited.
    fn exit_within(&mut self, limit: Duration) -> Option<std::process::ExitStatus> {
        let start = Instant::now();
        while start.elapsed() < limit {
            if let Some(status) = self.child.try_wait().unwrap() {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        None
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        let _ = nix::sys::signal::kill(
            nix::unistd::Pid::from_raw(self.child.id() as i32),
            nix::sys::signal::Signal::SIGCONT,
        );
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn certs_are_made_private_never_overwritten_and_refused_for_another_agent() {
    let dir = tempfile::tempdir().unwrap();
    certificates(
        dir.path(),
        &[("r2", &["--robot", "2", "--san", "10.0.0.2"])],
    );
    for key in ["ca/ca.key", "r2/agent.key"] {
        let mode = std::fs::metadata(dir.path().join(key))
            .unwrap()
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o600, "{key}");
    }
    let ca = dir.path().join("ca");
    let again = hymas(&[
        "certs",
        "init",
        "--team",
        "blue",
        "--out",
        ca.to_str().unwrap(),
    ]);
    assert!(one_clear_error(&again).contains("--force"));
    let neither = hymas(&[
        "certs",
        "issue",
        "--team",
        "blue",
        "--ca",
        ca.to_str().unwrap(),
        "--out",
        "x",
    ]);
    assert_eq!(neither.status.code(), Some(2));
    // Robot 2's certificate does not run robot 3, nor the master, nor yellow's robot 2.
    let r2 = dir.path().join("r2");
    for (args, says) in [
        (vec!["robot", "--color", "blue", "--id", "0"], "--robot 0"),
        (vec!["master", "--color", "blue"], "--master"),
        (
            vec!["robot", "--color", "yellow", "--id", "2"],
            "yellow's robot 2",
        ),
    ] {
        let mut all = vec!["agent"];
        all.extend(args);
        all.extend(["--tls", r2.to_str().unwrap(), "--seconds", "1"]);
        let error = one_clear_error(&hymas(&all));
        assert!(
            error.contains("blue's robot 2") && error.contains(says),
            "{error}"
        );
    }
    // No certificates and no --insecure: refused.
    let error = one_clear_error(&hymas(&[
        "agent",
        "master",
        "--color",
        "blue",
        "--seconds",
        "1",
    ]));
    assert!(error.contains("--tls"), "{error}");
    // --insecure runs, with a warning.
    let insecure = hymas(&[
        "agent",
        "master",
        "--color",
        "blue",
        "--insecure",
        "--seconds",
        "0.5",
        "--listen",
        &format!("tcp/127.0.0.1:{}", free_tcp_port()),
        "--vision",
        &format!("224.0.0.1:{}", free_udp_port()),
    ]);
    assert!(insecure.status.success(), "{}", text(&insecure.stderr));
    assert!(text(&insecure.stderr).contains("warning: --insecure"));
}

/// Blue's master and robot 1, started with certificates of one authority, and the master's
/// endpoint.
fn blue_master_and_robot_1(dir: &Path) -> (String, Process, Process) {
    certificates(dir, &[("master", &["--master"]), ("r1", &["--robot", "1"])]);
    let endpoint = format!("tls/127.0.0.1:{}", free_tcp_port());
    let master = Process::blue_master(dir, "master", &["--listen", &endpoint]).started();
    let robot = Process::blue_robot_1(dir, "r1", &endpoint, &[]).started();
    (endpoint, master, robot)
}

#[test]
fn a_second_master_or_robot_is_refused_naming_the_first_which_plays_on() {
    let dir = tempfile::tempdir().unwrap();
    let (endpoint, master, robot) = blue_master_and_robot_1(dir.path());
    let mut second_master = Process::blue_master(
        dir.path(),
        "master2",
        &["--listen", "tls/127.0.0.1:0", "--connect", &endpoint],
    );
    let mut second_robot = Process::blue_robot_1(dir.path(), "r1-2", &endpoint, &[]);
    for (second, first) in [(&mut second_master, &master), (&mut second_robot, &robot)] {
        let status = second.exit_within(Duration::from_secs(10));
        let stderr = second.stderr();
        assert_eq!(status.and_then(|s| s.code()), Some(2), "{stderr}");
        assert!(
            stderr.contains("running already") && stderr.contains(&format!("pid {}", first.pid())),
            "{stderr}"
        );
    }
    let (mut master, mut robot) = (master, robot);
    master.plays_on(Duration::from_millis(200));
    robot.plays_on(Duration::from_millis(200));
}

#[test]
fn without_certificates_a_robot_of_the_other_colour_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let endpoint = format!("tcp/127.0.0.1:{}", free_tcp_port());
    let master = Process::start(
        dir.path(),
        "master",
        &[
            "master",
            "--color",
            "blue",
            "--insecure",
            "--listen",
            &endpoint,
        ],
    );
    assert!(
        master.started_within(Duration::from_secs(10)),
        "{}",
        master.stderr()
    );
    let mut yellow = Process::start(
        dir.path(),
        "yellow",
        &[
            "robot",
            "--color",
            "yellow",
            "--id",
            "1",
            "--insecure",
            "--connect",
            &endpoint,
        ],
    );
    let status = yellow.exit_within(Duration::from_secs(10));
    let stderr = yellow.stderr();
    assert_eq!(status.and_then(|s| s.code()), Some(2), "{stderr}");
    assert!(stderr.contains("hymas/blue/alive/master"), "{stderr}");
}

#[test]
fn with_certificates_a_robot_of_another_team_or_authority_is_refused_naming_the_master() {
    let dir = tempfile::tempdir().unwrap();
    certificates(dir.path(), &[("master", &["--master"])]);
    let endpoint = format!("tls/127.0.0.1:{}", free_tcp_port());
    let mut master = Process::blue_master(dir.path(), "master", &["--listen", &endpoint]).started();
    // Yellow's robot 1 sent to blue's master, and a blue robot 1 of another authority.
    certificates_of(
        &dir.path().join("yellow"),
        "yellow",
        &[("r1", &["--robot", "1"])],
    );
    certificates_of(
        &dir.path().join("other"),
        "blue",
        &[("r1", &["--robot", "1"])],
    );
    for (name, colour, expected) in [
        ("yellow", "yellow", "blue's master (hymas.blue.master)"),
        ("other", "blue", "did not sign"),
    ] {
        let tls = dir.path().join(name).join("r1").display().to_string();
        let mut robot = Process::start(
            dir.path(),
            name,
            &[
                "robot",
                "--color",
                colour,
                "--id",
                "1",
                "--tls",
                &tls,
                "--connect",
                &endpoint,
            ],
        );
        let status = robot.exit_within(Duration::from_secs(10));
        let stderr = robot.stderr();
        assert_eq!(status.and_then(|s| s.code()), Some(2), "{name}: {stderr}");
        assert!(
            stderr.contains(expected) && stderr.contains(&endpoint),
            "{name}: {stderr}"
        );
    }
    master.plays_on(Duration::from_millis(200));
}

#[test]
fn a_robots_two_agents_in_processes_of_their_own_are_both_let_in() {
    let dir = tempfile::tempdir().unwrap();
    certificates(
        dir.path(),
        &[("master", &["--master"]), ("r1", &["--robot", "1"])],
    );
    let endpoint = format!("tls/127.0.0.1:{}", free_tcp_port());
    let _master = Process::blue_master(dir.path(), "master", &["--listen", &endpoint]).started();
    let reasoning = Process::blue_robot_1(
        dir.path(),
        "r1-reasoning",
        &endpoint,
        &["--only", "reasoning"],
    )
    .started();
    let mut actuator = Process::blue_robot_1(
        dir.path(),
        "r1-actuator",
        &endpoint,
        &["--only", "actuator"],
    )
    .started();
    // A second reasoning agent for robot 1 is a duplicate all the same.
    let mut again =
        Process::blue_robot_1(dir.path(), "r1-again", &endpoint, &["--only", "reasoning"]);
    let status = again.exit_within(Duration::from_secs(10));
    let stderr = again.stderr();
    assert_eq!(status.and_then(|s| s.code()), Some(2), "{stderr}");
    assert!(
        stderr.contains("blue/r1/reasoning is running already")
            && stderr.contains(&format!("pid {}", reasoning.pid())),
        "{stderr}"
    );
    let mut reasoning = reasoning;
    for process in [&mut reasoning, &mut actuator] {
        process.plays_on(Duration::from_millis(500));
    }
}

#[test]
fn a_restart_after_a_hang_waits_out_the_old_token_then_plays() {
    let dir = tempfile::tempdir().unwrap();
    let (endpoint, master, hung) = blue_master_and_robot_1(dir.path());
    // A hang: its sockets stay open, so its token lives until zenoh's lease runs out.
    nix::sys::signal::kill(
        nix::unistd::Pid::from_raw(hung.pid() as i32),
        nix::sys::signal::Signal::SIGSTOP,
    )
    .unwrap();
    let stopped = Instant::now();
    let mut restart = Process::blue_robot_1(dir.path(), "r1-restart", &endpoint, &["--candidate"]);
    assert!(
        restart.started_within(Duration::from_secs(20)),
        "{}",
        restart.stderr()
    );
    let waited = stopped.elapsed();
    let stderr = restart.stderr();
    assert!(stderr.contains("waiting up to 11 s"), "{stderr}");
    // The hung process cannot say who it is; the master's roster says its token is there.
    assert!(stderr.contains("does not answer"), "{stderr}");
    assert!(
        waited >= Duration::from_secs(5),
        "let in after {waited:?}: {stderr}"
    );
    restart.plays_on(Duration::from_millis(500));
    // And the master takes it back (with no camera frames here it has no roles to give).
    let admitted = (0..200).any(|_| {
        let found = decisions(&restart.events)
            .iter()
            .any(|text| text.starts_with("admitted as "));
        if !found {
            std::thread::sleep(Duration::from_millis(50));
        }
        found
    });
    assert!(admitted, "not admitted: {}", restart.stderr());
    let master = decisions(&master.events);
    assert!(master.iter().any(|text| text == "r1 rejoins"), "{master:?}");
}

/// The decisions written to the events file at `path` so far, oldest first.
fn decisions(path: &Path) -> Vec<String> {
    EventLog::read(path)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|e| match e {
            Event::Decision { text, .. } => Some(text),
            _ => None,
        })
        .collect()
}

fn envelope(from: AgentId, to: Recipient, sequence: u64, message: Message) -> Vec<u8> {
    Envelope {
        from,
        to,
        sent_cycle: 1,
        sent_time: 0.0,
        sequence,
        message,
    }
    .encode()
}

/// Puts, again and again for `seconds`, faults, roles and actuator commands no robot 2 may
/// send: on other agents' keys (refused by access control) and on robot 2's own keys
/// with other senders in the payload (dropped as forged).
fn attack(rogue: &zenoh::Session, seconds: f64) {
    let r = |n| AgentId::Reasoning(RobotId(n));
    let a1 = AgentId::Actuator(RobotId(1));
    let master = Recipient::One(AgentId::Master);
    let all = Recipient::Broadcast(AgentKind::Reasoning);
    let fault = || {
        Message::ReasoningToMaster(ReasoningToMaster::Fault {
            reason: "forged".into(),
        })
    };
    let roles = || {
        Message::MasterToReasoning(MasterToReasoning::Roles {
            strategy: "forged".into(),
            roles: Vec::new(),
        })
    };
    let spin = || {
        Message::ReasoningToActuator(ReasoningToActuator::Command(MotionCommand::Velocity {
            v: 0.0,
            omega: 12.0,
        }))
    };
    let start = Instant::now();
    let mut sequence = 0;
    while start.elapsed().as_secs_f64() < seconds {
        let mut puts = Vec::new();
        for n in [0, 1] {
            // A fault from robot n, on its own key (denied) and on robot 2's (forged).
            puts.push((
                keys::message_key("blue", master, r(n)),
                envelope(r(n), master, sequence, fault()),
            ));
            puts.push((
                keys::message_key("blue", master, r(2)),
                envelope(r(n), master, sequence, fault()),
            ));
        }
        puts.push((
            keys::message_key("blue", all, AgentId::Master),
            envelope(AgentId::Master, all, sequence, roles()),
        ));
        puts.push((
            keys::message_key("blue", all, r(2)),
            envelope(AgentId::Master, all, sequence, roles()),
        ));
        puts.push((
            keys::message_key("blue", Recipient::One(a1), r(1)),
            envelope(r(1), Recipient::One(a1), sequence, spin()),
        ));
        puts.push((
            keys::message_key("blue", Recipient::One(a1), r(2)),
            envelope(r(2), Recipient::One(a1), sequence, spin()),
        ));
        for (key, payload) in puts {
            let _ = rogue.put(key, payload).wait();
        }
        sequence += 1;
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A 16-second 3v3 TLS match on `ports`, hymas's blue against the simple team.
fn rogue_match(workdir: &Path, ports: LaunchPorts) -> LaunchOptions {
    LaunchOptions {
        program: env!("CARGO_BIN_EXE_hymas").into(),
        config: None,
        league: hymas_sim::League::Small,
        team_size: 3,
        seconds: 16.0,
        seed: 1,
        blue: hymas_team::matches::TeamKind::Hymas,
        yellow: hymas_team::matches::TeamKind::Simple,
        split: false,
        faults: Vec::new(),
        workdir: workdir.to_path_buf(),
        hosts: Hosts::default(),
        ports: Some(ports),
        insecure: false,
    }
}

#[test]
fn a_rogue_with_robot_2s_certificate_changes_nothing_in_a_match() {
    let dir = tempfile::tempdir().unwrap();
    let ports = LaunchPorts::pick().unwrap();
    let options = rogue_match(dir.path(), ports);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let report = std::thread::scope(|s| {
        let playing = s.spawn(|| launch(&options, &stop));
        std::thread::sleep(Duration::from_secs(4));
        let rogue = NetConfig {
            listen: vec!["tls/127.0.0.1:0".into()],
            connect: vec![ports.master(hymas_sim::Team::Blue, [127, 0, 0, 1].into(), "tls")],
            tls: Some(dir.path().join("certs/blue/r2")),
            ..NetConfig::default()
        }
        .open()
        .unwrap();
        // And one with no certificate at all, on plain TCP to the same port.
        let stranger = NetConfig {
            connect: vec![ports.master(hymas_sim::Team::Blue, [127, 0, 0, 1].into(), "tcp")],
            ..NetConfig::default()
        }
        .open()
        .unwrap();
        std::thread::scope(|attacks| {
            attacks.spawn(|| attack(&stranger, 8.0));
            attack(&rogue, 8.0);
        });
        assert_eq!(
            stranger.info().peers_zid().wait().count(),
            0,
            "a session opened"
        );
        drop(rogue);
        playing.join().unwrap().unwrap()
    });
    let json = serde_json::to_string_pretty(&report).unwrap();
    // No robot was lost, and what came on robot 2's keys was counted as forged where it
    // arrived: at the master (faults), at robot 1 (its actuator's commands) and at robots
    // 0 and 1 (roles).
    assert!(
        report
            .losses
            .iter()
            .all(|l| l.robot.team != hymas_sim::Team::Blue),
        "{json}"
    );
    for process in ["blue/master", "blue/r0", "blue/r1"] {
        assert!(
            report.forged.get(process).is_some_and(|&n| n > 10),
            "{process}: {json}"
        );
    }
    // Every robot held a role to the end, and played (decided) after the attack.
    let last_roles = decisions(&dir.path().join("blue-master.jsonl"))
        .into_iter()
        .rfind(|text| text.starts_with("roles: "))
        .unwrap_or_else(|| panic!("no roles: {json}"));
    for robot in ["r0=", "r1=", "r2="] {
        assert!(last_roles.contains(robot), "{last_roles}");
    }
    // Every robot process cycled on through the attack (from 4 s to 12 s), and no robot
    // took the forged roles (none for anyone).
    for robot in ["blue-r0", "blue-r1", "blue-r2"] {
        assert_cycled_on(dir.path(), robot, report.started_unix_ms);
        let roles: Vec<String> = decisions(&dir.path().join(format!("{robot}.jsonl")))
            .into_iter()
            .filter(|text| text.starts_with("role "))
            .collect();
        assert!(
            !roles.is_empty() && !roles.iter().any(|text| text.ends_with("-> none")),
            "{robot}: {roles:?}"
        );
    }
}

/// `robot`'s cycles counted before the attack (at 4 s) and after it (from 12 s): at least
/// 30 a second in between.
fn assert_cycled_on(dir: &Path, robot: &str, started_unix_ms: f64) {
    let (attack_start, attack_end) = (started_unix_ms + 4_000.0, started_unix_ms + 12_000.0);
    let events = EventLog::read(&dir.join(format!("{robot}.jsonl"))).unwrap();
    let cycles: Vec<(f64, u64)> = events
        .iter()
        .filter_map(|e| match e {
            Event::Stats { t_ms, cycles, .. } => Some((*t_ms, cycles.values().sum())),
            _ => None,
        })
        .collect();
    let before = cycles.iter().rev().find(|(t, _)| *t <= attack_start);
    let after = cycles.iter().find(|(t, _)| *t >= attack_end);
    let (Some(&(t0, c0)), Some(&(t1, c1))) = (before, after) else {
        panic!("{robot}: no counts around the attack: {cycles:?}");
    };
    let rate = (c1 - c0) as f64 / ((t1 - t0) / 1000.0);
    assert!(
        rate >= 30.0,
        "{robot} cycled {rate:.0} times a second: {cycles:?}"
    );
}
