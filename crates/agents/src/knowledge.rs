//! A robot's dynamic knowledge base: what its reasoning agent knows now, which the
//! decision level reads.

use hymas_geom::Pose;
use serde::Serialize;

use crate::id::RobotId;
use crate::percept::Percept;

/// The robot's dynamic knowledge base, which the decision level reads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicKnowledge {
    /// The robot.
    pub robot: RobotId,
    /// The clock, seconds.
    pub time: f64,
    /// The robot's pose, after the sensor level.
    pub pose: Pose,
    /// The sensor level's view.
    pub percept: Percept,
    /// Health in [0, 1].
    pub health: f64,
    /// Own ability matrices A_r, by task name (sent when joining).
    pub abilities: Vec<(String, Vec<Vec<f64>>)>,
    /// The role given by the master.
    pub role: Option<String>,
    /// The stage reached in the role.
    pub stage: usize,
    /// The strategy the master announced.
    pub strategy: Option<String>,
    /// Objectives of its own (targets to reach when it has no role, say).
    pub objectives: Vec<Pose>,
    /// The reflex the actuator reports, if any.
    pub reflex: Option<String>,
    /// The version of the last model the master shared, if any.
    pub model_version: Option<u32>,
}

impl DynamicKnowledge {
    /// What robot `robot` knows before its first cycle: full health, no role.
    pub fn new(robot: RobotId) -> Self {
        Self {
            robot,
            time: 0.0,
            pose: Pose::default(),
            percept: Percept::default(),
            health: 1.0,
            abilities: Vec::new(),
            role: None,
            stage: 0,
            strategy: None,
            objectives: Vec::new(),
            reflex: None,
            model_version: None,
        }
    }
}
