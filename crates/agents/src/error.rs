//! Typed errors of the multi-agent runtime. Configuration errors (rules files, parameters)
//! are raised when a thing is built, before any cycle runs.

/// Everything that can go wrong in `hymas-agents`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Bytes did not decode as the expected message.
    #[error("could not decode {what}: {reason}")]
    Decode {
        /// The message type expected.
        what: &'static str,
        /// The decoder's explanation.
        reason: String,
    },
    /// A rules file is not TOML of the documented shape.
    #[error("rules file: {0}")]
    RulesSyntax(String),
    /// A rules file is well-formed TOML but refers to something that does not exist or
    /// breaks a constraint (an unknown strategy or task, an empty strategy list).
    #[error("rules file: {place}: {reason}")]
    RulesMeaning {
        /// Where (`rule[2] ("few robots").action`).
        place: String,
        /// What is wrong.
        reason: String,
    },
    /// A parameter is NaN, infinite or out of its accepted range.
    #[error("{field}: {value} is not accepted; expected {expected}")]
    Parameter {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range, in words.
        expected: &'static str,
    },
    /// Two agents with the same address were added to a runtime.
    #[error("agent {0} is added twice")]
    DuplicateAgent(String),
    /// The role-assignment crate refused the team's problem.
    #[error("role assignment: {0}")]
    Roles(#[from] hymas_roles::Error),
    /// The lockstep runtime's worker threads could not be started.
    #[error("thread pool: {0}")]
    ThreadPool(String),
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
