//! Physical credibility: rolling, driving, wheel limits, walls and pushing.

use hymas_sim::{
    Fault, FieldGeometry, League, Lineup, PlayerId, Pose, SimConfig, Team, WheelCommand, World,
};

const BLUE0: PlayerId = PlayerId {
    team: Team::Blue,
    number: 0,
};
const BLUE1: PlayerId = PlayerId {
    team: Team::Blue,
    number: 1,
};

fn exact_config() -> SimConfig {
    let mut config = SimConfig::default();
    config.vision.enabled = false;
    config
}

/// A world with `blue` robots and the ball parked out of their way, in a corner.
fn world_with(config: &SimConfig, blue: usize) -> World {
    let lineup = Lineup {
        blue: vec!["standard".into(); blue],
        yellow: vec![],
    };
    let mut world = World::new(config, League::Middle, &lineup, 0).unwrap();
    world.place_ball([0.9, -0.7], [0.0, 0.0]).unwrap();
    world
}

fn speed(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

#[test]
fn ball_rolled_at_2_m_s_stops_within_10_percent_of_v2_over_2a() {
    let mut config = exact_config();
    config.middle.field.length = 8.0;
    config.middle.field.width = 3.0;
    let a = config.ball.rolling_deceleration;
    let mut world = world_with(&config, 0);
    world.place_ball([-3.5, 0.0], [2.0, 0.0]).unwrap();
    let mut state = world.state();
    for _ in 0..60 * 20 {
        state = world.step(&[]).unwrap().state;
        if speed(state.ball.velocity) == 0.0 {
            break;
        }
    }
    assert_eq!(speed(state.ball.velocity), 0.0, "the ball must stop");
    let travelled = state.ball.position[0] + 3.5;
    let expected = 2.0 * 2.0 / (2.0 * a);
    assert!(
        (travelled - expected).abs() <= 0.1 * expected,
        "rolled {travelled} m, expected {expected} m"
    );
}

#[test]
fn equal_wheel_speeds_drive_straight() {
    let mut world = world_with(&exact_config(), 1);
    world.place_robot(BLUE0, Pose::new(-0.6, 0.2, 0.3)).unwrap();
    let command = [(BLUE0, WheelCommand::new(0.8, 0.8))];
    let mut state = world.state();
    for _ in 0..60 {
        state = world.step(&command).unwrap().state;
    }
    let robot = state.robot(BLUE0).unwrap();
    let (dx, dy) = (robot.pose.x + 0.6, robot.pose.y - 0.2);
    let off_line = -dx * 0.3f64.sin() + dy * 0.3f64.cos();
    assert!(off_line.abs() < 1e-3, "drifted {off_line} m off the line");
    assert!(
        (robot.pose.theta - 0.3).abs() < 1e-3,
        "turned to {}",
        robot.pose.theta
    );
    assert!(
        (speed(robot.velocity) - 0.8).abs() < 0.01,
        "{:?}",
        robot.velocity
    );
    assert!(dx.hypot(dy) > 0.6, "travelled only {}", dx.hypot(dy));
}

#[test]
fn opposite_wheel_speeds_turn_in_place() {
    let config = exact_config();
    let track = config.robot_types["standard"].track_width;
    let mut world = world_with(&config, 1);
    world.place_robot(BLUE0, Pose::new(0.0, 0.0, 0.0)).unwrap();
    let command = [(BLUE0, WheelCommand::new(-0.3, 0.3))];
    let mut state = world.state();
    for _ in 0..60 {
        state = world.step(&command).unwrap().state;
    }
    let robot = state.robot(BLUE0).unwrap();
    assert!(
        robot.pose.x.hypot(robot.pose.y) < 2e-3,
        "moved to {:?}",
        robot.pose
    );
    let expected = 0.6 / track;
    assert!(
        (robot.angular_velocity - expected).abs() < 0.02 * expected,
        "spins at {} rad/s, expected {expected}",
        robot.angular_velocity
    );
}

#[test]
fn wheel_speed_and_acceleration_limits_hold() {
    let config = exact_config();
    let spec = config.robot_types["standard"].clone();
    let mut world = world_with(&config, 1);
    world.place_robot(BLUE0, Pose::new(-0.9, 0.3, 0.0)).unwrap();
    let command = [(BLUE0, WheelCommand::new(9.0, 9.0))];
    let dt = config.control_dt();
    let mut previous = 0.0;
    for step in 0..90 {
        let state = world.step(&command).unwrap().state;
        let robot = state.robot(BLUE0).unwrap();
        let v = speed(robot.velocity);
        assert!(robot.wheel_speeds.left <= spec.max_wheel_speed);
        assert!(v <= spec.max_wheel_speed * 1.001, "step {step}: {v} m/s");
        assert!(
            v - previous <= spec.max_wheel_acceleration * dt * 1.01,
            "step {step}: accelerated {} m/s^2",
            (v - previous) / dt
        );
        previous = v;
    }
    assert!(
        previous > spec.max_wheel_speed * 0.99,
        "reached only {previous}"
    );
}

/// Whether `p` lies inside the walls of `field` (goal pockets included), given `margin`.
fn inside_walls(field: &FieldGeometry, p: [f64; 2], margin: f64) -> bool {
    let (hl, hw) = (field.length / 2.0, field.width / 2.0);
    let in_play = p[0].abs() <= hl + margin && p[1].abs() <= hw + margin;
    let in_goal = p[0].abs() <= hl + field.goal_depth + margin
        && p[1].abs() <= field.goal_width / 2.0 + margin;
    in_play || in_goal
}

#[test]
fn ball_driven_at_walls_at_top_speed_never_leaves_the_field() {
    let config = exact_config();
    let r = config.ball.radius;
    for (target, label) in [
        ([0.0, 1.0], "side wall"),
        ([1.0, 0.6], "end wall"),
        ([1.0, 0.9], "corner"),
        ([1.0, 0.0], "goal back"),
        ([1.0, 0.2], "post"),
        ([-1.0, -0.95], "far corner"),
    ] {
        let mut world = world_with(&config, 0);
        world.place_ball([0.0, 0.0], [0.0, 0.0]).unwrap();
        let length = f64::hypot(target[0], target[1]);
        let dir = [target[0] / length, target[1] / length];
        let top = 6.0;
        world
            .place_ball([0.0, 0.0], [dir[0] * top, dir[1] * top])
            .unwrap();
        for _ in 0..180 {
            let state = world.step(&[]).unwrap().state;
            let p = state.ball.position;
            assert!(
                inside_walls(world.field(), p, -r / 2.0),
                "{label}: ball at {p:?}"
            );
        }
    }
}

#[test]
fn a_robot_cannot_be_pushed_through_a_wall() {
    let config = exact_config();
    let half = config.robot_types["standard"].size / 2.0;
    let mut world = world_with(&config, 2);
    let wall_y = world.field().width / 2.0;
    world
        .place_robot(BLUE0, Pose::new(0.0, wall_y - half - 0.01, 0.0))
        .unwrap();
    world
        .place_robot(
            BLUE1,
            Pose::new(0.0, wall_y - 3.0 * half - 0.05, std::f64::consts::FRAC_PI_2),
        )
        .unwrap();
    let command = [(BLUE1, WheelCommand::new(1.2, 1.2))];
    for _ in 0..180 {
        let state = world.step(&command).unwrap().state;
        for robot in &state.robots {
            assert!(
                robot.pose.y < wall_y - half * 0.95,
                "robot {} at y = {} crossed the wall at {wall_y}",
                robot.id,
                robot.pose.y
            );
        }
    }
}

#[test]
fn a_robot_pushes_the_ball_and_a_lighter_robot() {
    let mut config = exact_config();
    let mut light = config.robot_types["standard"].clone();
    light.mass = 0.1;
    config.robot_types.insert("light".into(), light);
    let lineup = Lineup {
        blue: vec!["standard".into(), "light".into()],
        yellow: vec![],
    };
    let mut world = World::new(&config, League::Middle, &lineup, 0).unwrap();
    world.place_robot(BLUE0, Pose::new(-0.5, 0.0, 0.0)).unwrap();
    world.place_robot(BLUE1, Pose::new(-0.3, 0.0, 0.0)).unwrap();
    world.place_ball([-0.5, 0.5], [0.0, 0.0]).unwrap();
    // Blue 1 holds still (its wheels are commanded to stop) while blue 0 drives into it.
    let command = [
        (BLUE0, WheelCommand::new(1.0, 1.0)),
        (BLUE1, WheelCommand::STOP),
    ];
    let mut state = world.state();
    for _ in 0..60 {
        state = world.step(&command).unwrap().state;
    }
    let pushed = state.robot(BLUE1).unwrap();
    assert!(
        pushed.pose.x > -0.2,
        "the lighter robot was not shoved: {:?}",
        pushed.pose
    );

    world
        .place_robot(BLUE0, Pose::new(-0.5, 0.3, std::f64::consts::FRAC_PI_2))
        .unwrap();
    for _ in 0..45 {
        state = world
            .step(&[(BLUE0, WheelCommand::new(1.0, 1.0))])
            .unwrap()
            .state;
    }
    assert!(
        state.ball.position[1] > 0.6,
        "the ball was not pushed: {:?}",
        state.ball
    );
}

#[test]
fn a_switched_off_robot_does_not_move_under_commands() {
    let mut world = world_with(&exact_config(), 1);
    world.place_robot(BLUE0, Pose::new(0.1, -0.2, 1.0)).unwrap();
    world.inject_fault(BLUE0, Fault::SwitchedOff).unwrap();
    let before = world.state().robot(BLUE0).unwrap().pose;
    for _ in 0..60 {
        world
            .step(&[(BLUE0, WheelCommand::new(1.0, -0.5))])
            .unwrap();
    }
    let after = world.state().robot(BLUE0).unwrap().pose;
    assert!((after.x - before.x).abs() < 1e-6 && (after.y - before.y).abs() < 1e-6);
    assert!((after.theta - before.theta).abs() < 1e-6);
}

#[test]
fn a_stuck_wheel_makes_the_robot_pivot() {
    let mut world = world_with(&exact_config(), 1);
    world.place_robot(BLUE0, Pose::new(0.0, 0.0, 0.0)).unwrap();
    world
        .inject_fault(
            BLUE0,
            Fault::StuckWheel {
                wheel: hymas_sim::Wheel::Left,
            },
        )
        .unwrap();
    let mut state = world.state();
    for _ in 0..20 {
        state = world
            .step(&[(BLUE0, WheelCommand::new(0.5, 0.5))])
            .unwrap()
            .state;
    }
    // It turns about the locked left wheel, which sits half a track to the robot's left.
    let robot = state.robot(BLUE0).unwrap();
    let track = world.robot_type(BLUE0).unwrap().track_width;
    assert!(robot.pose.theta > 0.5, "turned only {}", robot.pose.theta);
    let from_pivot = robot.pose.x.hypot(robot.pose.y - track / 2.0);
    assert!((from_pivot - track / 2.0).abs() < 0.01, "{:?}", robot.pose);
}

#[test]
fn bad_commands_and_placements_are_errors_that_change_nothing() {
    let mut world = world_with(&exact_config(), 1);
    let before = world.state();
    let nan = world.step(&[(BLUE0, WheelCommand::new(f64::NAN, 0.0))]);
    assert!(
        nan.unwrap_err()
            .to_string()
            .contains("left wheel speed of robot blue:0")
    );
    let unknown = world.step(&[(PlayerId::new(Team::Yellow, 3), WheelCommand::STOP)]);
    assert!(unknown.unwrap_err().to_string().contains("yellow:3"));
    let twice = world.step(&[(BLUE0, WheelCommand::STOP), (BLUE0, WheelCommand::STOP)]);
    assert!(twice.is_err());
    assert!(world.place_ball([5.0, 0.0], [0.0, 0.0]).is_err());
    assert!(world.place_ball([0.0, 0.0], [f64::INFINITY, 0.0]).is_err());
    assert!(
        world
            .place_robot(BLUE0, Pose::new(1.09, 0.89, 0.0))
            .is_err()
    );
    assert_eq!(world.state(), before);
}

/// How fast a ball rolled at 1.5 m/s into a parked robot of ball control `control` comes
/// back off its face.
fn rebound_speed(control: f64) -> f64 {
    let mut config = exact_config();
    let mut spec = config.robot_types["standard"].clone();
    spec.ball_control = control;
    config.robot_types.insert("tested".into(), spec);
    let lineup = Lineup {
        blue: vec!["tested".into()],
        yellow: vec![],
    };
    let mut world = World::new(&config, League::Middle, &lineup, 0).unwrap();
    world.place_robot(BLUE0, Pose::new(0.3, 0.0, 0.0)).unwrap();
    world.place_ball([-0.3, 0.0], [1.5, 0.0]).unwrap();
    let mut slowest_back: f64 = 0.0;
    for _ in 0..90 {
        let state = world.step(&[(BLUE0, WheelCommand::STOP)]).unwrap().state;
        slowest_back = slowest_back.min(state.ball.velocity[0]);
    }
    -slowest_back
}

#[test]
fn ball_control_is_physical_the_ball_bounces_less_off_a_good_handler() {
    let (poor, standard, good) = (rebound_speed(0.1), rebound_speed(0.5), rebound_speed(0.9));
    assert!(
        poor > standard && standard > good,
        "rebounds {poor} / {standard} / {good} m/s"
    );
    assert!(good < 0.5 * standard, "rebounds {standard} / {good} m/s");
    // The standard robot keeps the ball's configured restitution.
    let config = SimConfig::default();
    let (restitution, friction) = hymas_sim::ball_contact(&config.robot_types["standard"], &config);
    assert_eq!(
        (restitution, friction),
        (config.ball.robot_restitution, config.ball.friction)
    );
}
