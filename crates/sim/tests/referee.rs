//! The referee in play: goals, posts, touches, a stuck ball and the time limit.

use hymas_sim::{
    League, Lineup, PlayerId, Pose, RefereeEvent, Side, SimConfig, Team, WheelCommand, World,
};

fn ball_only_world(config: &SimConfig) -> World {
    let lineup = Lineup {
        blue: vec![],
        yellow: vec![],
    };
    World::new(config, League::Middle, &lineup, 3).unwrap()
}

fn goals(events: &[RefereeEvent]) -> Vec<(Side, Team)> {
    events
        .iter()
        .filter_map(|e| match *e {
            RefereeEvent::Goal {
                side, scored_by, ..
            } => Some((side, scored_by)),
            _ => None,
        })
        .collect()
}

fn run(world: &mut World, steps: usize) -> Vec<RefereeEvent> {
    (0..steps)
        .flat_map(|_| world.step(&[]).unwrap().events)
        .collect()
}

#[test]
fn a_ball_resting_on_the_goal_line_is_not_a_goal() {
    let config = SimConfig::default();
    let mut world = ball_only_world(&config);
    let line = world.field().length / 2.0;
    world.place_ball([line, 0.0], [0.0, 0.0]).unwrap();
    assert_eq!(goals(&run(&mut world, 120)), vec![]);
}

#[test]
fn a_ball_wholly_past_the_line_is_a_goal_for_the_attackers() {
    let config = SimConfig::default();
    let mut world = ball_only_world(&config);
    let line = world.field().length / 2.0;
    world
        .place_ball([line + config.ball.radius + 0.01, 0.1], [0.0, 0.0])
        .unwrap();
    assert_eq!(goals(&run(&mut world, 2)), vec![(Side::Right, Team::Blue)]);

    world.place_ball([0.0, 0.0], [-2.0, 0.05]).unwrap();
    world.reset_referee();
    assert_eq!(
        goals(&run(&mut world, 90)),
        vec![(Side::Left, Team::Yellow)]
    );
}

#[test]
fn a_ball_passing_beside_a_post_is_not_a_goal() {
    let config = SimConfig::default();
    let mut world = ball_only_world(&config);
    let line = world.field().length / 2.0;
    let post = world.field().goal_width / 2.0;
    // Just outside the post, rolling along the goal line's direction and into the end wall.
    world
        .place_ball([line - 0.3, post + config.ball.radius + 0.005], [2.0, 0.0])
        .unwrap();
    let events = run(&mut world, 120);
    assert_eq!(goals(&events), vec![]);
    assert!(
        world.state().ball.position[0] < line,
        "{:?}",
        world.state().ball
    );
}

#[test]
fn touches_are_reported_with_the_robot_that_touched() {
    let config = SimConfig::default();
    let lineup = Lineup {
        blue: vec![],
        yellow: vec!["standard".into(); 2],
    };
    let mut world = World::new(&config, League::Middle, &lineup, 0).unwrap();
    let yellow1 = PlayerId::new(Team::Yellow, 1);
    world
        .place_robot(yellow1, Pose::new(0.3, 0.0, std::f64::consts::PI))
        .unwrap();
    world.place_ball([0.1, 0.0], [0.0, 0.0]).unwrap();
    let mut touches = Vec::new();
    for _ in 0..60 {
        let output = world
            .step(&[(yellow1, WheelCommand::new(0.5, 0.5))])
            .unwrap();
        touches.extend(output.events.into_iter().filter_map(|e| match e {
            RefereeEvent::BallTouched { robot, time } => Some((robot, time)),
            _ => None,
        }));
    }
    assert!(!touches.is_empty(), "no touch reported");
    assert!(touches.iter().all(|(robot, _)| *robot == yellow1));
    // 0.2 m gap less a robot half and the ball radius, at up to 0.5 m/s: not before 0.2 s.
    assert!(touches[0].1 > 0.2, "touched at {}", touches[0].1);
}

#[test]
fn a_still_ball_is_called_stuck_and_the_clock_runs_out() {
    let mut config = SimConfig::default();
    config.referee.stuck_seconds = 0.5;
    config.referee.time_limit = Some(1.0);
    let mut world = ball_only_world(&config);
    world.place_ball([0.3, 0.3], [0.0, 0.0]).unwrap();
    let events = run(&mut world, 90);
    let stuck: Vec<_> = events
        .iter()
        .filter(|e| matches!(e, RefereeEvent::BallStuck { .. }))
        .collect();
    let timeouts: Vec<_> = events
        .iter()
        .filter(|e| matches!(e, RefereeEvent::Timeout { .. }))
        .collect();
    assert_eq!(stuck.len(), 1, "{events:?}");
    assert!((stuck[0].time() - 0.5).abs() <= 2.0 / 60.0, "{events:?}");
    assert_eq!(timeouts.len(), 1);
    assert!((timeouts[0].time() - 1.0).abs() < 1e-9);
}
