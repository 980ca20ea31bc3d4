//! The failure, join and crossing scenarios under the real-time runtime (a thread per
//! agent, the wall clock). Bounds are generous: the machine may be loaded.

use crate::common;

use std::time::Duration;

use common::*;
use hymas_agents::{AgentId, Lockstep, Pose, RealTime, RobotId, toy::ToyWorld};

fn keeper_of(rt: &RealTime<ToyWorld>) -> Option<RobotId> {
    let master = rt.record(AgentId::Master)?;
    master
        .assignment()
        .iter()
        .find(|(_, t)| t == "keeper")
        .map(|(r, _)| *r)
}

#[test]
fn realtime_lost_keeper_is_reassigned_in_the_master_cycle_that_declares_it_lost() {
    let (world, agents) = team(&["keeper", "striker", "support"]);
    let rt = RealTime::start(world, perfect(), DT, agents).unwrap();
    assert!(rt.wait_until(Duration::from_secs(10), |rt| keeper_of(rt).is_some()));
    let first = keeper_of(&rt).unwrap();
    rt.kill_robot(first);
    let reassigned = rt.wait_until(Duration::from_secs(15), |rt| {
        keeper_of(rt).is_some_and(|k| {
            k != first
                && rt
                    .record(AgentId::Reasoning(k))
                    .and_then(|r| r.role().map(str::to_owned))
                    .as_deref()
                    == Some("keeper")
        })
    });
    let decisions = rt.decisions(AgentId::Master);
    rt.stop();
    assert!(reassigned, "the keeper task moved to a live robot");
    let lost = decisions
        .iter()
        .find(|(_, d)| d.starts_with(&format!("{first} lost")))
        .expect("declared lost");
    assert!(
        decisions
            .iter()
            .any(|(c, d)| *c == lost.0 && d.starts_with("roles:")),
        "roles were reassigned in the same master cycle: {decisions:?}"
    );
}

#[test]
fn realtime_join_admits_the_needed_robot_and_refuses_the_unqualified_one() {
    let (mut world, mut agents) = team(&TASKS);
    world.add_robot(RobotId(6), Pose::new(0.3, -0.6, 0.0), RADIUS);
    world.add_robot(RobotId(7), Pose::new(-0.3, -1.2, 0.0), RADIUS);
    agents.extend(candidate(RobotId(6), 0.8, 0.9));
    agents.extend(candidate(RobotId(7), 0.1, 0.1));
    let rt = RealTime::start(world, perfect(), DT, agents).unwrap();
    let said = |rt: &RealTime<ToyWorld>, robot: u32, prefix: &str| {
        rt.decisions(AgentId::Reasoning(RobotId(robot)))
            .iter()
            .any(|(_, d)| d.starts_with(prefix))
    };
    let done = rt.wait_until(Duration::from_secs(15), |rt| {
        said(rt, 6, "admitted as scout") && said(rt, 7, "refused: not qualified")
    });
    let six = rt.record(AgentId::Reasoning(RobotId(6))).unwrap();
    rt.stop();
    assert!(done);
    assert_eq!(six.role(), Some("scout"));
}

#[test]
fn realtime_negotiated_crossings_do_not_collide_and_arrive() {
    // Four seeds that do collide without negotiation (checked in lockstep), run at once.
    let seeds: Vec<u64> = (0..100)
        .filter(|&s| {
            let (world, agents, goals) = crossing_team(s, false);
            let mut rt = Lockstep::new(world, perfect(), DT, 1).unwrap();
            for a in agents {
                rt.add(a).unwrap();
            }
            for _ in 0..900 {
                rt.step();
                if arrived(rt.world(), &goals) {
                    break;
                }
            }
            rt.world().collisions() > 0
        })
        .take(4)
        .collect();
    assert_eq!(seeds.len(), 4);
    let runs: Vec<_> = seeds
        .iter()
        .map(|&s| {
            let (world, agents, goals) = crossing_team(s, true);
            (
                s,
                goals,
                RealTime::start(world, lossy(0.2, s), DT, agents).unwrap(),
            )
        })
        .collect();
    for (seed, goals, rt) in runs {
        let ok = rt.wait_until(Duration::from_secs(40), |rt| {
            rt.with_world(|w| arrived(w, &goals))
        });
        let collisions = rt.with_world(|w| w.collisions());
        rt.stop();
        assert!(ok, "seed {seed}: all arrived");
        assert_eq!(collisions, 0, "seed {seed}");
    }
}
