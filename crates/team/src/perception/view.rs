//! What a team knows of the game at one control step: the world model's estimates seen
//! from one side, the score and the clock. The match writes it between cycles; the master's
//! benefit model, the reasoning policies and planners read it during a cycle.

use std::sync::{Arc, RwLock};

use hymas_sim::{FieldGeometry, Pose, Side, Team};

use crate::action::DriveLimits;
use crate::perception::{BallPath, RobotEstimate};

/// One robot of the team, as the world model and its own telemetry see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mate {
    /// Its number in the team.
    pub number: u8,
    /// Filtered state.
    pub estimate: RobotEstimate,
    /// What its motors can do.
    pub limits: DriveLimits,
    /// Battery charge in [0, 1] (the robot's own telemetry).
    pub battery: f64,
    /// Whether it is switched on.
    pub powered: bool,
}

/// The game from one team's side.
#[derive(Debug, Clone, PartialEq)]
pub struct GameView {
    /// Simulated time (s).
    pub time: f64,
    /// Seconds left in the match.
    pub time_left: f64,
    /// The field.
    pub field: FieldGeometry,
    /// Ball radius (m).
    pub ball_radius: f64,
    /// The team.
    pub team: Team,
    /// The goal it defends.
    pub defends: Side,
    /// The filtered ball, once seen.
    pub ball: Option<BallPath>,
    /// The team's robots.
    pub mates: Vec<Mate>,
    /// The opponents' filtered poses.
    pub opponents: Vec<Pose>,
    /// Goals scored and conceded.
    pub score: (u32, u32),
}

/// A view the match writes and the agents read; written only between cycles.
pub type SharedView = Arc<RwLock<GameView>>;

impl GameView {
    /// An empty view of `field` for `team` defending `defends`.
    pub fn new(field: FieldGeometry, ball_radius: f64, team: Team, defends: Side) -> Self {
        Self {
            time: 0.0,
            time_left: 0.0,
            field,
            ball_radius,
            team,
            defends,
            ball: None,
            mates: Vec::new(),
            opponents: Vec::new(),
            score: (0, 0),
        }
    }

    /// +1 when the team attacks toward +x, -1 otherwise.
    pub fn attack_sign(&self) -> f64 {
        -self.defends.sign()
    }

    /// The centre of the goal the team defends.
    pub fn own_goal(&self) -> [f64; 2] {
        self.field.goal_center(self.defends)
    }

    /// The centre of the goal it attacks.
    pub fn their_goal(&self) -> [f64; 2] {
        self.field.goal_center(self.defends.opposite())
    }

    /// The ball's filtered position (the centre spot before it is seen).
    pub fn ball_position(&self) -> [f64; 2] {
        self.ball.map_or([0.0, 0.0], |b| b.position)
    }

    /// Robot `number` of the team.
    pub fn mate(&self, number: u8) -> Option<&Mate> {
        self.mates.iter().find(|m| m.number == number)
    }

    /// A read lock that survives a poisoned lock (a panicking reader cannot corrupt it).
    pub fn read(shared: &SharedView) -> std::sync::RwLockReadGuard<'_, GameView> {
        shared
            .read()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}
