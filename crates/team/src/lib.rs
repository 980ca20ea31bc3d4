//! The hymas robot-soccer team: the paper's architecture playing FIRA MiroSot on the
//! simulator, one folder per level of the paper's figures.
//!
//! | paper | module |
//! |---|---|
//! | Fig. 2 sensor level; Fig. 3 sensor and reasoning layers (Sec. 4.1) | [`perception`]: the [`WorldModel`](perception::WorldModel) filter, the ball's path, interception, the shared [`GameView`](perception::GameView) |
//! | Fig. 1 master agent; Sec. 3, eqs. (1)-(5) | [`master`]: the ability set, the soccer [`Role`](master::Role)s and their matrices, strategies and rules, f(rewd) and f(cost), the roster of agents |
//! | Fig. 1 reasoning agent; Fig. 2 decision level | [`decision`]: each robot's [`SoccerPolicy`](decision::SoccerPolicy) and the [`skills`](decision::skills) of each role |
//! | Fig. 1 reasoning agent; Fig. 2 planning level | [`planning`]: the [`FieldPlanner`](planning::FieldPlanner)'s paths around robots and keep-out regions |
//! | Fig. 1 actuator agent; Fig. 2 action level | [`action`]: the [`SoccerController`](action::SoccerController) and the robot's [`DriveLimits`](action::DriveLimits) |
//! | Fig. 3 decision layer; Sec. 4.2-4.3 | [`shooting`]: the [`ShotDecision`](shooting::ShotDecision), the protocol's kinematics, the paper's variants and the learned [`ShotModel`](shooting::ShotModel) |
//! | Sec. 2 (3): learning from experience | [`learning`]: each side's shot records, exploration, the master's [`ShotLearner`](learning::ShotLearner) |
//! | the test bed | [`matches`](mod@matches): two [`MatchSide`](matches::MatchSide)s on the simulator, the architecture ([`HymasSide`](matches::HymasSide)) or the nearest-robot baseline, and series of matches |
//!
//! The [`prelude`] holds what playing a match and training a shot model need.
//!
//! ```
//! use std::sync::Arc;
//! use hymas_sim::{League, SimConfig};
//! use hymas_team::prelude::*;
//!
//! let mut setup = MatchSetup::new(League::Small, 3, 1);
//! setup.minutes = 0.05; // three seconds
//! let team = TeamConfig::default().check()?; // checked once, then taken by every match
//! let report = Match::new(&SimConfig::default(), &team, &setup, Arc::new(GeometricShot))?
//!     .play()?;
//! assert!((report.seconds - 3.0).abs() < 1e-9);
//! # Ok::<(), hymas_team::TeamError>(())
//! ```
#![deny(missing_docs)]

pub mod action;
mod check;
mod convert;
pub mod decision;
mod error;
pub mod learning;
pub mod master;
pub mod matches;
mod names;
pub mod perception;
pub mod planning;
pub mod prelude;
pub mod shooting;

pub use convert::{agent_id, player_id};
pub use error::{MatchField, Result, TeamError};

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
