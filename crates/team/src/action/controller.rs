//! The action level of Fig. 2: a target pose to wheel speeds within the robot's limits.

use hymas_agents::{ActionLevel, MotionCommand, WheelSpeeds};
use hymas_geom::distance;
use hymas_sim::{Pose, WheelCommand};

use crate::action::DriveLimits;

/// The action level: drive to the target point (forwards or backwards) within the robot's
/// limits and the command's speed, then turn to the target heading.
pub struct SoccerController {
    /// The robot's limits.
    pub limits: DriveLimits,
}

/// Wheel commands for `target` at up to `speed` from `pose`.
pub fn drive_to(limits: &DriveLimits, pose: Pose, target: Pose, speed: f64) -> WheelCommand {
    let d = distance(target.position(), pose.position());
    let command = if d > 0.015 {
        limits.go_to(pose, target.position())
    } else {
        limits.turn_in_place(pose, target.theta)
    };
    let top = command.left.abs().max(command.right.abs());
    let speed = speed.max(0.05);
    if top > speed {
        WheelCommand::new(command.left * speed / top, command.right * speed / top)
    } else {
        command
    }
}

impl ActionLevel for SoccerController {
    fn wheels(&mut self, pose: Pose, command: &MotionCommand, _dt: f64) -> WheelSpeeds {
        let w = match *command {
            MotionCommand::Target {
                pose: target,
                speed,
            } => drive_to(&self.limits, pose, target, speed),
            MotionCommand::Velocity { v, omega } => self.limits.wheels(v, omega),
            MotionCommand::Stop => WheelCommand::STOP,
        };
        WheelSpeeds {
            left: w.left,
            right: w.right,
        }
    }
}
