//! What a robot senses in one cycle: the sensor level's input.

use hymas_geom::{Point, Pose};
use serde::{Deserialize, Serialize};

use crate::id::RobotId;

/// What a robot senses in one cycle (the sensor level's input): its pose and the nearby
/// things it could touch.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Percept {
    /// The robot's pose.
    pub pose: Pose,
    /// Obstacles within sensing range.
    pub contacts: Vec<Contact>,
}

/// An obstacle near a robot: a wall's nearest point (radius 0) or another robot's centre
/// and radius.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// World-frame point, metres.
    pub point: Point,
    /// Radius around `point`, metres.
    pub radius: f64,
    /// What it is.
    pub kind: ContactKind,
}

/// The kind of an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactKind {
    /// A wall or other fixed obstacle.
    Wall,
    /// Another robot.
    Robot(RobotId),
}
