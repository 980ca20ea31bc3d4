//! Errors of the simulator.

use crate::player::PlayerId;

/// A configuration value that is out of range, named by its full key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("config key `{key}`: {message}")]
pub struct ConfigError {
    /// The dotted key, e.g. `sim.ball.radius`.
    pub key: String,
    /// What is wrong and what is accepted.
    pub message: String,
}

/// Everything that can go wrong building or stepping a world.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The configuration has a bad value.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A lineup names a robot type the configuration does not define.
    #[error("unknown robot type `{0}` (define it under [sim.robot_types])")]
    UnknownRobotType(String),
    /// A team has more robots than the field can hold in its formation.
    #[error("team size {size} is outside the accepted range 0 to {max}")]
    TeamSize {
        /// The size asked for.
        size: usize,
        /// The largest accepted.
        max: usize,
    },
    /// A command or scenario call names a robot that is not on the field.
    #[error("no robot {0} on the field")]
    UnknownRobot(PlayerId),
    /// The same robot is commanded twice in one step.
    #[error("robot {0} is commanded twice in one step")]
    DuplicateCommand(PlayerId),
    /// A number given to the world is NaN or infinite.
    #[error("{what} must be a finite number, got {value}")]
    NotFinite {
        /// What the number was for.
        what: String,
        /// The value given.
        value: f64,
    },
    /// A placement puts a body outside the field or its goals.
    #[error("{what} at ({x}, {y}) is outside the field")]
    OutsideField {
        /// What was placed.
        what: String,
        /// x of the placement (m).
        x: f64,
        /// y of the placement (m).
        y: f64,
    },
    /// A fault parameter is out of range.
    #[error("{0}")]
    BadFault(String),
}

/// The simulator's result type.
pub type Result<T> = std::result::Result<T, SimError>;
