//! hymas-gym's integration tests, one binary.

mod batch;
mod full_match;
mod multi;
mod players;
mod shoot;
mod vss;
