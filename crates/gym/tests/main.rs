//! hymas-gym's integration tests, one binary.

mod batch;
mod shoot;
mod vss;
