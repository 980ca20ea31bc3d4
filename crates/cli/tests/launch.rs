//! `hymas launch`: a match in separate processes over zenoh on loopback, with real process
//! deaths (SIGKILL), a hung robot (SIGSTOP) and a master killed and restarted; every
//! process gone at the end, also when the launcher itself is killed.

#![cfg(feature = "net")]

use crate::support;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use support::text;

/// The processes the launch in `dir` started that are still there (`processes.txt` has
/// `pid name` lines; a process is there while /proc has it and it is no zombie).
fn processes_mentioning(dir: &Path) -> Vec<String> {
    let list = std::fs::read_to_string(dir.join("processes.txt")).unwrap_or_default();
    list.lines()
        .filter(|line| {
            let pid = line.split_whitespace().next().unwrap_or_default();
            std::fs::read_to_string(format!("/proc/{pid}/stat"))
                .is_ok_and(|stat| !stat.contains(") Z "))
        })
        .map(str::to_owned)
        .collect()
}

fn launch(args: &[&str], dir: &Path) -> serde_json::Value {
    let output = Command::new(env!("CARGO_BIN_EXE_hymas"))
        .arg("launch")
        .args(args)
        .args(["--json", "--keep", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = text(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| panic!("{e}: {stderr}"))
}

#[test]
fn a_killed_robot_is_lost_within_50_ms_and_a_hung_one_after_the_heartbeat_timeout() {
    let dir = tempfile::tempdir().unwrap();
    let report = launch(
        &[
            "--team-size",
            "3",
            "--seconds",
            "12",
            "--kill",
            "blue:1@4s",
            "--stop",
            "blue:2@7s",
        ],
        dir.path(),
    );
    let kill = &report["kills"][0];
    let detect = kill["detect_ms"]
        .as_f64()
        .unwrap_or_else(|| panic!("{report:#}"));
    assert!(
        detect < 50.0,
        "killed robot lost after {detect} ms: {report:#}"
    );
    let stop = &report["stops"][0];
    let hung = stop["detect_ms"]
        .as_f64()
        .unwrap_or_else(|| panic!("{report:#}"));
    // heartbeat_timeout 0.5 s, plus 3 cycles of 1/60 s; not before the timeout.
    assert!(
        (450.0..=550.0).contains(&hung),
        "hung robot lost after {hung} ms: {report:#}"
    );
    assert_eq!(report["processes_left"], 0, "{report:#}");
    assert!(processes_mentioning(dir.path()).is_empty());
    let misses = report["deadline_misses"].as_object().unwrap();
    assert!(misses.contains_key("blue/r0/reasoning"), "{report:#}");
    assert!(
        report["round_trip_ms"]["samples"].as_u64().unwrap() > 10,
        "{report:#}"
    );
}

#[test]
fn a_restarted_master_gives_every_robot_a_role_within_a_second() {
    let dir = tempfile::tempdir().unwrap();
    let report = launch(
        &[
            "--team-size",
            "3",
            "--seconds",
            "8",
            "--kill-master",
            "blue@3s",
            "--restart-master",
            "blue@5s",
        ],
        dir.path(),
    );
    let restart = &report["master_restart"][0];
    let all = restart["all_roles_ms"]
        .as_f64()
        .unwrap_or_else(|| panic!("{report:#}"));
    assert!(all < 1000.0, "{report:#}");
    // The robots said the master was gone, and kept playing.
    let events = std::fs::read_to_string(dir.path().join("blue-r0.jsonl")).unwrap();
    assert!(events.contains("master gone: keeping role"), "{events}");
    assert_eq!(report["false_losses"], 0, "{report:#}");
}

#[test]
fn processes_end_with_a_launcher_that_is_killed() {
    let dir = tempfile::tempdir().unwrap();
    let mut launcher = Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(["launch", "--team-size", "2", "--seconds", "60", "--keep"])
        .arg(dir.path())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while processes_mentioning(dir.path()).len() < 3 {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "the processes did not start"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    launcher.kill().unwrap();
    launcher.wait().unwrap();
    let killed = Instant::now();
    while !processes_mentioning(dir.path()).is_empty() {
        assert!(
            killed.elapsed() < Duration::from_secs(3),
            "left behind: {:?}",
            processes_mentioning(dir.path())
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn a_master_process_learning_attackers_tries_a_robot_claimed_too_poor_to_attack() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("learn.toml");
    std::fs::write(
        &config,
        "[team.claimed_ball_control]\nhandler = 0.4\n\n[team.learning]\nattackers = true\n",
    )
    .unwrap();
    let keep = dir.path().join("run");
    let output = Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(["--config", config.to_str().unwrap(), "launch"])
        .args(["--team-size", "3", "--seconds", "4", "--json", "--keep"])
        .arg(&keep)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", text(&output.stderr));
    // Robot 2, the handler, is claimed below the attacker's need: on trial, the master
    // qualifies it in its own process at once.
    let events = std::fs::read_to_string(keep.join("blue-master.jsonl")).unwrap();
    assert!(
        events.contains("abilities of r2 revised from experience"),
        "{events}"
    );
    assert!(!events.contains("abilities of r0 revised"), "{events}");
}
