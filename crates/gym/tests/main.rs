//! hymas-gym's integration tests, one binary.

mod batch;
mod full_match;
mod keeper;
mod multi;
mod players;
mod shoot;
mod vss;
