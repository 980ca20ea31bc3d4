//! Blocking: a wall player stands between the ball and the own goal and goes for a ball
//! that comes within its reach.

use hymas_geom::{distance, heading_to};
use hymas_sim::Pose;

use crate::action::DriveLimits;
use crate::decision::{
    Skill, SkillTarget, skills::attack::shoot_through, skills::positions::go_to_pose,
};
use crate::perception::GameView;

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
    let d = distance(ball, pose.position());
    if d < reach && (ball[0] - pose.x) * view.attack_sign() > -0.02 {
        let mut target = shoot_through(view, pose, limits, heading_to(ball, view.their_goal()));
        if target.skill == Skill::Shoot {
            target.skill = Skill::Block;
        }
        target.stage = 1;
        return target;
    }
    go_to_pose(
        Pose::new(spot[0], spot[1], heading_to(spot, ball)),
        limits,
        Skill::Position,
        0,
    )
}
