//! Flexibility (Sec. 2 (3)): a new robot joins when it is needed and qualified and is refused
//! with a reason otherwise; real-time reactivity (Sec. 2 (2)): the actuator's reflex stops
//! a robot before a wall while its reasoning is silent.

use crate::common;

use common::*;
use hymas_agents::{
    ActuatorConfig, AgentId, Claim, CycleRecord, Lockstep, Pose, ReasoningConfig, RobotId,
    toy::ToyWorld,
};

fn decisions(record: &CycleRecord, robot: u32) -> Vec<String> {
    record
        .agent(AgentId::Reasoning(RobotId(robot)))
        .map(|a| a.decisions.clone())
        .unwrap_or_default()
}

/// Five founders filling keeper, striker, support and scout (which none of them can do),
/// plus newcomers 6 (a good scout), 7 (qualified for nothing) and, later, 8 (a scout, far
/// from the scout's site).
fn join_scenario() -> (Lockstep<ToyWorld>, Vec<Vec<String>>) {
    let (mut world, mut agents) = team(&TASKS);
    world.add_robot(RobotId(6), Pose::new(0.3, -0.6, 0.0), RADIUS);
    world.add_robot(RobotId(7), Pose::new(-0.3, -1.2, 0.0), RADIUS);
    world.add_robot(RobotId(8), Pose::new(1.8, 1.3, 0.0), RADIUS);
    agents.extend(candidate(RobotId(6), 0.8, 0.9));
    agents.extend(candidate(RobotId(7), 0.1, 0.1));
    let mut rt = lockstep(world, agents, perfect(), 1);
    let mut log = vec![Vec::new(); 9];
    rt.run(60, |r| {
        for (robot, lines) in log.iter_mut().enumerate().skip(6).take(2) {
            lines.extend(decisions(r, robot as u32));
        }
    });
    (rt, log)
}

#[test]
fn a_needed_and_qualified_robot_is_admitted_with_a_role() {
    let (mut rt, log) = join_scenario();
    assert!(
        log[6].iter().any(|d| d == "admitted as scout"),
        "{:?}",
        log[6]
    );
    let record = rt.step();
    assert_eq!(holder(record, "scout"), Some(RobotId(6)));
    assert_eq!(
        record.agent(AgentId::Reasoning(RobotId(6))).unwrap().role(),
        Some("scout")
    );
}

#[test]
fn an_unqualified_robot_is_refused_naming_what_it_lacks() {
    let (_, log) = join_scenario();
    let refusal = log[7]
        .iter()
        .find(|d| d.starts_with("refused"))
        .expect("robot 7 was refused");
    assert!(refusal.contains("not qualified"), "{refusal}");
    assert!(refusal.contains("needs speed 0.5, has 0.1"), "{refusal}");
}

#[test]
fn a_qualified_robot_that_is_not_needed_is_refused() {
    let (mut rt, _) = join_scenario();
    let claim = Claim {
        priority: 0,
        benefit: 0.0,
    };
    // Robot 8 arrives late: every task is held.
    let config = ReasoningConfig::default();
    rt.add(Box::new(
        reasoning(RobotId(8), config, claim).as_candidate(abilities(0.9, 0.85)),
    ))
    .unwrap();
    rt.add(Box::new(actuator(RobotId(8), ActuatorConfig::default())))
        .unwrap();
    let mut log = Vec::new();
    rt.run(30, |r| log.extend(decisions(r, 8)));
    let refusal = log
        .iter()
        .find(|d| d.starts_with("refused"))
        .expect("robot 8 was refused");
    assert!(refusal.contains("not needed"), "{refusal}");
    assert_eq!(holder(rt.step(), "scout"), Some(RobotId(6)));
}

#[test]
fn a_malformed_join_request_is_refused_not_a_panic() {
    let (world, mut agents) = team(&TASKS);
    let claim = Claim {
        priority: 0,
        benefit: 0.0,
    };
    let mut bad = abilities(0.9, 0.9);
    bad[1].1 = vec![vec![0.9]]; // one weight for two abilities
    agents.push(Box::new(
        reasoning(RobotId(9), ReasoningConfig::default(), claim).as_candidate(bad),
    ));
    let mut rt = lockstep(world, agents, perfect(), 1);
    let mut log = Vec::new();
    rt.run(10, |r| log.extend(decisions(r, 9)));
    let refusal = log.iter().find(|d| d.starts_with("refused")).unwrap();
    assert!(refusal.contains("striker"), "{refusal}");
}

/// A robot 0.66 m from a wall, told to drive through it at 0.5 m/s; its reasoning dies
/// after 5 cycles and stays silent for 90 cycles (1.5 s).
fn silent_reasoning_run(reflex_walls: bool) -> (ToyWorld, Vec<Option<String>>) {
    let robot = RobotId(1);
    let mut world = ToyWorld::new(HALF_WIDTH, HALF_HEIGHT, TRACK, 0.4);
    world.add_robot(robot, Pose::new(1.3, 0.0, 0.0), RADIUS);
    let claim = Claim {
        priority: 0,
        benefit: 0.0,
    };
    let config = ReasoningConfig {
        heartbeat_every: 0,
        ..ReasoningConfig::default()
    };
    let reasoning = reasoning(robot, config, claim).with_objectives(vec![Pose::new(5.0, 0.0, 0.0)]);
    let act = ActuatorConfig {
        reflex_walls,
        ..ActuatorConfig::default()
    };
    let mut rt = lockstep(
        world,
        vec![Box::new(reasoning), Box::new(actuator(robot, act))],
        perfect(),
        1,
    );
    rt.run(5, |_| {});
    rt.kill(AgentId::Reasoning(robot));
    let mut reflexes = Vec::new();
    rt.run(90, |r| {
        reflexes.push(
            r.agent(AgentId::Actuator(robot))
                .unwrap()
                .reflex()
                .map(str::to_owned),
        )
    });
    (rt.world().clone(), reflexes)
}

#[test]
fn with_reasoning_silent_for_over_a_second_the_reflex_stops_the_robot_before_the_wall() {
    let (world, reflexes) = silent_reasoning_run(true);
    let r = world.robot(RobotId(1)).unwrap();
    assert_eq!(world.wall_contacts(), 0);
    assert!(
        r.pose.x > 1.6,
        "the last command kept running: x = {}",
        r.pose.x
    );
    assert_eq!((r.wheels.left + r.wheels.right) / 2.0, 0.0, "stopped");
    assert_eq!(
        reflexes.last().unwrap().as_deref(),
        Some("stop_before_wall")
    );
}

#[test]
fn without_the_reflex_the_same_robot_hits_the_wall() {
    let (world, _) = silent_reasoning_run(false);
    assert!(world.wall_contacts() > 0);
}
