//! The attacker's skills, and the push every role uses: line up behind the ball, drive
//! through it, never into the own goal; dribble from afar, shoot within range along the
//! angle the shooting decision picks.

use hymas_geom::{angle_between, distance, heading_to};
use hymas_sim::{Pose, Side, wrap_angle};

use crate::action::DriveLimits;
use crate::decision::{Skill, SkillTarget};
use crate::perception::{GameView, time_to_reach};
use crate::shooting::{ShotDecision, ShotSituation, shot_heading, within_mouth};

/// How far behind the ball (m, centre to centre) the attacker lines up before pushing:
/// far enough that lining up does not clip the ball (contact is at 0.06 m).
const BEHIND: f64 = 0.12;
/// How far past the ball (m) a shot drives.
const THROUGH: f64 = 0.25;
/// Closer than this to the opponent's goal (m) the attacker shoots rather than dribbles:
/// simple's always, hymas's unless `team.shooting_range` says otherwise.
pub const SHOOTING_RANGE: f64 = 0.8;

/// Approach the ball from behind (relative to `direction`), then drive through it along
/// `direction`: the push, dribble and shot of a robot without a kicker.
pub fn shoot_through(
    view: &GameView,
    pose: Pose,
    limits: &DriveLimits,
    direction: f64,
) -> SkillTarget {
    let ball = lead_ball(view, pose, limits);
    let direction = clear_of_own_goal(view, ball, direction, pose);
    let (dy, dx) = direction.sin_cos();
    let wanted = [ball[0] - dx * BEHIND, ball[1] - dy * BEHIND];
    // Against a wall or in a corner the spot behind the ball is off the field: stand at the
    // nearest spot on it and push the ball away from there instead (along the wall).
    let f = &view.field;
    let m = 0.045;
    // Behind the ball means away from the goal it is pushed to.
    let behind = [
        wanted[0].clamp(-f.length / 2.0 + m, f.length / 2.0 - m),
        wanted[1].clamp(-f.width / 2.0 + m, f.width / 2.0 - m),
    ];
    let cramped = behind != wanted && distance(behind, ball) >= 0.01;
    let direction = if cramped {
        heading_to(behind, ball)
    } else {
        direction
    };
    if into_own_goal(view, ball, direction) || (cramped && in_own_goal_mouth(view, ball)) {
        // At the own goal line there is no room behind the ball, and going round it to
        // get there pushes it in: sweep it sideways, out past the post.
        let side = if ball[1].abs() > 0.01 {
            ball[1].signum()
        } else if pose.y >= ball[1] {
            -1.0
        } else {
            1.0
        };
        let along = side * std::f64::consts::FRAC_PI_2;
        let (dy, dx) = along.sin_cos();
        let behind = [ball[0] - dx * BEHIND, ball[1] - dy * BEHIND];
        return push_along(pose, limits, ball, behind, along);
    }
    push_along(pose, limits, ball, behind, direction)
}

/// Whether `ball` lies in front of the own goal mouth, too near the line to get behind.
fn in_own_goal_mouth(view: &GameView, ball: [f64; 2]) -> bool {
    let own = view.own_goal();
    (ball[0] - own[0]).abs() < BEHIND + 0.03 && ball[1].abs() < view.field.goal_width / 2.0 + 0.1
}

/// Line up at `behind` and then drive through `ball` along `direction`.
fn push_along(
    pose: Pose,
    limits: &DriveLimits,
    ball: [f64; 2],
    behind: [f64; 2],
    direction: f64,
) -> SkillTarget {
    let (dy, dx) = direction.sin_cos();
    let to_ball = heading_to(pose.position(), ball);
    let offset = distance(pose.position(), behind);
    // Behind the ball: the robot is on the far side of it from the goal, facing along.
    let along = (pose.x - ball[0]) * dx + (pose.y - ball[1]) * dy;
    let aligned = angle_between(direction, to_ball).abs() < 0.35 && along < -0.03;
    if aligned || offset < 0.025 {
        SkillTarget {
            skill: Skill::Shoot,
            pose: Pose::new(ball[0] + dx * THROUGH, ball[1] + dy * THROUGH, direction),
            speed: limits.max_wheel_speed,
            stage: 2,
        }
    } else {
        SkillTarget {
            skill: Skill::ApproachBall,
            pose: Pose::new(behind[0], behind[1], direction),
            speed: limits.max_wheel_speed,
            stage: 0,
        }
    }
}

/// Whether a ball pushed from `ball` along `direction` would roll into the own goal, or
/// within a ball's width and 4 cm of either post.
pub(crate) fn into_own_goal(view: &GameView, ball: [f64; 2], direction: f64) -> bool {
    let own = view.own_goal();
    let (dy, dx) = direction.sin_cos();
    let toward = (own[0] - ball[0]) * dx;
    if toward <= 0.0 || dx.abs() < 1e-9 {
        return false;
    }
    let t = (own[0] - ball[0]) / dx;
    let y = ball[1] + dy * t;
    y.abs() < view.field.goal_width / 2.0 + 2.0 * view.ball_radius + 0.04
}

/// `direction`, or when it would send the ball into the own goal, the nearest heading that
/// does not (turned toward the side the robot can reach first).
fn clear_of_own_goal(view: &GameView, ball: [f64; 2], direction: f64, pose: Pose) -> f64 {
    if !into_own_goal(view, ball, direction) {
        return direction;
    }
    let first = if angle_between(direction, heading_to(ball, pose.position())) > 0.0 {
        -1.0
    } else {
        1.0
    };
    for k in 1..=16 {
        for sign in [first, -first] {
            let turned = wrap_angle(direction + sign * f64::from(k) * 0.2);
            if !into_own_goal(view, ball, turned) {
                return turned;
            }
        }
    }
    direction
}

/// The ball where the robot can meet it: its predicted position after the robot's travel
/// time (capped at 1 s), kept on the field.
fn lead_ball(view: &GameView, pose: Pose, limits: &DriveLimits) -> [f64; 2] {
    let Some(path) = view.ball else {
        return [0.0, 0.0];
    };
    let t = time_to_reach(pose, path.position, 0.04, limits).min(1.0);
    let p = path.position_at(t);
    let f = &view.field;
    let m = view.ball_radius;
    [
        p[0].clamp(-f.length / 2.0 + m, f.length / 2.0 - m),
        p[1].clamp(-f.width / 2.0 + m, f.width / 2.0 - m),
    ]
}

/// The attacker: dribble toward the goal; within shooting range ask `shot` for the angle
/// (the two opponents nearest the ball are the paper's defenders) and drive through the ball
/// along it.
pub fn attack(
    view: &GameView,
    pose: Pose,
    limits: &DriveLimits,
    shot: &dyn ShotDecision,
) -> SkillTarget {
    attack_within(view, pose, limits, shot, SHOOTING_RANGE)
}

/// [`attack`], shooting within `range` (m) of the opponent's goal.
pub fn attack_within(
    view: &GameView,
    pose: Pose,
    limits: &DriveLimits,
    shot: &dyn ShotDecision,
    range: f64,
) -> SkillTarget {
    let ball = view.ball_position();
    let goal = view.their_goal();
    let distance = distance(goal, ball);
    if distance > range {
        let mut target = shoot_through(view, pose, limits, heading_to(ball, goal));
        if target.skill == Skill::Shoot {
            target.skill = Skill::Dribble;
            target.stage = 1;
            target.speed = 0.8 * limits.max_wheel_speed;
        }
        return target;
    }
    shoot_through(view, pose, limits, shot_direction(view, ball, shot))
}

/// The field-frame heading of the shot `shot` chooses from `ball`. The features are taken
/// in a frame turned so that the attacked goal is on the right, as the model was trained.
pub fn shot_direction(view: &GameView, ball: [f64; 2], shot: &dyn ShotDecision) -> f64 {
    let s = view.attack_sign();
    let turn = |p: [f64; 2]| [p[0] * s, p[1] * s];
    let turn_pose = |p: Pose| {
        let [x, y] = turn(p.position());
        let theta = if s > 0.0 {
            p.theta
        } else {
            wrap_angle(p.theta + std::f64::consts::PI)
        };
        Pose::new(x, y, theta)
    };
    let b = turn(ball);
    let mut nearest: Vec<Pose> = view.opponents.iter().map(|p| turn_pose(*p)).collect();
    nearest.sort_by(|p, q| {
        let dp = distance(p.position(), b);
        let dq = distance(q.position(), b);
        dp.total_cmp(&dq)
    });
    let far = Pose::new(view.field.length, 0.0, 0.0);
    let mut defenders = [
        nearest.first().copied().unwrap_or(far),
        nearest.get(1).copied().unwrap_or(far),
    ];
    // Defender 1 is the more clockwise as seen from the ball, as in the experiment.
    let axis = heading_to(b, view.field.goal_center(Side::Right));
    if angle_between(axis, heading_to(b, defenders[0].position()))
        > angle_between(axis, heading_to(b, defenders[1].position()))
    {
        defenders.swap(0, 1);
    }
    let mut situation = ShotSituation::seen(&view.field, b, defenders, view.ball_radius);
    // Beside or behind the goal line the mouth can come out reversed: order it.
    let mouth = (
        situation.mouth.0.min(situation.mouth.1),
        situation.mouth.0.max(situation.mouth.1),
    );
    situation.mouth = mouth;
    let theta_s = within_mouth(shot.shot_angle(&situation), mouth);
    let heading = shot_heading(&view.field, b, theta_s);
    if s > 0.0 {
        heading
    } else {
        wrap_angle(heading + std::f64::consts::PI)
    }
}
