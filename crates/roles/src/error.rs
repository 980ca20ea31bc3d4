//! Typed errors of the role-assignment crate. Problem errors (shapes, signs, names) are
//! raised when a problem is built, before any work; evaluation errors come from the
//! caller's cost and reward functions at run time.

/// Everything that can go wrong in `hymas-roles`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A matrix was given rows of different lengths.
    #[error("{place}: row {row} has {found} entries, expected {expected} like row 0")]
    RaggedMatrix {
        /// Which matrix (for example `task "keeper" requirements`).
        place: String,
        /// The offending row, from 0.
        row: usize,
        /// Its length.
        found: usize,
        /// The length of row 0.
        expected: usize,
    },
    /// A flat matrix buffer does not hold `rows * cols` values.
    #[error("{place}: {found} values given for a {rows} x {cols} matrix")]
    MatrixSize {
        /// Which matrix.
        place: String,
        /// Rows asked for.
        rows: usize,
        /// Columns asked for.
        cols: usize,
        /// Values supplied.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("{place}: value {value} is not a finite number")]
    NotFinite {
        /// Where the value sits (matrix, row, column).
        place: String,
        /// The value.
        value: f64,
    },
    /// A weight that must be `>= 0` (t_ij, r_ij, c_j, the switching bonus) is negative.
    #[error("{place}: value {value} is negative; weights must be >= 0")]
    Negative {
        /// Where the value sits.
        place: String,
        /// The value.
        value: f64,
    },
    /// A matrix has the wrong shape for where it is used.
    #[error("{place}: matrix is {rows} x {cols}, expected {expected_rows} x {expected_cols}")]
    Shape {
        /// Which matrix.
        place: String,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// Rows expected (the task's stages).
        expected_rows: usize,
        /// Columns expected (the number of abilities).
        expected_cols: usize,
    },
    /// A task has no stages.
    #[error("task \"{task}\": has no stages; give at least one requirement row")]
    NoStages {
        /// The task's name.
        task: String,
    },
    /// The same name was used twice for abilities, tasks or robots.
    #[error("{kind} name \"{name}\" is used twice; names must be unique")]
    DuplicateName {
        /// `ability`, `task` or `robot`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A name refers to no known ability, task or robot.
    #[error("{place}: unknown {kind} \"{name}\"")]
    UnknownName {
        /// Where the name was used.
        place: String,
        /// `ability`, `task` or `robot`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// An index is out of range (robot or task index passed to an update).
    #[error("{kind} index {index} is out of range (there are {len})")]
    IndexOutOfRange {
        /// `robot` or `task`.
        kind: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        len: usize,
    },
    /// A number is outside the range the solver accepts (its duals must not overflow).
    #[error("{place}: {value} is beyond the accepted magnitude {limit}")]
    OutOfRange {
        /// What the number is.
        place: String,
        /// The number.
        value: f64,
        /// The largest accepted magnitude.
        limit: f64,
    },
    /// The problem file could not be parsed as JSON of the documented shape.
    #[error("problem file: {0}")]
    Json(String),
    /// A cost or reward function returned NaN or an infinity.
    #[error("{function} of robot \"{robot}\" for task \"{task}\" is {value}, not a finite number")]
    NonFiniteValue {
        /// `cost` or `reward`.
        function: &'static str,
        /// The robot's name.
        robot: String,
        /// The task's name.
        task: String,
        /// The value returned.
        value: f64,
    },
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
