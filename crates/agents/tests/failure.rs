//! Robustness (Sec. 2 (1)): a lost robot's task is reassigned, a robot that comes back
//! competes again, and robots keep their roles and reflexes when the master dies.

use crate::common;

use common::*;
use hymas_agents::{AgentId, CycleRecord, RobotId};

const THREE: [&str; 3] = ["keeper", "striker", "support"];

fn role_of(record: &CycleRecord, robot: RobotId) -> Option<String> {
    record
        .agent(AgentId::Reasoning(robot))?
        .role()
        .map(str::to_owned)
}

#[test]
fn priority_task_is_reassigned_within_three_cycles_of_the_heartbeat_timeout() {
    let (world, agents) = team(&THREE);
    let mut rt = lockstep(world, agents, perfect(), 1);
    rt.run(60, |_| {});
    let first = holder(rt.step(), "keeper").expect("someone keeps goal");
    assert_eq!(role_of(rt.step(), first).as_deref(), Some("keeper"));
    let killed_at = rt.cycle();
    rt.kill_robot(first);
    // The master last heard it in `killed_at` (a heartbeat sent the cycle before); the
    // timeout (0.5 s, 30 cycles) runs out at cycle killed_at + 30.
    let timeout_cycle = killed_at + 30;
    let mut adopted = None;
    while rt.cycle() < timeout_cycle + 20 {
        let record = rt.step();
        let c = record.cycle;
        let h = holder(record, "keeper");
        if c < timeout_cycle {
            assert_eq!(
                h,
                Some(first),
                "nothing changes below the timeout (cycle {c})"
            );
        }
        if let Some(h) = h.filter(|h| *h != first)
            && adopted.is_none()
            && role_of(record, h).as_deref() == Some("keeper")
        {
            adopted = Some(c);
        }
    }
    let adopted = adopted.expect("the keeper task was reassigned");
    assert!(
        adopted <= timeout_cycle + 3,
        "adopted in cycle {adopted}, timeout at {timeout_cycle}"
    );
}

#[test]
fn loss_and_reassignment_happen_in_the_same_master_cycle() {
    let (world, agents) = team(&THREE);
    let mut rt = lockstep(world, agents, perfect(), 1);
    rt.run(60, |_| {});
    let first = holder(rt.step(), "keeper").unwrap();
    rt.kill_robot(first);
    for _ in 0..60 {
        let record = rt.step();
        let master = record.agent(AgentId::Master).unwrap();
        if master.lost().contains(&first) {
            assert!(master.decisions.iter().any(|d| d.contains("lost")));
            assert_ne!(holder(record, "keeper"), Some(first));
            assert!(holder(record, "keeper").is_some());
            return;
        }
    }
    panic!("the robot was never declared lost");
}

#[test]
fn reported_fault_makes_the_robot_lost_at_once() {
    let (world, mut agents) = team(&THREE);
    // Robot 1 will report a fault at t = 1 s.
    let config = hymas_agents::ReasoningConfig::default();
    let claim = hymas_agents::Claim {
        priority: 0,
        benefit: 0.0,
    };
    let index = agents
        .iter()
        .position(|a| a.id() == AgentId::Reasoning(RobotId(1)))
        .unwrap();
    agents[index] = Box::new(reasoning(RobotId(1), config, claim).with_fault_at(1.0, "left wheel"));
    let mut rt = lockstep(world, agents, perfect(), 1);
    let mut lost_at = None;
    rt.run(90, |r| {
        let m = r.agent(AgentId::Master).unwrap();
        if lost_at.is_none() && m.lost().contains(&RobotId(1)) {
            lost_at = Some(r.cycle);
        }
    });
    // Fault detected in cycle 60 (t = 1 s), delivered and acted on in cycle 61.
    assert_eq!(lost_at, Some(61));
}

#[test]
fn a_robot_that_comes_back_rejoins_and_roles_do_not_flip_back_and_forth() {
    let (world, agents) = team(&THREE);
    let mut rt = lockstep(world, agents, perfect(), 1);
    rt.run(60, |_| {});
    let first = holder(rt.step(), "keeper").unwrap();
    rt.kill_robot(first);
    rt.run(60, |_| {});
    let second = holder(rt.step(), "keeper").unwrap();
    assert_ne!(second, first);
    rt.revive(AgentId::Reasoning(first));
    rt.revive(AgentId::Actuator(first));
    let mut changes = 0;
    let mut last = Some(second);
    let mut back = false;
    for _ in 0..240 {
        let record = rt.step();
        let master = record.agent(AgentId::Master).unwrap();
        back |= master.lost().is_empty();
        let h = holder(record, "keeper");
        if h != last {
            changes += 1;
            last = h;
        }
    }
    assert!(back, "the robot is no longer counted lost");
    assert!(changes <= 1, "keeper changed hands {changes} times");
    let record = rt.step();
    let assigned = record
        .agent(AgentId::Master)
        .unwrap()
        .assignment()
        .iter()
        .find(|(r, _)| *r == first)
        .map(|(_, t)| t.clone());
    assert_eq!(role_of(record, first), assigned, "its role is the master's");
}

#[test]
fn with_the_master_dead_robots_keep_their_roles_and_reflexes() {
    let (world, agents) = team(&THREE);
    let mut rt = lockstep(world, agents, perfect(), 1);
    rt.run(60, |_| {});
    let striker = holder(rt.step(), "striker").unwrap();
    let before: Vec<_> = (1..=5).map(|r| role_of(rt.step(), RobotId(r))).collect();
    rt.kill(AgentId::Master);
    let mut silent_noted = false;
    let mut reflex = false;
    rt.run(600, |r| {
        for robot in 1..=5 {
            silent_noted |= r
                .agent(AgentId::Reasoning(RobotId(robot)))
                .unwrap()
                .decisions
                .iter()
                .any(|d| d.starts_with("master silent"));
        }
        reflex |= r.agent(AgentId::Actuator(striker)).unwrap().reflex() == Some("stop_before_wall");
    });
    let after: Vec<_> = (1..=5).map(|r| role_of(rt.step(), RobotId(r))).collect();
    assert_eq!(before, after);
    assert!(silent_noted);
    // The striker's site is in the wall zone: the reflex, not the master, keeps it off the wall.
    assert!(reflex, "the striker's wall reflex fired");
    assert_eq!(rt.world().wall_contacts(), 0);
}
