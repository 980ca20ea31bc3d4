//! The simulated robot-soccer world hymas runs on: a FIRA MiroSot or IEEE Very Small Size
//! field with walls, corner triangles and goal pockets; differential-drive robots with a
//! motor model, tyre traction, batteries and injectable faults; a rolling golf ball; all on
//! rapier2d at a fixed physics rate under a 60 Hz control step.
//!
//! [`World`] is the facade: [`World::step`] takes wheel commands and returns the true
//! [`WorldState`], the noisy [`VisionFrame`] (absent when the frame was lost) and the
//! referee's [`RefereeEvent`]s. Everything is seeded: the same seed and commands give the
//! same frames bit for bit, and a [`Snapshot`] resumes a run exactly. [`SimConfig`] holds
//! every parameter with documented defaults.
//!
//! ```
//! use hymas_sim::{League, Lineup, SimConfig, World};
//!
//! let mut world = World::new(&SimConfig::default(), League::Small, &Lineup::uniform(3), 1)?;
//! world.place_ball([0.3, 0.0], [1.0, 0.0])?;
//! let mut goals = 0;
//! for _ in 0..120 {
//!     let output = world.step(&[])?;
//!     goals += output.events.iter().filter(|e| matches!(e, hymas_sim::RefereeEvent::Goal { .. })).count();
//! }
//! assert!(world.state().ball.position[0] > 0.3);
//! # let _ = goals;
//! # Ok::<(), hymas_sim::SimError>(())
//! ```
#![deny(missing_docs)]

pub mod bench;
mod check;
mod config;
mod error;
mod field;
mod lineup;
mod physics;
mod player;
mod random_run;
mod referee;
mod replay;
mod robot;
mod state;
mod text_form;
mod vision;
mod world;

pub use config::{
    BallConfig, BatteryConfig, LeagueSpec, PhysicsConfig, RefereeConfig, RobotType, SimConfig,
    VisionConfig,
};
pub use error::{ConfigError, Result, SimError};
pub use field::{FieldGeometry, League, MarkedArea, Side, UnknownLeague, WallShape};
pub use hymas_geom::{Pose, wrap_angle};
pub use lineup::{Lineup, MAX_TEAM_SIZE, kickoff_pose};
pub use physics::ball_contact;
pub use player::{PlayerId, PlayerParseError, Team};
pub use random_run::RandomRun;
pub use referee::RefereeEvent;
pub use replay::{
    Annotations, DEFAULT_MAX_EVENTS, DEFAULT_MAX_LINE_BYTES, Expected, IndexError, IndexLimits,
    IndexWarning, IndexedEvent, PlannedPath, REPLAY_FORMAT_VERSION, Replay, ReplayError,
    ReplayFrame, ReplayHeader, ReplayIndex, ReplayWriter, RoleLabel,
};
pub use robot::{Fault, RobotCondition, Wheel, WheelCommand, WheelHealth};
pub use state::{BallState, RobotState, WorldState};
pub use text_form::UnknownName;
pub use vision::{RobotObservation, VisionFrame};
pub use world::{Snapshot, StepOutput, World};

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
