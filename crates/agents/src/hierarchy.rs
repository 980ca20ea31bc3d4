//! The decision hierarchy of Fig. 2: sensor level -> decision level -> planning level ->
//! action level, one small trait per level. A reasoning agent holds the first three, an
//! actuator agent the fourth; a team plugs its own implementations in.

use hymas_geom::{Point, Pose};
use serde::{Deserialize, Serialize};

use crate::knowledge::DynamicKnowledge;
use crate::message::{Claim, Experience, ModelUpdate, MotionCommand};
use crate::percept::Percept;
use crate::wheels::WheelSpeeds;

/// Sensor level: turns the raw percept into the robot's view (filtering, prediction).
pub trait SensorLevel: Send {
    /// Writes the filtered view of `raw` into `view`.
    fn perceive(&mut self, raw: &Percept, view: &mut Percept);
}

/// Decision level, the reasoning policy: from the dynamic knowledge (role, stage,
/// objectives) to a skill and its target.
pub trait DecisionLevel: Send {
    /// The decision for this deliberation.
    fn decide(&mut self, knowledge: &DynamicKnowledge) -> Decision;

    /// Takes in a model the master learned (a policy that does not learn ignores it).
    fn learn(&mut self, _model: &ModelUpdate) {}

    /// What it experienced since the last call, for the master's learning.
    fn take_experience(&mut self) -> Vec<Experience> {
        Vec::new()
    }
}

/// Planning level, the path planner: a path from the robot's pose to the decision's target
/// that stays out of the `keep_out` regions.
pub trait PlanningLevel: Send {
    /// Writes the plan into `plan` (cleared first by the caller).
    fn plan(&mut self, from: Pose, decision: &Decision, keep_out: &[KeepOut], plan: &mut Plan);
}

/// Action level, the wheel controller: a motion command to wheel speeds (before saturation
/// and reflexes, which the actuator agent applies).
pub trait ActionLevel: Send {
    /// Wheel speeds to follow `command` from `pose` over the next `dt` seconds.
    fn wheels(&mut self, pose: Pose, command: &MotionCommand, dt: f64) -> WheelSpeeds;
}

/// A sensor level that passes the percept through unchanged.
#[derive(Debug, Clone, Copy, Default)]
pub struct PassThrough;

impl SensorLevel for PassThrough {
    fn perceive(&mut self, raw: &Percept, view: &mut Percept) {
        view.clone_from(raw);
    }
}

/// What the decision level chose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// The skill, by name (`"go_to"`, `"hold"`, `"shoot"`...).
    pub skill: String,
    /// The skill's target pose.
    pub target: Pose,
    /// Speed limit, m/s.
    pub speed: f64,
    /// The stage of the role now reached.
    pub stage: usize,
    /// What the robot claims if its path conflicts with a teammate's.
    pub claim: Claim,
}

/// A region a path must avoid: every point within `radius` of the segment `a`-`b` (a
/// capsule; `a == b` is a disc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KeepOut {
    /// One end of the segment.
    pub a: Point,
    /// The other end.
    pub b: Point,
    /// Clearance, metres.
    pub radius: f64,
}

impl KeepOut {
    /// How far `p` is outside the region (negative inside).
    pub fn clearance(&self, p: Point) -> f64 {
        p.distance_to_segment(self.a, self.b) - self.radius
    }
}

/// A path: waypoints to visit in order at up to `speed`. No waypoints means stand still.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Waypoints, the first one next.
    pub waypoints: Vec<Pose>,
    /// Speed limit, m/s.
    pub speed: f64,
}
