//! The lockstep runtime is reproducible: the same seed gives the same message trace and the
//! same per-cycle records with one thread and with two.

use crate::common;

use common::*;
use hymas_agents::{InProcess, LinkFaults, Pose, RobotId};

/// A five-robot team with a newcomer, a lossy, slow and reordering link, and a breakdown at
/// cycle 100; every cycle record as one JSON line.
fn trace(threads: usize, seed: u64) -> Vec<String> {
    let (mut world, mut agents) = team(&TASKS);
    world.add_robot(RobotId(6), Pose::new(0.3, -0.6, 0.0), RADIUS);
    agents.extend(candidate(RobotId(6), 0.8, 0.9));
    let faults = LinkFaults {
        loss: 0.1,
        latency_cycles: [0, 2],
        reorder: 0.1,
        seed,
    };
    let transport = Box::new(InProcess::with_faults(faults).unwrap());
    let mut rt = lockstep(world, agents, transport, threads);
    let mut lines = Vec::new();
    for cycle in 0..400 {
        if cycle == 100 {
            rt.kill_robot(RobotId(1));
        }
        lines.push(rt.step().to_json());
    }
    lines
}

#[test]
fn same_seed_gives_an_identical_trace_with_one_and_two_threads() {
    let one = trace(1, 7);
    let two = trace(2, 7);
    assert_eq!(one.len(), two.len());
    for (k, (a, b)) in one.iter().zip(&two).enumerate() {
        assert_eq!(a, b, "cycle {k} differs");
    }
}

#[test]
fn another_seed_gives_another_trace() {
    assert_ne!(trace(1, 7), trace(1, 8));
}

#[test]
fn records_carry_their_version_and_every_message_sent() {
    let lines = trace(1, 7);
    let first: serde_json::Value = serde_json::from_str(&lines[1]).unwrap();
    assert_eq!(first["version"], hymas_agents::RECORD_VERSION);
    assert!(first["messages"].as_array().unwrap().len() >= 10);
    assert!(lines.iter().any(|l| l.contains("\"dropped\":[{")));
}
