//! The hymas web viewer: an HTTP and WebSocket server (axum, bound to 127.0.0.1) with an
//! embedded page (plain JavaScript and a canvas, no CDN) that draws live matches, replays
//! in the sim replay format, and shooting trials re-simulated from the experiment store.
//!
//! [`Viewer`] is the server; [`LiveMatch`] is what a live match must provide (a header and
//! one [`hymas_sim::ReplayFrame`] per step) and [`LiveFactory`] makes one from the page's
//! [`MatchSettings`]. [`MatchFactory`] makes the page's live matches: the soccer teams of
//! `hymas-team` (`hymas` or `simple` on each side, as `hymas match` plays them) in a
//! [`TeamMatch`], or, with `teams = "chase"`, a bare [`ChaseMatch`] in which every robot
//! drives at the ball. [`Session`] paces a match for one page; [`Scene`] is a whole
//! shooting trial as the page takes it.
//!
//! The server is closed to other origins ([`access`]): it answers only to its own host
//! names, and whatever opens a file or starts work needs the token its page carries.
//! Replays open from under one folder within [`ReplayLimits`], indexed rather than read
//! into memory; the page fetches their frames by range.
//!
//! ```
//! use hymas_sim::{League, SimConfig};
//! use hymas_viewer::{ChaseFactory, LiveFactory, MatchSettings, Viewer};
//!
//! let settings = MatchSettings { league: League::Small, team_size: 3, seed: 1, failures: "blue:0 off @0".into(), teams: "chase".into() };
//! let mut game = ChaseFactory::default().start(&settings)?;
//! let frame = game.step()?;
//! assert_eq!(frame.state.robots.len(), 6);
//! assert_eq!(game.header().control_hz, 60.0);
//! let viewer = Viewer::new(SimConfig::default(), None)?.allow_host("localhost:9000")?;
//! assert_eq!(viewer.token().len(), 32);
//! let _routes = viewer.router(8000);
//! # Ok::<(), hymas_viewer::ViewerError>(())
//! ```
#![deny(missing_docs)]

pub mod access;
mod error;
mod live;
mod replays;
mod scene;
mod server;
mod session;

pub use error::{Result, ViewerError};
pub use live::{
    ChaseFactory, ChaseMatch, FailurePlan, LiveFactory, LiveMatch, MatchFactory, MatchSettings,
    TeamMatch,
};
pub use replays::{
    DEFAULT_MAX_REPLAY_BYTES, DEFAULT_REPLAY_TIME_LIMIT, FramePage, MAX_FRAMES_PER_REQUEST,
    MAX_OPEN, MAX_OPENING, MAX_UPLOADING, OpenedReplay, ReplayLimits,
};
pub use scene::{Scene, SceneHeader, TrialSummary, trial_scene};
pub use server::{Viewer, bind, parse_command};
pub use session::{Command, MAX_SPEED, Message, Session, now_ms};

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
