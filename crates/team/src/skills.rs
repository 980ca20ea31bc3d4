//! Skills for each role on a differential-drive robot, and the levels of Fig. 2 that use
//! them: [`SoccerPolicy`] (decision level: role -> skill -> target), [`FieldPlanner`]
//! (planning level: a path around robots, the ball and walls) and [`SoccerController`]
//! (action level: wheel speeds through [`DriveLimits`]). MiroSot robots have no kicker: a
//! shot is driving through the ball.

use std::sync::Arc;

use hymas_agents::{
    ActionLevel, Claim, Decision, DecisionLevel, DynamicKnowledge, KeepOut, MotionCommand, Plan,
    PlanningLevel, Point, WheelSpeeds,
};
use hymas_sim::{Pose, Side, wrap_angle};

use crate::drive::{DriveLimits, angle_between, heading_to};
use crate::intercept::time_to_reach;
use crate::shot::{ShotDecision, ShotFeatures, goal_mouth, shot_heading};
use crate::view::{GameView, SharedView};

/// How far behind the ball (m, centre to centre) the attacker lines up before pushing:
/// far enough that lining up does not clip the ball (contact is at 0.06 m).
const BEHIND: f64 = 0.12;
/// How far past the ball (m) a shot drives.
const THROUGH: f64 = 0.25;
/// Closer than this to the opponent's goal (m) the attacker shoots rather than dribbles.
const SHOOTING_RANGE: f64 = 0.8;

/// What a skill wants: a named skill, its target pose, a speed limit and the stage reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkillTarget {
    /// The skill's name.
    pub skill: &'static str,
    /// Where to go, and the heading to end with.
    pub pose: Pose,
    /// Speed limit, m/s.
    pub speed: f64,
    /// The role's stage (row of its requirement matrix).
    pub stage: usize,
}

/// The spot a role plays from, for cost (time to get there) and positioning.
pub fn role_point(view: &GameView, role: &str, number: u8) -> [f64; 2] {
    let ball = view.ball_position();
    let own = view.own_goal();
    let s = view.attack_sign();
    let f = &view.field;
    let clamp_y = |y: f64, m: f64| y.clamp(-f.width / 2.0 + m, f.width / 2.0 - m);
    let clamp_x = |x: f64| x.clamp(-f.length / 2.0 + 0.08, f.length / 2.0 - 0.08);
    match role {
        "goalkeeper" => [
            own[0] + s * 0.05,
            ball[1].clamp(-f.goal_width / 2.0, f.goal_width / 2.0),
        ],
        "attacker" => ball,
        "defender" => {
            // On the ball-to-goal line, 40% of the way from the goal, at least 0.3 m out.
            let t = 0.4f64;
            let x = own[0] + (ball[0] - own[0]) * t;
            let x = if (x - own[0]).abs() < 0.3 {
                own[0] + s * 0.3
            } else {
                x
            };
            [clamp_x(x), clamp_y(own[1] + (ball[1] - own[1]) * t, 0.1)]
        }
        "sweeper" => [own[0] + s * 0.45, clamp_y(ball[1] * 0.4, 0.1)],
        "supporter" => {
            let side = if ball[1] > 0.0 { -1.0 } else { 1.0 };
            [
                clamp_x(ball[0] - s * 0.25),
                clamp_y(ball[1] + side * 0.2, 0.1),
            ]
        }
        "wing" => {
            let side = if ball[1] > 0.0 { -1.0 } else { 1.0 };
            [
                clamp_x(ball[0] + s * 0.15),
                clamp_y(side * f.width * 0.3, 0.1),
            ]
        }
        _ => view
            .mate(number)
            .map_or([0.0, 0.0], |m| [m.estimate.pose.x, m.estimate.pose.y]),
    }
}

/// Keep goal: stand on the goal line where the ball will cross it (or level with it), and
/// clear it when it lies still in front of the goal.
pub fn keep_goal(view: &GameView, pose: Pose, limits: &DriveLimits) -> SkillTarget {
    let own = view.own_goal();
    let s = view.attack_sign();
    // Close enough to the line that the ball cannot roll behind the keeper.
    let line_x = own[0] + s * 0.05;
    let ball = view.ball_position();
    let half = view.field.goal_width / 2.0;
    let mut y = ball[1];
    if let Some(path) = view.ball
        && path.velocity[0] * s < -0.1
        && let Some(t) = path.time_to_x(line_x)
    {
        y = path.position_at(t)[1];
    }
    let near = (ball[0] - own[0]).abs() < 0.3 && ball[1].abs() < 0.35;
    let slow = view.ball.is_none_or(|b| b.speed() < 0.3);
    if near && slow && (ball[0] - line_x) * s > 0.0 {
        let mut target = shoot_through(view, pose, limits, heading_to(ball, view.their_goal()));
        target.skill = "clear";
        target.stage = 1;
        return target;
    }
    SkillTarget {
        skill: "keep_goal",
        pose: Pose::new(line_x, y.clamp(-half, half), std::f64::consts::FRAC_PI_2),
        speed: limits.max_wheel_speed,
        stage: 0,
    }
}

/// Block: stand at `spot` between the ball and the own goal, facing the ball; go for the
/// ball when it comes within 0.15 m.
pub fn block(view: &GameView, pose: Pose, limits: &DriveLimits, spot: [f64; 2]) -> SkillTarget {
    let ball = view.ball_position();
    let d = (ball[0] - pose.x).hypot(ball[1] - pose.y);
    if d < 0.15 && (ball[0] - pose.x) * view.attack_sign() > -0.02 {
        let mut target = shoot_through(view, pose, limits, heading_to(ball, view.their_goal()));
        target.skill = "block";
        target.stage = 1;
        return target;
    }
    go_to_pose(
        Pose::new(spot[0], spot[1], heading_to(spot, ball)),
        limits,
        "position",
        0,
    )
}

/// Go to a pose at full speed.
pub fn go_to_pose(
    pose: Pose,
    limits: &DriveLimits,
    skill: &'static str,
    stage: usize,
) -> SkillTarget {
    SkillTarget {
        skill,
        pose,
        speed: limits.max_wheel_speed,
        stage,
    }
}

/// Approach the ball from behind (relative to `direction`), then drive through it along
/// `direction`: the push, dribble and shot of a robot without a kicker.
pub fn shoot_through(
    view: &GameView,
    pose: Pose,
    limits: &DriveLimits,
    direction: f64,
) -> SkillTarget {
    let ball = lead_ball(view, pose, limits);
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
    let direction = if behind == wanted || (behind[0] - ball[0]).hypot(behind[1] - ball[1]) < 0.01 {
        direction
    } else {
        heading_to(behind, ball)
    };
    let (dy, dx) = direction.sin_cos();
    let to_ball = heading_to(pose.position(), ball);
    let offset = (pose.x - behind[0]).hypot(pose.y - behind[1]);
    // Behind the ball: the robot is on the far side of it from the goal, facing along.
    let along = (pose.x - ball[0]) * dx + (pose.y - ball[1]) * dy;
    let aligned = angle_between(direction, to_ball).abs() < 0.35 && along < -0.03;
    if aligned || offset < 0.025 {
        SkillTarget {
            skill: "shoot",
            pose: Pose::new(ball[0] + dx * THROUGH, ball[1] + dy * THROUGH, direction),
            speed: limits.max_wheel_speed,
            stage: 2,
        }
    } else {
        SkillTarget {
            skill: "approach_ball",
            pose: Pose::new(behind[0], behind[1], direction),
            speed: limits.max_wheel_speed,
            stage: 0,
        }
    }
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
    let ball = view.ball_position();
    let goal = view.their_goal();
    let distance = (goal[0] - ball[0]).hypot(goal[1] - ball[1]);
    if distance > SHOOTING_RANGE {
        let mut target = shoot_through(view, pose, limits, heading_to(ball, goal));
        if target.skill == "shoot" {
            target.skill = "dribble";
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
    let b = turn(ball);
    let mut nearest: Vec<[f64; 2]> = view.opponents.iter().map(|p| turn(p.position())).collect();
    nearest.sort_by(|p, q| {
        let dp = (p[0] - b[0]).hypot(p[1] - b[1]);
        let dq = (q[0] - b[0]).hypot(q[1] - b[1]);
        dp.total_cmp(&dq)
    });
    let far = [view.field.length, 0.0];
    let mut defenders = [
        nearest.first().copied().unwrap_or(far),
        nearest.get(1).copied().unwrap_or(far),
    ];
    // Defender 1 is the more clockwise as seen from the ball, as in the experiment.
    let axis = heading_to(b, view.field.goal_center(Side::Right));
    if angle_between(axis, heading_to(b, defenders[0]))
        > angle_between(axis, heading_to(b, defenders[1]))
    {
        defenders.swap(0, 1);
    }
    let features = ShotFeatures::measure(&view.field, b, defenders);
    let mouth = goal_mouth(&view.field, b, view.ball_radius);
    // Beside or behind the goal line the mouth can come out reversed: order it.
    let mouth = (mouth.0.min(mouth.1), mouth.0.max(mouth.1));
    let theta_s = shot.shot_angle(features, mouth);
    let theta_s = if theta_s.is_finite() {
        theta_s.clamp(mouth.0, mouth.1)
    } else {
        0.0
    };
    let heading = shot_heading(&view.field, b, theta_s);
    if s > 0.0 {
        heading
    } else {
        wrap_angle(heading + std::f64::consts::PI)
    }
}

/// The skill for `role` (none: hold the current pose).
pub fn role_skill(
    view: &GameView,
    role: Option<&str>,
    number: u8,
    pose: Pose,
    limits: &DriveLimits,
    shot: &dyn ShotDecision,
) -> SkillTarget {
    match role {
        Some("goalkeeper") => keep_goal(view, pose, limits),
        Some("attacker") => attack(view, pose, limits, shot),
        Some(r @ ("defender" | "sweeper")) => {
            block(view, pose, limits, role_point(view, r, number))
        }
        // Supporters stand where a lost duel sends the ball and play it when it comes.
        Some(r @ ("supporter" | "wing")) => {
            let mut target = block(view, pose, limits, role_point(view, r, number));
            if target.skill == "position" {
                target.skill = "support";
            }
            target.stage = 0;
            target
        }
        _ => SkillTarget {
            skill: "hold",
            pose,
            speed: 0.0,
            stage: 0,
        },
    }
}

/// The decision level of a hymas robot: its role's skill, from the shared game view.
pub struct SoccerPolicy {
    view: SharedView,
    number: u8,
    shot: Arc<dyn ShotDecision>,
    /// Where the ball was, and since when, while this robot stayed at it.
    contest: Option<([f64; 2], f64)>,
    /// Backing off from a deadlock until this time (s).
    back_off_until: f64,
}

/// A robot at the ball for this long (s) without the ball moving is deadlocked (pinned
/// against a wall or an opponent) and backs off for [`BACK_OFF`] seconds.
const DEADLOCK: f64 = 1.0;
const BACK_OFF: f64 = 0.6;

impl SoccerPolicy {
    /// The policy of robot `number`, shooting with `shot`.
    pub fn new(view: SharedView, number: u8, shot: Arc<dyn ShotDecision>) -> Self {
        Self {
            view,
            number,
            shot,
            contest: None,
            back_off_until: f64::NEG_INFINITY,
        }
    }

    /// Dynamic knowledge the skills lack: a robot that has pushed a ball going nowhere for
    /// a second (pinned in a corner or against an opponent) backs off, toward the field's
    /// centre, and comes again.
    fn deadlock(&mut self, view: &GameView, pose: Pose) -> Option<Pose> {
        let ball = view.ball_position();
        let f = &view.field;
        let by_wall = ball[0].abs() > f.length / 2.0 - 0.08 || ball[1].abs() > f.width / 2.0 - 0.08;
        let near = by_wall && (ball[0] - pose.x).hypot(ball[1] - pose.y) < 0.15;
        if view.time < self.back_off_until {
            let away = heading_to(ball, [0.0, 0.0]);
            let (dy, dx) = away.sin_cos();
            let p = [ball[0] + dx * 0.2, ball[1] + dy * 0.2];
            return Some(Pose::new(p[0], p[1], heading_to(p, ball)));
        }
        match self.contest {
            Some((anchor, since))
                if near && (anchor[0] - ball[0]).hypot(anchor[1] - ball[1]) < 0.04 =>
            {
                if view.time - since > DEADLOCK {
                    self.back_off_until = view.time + BACK_OFF;
                    self.contest = None;
                }
            }
            _ => self.contest = near.then_some((ball, view.time)),
        }
        None
    }
}

impl DecisionLevel for SoccerPolicy {
    fn decide(&mut self, knowledge: &DynamicKnowledge) -> Decision {
        let shared = self.view.clone();
        let view = GameView::read(&shared);
        let pose = Pose::new(knowledge.pose.x, knowledge.pose.y, knowledge.pose.theta);
        let Some(mate) = view.mate(self.number) else {
            return hold(pose);
        };
        let mut target = role_skill(
            &view,
            knowledge.role.as_deref(),
            self.number,
            pose,
            &mate.limits,
            self.shot.as_ref(),
        );
        let limits = mate.limits;
        if matches!(
            target.skill,
            "shoot" | "dribble" | "approach_ball" | "clear" | "block"
        ) && let Some(back) = self.deadlock(&view, pose)
        {
            target = go_to_pose(back, &limits, "back_off", target.stage);
        }
        let priority = match knowledge.role.as_deref() {
            Some("attacker") => 3,
            Some("goalkeeper") => 2,
            Some(_) => 1,
            None => 0,
        };
        Decision {
            skill: target.skill.to_owned(),
            target: to_agents(target.pose),
            speed: target.speed,
            stage: target.stage,
            claim: Claim {
                priority,
                benefit: 0.0,
            },
        }
    }
}

fn hold(pose: Pose) -> Decision {
    Decision {
        skill: "hold".to_owned(),
        target: to_agents(pose),
        speed: 0.0,
        stage: 0,
        claim: Claim {
            priority: 0,
            benefit: 0.0,
        },
    }
}

/// A sim pose as an agents pose.
pub fn to_agents(p: Pose) -> hymas_agents::Pose {
    hymas_agents::Pose::new(p.x, p.y, p.theta)
}

/// An agents pose as a sim pose.
pub fn to_sim(p: hymas_agents::Pose) -> Pose {
    Pose::new(p.x, p.y, p.theta)
}

/// The planning level: a straight path, or one detour waypoint beside the first obstacle on
/// it (other robots; the ball while approaching it; the negotiation's keep-out regions),
/// kept inside the walls.
pub struct FieldPlanner {
    view: SharedView,
    number: u8,
    /// Clearance kept from another robot's centre (m).
    pub clearance: f64,
}

impl FieldPlanner {
    /// The planner of robot `number`.
    pub fn new(view: SharedView, number: u8) -> Self {
        Self {
            view,
            number,
            clearance: 0.1,
        }
    }
}

/// A path from `from` to `to` that passes beside the first of `obstacles` (centre,
/// radius) that the straight line hits, inside a field of `length` x `width`.
pub fn plan_path(
    from: [f64; 2],
    to: [f64; 2],
    obstacles: &[([f64; 2], f64)],
    length: f64,
    width: f64,
) -> Vec<[f64; 2]> {
    let (p, q) = (Point::new(from[0], from[1]), Point::new(to[0], to[1]));
    let mut first: Option<(f64, [f64; 2], f64)> = None;
    for &(c, r) in obstacles {
        let cp = Point::new(c[0], c[1]);
        if cp.distance_to_segment(p, q) >= r || p.distance(cp) < r * 0.8 || q.distance(cp) < r * 0.8
        {
            continue;
        }
        let along = (cp - p).dot(q - p);
        if first.is_none_or(|f| along < f.0) {
            first = Some((along, c, r));
        }
    }
    let Some((_, c, r)) = first else {
        return vec![to];
    };
    let d = [to[0] - from[0], to[1] - from[1]];
    let n = d[0].hypot(d[1]).max(1e-9);
    let normal = [-d[1] / n, d[0] / n];
    let side = |k: f64| {
        let w = [
            c[0] + normal[0] * k * (r + 0.04),
            c[1] + normal[1] * k * (r + 0.04),
        ];
        [
            w[0].clamp(-length / 2.0 + 0.06, length / 2.0 - 0.06),
            w[1].clamp(-width / 2.0 + 0.06, width / 2.0 - 0.06),
        ]
    };
    // Pass on the side the robot is already on, unless the wall leaves no room there.
    let rel = (from[0] - c[0]) * normal[0] + (from[1] - c[1]) * normal[1];
    let (a, b) = if rel >= 0.0 {
        (side(1.0), side(-1.0))
    } else {
        (side(-1.0), side(1.0))
    };
    let room = |w: [f64; 2]| (w[0] - c[0]).hypot(w[1] - c[1]) >= r;
    let waypoint = if room(a) { a } else { b };
    vec![waypoint, to]
}

impl PlanningLevel for FieldPlanner {
    fn plan(
        &mut self,
        from: hymas_agents::Pose,
        decision: &Decision,
        keep_out: &[KeepOut],
        plan: &mut Plan,
    ) {
        plan.speed = decision.speed;
        if decision.skill == "hold" || decision.speed == 0.0 {
            return;
        }
        let view = GameView::read(&self.view);
        let mut obstacles: Vec<([f64; 2], f64)> = Vec::new();
        let pushing = matches!(
            decision.skill.as_str(),
            "shoot" | "dribble" | "clear" | "block" | "approach_ball"
        );
        for m in view.mates.iter().filter(|m| m.number != self.number) {
            obstacles.push((m.estimate.pose.position(), self.clearance));
        }
        if !pushing {
            for o in &view.opponents {
                obstacles.push((o.position(), self.clearance));
            }
        }
        if decision.skill == "approach_ball" {
            obstacles.push((view.ball_position(), 0.09));
        }
        for k in keep_out {
            // A capsule seen as discs along its axis.
            for i in 0..=4 {
                let t = f64::from(i) / 4.0;
                let c = [k.a.x + (k.b.x - k.a.x) * t, k.a.y + (k.b.y - k.a.y) * t];
                obstacles.push((c, k.radius));
            }
        }
        let path = plan_path(
            [from.x, from.y],
            [decision.target.x, decision.target.y],
            &obstacles,
            view.field.length,
            view.field.width,
        );
        let last = path.len() - 1;
        for (i, w) in path.into_iter().enumerate() {
            let theta = if i == last {
                decision.target.theta
            } else {
                heading_to([from.x, from.y], w)
            };
            plan.waypoints
                .push(hymas_agents::Pose::new(w[0], w[1], theta));
        }
    }
}

/// The action level: drive to the target point (forwards or backwards) within the robot's
/// limits and the command's speed, then turn to the target heading.
pub struct SoccerController {
    /// The robot's limits.
    pub limits: DriveLimits,
}

/// Wheel commands for `target` at up to `speed` from `pose`.
pub fn drive_to(
    limits: &DriveLimits,
    pose: Pose,
    target: Pose,
    speed: f64,
) -> hymas_sim::WheelCommand {
    let d = (target.x - pose.x).hypot(target.y - pose.y);
    let command = if d > 0.015 {
        limits.go_to(pose, target.position())
    } else {
        limits.turn_in_place(pose, target.theta)
    };
    let top = command.left.abs().max(command.right.abs());
    let speed = speed.max(0.05);
    if top > speed {
        hymas_sim::WheelCommand::new(command.left * speed / top, command.right * speed / top)
    } else {
        command
    }
}

impl ActionLevel for SoccerController {
    fn wheels(
        &mut self,
        pose: hymas_agents::Pose,
        command: &MotionCommand,
        _dt: f64,
    ) -> WheelSpeeds {
        let w = match *command {
            MotionCommand::Target {
                pose: target,
                speed,
            } => drive_to(&self.limits, to_sim(pose), to_sim(target), speed),
            MotionCommand::Velocity { v, omega } => self.limits.wheels(v, omega),
            MotionCommand::Stop => hymas_sim::WheelCommand::STOP,
        };
        WheelSpeeds {
            left: w.left,
            right: w.right,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_through_a_robot_goes_round_it() {
        let path = plan_path([-0.5, 0.0], [0.5, 0.0], &[([0.0, 0.0], 0.1)], 2.2, 1.8);
        assert_eq!(path.len(), 2);
        assert!(path[0][1].abs() >= 0.1, "{path:?}");
    }

    #[test]
    fn a_clear_path_is_straight() {
        let path = plan_path([-0.5, 0.0], [0.5, 0.0], &[([0.0, 0.5], 0.1)], 2.2, 1.8);
        assert_eq!(path, vec![[0.5, 0.0]]);
    }
}
