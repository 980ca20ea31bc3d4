//! What a task can refuse.

use thiserror::Error;

/// A task's error.
#[derive(Debug, Error)]
pub enum GymError {
    /// The simulator refused.
    #[error(transparent)]
    Sim(#[from] hymas_sim::SimError),
    /// The match layer refused.
    #[error(transparent)]
    Team(#[from] hymas_team::TeamError),
    /// The shooting protocol refused.
    #[error(transparent)]
    Lab(#[from] hymas_lab::LabError),
    /// An action that is not one.
    #[error("action {index} is {value}: actions must be finite numbers")]
    NotAnAction {
        /// Which of the action's values.
        index: usize,
        /// What it was.
        value: f64,
    },
    /// A parameter or argument that cannot be, with why.
    #[error("{0}")]
    Invalid(String),
    /// `step` after the episode ended, before `reset`.
    #[error("the episode is over ({0}): call reset before step")]
    EpisodeOver(&'static str),
}

/// A task's result.
pub type Result<T> = std::result::Result<T, GymError>;
