//! The hymas robot-soccer team: the skills a differential-drive robot plays with and the
//! ball model they share, built on `hymas-sim`. The shooting experiment and matches use
//! the same skills.
//!
//! [`DriveLimits`] turns targets into wheel commands within a robot's limits (turn in
//! place, hold a heading, go to a point); [`BallTracker`] estimates the ball's velocity
//! from noisy, sometimes missing camera frames and predicts its rolling path
//! ([`BallPath`]); [`intercept_point`] picks the best point of that path a robot can reach.
//!
//! ```
//! use hymas_sim::{Pose, RobotType};
//! use hymas_team::DriveLimits;
//!
//! let limits = DriveLimits::of(&RobotType::default());
//! let command = limits.turn_in_place(Pose::new(0.0, 0.0, 0.0), 1.0);
//! assert!(command.right > 0.0 && command.left < 0.0);
//! ```
#![deny(missing_docs)]

mod ball_track;
mod drive;
mod intercept;

pub use ball_track::{BallPath, BallTracker};
pub use drive::{DriveLimits, angle_between, heading_to};
pub use intercept::{Interception, intercept_point, time_to_reach};
