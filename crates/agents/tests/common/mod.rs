//! Toy teams shared by the integration tests and the benchmark: disc robots in a walled
//! rectangle, a master with four known tasks, and seeded crossing scenarios.
#![allow(dead_code)]

use hymas_agents::toy::{
    DistanceBenefit, GoToPolicy, StraightLinePlanner, ToyWorld, UnicycleController,
};
use hymas_agents::{
    ActuatorAgent, ActuatorConfig, Agent, Claim, CycleRecord, InProcess, LinkFaults, Lockstep,
    MasterAgent, MasterConfig, Point, Pose, ReasoningAgent, ReasoningConfig, RobotId, RuleBook,
    TeamKnowledge, Transport,
};
use hymas_roles::{AbilitySet, Matrix, Task};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub const DT: f64 = 1.0 / 60.0;
pub const RADIUS: f64 = 0.04;
pub const TRACK: f64 = 0.075;
pub const HALF_WIDTH: f64 = 2.0;
pub const HALF_HEIGHT: f64 = 1.5;

/// The tasks: keeper (tier 0, the priority task), striker (tier 1), support and scout
/// (tier 2). Abilities: speed, sensing. Scout needs sensing 0.8, which no founding robot has.
pub const TASKS: [&str; 4] = ["keeper", "striker", "support", "scout"];
const REQUIRE: [[f64; 2]; 4] = [[0.5, 0.0], [0.6, 0.0], [0.3, 0.0], [0.2, 0.8]];
const TIERS: [u32; 4] = [0, 1, 2, 2];
const REWARD: [f64; 4] = [4.0, 3.0, 2.0, 2.0];
/// The striker's site lies in the wall zone: reaching for it exercises the wall reflex.
pub const SITES: [(f64, f64); 4] = [(-1.5, 0.0), (1.99, 0.0), (0.0, 0.8), (0.0, -0.8)];
pub const STARTS: [(f64, f64); 5] = [
    (-1.2, 0.3),
    (0.5, 0.2),
    (0.0, 0.5),
    (-0.5, -0.5),
    (1.0, -1.0),
];

/// A robot's A_r for every task: its (speed, sensing) at every stage.
pub fn abilities(speed: f64, sensing: f64) -> Vec<(String, Vec<Vec<f64>>)> {
    TASKS
        .iter()
        .map(|t| ((*t).to_owned(), vec![vec![speed, sensing]]))
        .collect()
}

pub fn sites() -> Vec<(String, Pose)> {
    TASKS
        .iter()
        .zip(SITES)
        .map(|(t, (x, y))| ((*t).to_owned(), Pose::new(x, y, 0.0)))
        .collect()
}

pub fn controller() -> Box<UnicycleController> {
    Box::new(UnicycleController {
        track: TRACK,
        heading_gain: 4.0,
        tolerance: 0.01,
    })
}

pub fn reasoning(robot: RobotId, config: ReasoningConfig, claim: Claim) -> ReasoningAgent {
    let policy = GoToPolicy {
        sites: sites(),
        speed: 0.5,
        claim,
    };
    let planner = StraightLinePlanner { stop_margin: 0.02 };
    ReasoningAgent::new(robot, config, Box::new(policy), Box::new(planner)).unwrap()
}

pub fn actuator(robot: RobotId, config: ActuatorConfig) -> ActuatorAgent {
    ActuatorAgent::new(robot, config, controller()).unwrap()
}

pub fn master(active: &[&str], founders: usize) -> MasterAgent {
    master_with_rules(RuleBook::single(active), founders)
}

/// The master of the toy teams with `rules`; robots 1 to `founders` are founding members.
pub fn master_with_rules(rules: RuleBook, founders: usize) -> MasterAgent {
    let set = AbilitySet::new(["speed", "sensing"]).unwrap();
    let tasks = TASKS
        .iter()
        .enumerate()
        .map(|(k, name)| {
            Task::new(*name, Matrix::from_rows(&[REQUIRE[k]], name).unwrap()).with_tier(TIERS[k])
        })
        .collect();
    let members = (1..=founders as u32)
        .map(|r| {
            let row = [0.7 + 0.04 * f64::from(r), 0.2];
            let m = Matrix::from_rows(&[row], "founder").unwrap();
            (RobotId(r), vec![m; TASKS.len()])
        })
        .collect();
    let knowledge = TeamKnowledge {
        abilities: set,
        tasks,
        members,
    };
    let benefit = DistanceBenefit {
        tasks: TASKS
            .iter()
            .zip(REWARD)
            .zip(SITES)
            .map(|((t, r), (x, y))| ((*t).to_owned(), r, Point::new(x, y)))
            .collect(),
        cost_per_metre: 0.5,
    };
    MasterAgent::new(knowledge, rules, MasterConfig::default(), Box::new(benefit)).unwrap()
}

/// The five-robot team (robots 1 to 5 at [`STARTS`]) with a master filling `active`.
pub fn team(active: &[&str]) -> (ToyWorld, Vec<Box<dyn Agent>>) {
    let mut world = ToyWorld::new(HALF_WIDTH, HALF_HEIGHT, TRACK, 0.4);
    let mut agents: Vec<Box<dyn Agent>> = vec![Box::new(master(active, STARTS.len()))];
    for (k, (x, y)) in STARTS.iter().enumerate() {
        let robot = RobotId(k as u32 + 1);
        add_robot(&mut world, &mut agents, robot, Pose::new(*x, *y, 0.0), 0.0);
    }
    (world, agents)
}

/// `robot` placed at `pose` with its reasoning agent (claiming `benefit`) and actuator.
fn add_robot(
    world: &mut ToyWorld,
    agents: &mut Vec<Box<dyn Agent>>,
    robot: RobotId,
    pose: Pose,
    benefit: f64,
) {
    world.add_robot(robot, pose, RADIUS);
    let claim = Claim {
        priority: 0,
        benefit,
    };
    agents.push(Box::new(reasoning(
        robot,
        ReasoningConfig::default(),
        claim,
    )));
    agents.push(Box::new(actuator(robot, ActuatorConfig::default())));
}

/// A newcomer asking to join with (speed, sensing); add it to the world separately.
pub fn candidate(robot: RobotId, speed: f64, sensing: f64) -> Vec<Box<dyn Agent>> {
    let claim = Claim {
        priority: 0,
        benefit: 0.0,
    };
    vec![
        Box::new(
            reasoning(robot, ReasoningConfig::default(), claim)
                .as_candidate(abilities(speed, sensing)),
        ),
        Box::new(actuator(robot, ActuatorConfig::default())),
    ]
}

pub fn lockstep(
    world: ToyWorld,
    agents: Vec<Box<dyn Agent>>,
    transport: Box<dyn Transport>,
    threads: usize,
) -> Lockstep<ToyWorld> {
    let mut runtime = Lockstep::new(world, transport, DT, threads).unwrap();
    for agent in agents {
        runtime.add(agent).unwrap();
    }
    runtime
}

pub fn perfect() -> Box<dyn Transport> {
    Box::new(InProcess::new())
}

pub fn lossy(loss: f64, seed: u64) -> Box<dyn Transport> {
    Box::new(InProcess::with_faults(LinkFaults::lossy(loss, seed)).unwrap())
}

/// The robot holding `task` in the master's record.
pub fn holder(record: &CycleRecord, task: &str) -> Option<RobotId> {
    let master = record.agent(hymas_agents::AgentId::Master)?;
    master
        .assignment()
        .iter()
        .find(|(_, t)| t == task)
        .map(|(r, _)| *r)
}

/// A seeded crossing: two robots whose straight paths cross at 60 to 120 degrees, timed to
/// reach the crossing within 0.25 s of each other. Returns (start, goal, claim) per robot.
pub fn crossing(seed: u64) -> Vec<(Pose, Pose, Claim)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let c = Point::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3));
    let a1: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let turn: f64 =
        rng.random_range(std::f64::consts::FRAC_PI_3..2.0 * std::f64::consts::FRAC_PI_3);
    let a2 = a1 + if rng.random_bool(0.5) { turn } else { -turn };
    let speed = 0.5;
    let d1: f64 = rng.random_range(0.8..1.2);
    let offset: f64 = rng.random_range(-0.25..0.25);
    let d2 = (d1 + speed * offset).max(0.5);
    let mut out = Vec::new();
    for (a, d) in [(a1, d1), (a2, d2)] {
        let dir = Point::new(a.cos(), a.sin());
        let start = c - dir.scale(d);
        let goal = c + dir.scale(1.0);
        let claim = Claim {
            priority: rng.random_range(0..2),
            benefit: if rng.random_bool(0.5) { 0.0 } else { 0.5 },
        };
        out.push((
            Pose::new(start.x, start.y, a),
            Pose::new(goal.x, goal.y, a),
            claim,
        ));
    }
    out
}

/// The world and agents of a crossing scenario (no master; robots 1 and 2 go to their
/// objectives). Robot-contact reflexes are off so that only negotiation avoids collisions.
pub fn crossing_team(seed: u64, negotiation: bool) -> (ToyWorld, Vec<Box<dyn Agent>>, Vec<Pose>) {
    let mut world = ToyWorld::new(2.5, 2.5, TRACK, 0.4);
    let mut agents: Vec<Box<dyn Agent>> = Vec::new();
    let mut goals = Vec::new();
    for (k, (start, goal, claim)) in crossing(seed).into_iter().enumerate() {
        let robot = RobotId(k as u32 + 1);
        world.add_robot(robot, start, RADIUS);
        let config = ReasoningConfig {
            negotiation,
            heartbeat_every: 0,
            ..ReasoningConfig::default()
        };
        agents.push(Box::new(
            reasoning(robot, config, claim).with_objectives(vec![goal]),
        ));
        let act = ActuatorConfig {
            reflex_robots: false,
            ..ActuatorConfig::default()
        };
        agents.push(Box::new(actuator(robot, act)));
        goals.push(goal);
    }
    (world, agents, goals)
}

/// Whether every robot of the world is within 5 cm of its goal.
pub fn arrived(world: &ToyWorld, goals: &[Pose]) -> bool {
    goals.iter().enumerate().all(|(k, g)| {
        let r = world.robot(RobotId(k as u32 + 1)).unwrap();
        r.pose.point().distance(g.point()) < 0.05
    })
}

/// A team of `n` robots on a grid (robots 1 to n) with a master filling `active`.
pub fn grid_team(n: usize, active: &[&str]) -> (ToyWorld, Vec<Box<dyn Agent>>) {
    let mut world = ToyWorld::new(HALF_WIDTH, HALF_HEIGHT, TRACK, 0.4);
    let mut agents: Vec<Box<dyn Agent>> = vec![Box::new(master(active, n))];
    for k in 0..n {
        let robot = RobotId(k as u32 + 1);
        let (x, y) = (-1.5 + 0.6 * (k % 5) as f64, -0.6 + 0.8 * (k / 5) as f64);
        add_robot(
            &mut world,
            &mut agents,
            robot,
            Pose::new(x, y, 0.0),
            k as f64,
        );
    }
    (world, agents)
}
