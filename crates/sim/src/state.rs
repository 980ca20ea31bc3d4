//! The true state of the world, as the physics holds it.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::robot::{RobotCondition, WheelCommand};

/// A team colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Team {
    /// The blue team.
    Blue,
    /// The yellow team.
    Yellow,
}

impl Team {
    /// The other team.
    pub fn opponent(self) -> Team {
        match self {
            Team::Blue => Team::Yellow,
            Team::Yellow => Team::Blue,
        }
    }
}

impl fmt::Display for Team {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Team::Blue => "blue",
            Team::Yellow => "yellow",
        })
    }
}

/// A robot: its team and its number in the team, counting from 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RobotId {
    /// The robot's team.
    pub team: Team,
    /// Its number in the team, from 0.
    pub number: u8,
}

impl RobotId {
    /// Robot `number` of `team`.
    pub fn new(team: Team, number: u8) -> Self {
        Self { team, number }
    }
}

impl fmt::Display for RobotId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.team, self.number)
    }
}

/// A position and heading: metres, and radians counter-clockwise from +x.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading (rad), in (-pi, pi].
    pub theta: f64,
}

impl Pose {
    /// A pose from its parts.
    pub fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// The position part.
    pub fn position(&self) -> [f64; 2] {
        [self.x, self.y]
    }
}

/// One robot's true state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// Which robot.
    pub id: RobotId,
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
    pub fn robot(&self, id: RobotId) -> Option<&RobotState> {
        self.robots.iter().find(|r| r.id == id)
    }
}

/// Wraps an angle into (-pi, pi].
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_stays_in_half_open_range() {
        use std::f64::consts::PI;
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(0.1 - 4.0 * PI) - 0.1).abs() < 1e-12);
    }
}
