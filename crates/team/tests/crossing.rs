//! Two teammates whose straight paths cross in the middle of the field, on the simulator,
//! with the team's planner and wheel controller and the agents' negotiation: neither
//! touches the other and both arrive.

use std::collections::BTreeMap;
use std::sync::{Arc, RwLock};

use hymas_agents::toy::GoToPolicy;
use hymas_agents::{
    ActuatorAgent, ActuatorConfig, Claim, Contact, ContactKind, InProcess, Lockstep, Percept,
    Point, Pose, ReasoningAgent, ReasoningConfig, RobotId, WheelSpeeds,
};
use hymas_sim::{League, Lineup, RobotType, SimConfig, Team, WheelCommand};
use hymas_team::action::{DriveLimits, SoccerController};
use hymas_team::perception::{GameView, Mate, RobotEstimate, SharedView};
use hymas_team::planning::FieldPlanner;

/// The simulator as the agents' world; the shared view gets the teammates' poses.
struct SimPort {
    world: hymas_sim::World,
    wheels: BTreeMap<u32, WheelSpeeds>,
    view: SharedView,
    closest: f64,
}

impl SimPort {
    fn publish(&mut self) {
        let state = self.world.state();
        let limits = DriveLimits::of(&RobotType::default());
        let mut view = self.view.write().unwrap();
        view.mates = state
            .robots
            .iter()
            .map(|r| Mate {
                number: r.id.number,
                estimate: RobotEstimate {
                    pose: r.pose,
                    velocity: r.velocity,
                    turn_rate: r.angular_velocity,
                    unseen_for: 0.0,
                },
                limits,
                battery: 1.0,
                powered: true,
            })
            .collect();
        let (a, b) = (state.robots[0].pose, state.robots[1].pose);
        self.closest = self.closest.min((a.x - b.x).hypot(a.y - b.y));
    }
}

impl hymas_agents::World for SimPort {
    fn sense(&mut self, robot: RobotId, percept: &mut Percept) -> bool {
        let state = self.world.state();
        let me = &state.robots[robot.0 as usize];
        percept.pose = Pose::new(me.pose.x, me.pose.y, me.pose.theta);
        percept.contacts = state
            .robots
            .iter()
            .filter(|r| u32::from(r.id.number) != robot.0)
            .map(|r| Contact {
                point: Point::new(r.pose.x, r.pose.y),
                radius: 0.05,
                kind: ContactKind::Robot(RobotId(u32::from(r.id.number))),
            })
            .collect();
        true
    }

    fn actuate(&mut self, robot: RobotId, wheels: WheelSpeeds) {
        self.wheels.insert(robot.0, wheels);
    }

    fn step(&mut self, _dt: f64) {
        let commands: Vec<_> = self
            .wheels
            .iter()
            .map(|(&k, w)| {
                (
                    hymas_sim::PlayerId::new(Team::Blue, k as u8),
                    WheelCommand::new(w.left, w.right),
                )
            })
            .collect();
        self.world.step(&commands).unwrap();
        self.publish();
    }
}

/// A standard robot's circumscribed radius (m).
fn robot_radius() -> f64 {
    RobotType::default().size / 2.0 * std::f64::consts::SQRT_2
}

/// Robot `k`'s reasoning agent, going to `goal` with the team's planner, and its actuator
/// with the team's controller.
fn add_robot(runtime: &mut Lockstep<SimPort>, view: &SharedView, k: u8, goal: Pose) {
    let robot_type = RobotType::default();
    let radius = robot_radius();
    let policy = GoToPolicy {
        sites: vec![],
        speed: 0.8,
        claim: Claim {
            priority: 1,
            benefit: 0.0,
        },
    };
    let reasoning = ReasoningAgent::new(
        RobotId(u32::from(k)),
        ReasoningConfig {
            radius,
            horizon: 0.6,
            ..ReasoningConfig::default()
        },
        Box::new(policy),
        Box::new(FieldPlanner::new(view.clone(), k)),
    )
    .unwrap()
    .with_objectives(vec![goal]);
    let actuator = ActuatorAgent::new(
        RobotId(u32::from(k)),
        ActuatorConfig {
            radius,
            track: robot_type.track_width,
            max_wheel_speed: robot_type.max_wheel_speed,
            ..ActuatorConfig::default()
        },
        Box::new(SoccerController {
            limits: DriveLimits::of(&robot_type),
        }),
    )
    .unwrap();
    runtime.add(Box::new(reasoning)).unwrap();
    runtime.add(Box::new(actuator)).unwrap();
}

#[test]
fn teammates_on_crossing_paths_do_not_collide_and_both_arrive() {
    let config = SimConfig::default();
    let lineup = Lineup {
        blue: vec!["standard".to_owned(); 2],
        yellow: vec![],
    };
    let mut world = hymas_sim::World::new(&config, League::Middle, &lineup, 1).unwrap();
    let starts = [(-0.4, -0.3), (-0.4, 0.3)];
    let goals = [Pose::new(0.4, 0.3, 0.0), Pose::new(0.4, -0.3, 0.0)];
    for (k, &(x, y)) in starts.iter().enumerate() {
        let id = hymas_sim::PlayerId::new(Team::Blue, k as u8);
        world
            .place_robot(id, hymas_sim::Pose::new(x, y, (-y).atan2(0.8)))
            .unwrap();
    }
    world.place_ball([0.9, -0.75], [0.0, 0.0]).unwrap();
    let field = world.field().clone();
    let view: SharedView = Arc::new(RwLock::new(GameView::new(
        field,
        config.ball.radius,
        Team::Blue,
        hymas_sim::Side::Left,
    )));
    let mut port = SimPort {
        world,
        wheels: BTreeMap::new(),
        view: view.clone(),
        closest: f64::INFINITY,
    };
    port.publish();
    let mut runtime = Lockstep::new(port, Box::new(InProcess::new()), 1.0 / 60.0, 1).unwrap();
    for k in 0..2u8 {
        add_robot(&mut runtime, &view, k, goals[usize::from(k)]);
    }
    let radius = robot_radius();
    runtime.run(6 * 60, |_| {});
    let port = runtime.world();
    // Two 7.5 cm squares cannot touch while their centres are farther apart than their
    // diagonals' halves added.
    assert!(
        port.closest > 2.0 * radius,
        "closest approach {} m",
        port.closest
    );
    let state = port.world.state();
    for (k, goal) in goals.iter().enumerate() {
        let p = state.robots[k].pose;
        let miss = (p.x - goal.x).hypot(p.y - goal.y);
        assert!(miss < 0.05, "robot {k} is {miss} m from its goal");
    }
}
