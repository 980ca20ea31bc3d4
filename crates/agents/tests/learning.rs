//! Learning during play (Sec. 2 (3)), with no domain in it: reasoning agents report their
//! experience to the master, whose learning yields models that reach every reasoning agent,
//! a robot admitted later included, each version once and in order.

use crate::common;

use std::sync::{Arc, Mutex};

use common::*;
use hymas_agents::toy::GoToPolicy;
use hymas_agents::{
    AgentId, Claim, Decision, DecisionLevel, DynamicKnowledge, Experience, Learning, ModelUpdate,
    Pose, ReasoningAgent, ReasoningConfig, RobotId, toy::StraightLinePlanner,
};

/// What the test sees: the master's reports in order, and the models each robot took in.
#[derive(Default)]
struct Seen {
    reports: Vec<(RobotId, String)>,
    models: Vec<(u32, u32)>,
}

/// A robot that reports its clock at every deliberation and keeps the models it gets.
struct Reporting {
    inner: GoToPolicy,
    robot: u32,
    time: f64,
    model: u32,
    seen: Arc<Mutex<Seen>>,
}

impl DecisionLevel for Reporting {
    fn decide(&mut self, knowledge: &DynamicKnowledge) -> Decision {
        self.time = knowledge.time;
        self.inner.decide(knowledge)
    }

    fn learn(&mut self, model: &ModelUpdate) {
        self.model = model.version;
        let mut seen = self.seen.lock().unwrap();
        seen.models.push((self.robot, model.version));
    }

    fn take_experience(&mut self) -> Vec<Experience> {
        vec![Experience {
            model_version: self.model,
            content: format!("{:.4}", self.time),
        }]
    }
}

/// A model every ten reports, its content the number of reports it learned from.
struct Counting {
    seen: Arc<Mutex<Seen>>,
    version: u32,
}

impl Learning for Counting {
    fn observe(&mut self, robot: RobotId, experience: &Experience) {
        let mut seen = self.seen.lock().unwrap();
        seen.reports.push((robot, experience.content.clone()));
    }

    fn poll(&mut self, _cycle: u64, _time: f64) -> Option<ModelUpdate> {
        let reports = self.seen.lock().unwrap().reports.len();
        (reports >= 10 * (self.version as usize + 1)).then(|| {
            self.version += 1;
            ModelUpdate {
                version: self.version,
                content: reports.to_string(),
            }
        })
    }
}

fn reporting(robot: u32, seen: &Arc<Mutex<Seen>>) -> ReasoningAgent {
    let policy = Reporting {
        inner: GoToPolicy {
            sites: sites(),
            speed: 0.5,
            claim: Claim {
                priority: 0,
                benefit: 0.0,
            },
        },
        robot,
        time: 0.0,
        model: 0,
        seen: seen.clone(),
    };
    let planner = StraightLinePlanner { stop_margin: 0.02 };
    ReasoningAgent::new(
        RobotId(robot),
        ReasoningConfig::default(),
        Box::new(policy),
        Box::new(planner),
    )
    .unwrap()
}

#[test]
fn experience_reaches_the_master_and_every_model_reaches_every_robot_once_in_order() {
    let seen = Arc::new(Mutex::new(Seen::default()));
    let learning = Counting {
        seen: seen.clone(),
        version: 0,
    };
    let mut world = hymas_agents::toy::ToyWorld::new(HALF_WIDTH, HALF_HEIGHT, TRACK, 0.4);
    let mut agents: Vec<Box<dyn hymas_agents::Agent>> = vec![Box::new(
        master(&TASKS, 2).with_learning(Box::new(learning)),
    )];
    for robot in 1..=2 {
        world.add_robot(
            RobotId(robot),
            Pose::new(-0.5 * f64::from(robot), 0.0, 0.0),
            RADIUS,
        );
        agents.push(Box::new(reporting(robot, &seen)));
        agents.push(Box::new(actuator(RobotId(robot), Default::default())));
    }
    let mut rt = lockstep(world, agents, perfect(), 2);
    let mut versions = Vec::new();
    rt.run(30, |record| {
        versions.push(record.agent(AgentId::Master).unwrap().model_version());
    });
    // A newcomer, admitted after the models, is sent the last one.
    rt.world_mut()
        .add_robot(RobotId(3), Pose::new(0.5, 0.5, 0.0), RADIUS);
    rt.add(Box::new(
        reporting(3, &seen).as_candidate(abilities(0.9, 0.9)),
    ))
    .unwrap();
    rt.add(Box::new(actuator(RobotId(3), Default::default())))
        .unwrap();
    rt.run(10, |_| {});
    let seen = seen.lock().unwrap();
    // Every cycle's report of both robots arrived, in cycle order, each robot's own clock.
    let from_one: Vec<&String> = seen
        .reports
        .iter()
        .filter(|(r, _)| *r == RobotId(1))
        .map(|(_, c)| c)
        .collect();
    assert!(from_one.len() >= 29, "{}", from_one.len());
    assert!(from_one.windows(2).all(|w| w[0] < w[1]), "{from_one:?}");
    // Models 1 to 3 were shared within 30 cycles (60 reports), each recorded by the master
    // from the cycle it was shared on, and each reached both founders once, in order.
    let last = versions.last().copied().flatten().unwrap();
    assert!(last >= 3, "{versions:?}");
    assert!(versions.windows(2).all(|w| w[0] <= w[1]), "{versions:?}");
    for robot in 1..=2 {
        let got: Vec<u32> = seen
            .models
            .iter()
            .filter(|(r, _)| *r == robot)
            .map(|&(_, v)| v)
            .collect();
        assert_eq!(
            got[..last as usize],
            (1..=last).collect::<Vec<_>>(),
            "robot {robot}"
        );
    }
    let newcomer: Vec<u32> = seen
        .models
        .iter()
        .filter(|(r, _)| *r == 3)
        .map(|&(_, v)| v)
        .collect();
    assert!(
        newcomer.first().is_some_and(|&v| v >= last),
        "the newcomer got {newcomer:?}, not model {last} or later first"
    );
}

/// A learning that, from cycle 20, says robot 3 senses well (0.9): `matrices` of them.
struct Revising {
    matrices: usize,
    cycle: u64,
    sent: bool,
}

impl Learning for Revising {
    fn observe(&mut self, _robot: RobotId, _experience: &Experience) {}

    fn poll(&mut self, cycle: u64, _time: f64) -> Option<ModelUpdate> {
        self.cycle = cycle;
        None
    }

    fn revised_abilities(&mut self) -> Vec<(RobotId, Vec<hymas_roles::Matrix>)> {
        if self.sent || self.cycle < 20 {
            return Vec::new();
        }
        self.sent = true;
        let m = hymas_roles::Matrix::from_rows(&[[0.8, 0.9]], "revised").unwrap();
        vec![(RobotId(3), vec![m; self.matrices])]
    }
}

/// Who holds the scout task after each of `cycles` cycles, under a master revising by `learning`.
fn scout_holders(learning: Revising, cycles: u64) -> Vec<Option<RobotId>> {
    let (world, mut agents) = team(&TASKS);
    let master = master(&TASKS, STARTS.len()).with_learning(Box::new(learning));
    agents[0] = Box::new(master);
    let mut rt = lockstep(world, agents, perfect(), 2);
    let mut holders = Vec::new();
    rt.run(cycles, |record| holders.push(holder(record, "scout")));
    holders
}

#[test]
fn abilities_the_learning_revises_reassign_roles_and_misfit_ones_are_refused() {
    let holders = scout_holders(
        Revising {
            matrices: TASKS.len(),
            cycle: 0,
            sent: false,
        },
        40,
    );
    // No founder senses 0.8: the scout is empty until robot 3 is known to sense 0.9.
    assert!(holders[..15].iter().all(Option::is_none), "{holders:?}");
    assert_eq!(holders.last(), Some(&Some(RobotId(3))), "{holders:?}");
    let misfit = scout_holders(
        Revising {
            matrices: 2,
            cycle: 0,
            sent: false,
        },
        40,
    );
    assert!(misfit.iter().all(Option::is_none), "{misfit:?}");
}
