//! The true state of the world, as the physics holds it.

use hymas_geom::Pose;
use serde::{Deserialize, Serialize};

use crate::player::PlayerId;
use crate::robot::{RobotCondition, WheelCommand};

/// One robot's true state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// Which robot.
    pub id: PlayerId,
    /// The name of its robot type.
    pub robot_type: String,
    /// Where it is and where it faces.
    pub pose: Pose,
    /// Linear velocity (m/s).
    pub velocity: [f64; 2],
    /// Angular velocity (rad/s).
    pub angular_velocity: f64,
    /// The wheel command in force.
    pub command: WheelCommand,
    /// The wheels' actual rim speeds after the motor model (m/s).
    pub wheel_speeds: WheelCommand,
    /// Battery, faults and power.
    pub condition: RobotCondition,
}

/// The ball's true state.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BallState {
    /// Centre (m).
    pub position: [f64; 2],
    /// Velocity (m/s).
    pub velocity: [f64; 2],
}

/// The whole world's true state at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldState {
    /// Control steps taken since the world was built.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// The ball.
    pub ball: BallState,
    /// Every robot on the field, blue first, each team by number.
    pub robots: Vec<RobotState>,
}

impl WorldState {
    /// The state of robot `id`, if it is on the field.
    pub fn robot(&self, id: PlayerId) -> Option<&RobotState> {
        self.robots.iter().find(|r| r.id == id)
    }
}
