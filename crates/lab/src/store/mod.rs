//! The experiment database: every trial, success and failure, under an experiment row that
//! holds the full configuration and the program version (the paper's "database, according
//! to success and failure"), in an embedded SQLite file.
//!
//! An experiment and all its trials are written in one transaction, so a failure part way
//! (a full disk, a lock) leaves the earlier experiments exactly as they were. The team's
//! shots in matches have a table of their own (`shots`); a match is stored whole with its
//! report (`matches`, or `series_matches` for a learning series), once per seed and
//! settings.

mod database;
mod experiments;
mod matches;
mod schema;
mod series;
mod shots;

pub use database::Store;
pub use experiments::{Experiment, ExperimentMeta};
pub use matches::match_settings_key;
pub use schema::PROGRAM_VERSION;
pub use series::learning_series_key;
pub use shots::StoredShot;
