//! Motion at constant velocity: the velocity a plan asks for, and where two robots moving
//! so come closest.

use hymas_geom::{Point, Pose};

use crate::hierarchy::Plan;

/// The time in `[0, horizon]` and the distance of closest approach of two points moving at
/// constant velocities.
pub fn closest_approach(p: Point, v: Point, q: Point, w: Point, horizon: f64) -> (f64, f64) {
    let d = q - p;
    let rel = w - v;
    let speed2 = rel.dot(rel);
    let t = if speed2 > 1e-12 {
        (-d.dot(rel) / speed2).clamp(0.0, horizon)
    } else {
        0.0
    };
    (t, (d + rel.scale(t)).norm())
}

/// The velocity of following `plan` from `pose`: toward the first waypoint at the plan's
/// speed, slowing within 0.5 m (zero without waypoints).
pub fn plan_velocity(pose: Pose, plan: &Plan) -> Point {
    let Some(wp) = plan.waypoints.first() else {
        return Point::default();
    };
    let d = wp.point() - pose.point();
    let dist = d.norm();
    if dist < 0.01 {
        return Point::default();
    }
    d.scale(plan.speed.min(2.0 * dist) / dist)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_robots_approach_closest_at_the_meeting_time() {
        let (t, d) = closest_approach(
            Point::new(-1.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(-1.0, 0.0),
            5.0,
        );
        assert!((t - 1.0).abs() < 1e-12 && d < 1e-12);
    }

    #[test]
    fn diverging_robots_are_closest_now() {
        let (t, d) = closest_approach(
            Point::new(0.0, 0.0),
            Point::new(-1.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 0.0),
            5.0,
        );
        assert_eq!((t, d), (0.0, 1.0));
    }
}
