//! Reasoning <-> actuator: motion commands down, actuator status up.

use hymas_geom::Pose;
use serde::{Deserialize, Serialize};

use crate::wheels::WheelSpeeds;

/// What the actuator is to do until told otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionCommand {
    /// Drive to `pose` at up to `speed` m/s.
    Target {
        /// The target pose.
        pose: Pose,
        /// Speed limit, m/s.
        speed: f64,
    },
    /// Drive at forward speed `v` (m/s) and turn rate `omega` (rad/s).
    Velocity {
        /// Forward speed, m/s.
        v: f64,
        /// Turn rate, rad/s.
        omega: f64,
    },
    /// Stand still.
    Stop,
}

/// From a reasoning agent to its actuator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReasoningToActuator {
    /// The command to execute (kept until the next one).
    Command(MotionCommand),
}

/// From an actuator to its reasoning agent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorToReasoning {
    /// Sent when a reflex starts or ends: what the wheels do and which reflex overrides
    /// the command, if any.
    Status {
        /// Wheel speeds sent to the motors.
        wheels: WheelSpeeds,
        /// The reflex in force (`"stop_before_wall"`, `"stop_before_robot"`), if any.
        reflex: Option<String>,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::Wire;

    #[test]
    fn commands_and_status_round_trip() {
        let c = ReasoningToActuator::Command(MotionCommand::Velocity {
            v: 0.5,
            omega: -1.0,
        });
        assert_eq!(ReasoningToActuator::decode(&c.encode()).unwrap(), c);
        let s = ActuatorToReasoning::Status {
            wheels: WheelSpeeds::ZERO,
            reflex: Some("stop_before_wall".into()),
        };
        assert_eq!(ActuatorToReasoning::decode(&s.encode()).unwrap(), s);
    }
}
