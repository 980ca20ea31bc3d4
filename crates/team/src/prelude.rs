//! What most users of the team need, in one import: a match and its setup, the sides, a
//! series, the shooting decisions and models, and the errors.
//!
//! ```
//! use hymas_team::prelude::*;
//!
//! let setup = MatchSetup::new(hymas_sim::League::Small, 3, 7);
//! assert_eq!(setup.seed, 7);
//! ```

pub use crate::error::{MatchField, TeamError};
pub use crate::learning::{LearningConfig, ShotRecord};
pub use crate::matches::{
    HymasSide, Match, MatchReport, MatchSetup, MatchSide, SeriesReport, SimpleSide, TeamConfig,
    TeamKind, ValidTeamConfig, play_series,
};
pub use crate::shooting::{
    GeometricShot, ModelKind, ShotDecision, ShotModel, ShotPhysics, ShotSample, ShotSituation,
};
