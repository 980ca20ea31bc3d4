//! The planning level of Fig. 2: a path around robots, the ball and the negotiation's
//! keep-out regions, inside the walls.

use hymas_agents::{Decision, KeepOut, Plan, PlanningLevel};
use hymas_geom::{Point, Pose, distance, heading_to, norm};

use crate::decision::Skill;
use crate::perception::{GameView, SharedView};

/// The planning level: a straight path, or one detour waypoint beside the first obstacle on
/// it (other robots; the ball while approaching it; the negotiation's keep-out regions),
/// kept inside the walls. A decision whose skill is not a [`Skill`] (another crate's
/// policy) is planned as a plain move.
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

    /// The discs to steer round for `skill` (centre, radius).
    fn obstacles(
        &self,
        view: &GameView,
        skill: Option<Skill>,
        keep_out: &[KeepOut],
    ) -> Vec<([f64; 2], f64)> {
        let mut obstacles: Vec<([f64; 2], f64)> = Vec::new();
        // The keeper slides along its line and the others keep out of its way.
        if skill != Some(Skill::KeepGoal) {
            for m in view.mates.iter().filter(|m| m.number != self.number) {
                obstacles.push((m.estimate.pose.position(), self.clearance));
            }
        }
        if !skill.is_some_and(Skill::pushes_ball) {
            for o in &view.opponents {
                obstacles.push((o.position(), self.clearance));
            }
        }
        if skill == Some(Skill::ApproachBall) {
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
        obstacles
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
    let n = norm(d).max(1e-9);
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
    let room = |w: [f64; 2]| distance(w, c) >= r;
    let waypoint = if room(a) { a } else { b };
    vec![waypoint, to]
}

impl PlanningLevel for FieldPlanner {
    fn plan(&mut self, from: Pose, decision: &Decision, keep_out: &[KeepOut], plan: &mut Plan) {
        plan.speed = decision.speed;
        let skill = decision.skill.parse::<Skill>().ok();
        if skill == Some(Skill::Hold) || decision.speed == 0.0 {
            return;
        }
        let view = GameView::read(&self.view);
        let obstacles = self.obstacles(&view, skill, keep_out);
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
            plan.waypoints.push(Pose::new(w[0], w[1], theta));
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
