//! The skills a robot plays, by name in the agents' decisions, traces and replays, and
//! what a skill asks of the planning level.

use hymas_sim::Pose;

use crate::error::TeamError;
use crate::names::unknown_name;

/// A skill of a soccer robot. MiroSot robots have no kicker: every push, dribble and shot
/// is driving through the ball.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Skill {
    /// The keeper on its line.
    KeepGoal,
    /// The keeper pushing a slow ball out of the goal area.
    Clear,
    /// Lining up behind the ball (the planner steers round it).
    ApproachBall,
    /// Pushing the ball toward the goal from afar.
    Dribble,
    /// Driving through the ball at the goal.
    Shoot,
    /// Standing at the role's spot.
    Position,
    /// A defender pushing the ball away from the own goal.
    Block,
    /// A flank player standing at its spot.
    Support,
    /// The attacker waiting at the edge of the keeper's room.
    WaitForClearance,
    /// Backing off from a ball pinned against a wall or an opponent.
    BackOff,
    /// Standing still.
    Hold,
}

hymas_sim::text_form!(Skill, TeamError, |text| unknown_name("skill", &Skill::ALL, Skill::name, text), [
    KeepGoal => "keep_goal",
    Clear => "clear",
    ApproachBall => "approach_ball",
    Dribble => "dribble",
    Shoot => "shoot",
    Position => "position",
    Block => "block",
    Support => "support",
    WaitForClearance => "wait_for_clearance",
    BackOff => "back_off",
    Hold => "hold",
]);

impl Skill {
    /// Whether the robot drives into the ball (opponents are not steered round then).
    pub const fn pushes_ball(self) -> bool {
        matches!(
            self,
            Skill::Shoot | Skill::Dribble | Skill::Clear | Skill::Block | Skill::ApproachBall
        )
    }
}

/// What a skill wants: the skill, its target pose, a speed limit and the stage reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkillTarget {
    /// The skill.
    pub skill: Skill,
    /// Where to go, and the heading to end with.
    pub pose: Pose,
    /// Speed limit, m/s.
    pub speed: f64,
    /// The role's stage (row of its requirement matrix).
    pub stage: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_skill_reads_back_from_its_name_and_a_typo_is_an_error() {
        for skill in Skill::ALL {
            assert_eq!(skill.to_string().parse::<Skill>().unwrap(), skill);
        }
        assert!("shot".parse::<Skill>().is_err());
    }
}
