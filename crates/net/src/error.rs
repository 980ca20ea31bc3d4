//! What can go wrong on the network side, in one sentence each.

/// A network error.
#[derive(Debug, thiserror::Error)]
pub enum NetError {
    /// An endpoint of the wrong form.
    #[error("endpoint {endpoint:?}: {reason}")]
    Endpoint {
        /// The endpoint as given.
        endpoint: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A team name that cannot be a key segment.
    #[error("team {0:?}: expected 1 to 32 letters, digits, '-' or '_'")]
    TeamName(String),
    /// A robot the team does not have.
    #[error("{0}")]
    NoSuchRobot(String),
    /// The team's configuration, as the team refuses it.
    #[error(transparent)]
    Team(#[from] hymas_team::TeamError),
    /// The agents' parameters, as the runtime refuses them.
    #[error(transparent)]
    Agents(#[from] hymas_agents::Error),
    /// A socket or file.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// A setting zenoh refused.
    #[error("network configuration: {0}")]
    Config(String),
    /// The session could not be opened.
    #[error("cannot open the zenoh session: {0}")]
    Open(String),
    /// A launch asked for what it cannot do (a fault, a work folder), in one sentence.
    #[error("{0}")]
    Fault(String),
    /// A process of a launch ended by itself with an error.
    #[error("{name} exited ({status}): {stderr}")]
    ProcessFailed {
        /// The process, like `blue/r2`.
        name: String,
        /// Its exit status.
        status: String,
        /// The last line of its standard error.
        stderr: String,
    },
    /// A certificate or key: missing, unreadable, of another team or agent, or out of date.
    #[error("{0}")]
    Certificate(String),
    /// This agent of the team is running already (or a process is of the wrong team).
    #[error("{0}")]
    Refused(String),
    /// A declaration (subscriber, token, queryable) failed.
    #[error("zenoh refused to declare {what}: {reason}")]
    Declare {
        /// What was declared.
        what: String,
        /// zenoh's reason.
        reason: String,
    },
}

/// A result with a [`NetError`].
pub type Result<T> = std::result::Result<T, NetError>;
