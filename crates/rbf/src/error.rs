//! The crate's error type.

/// What can go wrong when configuring, training, using or loading an RBF network.
#[derive(Debug, thiserror::Error)]
pub enum RbfError {
    /// A training parameter is outside its accepted range (reported by `check()`).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name, as in the params struct.
        name: &'static str,
        /// The accepted range or why the value was refused.
        reason: String,
    },
    /// The training data cannot be used with these parameters (reported by `fit()`).
    #[error("invalid training data: {0}")]
    InvalidData(String),
    /// A value in the data is NaN or infinite.
    #[error("{what} at row {row}, column {column} is not finite ({value})")]
    NonFinite {
        /// "input" or "target".
        what: &'static str,
        /// Zero-based row index.
        row: usize,
        /// Zero-based column index.
        column: usize,
        /// The offending value.
        value: f64,
    },
    /// An input vector has the wrong number of components for this network.
    #[error("input has {found} components but the network expects {expected}")]
    InputDimension {
        /// Number of inputs the network was trained on.
        expected: usize,
        /// Number of components supplied.
        found: usize,
    },
    /// A linear solve failed even on the QR path (the problem is singular).
    #[error("least squares system is singular: {0}")]
    Singular(String),
    /// A saved model could not be read or written.
    #[error("model file: {0}")]
    Io(#[from] std::io::Error),
    /// A saved model is not valid JSON for this format.
    #[error("model JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// A saved model has a format version this build cannot read.
    #[error("model format version {found} is not supported (this build reads version {supported})")]
    FormatVersion {
        /// Version found in the file.
        found: u32,
        /// Version this build reads and writes.
        supported: u32,
    },
    /// The work was stopped (a user's Ctrl-C) before a network was fitted.
    #[error("interrupted before a network was fitted")]
    Interrupted,
}

/// Result with an [`RbfError`].
pub type Result<T> = std::result::Result<T, RbfError>;

/// Shorthand for a parameter error.
pub(crate) fn invalid(name: &'static str, reason: impl Into<String>) -> RbfError {
    RbfError::InvalidParameter {
        name,
        reason: reason.into(),
    }
}
