//! The processes of a team: `hymas agent master` (the master agent) and `hymas agent robot`
//! (one robot's reasoning and actuator agents, or one of them), each on the wall clock under
//! the real-time runtime, each with its own camera ([`Camera`]), all on one zenoh session
//! per process. They append what they decide and count to an events file (JSON lines) that
//! `hymas launch` reads.

mod camera;
mod events;
pub mod guard;
mod probe;
mod run;

pub use camera::{Camera, CameraEndpoints};
pub use events::{Event, EventLog, unix_ms};
pub use run::{AgentProcess, ProcessOptions, ProcessReport, run_process};
