//! Replacements (`Packet.replace`) as the league takes them: a team's are refused while
//! hymas's referee runs (in the league, placements come from the referee), and no
//! replacement may set the ball or a robot moving faster than any shot.

use hymas_league::fira::{BallReplacement, Packet, Replacement, Robot, RobotReplacement};
use hymas_league::{Arena, MAX_REPLACEMENT_SPEED, RefereeMode, Replacements};
use support::arena;

use crate::support;

/// The ball put just before yellow's goal line, rolling in.
fn ball_into_the_goal() -> Packet {
    ball_at(0.7, 0.0, 1.5, 0.0)
}

fn ball_at(x: f64, y: f64, vx: f64, vy: f64) -> Packet {
    Packet {
        cmd: None,
        replace: Some(Replacement {
            ball: Some(BallReplacement { x, y, vx, vy }),
            robots: Vec::new(),
        }),
    }
}

#[test]
fn while_hymass_referee_runs_a_teams_replacements_are_refused_and_goals_are_all_announced() {
    let mut arena = arena(RefereeMode::Internal, Replacements::Referee);
    for _ in 0..20 {
        arena.apply(&ball_into_the_goal());
        for _ in 0..30 {
            arena.step().unwrap();
        }
    }
    assert_eq!(arena.dropped.refused_replacement, 20);
    let [blue, yellow] = arena.goals();
    let calls = arena.referee_calls();
    assert_eq!((blue, yellow), (0, 0), "no replaced ball scored");
    assert_eq!(blue + yellow, calls.goals_announced);

    let mut open = arena_open();
    // Past the opening kick-off's placement and STOP, whose placement would move the ball.
    for _ in 0..90 {
        open.step().unwrap();
    }
    open.apply(&ball_into_the_goal());
    for _ in 0..30 {
        open.step().unwrap();
    }
    assert_eq!(open.dropped.refused_replacement, 0);
    assert_eq!(
        open.goals(),
        [1, 0],
        "with --replacements any the ball is put there"
    );
}

fn arena_open() -> Arena {
    arena(RefereeMode::Internal, Replacements::Any)
}

#[test]
fn a_replacement_faster_than_any_shot_or_off_the_field_is_refused_and_the_rest_applied() {
    let mut arena = arena(RefereeMode::Off, Replacements::Referee);
    let before = arena.world().state().ball.position;
    arena.apply(&ball_at(0.2, 0.1, 1e20, 0.0));
    assert_eq!(arena.dropped.refused_placement, 1);
    assert_eq!(
        arena.world().state().ball.position,
        before,
        "the ball stayed"
    );
    for _ in 0..10 {
        arena.step().unwrap();
    }
    let ball = arena.world().state().ball;
    assert!(ball.position[0].is_finite() && ball.velocity[0].abs() < 1.0);

    // One robot too fast, one off the field, one fine, and a ball in range: two refused.
    let robot = |id: u32, x: f64, vx: f64| RobotReplacement {
        position: Some(Robot {
            robot_id: id,
            x,
            y: 0.3,
            vx,
            ..Robot::default()
        }),
        yellowteam: false,
        turnon: true,
    };
    let speed = MAX_REPLACEMENT_SPEED + 1.0;
    arena.apply(&Packet {
        cmd: None,
        replace: Some(Replacement {
            ball: Some(BallReplacement {
                x: 0.3,
                y: -0.2,
                vx: 0.0,
                vy: MAX_REPLACEMENT_SPEED,
            }),
            robots: vec![
                robot(0, -0.2, speed),
                robot(1, 5.0, 0.0),
                robot(2, -0.4, 0.0),
            ],
        }),
    });
    assert_eq!(arena.dropped.refused_placement, 3);
    let state = arena.world().state();
    let ball = state.ball.position;
    assert!(
        (ball[0] - 0.3).abs() < 1e-6 && (ball[1] + 0.2).abs() < 1e-6,
        "the ball at 10 m/s is taken: {ball:?}"
    );
    let blue2 = state
        .robots
        .iter()
        .find(|r| r.id.number == 2 && r.id.team == hymas_sim::Team::Blue);
    let x = blue2.unwrap().pose.x;
    assert!((x + 0.4).abs() < 1e-6, "the good robot was placed: x = {x}");
}
