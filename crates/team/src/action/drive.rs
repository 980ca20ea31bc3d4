//! Wheel control for a differential-drive robot: targets in, saturated wheel speeds out.

use hymas_sim::{Pose, RobotType, WheelCommand, wrap_angle};
use serde::{Deserialize, Serialize};

/// What a robot's wheels can do, and the gains that steer it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DriveLimits {
    /// Top wheel rim speed (m/s).
    pub max_wheel_speed: f64,
    /// Top wheel rim acceleration (m/s^2).
    pub max_wheel_acceleration: f64,
    /// Distance between the wheels (m).
    pub track_width: f64,
    /// Turn rate per radian of heading error (1/s).
    pub heading_gain: f64,
}

impl DriveLimits {
    /// The limits of a robot of type `robot_type`.
    pub fn of(robot_type: &RobotType) -> Self {
        Self {
            max_wheel_speed: robot_type.max_wheel_speed,
            max_wheel_acceleration: robot_type.max_wheel_acceleration,
            track_width: robot_type.track_width,
            heading_gain: 12.0,
        }
    }

    /// The fastest turn in place (rad/s).
    pub fn max_turn_rate(&self) -> f64 {
        2.0 * self.max_wheel_speed / self.track_width
    }

    /// Wheel speeds for `forward` speed (m/s) and `turn` rate (rad/s), scaled down together
    /// so neither wheel exceeds its top speed and the path's curvature is kept.
    pub fn wheels(&self, forward: f64, turn: f64) -> WheelCommand {
        let spin = turn * self.track_width / 2.0;
        let (left, right) = (forward - spin, forward + spin);
        let scale = (left.abs().max(right.abs()) / self.max_wheel_speed).max(1.0);
        WheelCommand::new(left / scale, right / scale)
    }

    /// Turns on the spot toward `heading`.
    pub fn turn_in_place(&self, pose: Pose, heading: f64) -> WheelCommand {
        let error = wrap_angle(heading - pose.theta);
        self.wheels(0.0, self.turn_rate(error))
    }

    /// Drives at `speed` (negative: backwards) while steering onto `heading`.
    pub fn hold_heading(&self, pose: Pose, heading: f64, speed: f64) -> WheelCommand {
        let error = wrap_angle(heading - pose.theta);
        self.wheels(speed, self.turn_rate(error))
    }

    /// Drives to `point` and stops there, forwards or backwards, whichever faces it better;
    /// slows down so it can stop in time.
    pub fn go_to(&self, pose: Pose, point: [f64; 2]) -> WheelCommand {
        let (dx, dy) = (point[0] - pose.x, point[1] - pose.y);
        let distance = dx.hypot(dy);
        if distance < 0.005 {
            return WheelCommand::STOP;
        }
        let error = wrap_angle(dy.atan2(dx) - pose.theta);
        let (error, direction) = if error.abs() > std::f64::consts::FRAC_PI_2 {
            (wrap_angle(error + std::f64::consts::PI), -1.0)
        } else {
            (error, 1.0)
        };
        let braking = (2.0 * self.max_wheel_acceleration * distance).sqrt();
        let speed = self.max_wheel_speed.min(braking) * error.cos().max(0.0).powi(2);
        self.wheels(direction * speed, self.turn_rate(error))
    }

    fn turn_rate(&self, error: f64) -> f64 {
        let top = self.max_turn_rate();
        (self.heading_gain * error).clamp(-top, top)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> DriveLimits {
        DriveLimits::of(&RobotType::default())
    }

    #[test]
    fn wheels_never_exceed_top_speed_and_keep_the_curvature() {
        let l = limits();
        let command = l.wheels(1.0, 20.0);
        assert!(command.left.abs() <= l.max_wheel_speed + 1e-12);
        assert!(command.right.abs() <= l.max_wheel_speed + 1e-12);
        let curvature =
            (command.right - command.left) / l.track_width / ((command.left + command.right) / 2.0);
        assert!((curvature - 20.0).abs() < 1e-9);
    }

    #[test]
    fn go_to_drives_backwards_to_a_point_behind() {
        let command = limits().go_to(Pose::new(0.0, 0.0, 0.0), [-0.5, 0.0]);
        assert!(command.left < 0.0 && command.right < 0.0, "{command:?}");
        let ahead = limits().go_to(Pose::new(0.0, 0.0, 0.0), [0.5, 0.0]);
        assert!(ahead.left > 0.0 && (ahead.left - ahead.right).abs() < 1e-12);
    }
}
