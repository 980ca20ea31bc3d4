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
/// How far from the own goal line (m) the wall of defenders stands.
const WALL_DEPTH: f64 = 0.33;
/// How near (m) a defender lets the ball come before it plays it.
const REACH_DEFENDER: f64 = 0.25;
/// How near (m) a supporter lets the ball come before it plays it.
const REACH_SUPPORTER: f64 = 0.35;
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

/// How far from the own goal line (m) field players keep out of the goal mouth, which is
/// the keeper's: crowding it is how own goals happen.
const KEEPER_ROOM: f64 = 0.22;
/// Half the width of the keeper's room (m).
const KEEPER_ROOM_HALF_WIDTH: f64 = 0.32;

/// Whether `p` lies in the keeper's room in front of the own goal.
fn in_keeper_room(view: &GameView, p: [f64; 2]) -> bool {
    let own = view.own_goal();
    (p[0] - own[0]).abs() < KEEPER_ROOM && p[1].abs() < KEEPER_ROOM_HALF_WIDTH
}

/// `p`, moved out of the keeper's room along x.
fn out_of_keeper_room(view: &GameView, p: [f64; 2]) -> [f64; 2] {
    if in_keeper_room(view, p) {
        [view.own_goal()[0] + view.attack_sign() * KEEPER_ROOM, p[1]]
    } else {
        p
    }
}

/// The spot a role plays from, for cost (time to get there) and positioning.
pub fn role_point(view: &GameView, role: &str, number: u8) -> [f64; 2] {
    let spot = field_spot(view, role, number);
    match role {
        "goalkeeper" | "attacker" => spot,
        _ => out_of_keeper_room(view, spot),
    }
}

fn field_spot(view: &GameView, role: &str, number: u8) -> [f64; 2] {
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
        // The others form a wall across the own goal, as a zone defence: the defender
        // slides with the ball in the middle, the sweeper and supporter hold the flanks.
        // With a robot down, two stand either side of the sliding centre.
        "defender" | "sweeper" | "supporter" => {
            let x = own[0] + s * WALL_DEPTH;
            let centre = (ball[1] * 0.3).clamp(-0.25, 0.25);
            // Besides the keeper and the attacker.
            let wall = view
                .mates
                .iter()
                .filter(|m| m.powered)
                .count()
                .saturating_sub(2);
            let y = match (role, wall) {
                (_, 0 | 1) => centre,
                ("defender", 2) => centre + 0.2,
                (_, 2) => centre - 0.2,
                ("defender", _) => centre,
                ("sweeper", _) => 0.45,
                _ => -0.45,
            };
            [x, y]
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
    let line_x = own[0] + s * 0.04;
    let ball = view.ball_position();
    let half = view.field.goal_width / 2.0;
    // Against a shot: where it crosses the line. Otherwise on the bisector of the angle the
    // ball sees the goal under, which leaves both posts equally covered.
    let bisector = {
        let a = heading_to(ball, [own[0], -half]);
        let b = heading_to(ball, [own[0], half]);
        let mid = a + angle_between(a, b) / 2.0;
        let (dy, dx) = mid.sin_cos();
        if (dx * (line_x - ball[0])) > 1e-6 {
            ball[1] + dy * (line_x - ball[0]) / dx
        } else {
            ball[1]
        }
    };
    let mut y = bisector;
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
        if target.skill == "shoot" {
            target.skill = "clear";
        }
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
/// ball when it comes within `reach` (m) on the side of the opponent's goal.
pub fn block(
    view: &GameView,
    pose: Pose,
    limits: &DriveLimits,
    spot: [f64; 2],
    reach: f64,
) -> SkillTarget {
    let ball = view.ball_position();
    let d = (ball[0] - pose.x).hypot(ball[1] - pose.y);
    if d < reach && (ball[0] - pose.x) * view.attack_sign() > -0.02 {
        let mut target = shoot_through(view, pose, limits, heading_to(ball, view.their_goal()));
        if target.skill == "shoot" {
            target.skill = "block";
        }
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
    let cramped = behind != wanted && (behind[0] - ball[0]).hypot(behind[1] - ball[1]) >= 0.01;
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

/// Whether a ball pushed from `ball` along `direction` would roll into the own goal, or
/// within a ball's width and 4 cm of either post.
fn into_own_goal(view: &GameView, ball: [f64; 2], direction: f64) -> bool {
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
        // A slow ball in the keeper's room is the keeper's to clear: wait at its edge.
        Some("attacker")
            if in_keeper_room(view, view.ball_position())
                && view.ball.is_none_or(|b| b.speed() < 0.3)
                && view.mates.iter().filter(|m| m.powered).count() > 1 =>
        {
            let ball = view.ball_position();
            let spot = out_of_keeper_room(view, ball);
            go_to_pose(
                Pose::new(spot[0], spot[1], heading_to(spot, ball)),
                limits,
                "wait_for_clearance",
                0,
            )
        }
        Some("attacker") => attack(view, pose, limits, shot),
        Some(r @ ("defender" | "sweeper")) => block(
            view,
            pose,
            limits,
            role_point(view, r, number),
            REACH_DEFENDER,
        ),
        // The supporter (a flank of the wall) and the wing play a ball from further away.
        Some(r @ ("supporter" | "wing")) => {
            let mut target = block(
                view,
                pose,
                limits,
                role_point(view, r, number),
                REACH_SUPPORTER,
            );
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
        // The keeper never backs off: that would leave the goal open.
        if knowledge.role.as_deref() != Some("goalkeeper")
            && matches!(
                target.skill,
                "shoot" | "dribble" | "approach_ball" | "clear" | "block"
            )
            && let Some(back) = self.deadlock(&view, pose)
        {
            target = go_to_pose(back, &limits, "back_off", target.stage);
        }
        let priority = match knowledge.role.as_deref() {
            // The keeper does not give way in its own goal mouth.
            Some("goalkeeper") => 4,
            Some("attacker") => 3,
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
        // The keeper slides along its line and the others keep out of its way.
        if decision.skill != "keep_goal" {
            for m in view.mates.iter().filter(|m| m.number != self.number) {
                obstacles.push((m.estimate.pose.position(), self.clearance));
            }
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

    use crate::ball_track::BallPath;
    use crate::view::Mate;
    use crate::world_model::RobotEstimate;
    use hymas_sim::{FieldGeometry, RobotType, Team};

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
            for role in ["defender", "sweeper", "supporter", "wing"] {
                let spot = role_point(&view, role, 2);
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
            let ys: Vec<f64> = ["defender", "sweeper", "supporter"]
                .iter()
                .map(|r| role_point(&view, r, 2)[1])
                .collect();
            ys
        };
        assert_eq!(spread(5), vec![0.0, 0.45, -0.45]);
        assert_eq!(spread(4), vec![0.2, -0.2, -0.2]);
    }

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
