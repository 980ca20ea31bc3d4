//! The viewer's errors. Each becomes a JSON error with an HTTP status, never a crash, and
//! none quotes a file the server read.

/// Everything that can go wrong serving the viewer.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// The page asked for something malformed (a bad setting, a bad failure list).
    #[error("{0}")]
    BadRequest(String),
    /// The request was addressed to a host name this server does not answer to: a page
    /// elsewhere reaching it through DNS rebinding, or a tunnel not yet allowed.
    #[error(
        "this viewer answers to {allowed}, not to the host this request named (add a name \
         with `hymas serve --allow-host NAME`)"
    )]
    WrongHost {
        /// The host names it answers to.
        allowed: String,
    },
    /// A page of another origin tried to open the live connection or send a request.
    #[error("only the viewer's own page may do this: the request came from another origin")]
    WrongOrigin,
    /// A request that opens a file or starts work came without the page's token.
    #[error(
        "this request needs the viewer's token (the X-Hymas-Token header, or `token` in a \
         live command), which only the viewer's own page has"
    )]
    MissingToken,
    /// A replay named by path is not a file under the replays folder: missing, or outside
    /// it (one error for both, so it tells nothing about files outside).
    #[error("no replay file {path} under the replays folder {root}")]
    NoSuchReplay {
        /// The path as given.
        path: String,
        /// The replays folder.
        root: String,
    },
    /// A replay named by path is a FIFO, a device or a folder.
    #[error("{path} is not a regular file: a replay is a file, not a FIFO, device or folder")]
    NotAFile {
        /// The path as given.
        path: String,
    },
    /// A replay is larger than the server takes.
    #[error("{what} is larger than the {limit} bytes a replay may have here")]
    TooLarge {
        /// The file, or `the upload`.
        what: String,
        /// The limit (bytes).
        limit: u64,
    },
    /// Too many replays are being opened at once.
    #[error("the viewer is already opening {0} replays; try again in a moment")]
    Busy(usize),
    /// Opening a replay, or receiving one, took longer than the limit.
    #[error("{what} took longer than the {seconds} s limit")]
    TimedOut {
        /// What was being done.
        what: &'static str,
        /// The limit (s).
        seconds: f64,
    },
    /// A replay id that is not (or no longer) open.
    #[error("replay {id} is not open (the viewer keeps the last {kept} it opened): open it again")]
    NotOpen {
        /// The id asked for.
        id: u64,
        /// How many opened replays the viewer keeps.
        kept: usize,
    },
    /// A replay is not in the replay format, or could not be read.
    #[error("{0}")]
    Replay(#[from] hymas_sim::IndexError),
    /// The simulator refused (an unknown robot, a bad team size).
    #[error("{0}")]
    Sim(#[from] hymas_sim::SimError),
    /// The experiment store failed, or has no such experiment or trial.
    #[error("{0}")]
    Lab(#[from] hymas_lab::LabError),
    /// The server was started without a database, so there is nothing to list.
    #[error("no database: start the server with `hymas serve --db FILE`")]
    NoDatabase,
    /// A file the server was given could not be opened.
    #[error("cannot open {path}: {reason}")]
    Io {
        /// The path as given.
        path: String,
        /// What the system said.
        reason: std::io::Error,
    },
    /// The replays folder is missing or not a folder.
    #[error("the replays folder {path} cannot be used: {reason}")]
    ReplayFolder {
        /// The folder as given.
        path: String,
        /// What the system said.
        reason: std::io::Error,
    },
    /// The server could not bind or serve, or a temporary file failed.
    #[error("server: {0}")]
    Server(std::io::Error),
}

/// The viewer's result type.
pub type Result<T> = std::result::Result<T, ViewerError>;
