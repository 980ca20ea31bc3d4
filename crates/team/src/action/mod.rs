//! The action level of Fig. 2, the actuator agent of Fig. 1: a target pose to saturated
//! wheel speeds ([`SoccerController`]) within a robot's [`DriveLimits`].

mod controller;
mod drive;

pub use controller::{SoccerController, drive_to};
pub use drive::DriveLimits;
