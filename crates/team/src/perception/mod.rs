//! The sensor and reasoning layers of Fig. 3 and the sensor level of Fig. 2: what a team
//! knows of the game. The [`WorldModel`] fuses noisy, sometimes missing camera frames with
//! the commanded wheel speeds; the [`BallTracker`] predicts the ball's rolling path; the
//! [`GameView`] is that knowledge seen from one side at one control step, which every
//! agent reads; [`intercept_point`] is where a robot can meet the ball in time.

mod ball_track;
mod intercept;
mod view;
mod world_model;

pub use ball_track::{BallPath, BallTracker, PathPositions};
pub use intercept::{
    Interception, drive_slope, drive_time, intercept_point, time_to_reach, turn_time,
};
pub use view::{GameView, Mate, SharedView};
pub use world_model::{FilterConfig, RobotEstimate, WorldModel};
