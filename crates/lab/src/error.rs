//! Errors of the experiments and their store.

use hymas_team::TeamError;
use hymas_team::shooting::{PaperVariant, ShotModelError};

use crate::policies::PolicyKind;
use crate::protocol::Split;

/// Everything that can go wrong running or storing an experiment.
#[derive(Debug, thiserror::Error)]
pub enum LabError {
    /// A protocol parameter is out of range.
    #[error("config key `{key}`: {message}")]
    Config {
        /// The dotted key, e.g. `shoot.max_turn`.
        key: String,
        /// What is wrong and what is accepted.
        message: String,
    },
    /// The configuration file cannot be read.
    #[error("cannot read config file {file}: {why}")]
    ConfigUnreadable {
        /// The file.
        file: String,
        /// Why.
        why: std::io::Error,
    },
    /// The configuration file is not TOML.
    #[error("config file {file} is not valid TOML: {message}")]
    ConfigSyntax {
        /// The file.
        file: String,
        /// The parser's account, with the line.
        message: String,
    },
    /// A grid file (`hymas sweep run --grid`) that cannot be played.
    #[error("grid {file}: {message}")]
    Grid {
        /// The grid file.
        file: String,
        /// What is wrong with it.
        message: String,
    },
    /// A key of the configuration file is unknown, of the wrong type or out of range.
    #[error("config file {file}: {message}")]
    ConfigValue {
        /// The file.
        file: String,
        /// The key and what is wrong with it.
        message: String,
    },
    /// The protocol cannot be carried out as configured.
    #[error("{0}")]
    Protocol(String),
    /// The simulator refused something.
    #[error(transparent)]
    Sim(#[from] hymas_sim::SimError),
    /// The database could not be opened, read or written.
    #[error("database {path}: {message}")]
    Store {
        /// The database file.
        path: String,
        /// What went wrong, in words.
        message: String,
    },
    /// The work was asked to stop (Ctrl-C); the experiment under way was not stored.
    #[error("interrupted: the experiment under way was not stored (one is stored whole)")]
    Interrupted,
    /// An experiment or trial asked for is not in the database.
    #[error("{0}")]
    NotFound(String),
    /// A decision model is unreadable, of the wrong shape, or cannot be trained.
    #[error("model: {0}")]
    ShotModel(#[from] ShotModelError),
    /// A retrain of `hymas shoot learn` failed.
    #[error(
        "model: {source} (model {version}, on the first {shots} shots: retrain after more \
         shots, `--retrain-every`)"
    )]
    Retrain {
        /// Why the training failed.
        source: ShotModelError,
        /// The model that was being trained, from 1.
        version: u32,
        /// The shots it was trained on.
        shots: u64,
    },
    /// A model needs the Step 1 positions of a trial stored without them.
    #[error(
        "model: {model}: {split} trial {index} has no Step 1 positions (stored by an older \
         hymas): collect again with `hymas shoot collect`"
    )]
    NoPositions {
        /// The model being trained.
        model: String,
        /// The trial's split.
        split: Split,
        /// The trial's index in its split.
        index: u64,
    },
    /// A policy chose a shot angle that is not a number.
    #[error("model: the policy chose a shot angle of {0}")]
    NotAnAngle(f64),
    /// A paper variant asked of a model that has none.
    #[error("model: the variant `{0}` is one of rbf-paper's; rbf-success has none")]
    NoVariant(PaperVariant),
    /// The team refused a setting.
    #[error(transparent)]
    Team(#[from] TeamError),
    /// A learned policy was asked for without its model.
    #[error("{policy} needs a trained model")]
    MissingModel {
        /// The policy.
        policy: PolicyKind,
    },
    /// A learned policy was given the model of another.
    #[error("a {found} model cannot drive {wanted}")]
    WrongModel {
        /// The policy the model is for.
        found: PolicyKind,
        /// The policy asked for.
        wanted: PolicyKind,
    },
}

/// The lab's result type.
pub type Result<T> = std::result::Result<T, LabError>;
