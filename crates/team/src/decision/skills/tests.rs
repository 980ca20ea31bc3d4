//! The skills against hand-made game views.

use hymas_sim::{FieldGeometry, Pose, RobotType, Side, Team};

use crate::action::DriveLimits;
use crate::decision::skills::attack::{into_own_goal, shoot_through};
use crate::decision::skills::keeper::keep_goal;
use crate::decision::skills::positions::{in_keeper_room, role_point};
use crate::master::Role;
use crate::perception::{BallPath, GameView, Mate, RobotEstimate};

/// Blue defends the left goal; the ball lies still at `ball`; blue has `mates` robots.
fn view_with(ball: [f64; 2], mates: u8) -> GameView {
    let mut view = GameView::new(
        FieldGeometry::middle_league(),
        0.021,
        Team::Blue,
        Side::Left,
    );
    view.ball = Some(BallPath::new(ball, [0.0, 0.0], 0.5));
    for number in 0..mates {
        view.mates.push(Mate {
            number,
            estimate: RobotEstimate {
                pose: Pose::new(-0.5, f64::from(number) * 0.2 - 0.4, 0.0),
                velocity: [0.0, 0.0],
                turn_rate: 0.0,
                unseen_for: 0.0,
            },
            limits: DriveLimits::of(&RobotType::default()),
            battery: 1.0,
            powered: true,
        });
    }
    view
}

#[test]
fn a_push_toward_the_own_goal_is_turned_away_from_it() {
    let view = view_with([-0.9, 0.05], 5);
    let limits = DriveLimits::of(&RobotType::default());
    // A robot on the field side, asked to push the ball straight at its own goal.
    let pose = Pose::new(-0.7, 0.05, std::f64::consts::PI);
    let target = shoot_through(&view, pose, &limits, std::f64::consts::PI);
    let direction = target.pose.theta;
    assert!(
        !into_own_goal(&view, [-0.9, 0.05], direction),
        "pushes along {direction} into the own goal"
    );
    assert!(into_own_goal(&view, [-0.9, 0.05], std::f64::consts::PI));
}

#[test]
fn at_the_own_goal_line_the_ball_is_swept_sideways() {
    // In the goal mouth, 3 cm off the line: there is no room behind it.
    let view = view_with([-1.07, 0.1], 5);
    let limits = DriveLimits::of(&RobotType::default());
    let target = shoot_through(&view, Pose::new(-0.8, 0.0, 0.0), &limits, 0.0);
    assert!(
        (target.pose.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-9,
        "{target:?}"
    );
    // Lining up is level with the ball, beside it, not behind the goal line.
    assert!((target.pose.x - -1.07).abs() < 1e-9, "{target:?}");
}

#[test]
fn field_players_stay_out_of_the_keepers_room() {
    for ball in [[-1.0, 0.0], [-0.95, 0.2], [0.0, 0.0], [0.8, -0.6]] {
        let view = view_with(ball, 5);
        for role in [Role::Defender, Role::Sweeper, Role::Supporter, Role::Wing] {
            let spot = role_point(&view, role);
            assert!(
                !in_keeper_room(&view, spot),
                "{role} at {spot:?}, ball {ball:?}"
            );
        }
        let keeper = keep_goal(&view, Pose::new(-1.05, 0.0, 0.0), &view.mates[0].limits);
        assert!(in_keeper_room(&view, keeper.pose.position()), "{keeper:?}");
    }
    // The wall: three across the goal with five robots, two with four.
    let spread = |mates: u8| {
        let view = view_with([0.0, 0.0], mates);
        let ys: Vec<f64> = [Role::Defender, Role::Sweeper, Role::Supporter]
            .iter()
            .map(|&r| role_point(&view, r)[1])
            .collect();
        ys
    };
    assert_eq!(spread(5), vec![0.0, 0.45, -0.45]);
    assert_eq!(spread(4), vec![0.2, -0.2, -0.2]);
}
