//! Interception: the best point of the ball's predicted path a robot can reach in time.

use hymas_geom::{distance, heading_to};
use hymas_sim::{Pose, wrap_angle};

use crate::action::DriveLimits;
use crate::perception::BallPath;

/// Where a robot should go to meet the ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interception {
    /// The point on the ball's path (m).
    pub point: [f64; 2],
    /// When the ball gets there (s from now).
    pub ball_time: f64,
    /// How long the robot needs to get there (s).
    pub robot_time: f64,
}

impl Interception {
    /// Whether the robot gets there first.
    pub fn in_time(&self) -> bool {
        self.robot_time <= self.ball_time
    }
}

/// The time a robot at rest at `pose` needs to bring its edge within `reach` of `point`:
/// turn on the spot to face it (either end first) at its top turn rate, then a
/// trapezoidal speed profile over the distance.
pub fn time_to_reach(pose: Pose, point: [f64; 2], reach: f64, limits: &DriveLimits) -> f64 {
    match drive_time(distance(point, pose.position()), reach, limits) {
        None => 0.0,
        Some(drive) => turn_time(heading_to(pose.position(), point), pose.theta, limits) + drive,
    }
}

/// The drive of [`time_to_reach`] to a point `distance` (m) away, centre to point: `None`
/// when the robot is within `reach` already (it needs no time, and no turn).
pub fn drive_time(distance: f64, reach: f64, limits: &DriveLimits) -> Option<f64> {
    let distance = (distance - reach).max(0.0);
    if distance == 0.0 {
        return None;
    }
    let (v, a) = (limits.max_wheel_speed, limits.max_wheel_acceleration);
    let ramp = v * v / a;
    Some(if distance < ramp {
        2.0 * (distance / a).sqrt()
    } else {
        (distance - ramp) / v + 2.0 * v / a
    })
}

/// How fast [`drive_time`] grows with the distance (s/m) at `distance`: the most it grows
/// per metre anywhere farther, as the drive is concave in the distance. Infinite within
/// reach.
pub fn drive_slope(distance: f64, reach: f64, limits: &DriveLimits) -> f64 {
    let distance = (distance - reach).max(0.0);
    let (v, a) = (limits.max_wheel_speed, limits.max_wheel_acceleration);
    if distance < v * v / a {
        1.0 / (a * distance).sqrt()
    } else {
        1.0 / v
    }
}

/// The turn of [`time_to_reach`]: a robot facing `theta` turns on the spot to face
/// `bearing`, either end first.
pub fn turn_time(bearing: f64, theta: f64, limits: &DriveLimits) -> f64 {
    let error = wrap_angle(bearing - theta).abs();
    error.min(std::f64::consts::PI - error) / limits.max_turn_rate()
}

/// The earliest point of `path`, within `horizon` seconds, that a robot at `pose` reaches
/// before the ball; when none is, the point it misses by the least time.
pub fn intercept_point(
    pose: Pose,
    path: &BallPath,
    reach: f64,
    horizon: f64,
    limits: &DriveLimits,
) -> Interception {
    const STEP: f64 = 1.0 / 120.0;
    let end = horizon.min(path.stop_time()).max(0.0);
    let positions = path.positions();
    let lateness = |c: &Interception| c.robot_time - c.ball_time;
    let mut best: Option<Interception> = None;
    let mut t = 0.0;
    loop {
        let point = positions.at(t);
        let drive = drive_time(distance(point, pose.position()), reach, limits);
        // The turn only adds to the drive: where the drive alone is late and no earlier
        // than the best so far, so is the whole, and the bearing (an atan2) is not needed.
        let hopeless =
            drive.is_some_and(|drive| drive > t && best.is_some_and(|b| drive - t >= lateness(&b)));
        if !hopeless {
            let robot_time = drive.map_or(0.0, |drive| {
                turn_time(heading_to(pose.position(), point), pose.theta, limits) + drive
            });
            let candidate = Interception {
                point,
                ball_time: t,
                robot_time,
            };
            if candidate.in_time() {
                return candidate;
            }
            if best.is_none_or(|b| lateness(&candidate) < lateness(&b)) {
                best = Some(candidate);
            }
        }
        if t >= end {
            break;
        }
        t = (t + STEP).min(end);
    }
    best.expect("the loop runs at least once")
}

#[cfg(test)]
mod tests {
    use super::*;
    use hymas_sim::RobotType;

    #[test]
    fn a_robot_on_the_path_meets_the_ball_at_once_and_a_far_one_later() {
        let limits = DriveLimits::of(&RobotType::default());
        let path = BallPath::new([0.0, 0.0], [1.0, 0.0], 0.5);
        let on_path = intercept_point(Pose::new(0.5, 0.02, 0.0), &path, 0.06, 2.0, &limits);
        assert!(on_path.in_time() && on_path.point[0] > 0.0 && on_path.point[0] < 0.5);
        let aside = intercept_point(Pose::new(0.5, 0.4, 0.0), &path, 0.06, 2.0, &limits);
        assert!(aside.in_time());
        assert!(aside.ball_time > on_path.ball_time);
        let hopeless = intercept_point(Pose::new(-1.0, 0.8, 0.0), &path, 0.06, 1.0, &limits);
        assert!(!hopeless.in_time());
    }

    /// `intercept_point` as it was written first: every step's time in full.
    fn plain_intercept_point(
        pose: Pose,
        path: &BallPath,
        reach: f64,
        horizon: f64,
        limits: &DriveLimits,
    ) -> Interception {
        let end = horizon.min(path.stop_time()).max(0.0);
        let mut best: Option<Interception> = None;
        let mut t = 0.0;
        loop {
            let point = path.position_at(t);
            let candidate = Interception {
                point,
                ball_time: t,
                robot_time: time_to_reach(pose, point, reach, limits),
            };
            if candidate.in_time() {
                return candidate;
            }
            let lateness = |c: &Interception| c.robot_time - c.ball_time;
            if best.is_none_or(|b| lateness(&candidate) < lateness(&b)) {
                best = Some(candidate);
            }
            if t >= end {
                break;
            }
            t = (t + 1.0 / 120.0).min(end);
        }
        best.unwrap()
    }

    #[test]
    fn skipping_the_bearing_where_the_drive_alone_is_too_late_changes_no_bit() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let limits = DriveLimits::of(&RobotType::default());
        let mut late = 0;
        for _ in 0..3000 {
            let mut draw = |low: f64, high: f64| low + (high - low) * rng.random::<f64>();
            let pose = Pose::new(draw(-1.1, 1.1), draw(-0.9, 0.9), draw(-3.2, 3.2));
            let path = BallPath::new(
                [draw(-1.1, 1.1), draw(-0.9, 0.9)],
                [draw(-3.0, 3.0), draw(-3.0, 3.0)],
                draw(0.0, 1.0),
            );
            let (reach, horizon) = (draw(0.0, 0.1), draw(0.0, 3.0));
            let fast = intercept_point(pose, &path, reach, horizon, &limits);
            let plain = plain_intercept_point(pose, &path, reach, horizon, &limits);
            let bits = |i: Interception| {
                [i.point[0], i.point[1], i.ball_time, i.robot_time].map(f64::to_bits)
            };
            assert_eq!(bits(fast), bits(plain), "{pose:?} {path:?}");
            late += usize::from(!fast.in_time());
        }
        // Both kinds of answer were checked.
        assert!(late > 300 && late < 2700, "{late} of 3000 late");
    }

    #[test]
    fn time_to_reach_grows_with_distance_and_turning() {
        let limits = DriveLimits::of(&RobotType::default());
        let pose = Pose::new(0.0, 0.0, 0.0);
        let near = time_to_reach(pose, [0.2, 0.0], 0.0, &limits);
        let far = time_to_reach(pose, [0.8, 0.0], 0.0, &limits);
        let sideways = time_to_reach(pose, [0.0, 0.8], 0.0, &limits);
        let behind = time_to_reach(pose, [-0.8, 0.0], 0.0, &limits);
        assert!(near < far && far < sideways);
        assert!(
            (behind - far).abs() < 1e-12,
            "drives backwards without turning"
        );
    }
}
