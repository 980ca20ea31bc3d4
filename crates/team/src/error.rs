//! Errors of the team and its matches.

/// Everything that can go wrong setting up or playing a match.
#[derive(Debug, thiserror::Error)]
pub enum TeamError {
    /// A match or team parameter is out of range.
    #[error("{field}: {message}")]
    Parameter {
        /// The flag or config key.
        field: String,
        /// What is wrong and what is accepted.
        message: String,
    },
    /// The soccer knowledge (roles, rules) is inconsistent.
    #[error("team knowledge: {0}")]
    Knowledge(String),
    /// The simulator refused something.
    #[error(transparent)]
    Sim(#[from] hymas_sim::SimError),
    /// The agents' runtime refused something.
    #[error(transparent)]
    Agents(#[from] hymas_agents::Error),
    /// The role model refused something.
    #[error(transparent)]
    Roles(#[from] hymas_roles::Error),
    /// A replay could not be written.
    #[error(transparent)]
    Replay(#[from] hymas_sim::ReplayError),
}

/// The team's result type.
pub type Result<T> = std::result::Result<T, TeamError>;

/// An out-of-range parameter error.
pub(crate) fn parameter(field: &str, message: impl Into<String>) -> TeamError {
    TeamError::Parameter {
        field: field.to_owned(),
        message: message.into(),
    }
}
