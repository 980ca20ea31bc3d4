//! The goalkeeper: on its line where the ball will cross it, clearing a slow ball in front
//! of the goal.

use hymas_geom::{angle_between, heading_to};
use hymas_sim::Pose;

use crate::action::DriveLimits;
use crate::decision::{Skill, SkillTarget, skills::attack::shoot_through};
use crate::perception::GameView;

/// Keep goal: stand on the goal line where the ball will cross it (or level with it), and
/// clear it when it lies still in front of the goal.
pub fn keep_goal(view: &GameView, pose: Pose, limits: &DriveLimits) -> SkillTarget {
    let own = view.own_goal();
    let s = view.attack_sign();
    // Close enough to the line that the ball cannot roll behind the keeper.
    let line_x = own[0] + s * 0.04;
    let ball = view.ball_position();
    let half = view.field.goal_width / 2.0;
    let mut y = bisector_y(view, ball, line_x);
    if let Some(path) = view.ball
        && path.velocity[0] * s < -0.3
        && let Some(t) = path.time_to_x(line_x)
        && t < 0.8
    {
        let crossing = path.position_at(t)[1];
        if crossing.abs() < half + 0.1 {
            y = crossing;
        }
    }
    let near = (ball[0] - own[0]).abs() < 0.3 && ball[1].abs() < 0.35;
    let slow = view.ball.is_none_or(|b| b.speed() < 0.3);
    // In front of the keeper, or beside the post at the line, where it is swept out.
    let playable = (ball[0] - line_x) * s > 0.0 || ball[1].abs() > half;
    if near && slow && playable {
        let mut target = shoot_through(view, pose, limits, heading_to(ball, view.their_goal()));
        // Lining up keeps the name `approach_ball` so the planner steers round the ball.
        if target.skill == Skill::Shoot {
            target.skill = Skill::Clear;
        }
        target.stage = 1;
        return target;
    }
    SkillTarget {
        skill: Skill::KeepGoal,
        pose: Pose::new(line_x, y.clamp(-half, half), std::f64::consts::FRAC_PI_2),
        speed: limits.max_wheel_speed,
        stage: 0,
    }
}

/// Where the bisector of the angle the ball sees the goal under crosses the keeper's line
/// at `line_x`: standing there leaves both posts equally covered.
fn bisector_y(view: &GameView, ball: [f64; 2], line_x: f64) -> f64 {
    let own = view.own_goal();
    let half = view.field.goal_width / 2.0;
    let a = heading_to(ball, [own[0], -half]);
    let b = heading_to(ball, [own[0], half]);
    let mid = a + angle_between(a, b) / 2.0;
    let (dy, dx) = mid.sin_cos();
    if (dx * (line_x - ball[0])) > 1e-6 {
        ball[1] + dy * (line_x - ball[0]) / dx
    } else {
        ball[1]
    }
}
