//! Presence from a network transport: a robot whose process vanished is lost and its role
//! reassigned in the master's next cycle, far inside the heartbeat timeout; heartbeats do
//! not bring it back until its process does; robots note a vanished master and keep their
//! roles.

use crate::common;

use std::sync::{Arc, Mutex};

use common::*;
use hymas_agents::{
    AgentId, Delivery, InProcess, Lockstep, Presence, RobotId, SharedEnvelope, Transport,
};

/// An in-process link on which the test announces presence changes to every agent.
struct Announcing {
    link: InProcess,
    pending: Pending,
}

impl Transport for Announcing {
    fn submit(&mut self, delivery: Delivery) -> bool {
        self.link.submit(delivery)
    }

    fn collect(&mut self, to: AgentId, cycle: u64, inbox: &mut Vec<SharedEnvelope>) {
        self.link.collect(to, cycle, inbox);
    }

    fn presence(&mut self, to: AgentId, out: &mut Vec<Presence>) {
        let mut pending = self.pending.lock().unwrap();
        out.extend(pending.iter().filter(|(a, _)| *a == to).map(|(_, p)| *p));
        pending.retain(|(a, _)| *a != to);
    }
}

/// Presence changes waiting for their agents' next cycle.
type Pending = Arc<Mutex<Vec<(AgentId, Presence)>>>;

/// Announces `change` to each of `agents` at their next cycle.
fn announce(pending: &Mutex<Vec<(AgentId, Presence)>>, agents: &[AgentId], change: Presence) {
    let mut pending = pending.lock().unwrap();
    pending.extend(agents.iter().map(|a| (*a, change)));
}

const THREE: [&str; 3] = ["keeper", "striker", "support"];

/// A team of three on an announcing transport after its first second, and the queue of
/// presence changes to announce.
fn three_announcing() -> (Lockstep<hymas_agents::toy::ToyWorld>, Pending) {
    let (world, agents) = team(&THREE);
    let pending = Arc::new(Mutex::new(Vec::new()));
    let transport = Announcing {
        link: InProcess::new(),
        pending: Arc::clone(&pending),
    };
    let mut rt = lockstep(world, agents, Box::new(transport), 1);
    rt.run(60, |_| {});
    (rt, pending)
}

#[test]
fn a_vanished_robot_is_lost_and_replaced_in_the_next_master_cycle() {
    let (mut rt, pending) = three_announcing();
    let keeper = holder(rt.step(), "keeper").expect("someone keeps goal");
    // Its process "dies": the agents stop, and the network says so.
    rt.kill_robot(keeper);
    let gone = Presence {
        agent: AgentId::Reasoning(keeper),
        alive: false,
    };
    announce(&pending, &[AgentId::Master], gone);
    let record = rt.step();
    let master = record.agent(AgentId::Master).unwrap();
    assert!(master.lost().contains(&keeper), "{:?}", master.decisions);
    assert!(
        master.decisions.iter().any(|d| d.contains("process gone")),
        "{:?}",
        master.decisions
    );
    let new_keeper = holder(record, "keeper").expect("the keeper task is held");
    assert_ne!(new_keeper, keeper);

    // Revived without its process back: its heartbeats do not make it a member again.
    rt.revive(AgentId::Reasoning(keeper));
    rt.revive(AgentId::Actuator(keeper));
    rt.run(30, |_| {});
    let master = rt.step().agent(AgentId::Master).unwrap().clone();
    assert!(master.lost().contains(&keeper));
    // Its process back: the next heartbeat brings it in.
    let back = Presence {
        alive: true,
        ..gone
    };
    announce(&pending, &[AgentId::Master], back);
    rt.run(5, |_| {});
    let master = rt.step().agent(AgentId::Master).unwrap().clone();
    assert!(!master.lost().contains(&keeper), "{:?}", master.decisions);
}

#[test]
fn robots_note_a_vanished_master_and_keep_their_roles() {
    let (mut rt, pending) = three_announcing();
    let keeper = holder(rt.step(), "keeper").unwrap();
    rt.kill(AgentId::Master);
    let robots: Vec<AgentId> = (1..=5).map(|k| AgentId::Reasoning(RobotId(k))).collect();
    let gone = Presence {
        agent: AgentId::Master,
        alive: false,
    };
    announce(&pending, &robots, gone);
    let record = rt.step();
    let noted = record
        .agent(AgentId::Reasoning(keeper))
        .unwrap()
        .decisions
        .iter()
        .any(|d| d == "master gone: keeping role keeper");
    assert!(noted, "{:?}", record.agent(AgentId::Reasoning(keeper)));
    rt.run(120, |_| {});
    let record = rt.step();
    let role = record.agent(AgentId::Reasoning(keeper)).unwrap().role();
    assert_eq!(role, Some("keeper"));
}
