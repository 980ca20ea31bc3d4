//! hymas-sim's integration tests in one binary, a module a file: one link instead of
//! one a file, and the tests of every file run side by side. Cargo.toml turns off
//! `autotests`, so a file left out here would never run; `.ci/test-targets` fails when one is.

mod determinism;
mod physics;
mod referee;
mod replay_readers_agree;
mod roundtrip;
