//! Experiments on the hymas team: the shooting experiment of Section 4.3 of the paper, its
//! policies, calibration and statistics, and the SQLite store that keeps every trial.
//!
//! | module | what it holds |
//! |---|---|
//! | [`config`] | every crate's parameters under one TOML document, checked once |
//! | [`protocol`] | Steps 1 to 5 on the simulator: [`ShootArena`](protocol::ShootArena) plays one trial, [`Scenario`](protocol::Scenario) draws its placements from seeded streams so splits never share a scenario and policies meet identical ones |
//! | [`policies`] | how the attacker picks the shot angle: the rules, the learned models, and the one name each has ([`PolicyKind`](policies::PolicyKind)) |
//! | [`experiments`] | what `hymas shoot` runs, one function a mode: collect, train, evaluate, reproduce, the paper's variants, learn, calibrate, replay |
//! | [`store`] | the SQLite database: experiments and their trials, the team's shots in matches, learning series |
//! | [`report`] | statistics (Wilson intervals, McNemar) and the figures |
//!
//! ```
//! use hymas_lab::protocol::{ShootArena, ShootConfig, Split};
//! use hymas_sim::SimConfig;
//!
//! let arena = ShootArena::new(&SimConfig::default(), &ShootConfig::default())?;
//! let trial = arena.run(1, Split::Evaluation, 0, |_view| 0.0, false)?;
//! assert_eq!(trial.theta_s, 0.0);
//! # Ok::<(), hymas_lab::LabError>(())
//! ```
#![deny(missing_docs)]

pub mod config;
mod error;
pub mod experiments;
mod files;
pub mod grid;
pub mod policies;
pub mod protocol;
pub mod report;
pub mod store;

pub use error::{LabError, Result};
pub use files::write_whole;

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
