//! Where each role stands: its spot on the field, the keeper's room that field players keep
//! out of, and going to a pose.

use hymas_sim::Pose;

use crate::action::DriveLimits;
use crate::decision::{Skill, SkillTarget};
use crate::master::Role;
use crate::perception::GameView;

/// How far from the own goal line (m) the wall of defenders stands.
const WALL_DEPTH: f64 = 0.33;
/// How far from the own goal line (m) field players keep out of the goal mouth, which is
/// the keeper's: crowding it is how own goals happen.
const KEEPER_ROOM: f64 = 0.22;
/// Half the width of the keeper's room (m).
const KEEPER_ROOM_HALF_WIDTH: f64 = 0.32;

/// Whether `p` lies in the keeper's room in front of the own goal.
pub(crate) fn in_keeper_room(view: &GameView, p: [f64; 2]) -> bool {
    let own = view.own_goal();
    (p[0] - own[0]).abs() < KEEPER_ROOM && p[1].abs() < KEEPER_ROOM_HALF_WIDTH
}

/// `p`, moved out of the keeper's room along x.
pub(crate) fn out_of_keeper_room(view: &GameView, p: [f64; 2]) -> [f64; 2] {
    if in_keeper_room(view, p) {
        [view.own_goal()[0] + view.attack_sign() * KEEPER_ROOM, p[1]]
    } else {
        p
    }
}

/// The spot a role plays from, for cost (time to get there) and positioning.
pub fn role_point(view: &GameView, role: Role) -> [f64; 2] {
    let spot = field_spot(view, role);
    match role {
        Role::Goalkeeper | Role::Attacker => spot,
        _ => out_of_keeper_room(view, spot),
    }
}

fn field_spot(view: &GameView, role: Role) -> [f64; 2] {
    let ball = view.ball_position();
    let own = view.own_goal();
    let s = view.attack_sign();
    let f = &view.field;
    match role {
        Role::Goalkeeper => [
            own[0] + s * 0.05,
            ball[1].clamp(-f.goal_width / 2.0, f.goal_width / 2.0),
        ],
        Role::Attacker => ball,
        Role::Defender | Role::Sweeper | Role::Supporter => {
            [own[0] + s * WALL_DEPTH, wall_y(view, role, ball)]
        }
        Role::Wing => {
            let side = if ball[1] > 0.0 { -1.0 } else { 1.0 };
            let m = 0.1;
            [
                (ball[0] + s * 0.15).clamp(-f.length / 2.0 + 0.08, f.length / 2.0 - 0.08),
                (side * f.width * 0.3).clamp(-f.width / 2.0 + m, f.width / 2.0 - m),
            ]
        }
    }
}

/// Where along the wall across the own goal a wall role stands, as a zone defence: the
/// defender slides with the ball in the middle, the sweeper and supporter hold the flanks.
/// With a robot down, two stand either side of the sliding centre.
fn wall_y(view: &GameView, role: Role, ball: [f64; 2]) -> f64 {
    let centre = (ball[1] * 0.3).clamp(-0.25, 0.25);
    // Besides the keeper and the attacker.
    let wall = view
        .mates
        .iter()
        .filter(|m| m.powered)
        .count()
        .saturating_sub(2);
    match (role, wall) {
        (_, 0 | 1) => centre,
        (Role::Defender, 2) => centre + 0.2,
        (_, 2) => centre - 0.2,
        (Role::Defender, _) => centre,
        (Role::Sweeper, _) => 0.45,
        _ => -0.45,
    }
}

/// Go to a pose at full speed.
pub fn go_to_pose(pose: Pose, limits: &DriveLimits, skill: Skill, stage: usize) -> SkillTarget {
    SkillTarget {
        skill,
        pose,
        speed: limits.max_wheel_speed,
        stage,
    }
}
