//! Reasoning <-> actuator: motion commands down, actuator status up.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::geometry::{Pose, WheelSpeeds};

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

/// Reasoning to actuator, as bytes.
pub fn encode_to_actuator(message: &ReasoningToActuator) -> Vec<u8> {
    super::encode_json(message)
}

/// Reasoning to actuator, from bytes.
pub fn decode_to_actuator(bytes: &[u8]) -> Result<ReasoningToActuator> {
    super::decode_json(bytes, "reasoning-to-actuator message")
}

/// Actuator to reasoning, as bytes.
pub fn encode_to_reasoning(message: &ActuatorToReasoning) -> Vec<u8> {
    super::encode_json(message)
}

/// Actuator to reasoning, from bytes.
pub fn decode_to_reasoning(bytes: &[u8]) -> Result<ActuatorToReasoning> {
    super::decode_json(bytes, "actuator-to-reasoning message")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_and_status_round_trip() {
        let c = ReasoningToActuator::Command(MotionCommand::Velocity {
            v: 0.5,
            omega: -1.0,
        });
        assert_eq!(decode_to_actuator(&encode_to_actuator(&c)).unwrap(), c);
        let s = ActuatorToReasoning::Status {
            wheels: WheelSpeeds::ZERO,
            reflex: Some("stop_before_wall".into()),
        };
        assert_eq!(decode_to_reasoning(&encode_to_reasoning(&s)).unwrap(), s);
    }
}
