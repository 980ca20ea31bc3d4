//! The decision level of Fig. 2 for a hymas robot: its role's skill from the shared game
//! view, and the dynamic knowledge the skills lack (backing off from a deadlock).

use std::sync::Arc;

use hymas_agents::{Claim, Decision, DecisionLevel, DynamicKnowledge, Experience, ModelUpdate};
use hymas_geom::{distance, heading_to};
use hymas_sim::Pose;

use crate::action::DriveLimits;
use crate::decision::skills::{
    SHOOTING_RANGE, attack_within, block, go_to_pose, in_keeper_room, keep_goal,
    out_of_keeper_room, role_point,
};
use crate::decision::{Skill, SkillTarget};
use crate::learning::{
    AttackMeter, AttackRecord, RobotShots, attack_experience, experience_of, shared_decision,
};
use crate::master::Role;
use crate::perception::{GameView, SharedView};
use crate::shooting::ShotDecision;

/// How near (m) a defender lets the ball come before it plays it.
const REACH_DEFENDER: f64 = 0.25;
/// How near (m) a supporter lets the ball come before it plays it.
const REACH_SUPPORTER: f64 = 0.35;
/// A robot at the ball for this long (s) without the ball moving is deadlocked (pinned
/// against a wall or an opponent) and backs off for [`BACK_OFF`] seconds.
const DEADLOCK: f64 = 1.0;
const BACK_OFF: f64 = 0.6;

/// The skill for `role` (none: hold the current pose); the attacker shoots within
/// `shooting_range` (m) of the goal.
pub fn role_skill(
    view: &GameView,
    role: Option<Role>,
    pose: Pose,
    limits: &DriveLimits,
    (shot, shooting_range): (&dyn ShotDecision, f64),
) -> SkillTarget {
    let Some(role) = role else {
        return SkillTarget {
            skill: Skill::Hold,
            pose,
            speed: 0.0,
            stage: 0,
        };
    };
    match role {
        Role::Goalkeeper => keep_goal(view, pose, limits),
        // A slow ball in the keeper's room is the keeper's to clear: wait at its edge.
        Role::Attacker
            if in_keeper_room(view, view.ball_position())
                && view.ball.is_none_or(|b| b.speed() < 0.3)
                && view.mates.iter().filter(|m| m.powered).count() > 1 =>
        {
            let ball = view.ball_position();
            let spot = out_of_keeper_room(view, ball);
            go_to_pose(
                Pose::new(spot[0], spot[1], heading_to(spot, ball)),
                limits,
                Skill::WaitForClearance,
                0,
            )
        }
        Role::Attacker => attack_within(view, pose, limits, shot, shooting_range),
        Role::Defender | Role::Sweeper => {
            block(view, pose, limits, role_point(view, role), REACH_DEFENDER)
        }
        // The supporter (a flank of the wall) and the wing play a ball from further away.
        Role::Supporter | Role::Wing => {
            let mut target = block(view, pose, limits, role_point(view, role), REACH_SUPPORTER);
            if target.skill == Skill::Position {
                target.skill = Skill::Support;
            }
            target.stage = 0;
            target
        }
    }
}

/// The decision level of a hymas robot: its role's skill, from the shared game view.
pub struct SoccerPolicy {
    view: SharedView,
    number: u8,
    shot: Arc<dyn ShotDecision>,
    /// How near the goal (m) its attacker shoots.
    shooting_range: f64,
    /// When the team learns: the robot's line to its shots, to report them and to take
    /// the models the master shares.
    learning: Option<RobotShots>,
    /// When the master learns which types attack well: the robot's meter of its attacks,
    /// and the records not yet reported.
    attacks: Option<(AttackMeter, Vec<AttackRecord>)>,
    /// Where the ball was, and since when, while this robot stayed at it.
    contest: Option<([f64; 2], f64)>,
    /// Backing off from a deadlock until this time (s).
    back_off_until: f64,
}

impl SoccerPolicy {
    /// The policy of robot `number`, shooting with `shot`.
    pub fn new(view: SharedView, number: u8, shot: Arc<dyn ShotDecision>) -> Self {
        Self {
            view,
            number,
            shot,
            shooting_range: SHOOTING_RANGE,
            learning: None,
            attacks: None,
            contest: None,
            back_off_until: f64::NEG_INFINITY,
        }
    }

    /// The policy of robot `number` in a team that learns: it shoots with `shots`'s
    /// decision, reports the shots that ended, and shoots with each model shared.
    pub fn learning(view: SharedView, number: u8, shots: RobotShots) -> Self {
        Self {
            learning: Some(shots.clone()),
            ..Self::new(view, number, shots.decision())
        }
    }

    /// The same policy with its attacker shooting within `range` (m) of the goal
    /// (`team.shooting_range`).
    #[must_use]
    pub fn with_shooting_range(mut self, range: f64) -> Self {
        self.shooting_range = range;
        self
    }

    /// The same policy keeping its robot's attacks with `meter` and reporting them, for the
    /// master to learn which types attack well.
    #[must_use]
    pub fn with_attack_meter(mut self, meter: AttackMeter) -> Self {
        self.attacks = Some((meter, Vec::new()));
        self
    }

    /// Dynamic knowledge the skills lack: a robot that has pushed a ball going nowhere for
    /// a second (pinned in a corner or against an opponent) backs off, toward the field's
    /// centre, and comes again.
    fn deadlock(&mut self, view: &GameView, pose: Pose) -> Option<Pose> {
        let ball = view.ball_position();
        let f = &view.field;
        let by_wall = ball[0].abs() > f.length / 2.0 - 0.08 || ball[1].abs() > f.width / 2.0 - 0.08;
        let near = by_wall && distance(ball, pose.position()) < 0.15;
        if view.time < self.back_off_until {
            let away = heading_to(ball, [0.0, 0.0]);
            let (dy, dx) = away.sin_cos();
            let p = [ball[0] + dx * 0.2, ball[1] + dy * 0.2];
            return Some(Pose::new(p[0], p[1], heading_to(p, ball)));
        }
        match self.contest {
            Some((anchor, since)) if near && distance(anchor, ball) < 0.04 => {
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
        let pose = knowledge.pose;
        // The master assigns only the tasks built from `Role::ALL`, so every name parses.
        let role = knowledge.role.as_deref().and_then(|name| name.parse().ok());
        if let Some((meter, found)) = &mut self.attacks {
            let attacking = role == Some(Role::Attacker);
            found.extend(meter.watch(attacking, view.time, view.score));
        }
        let Some(mate) = view.mate(self.number) else {
            return decision(
                SkillTarget {
                    skill: Skill::Hold,
                    pose,
                    speed: 0.0,
                    stage: 0,
                },
                0,
            );
        };
        let limits = mate.limits;
        let shot = (self.shot.as_ref(), self.shooting_range);
        let mut target = role_skill(&view, role, pose, &limits, shot);
        // The keeper never backs off: that would leave the goal open.
        if role != Some(Role::Goalkeeper)
            && target.skill.pushes_ball()
            && let Some(back) = self.deadlock(&view, pose)
        {
            target = go_to_pose(back, &limits, Skill::BackOff, target.stage);
        }
        let priority = match role {
            // The keeper does not give way in its own goal mouth.
            Some(Role::Goalkeeper) => 4,
            Some(Role::Attacker) => 3,
            Some(_) => 1,
            None => 0,
        };
        decision(target, priority)
    }

    fn learn(&mut self, model: &ModelUpdate) {
        // A model that cannot be read leaves the robot shooting as before.
        if let (Some(shots), Ok(decision)) = (&self.learning, shared_decision(model)) {
            shots.replace(decision);
        }
    }

    fn take_experience(&mut self) -> Vec<Experience> {
        let mut reports: Vec<Experience> = self
            .learning
            .as_ref()
            .map(|shots| shots.take_ended().iter().map(experience_of).collect())
            .unwrap_or_default();
        if let Some((_, found)) = &mut self.attacks {
            reports.extend(found.drain(..).map(|a| attack_experience(&a)));
        }
        reports
    }
}

/// The agents' decision for `target`, claiming the right of way at `priority`.
fn decision(target: SkillTarget, priority: i32) -> Decision {
    Decision {
        skill: target.skill.name().to_owned(),
        target: target.pose,
        speed: target.speed,
        stage: target.stage,
        claim: Claim {
            priority,
            benefit: 0.0,
        },
    }
}
