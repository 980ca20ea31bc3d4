//! hymas-gym's integration tests, one binary.

mod vss;
