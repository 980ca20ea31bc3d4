//! The viewer's errors. Each becomes a JSON error with an HTTP status, never a crash.

/// Everything that can go wrong serving the viewer.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// The page asked for something malformed (a bad setting, a bad failure list).
    #[error("{0}")]
    BadRequest(String),
    /// A replay file could not be read or is not in the replay format.
    #[error("{0}")]
    Replay(#[from] hymas_sim::ReplayError),
    /// The simulator refused (an unknown robot, a bad team size).
    #[error("{0}")]
    Sim(#[from] hymas_sim::SimError),
    /// The experiment store failed, or has no such experiment or trial.
    #[error("{0}")]
    Lab(#[from] hymas_lab::LabError),
    /// The server was started without a database, so there is nothing to list.
    #[error("no database: start the server with `hymas serve --db FILE`")]
    NoDatabase,
    /// A file the page named could not be opened.
    #[error("cannot open {path}: {source}")]
    Io {
        /// The path as given.
        path: String,
        /// What the system said.
        source: std::io::Error,
    },
    /// The server could not bind or serve.
    #[error("server: {0}")]
    Server(std::io::Error),
}

/// The viewer's result type.
pub type Result<T> = std::result::Result<T, ViewerError>;
