//! Errors of the team and its matches.

use std::fmt;

use crate::matches::SpecError;

/// Everything that can go wrong setting up or playing a match.
#[derive(Debug, thiserror::Error)]
pub enum TeamError {
    /// A team parameter (a key of the `[team]` config section) is out of range.
    #[error("{field}: {message}")]
    Parameter {
        /// The config key.
        field: String,
        /// What is wrong and what is accepted.
        message: String,
    },
    /// A field of a match's setup is out of range. The message does not name the field: the
    /// CLI names it by its flag, the viewer by its form field.
    #[error("{field}: {message}")]
    Match {
        /// The field.
        field: MatchField,
        /// What is wrong and what is accepted.
        message: String,
    },
    /// A failure, join, time or team given as text does not parse.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A role or skill name that the team does not know.
    #[error("unknown {kind} \"{name}\"; the {kind}s are {known}")]
    UnknownName {
        /// What the name was of: role or skill.
        kind: &'static str,
        /// The name.
        name: String,
        /// The names known, comma separated.
        known: String,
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

/// A field of [`MatchSetup`](crate::matches::MatchSetup) that is out of range; the CLI and the viewer name it their
/// way (a flag, a form field).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatchField {
    /// [`crate::matches::MatchSetup::team_size`].
    TeamSize,
    /// [`crate::matches::MatchSetup::minutes`].
    Minutes,
    /// [`crate::matches::MatchSetup::loss`].
    Loss,
    /// [`crate::matches::MatchSetup::latency`].
    Latency,
    /// [`crate::matches::MatchSetup::noise`].
    Noise,
    /// [`crate::matches::MatchSetup::failures`].
    Failures,
    /// [`crate::matches::MatchSetup::joins`].
    Joins,
    /// [`crate::matches::MatchSetup::seed`].
    Seed,
}

impl fmt::Display for MatchField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            MatchField::TeamSize => "team_size",
            MatchField::Minutes => "minutes",
            MatchField::Loss => "loss",
            MatchField::Latency => "latency",
            MatchField::Noise => "noise",
            MatchField::Failures => "failures",
            MatchField::Joins => "joins",
            MatchField::Seed => "seed",
        })
    }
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
