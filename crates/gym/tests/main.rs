//! hymas-gym's integration tests, one binary.

mod batch;
mod players;
mod shoot;
mod vss;
