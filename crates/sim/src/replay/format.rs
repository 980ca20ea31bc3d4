//! What a replay holds: its header, its frames with the team's annotations, its format
//! version, and what goes wrong reading or writing one.

use serde::{Deserialize, Serialize};

use crate::field::{FieldGeometry, League, Side};
use crate::lineup::Lineup;
use crate::player::PlayerId;
use crate::referee::RefereeEvent;
use crate::state::WorldState;
use crate::vision::VisionFrame;

/// The replay format this build writes and reads.
pub const REPLAY_FORMAT_VERSION: u32 = 1;

/// The first line of a replay.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayHeader {
    /// Always [`REPLAY_FORMAT_VERSION`] when written by this build.
    pub format_version: u32,
    /// The program that wrote it, e.g. `hymas 0.1.0`.
    pub program: String,
    /// What was recorded, in words (e.g. `match hymas vs simple, seed 3`).
    pub title: String,
    /// The league played.
    pub league: League,
    /// The field played on.
    pub field: FieldGeometry,
    /// The robot types of both teams at the start.
    pub lineup: Lineup,
    /// The goal blue defended at the start.
    pub blue_defends: Side,
    /// Control steps per second; one frame per step.
    pub control_hz: f64,
    /// The seed of the run.
    pub seed: u64,
}

/// What the team was doing at one step, for drawing over the field.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Annotations {
    /// Each robot's current role.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub roles: Vec<RoleLabel>,
    /// Each robot's planned path.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub paths: Vec<PlannedPath>,
    /// Short notes on decisions taken this step (a negotiation, a strategy change, a
    /// chosen shooting angle).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// A robot's role.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoleLabel {
    /// The robot.
    pub robot: PlayerId,
    /// Its role's name.
    pub role: String,
}

/// A robot's planned path: the points it means to pass, in order (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedPath {
    /// The robot.
    pub robot: PlayerId,
    /// The points.
    pub points: Vec<[f64; 2]>,
}

/// One recorded control step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayFrame {
    /// The true state after the step.
    pub state: WorldState,
    /// The camera frame, when it was not lost.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vision: Option<VisionFrame>,
    /// The referee's events of the step.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<RefereeEvent>,
    /// What the team was doing.
    #[serde(default)]
    pub annotations: Annotations,
}

/// A replay that could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The file could not be read or written.
    #[error("replay: {0}")]
    Io(#[from] std::io::Error),
    /// A line is not what the format says.
    #[error("replay line {line}: {message}")]
    Malformed {
        /// The line's number, from 1.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// The file is of another format version.
    #[error("replay format version {found} is not the {REPLAY_FORMAT_VERSION} this hymas reads")]
    Version {
        /// The version in the file.
        found: u32,
    },
}
