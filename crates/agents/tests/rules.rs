//! The master's rational rules from `examples/agents/rules.toml`: strategies change when
//! the facts say so, but not more often than the minimum interval.

use crate::common;

use common::*;
use hymas_agents::{Agent, AgentId, RobotId, RuleBook};

#[test]
fn strategy_follows_the_rules_but_not_faster_than_the_minimum_interval() {
    let text = include_str!("../../../examples/agents/rules.toml");
    let rules = RuleBook::from_toml(text, &TASKS).unwrap();
    let interval = rules.min_strategy_interval;
    let (world, mut agents) = team(&TASKS);
    agents[0] = Box::new(master_with_rules(rules, 5)) as Box<dyn Agent>;
    let mut rt = lockstep(world, agents, perfect(), 1);
    rt.run(60, |_| {});
    for r in 1..=3 {
        rt.kill_robot(RobotId(r));
    }
    let mut changes = Vec::new();
    let mut held_back = false;
    for cycle in 0..600 {
        if cycle == 60 {
            for r in 1..=3 {
                rt.revive(AgentId::Reasoning(RobotId(r)));
                rt.revive(AgentId::Actuator(RobotId(r)));
            }
        }
        let record = rt.step();
        let master = record.agent(AgentId::Master).unwrap();
        for d in &master.decisions {
            if d.starts_with("strategy ") && d.contains(" -> ") {
                changes.push((record.time, d.clone()));
            }
            held_back |= d.contains("held back");
        }
    }
    assert_eq!(changes.len(), 2, "{changes:?}");
    assert!(changes[0].1.contains("-> defensive"), "{changes:?}");
    assert!(changes[1].1.contains("-> balanced"), "{changes:?}");
    assert!(changes[1].0 - changes[0].0 >= interval, "{changes:?}");
    assert!(held_back, "the early change back was held back");
}
