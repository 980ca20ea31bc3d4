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
//! recording as the page takes it.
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
//! let _routes = Viewer::new(SimConfig::default(), None).router();
//! # Ok::<(), hymas_viewer::ViewerError>(())
//! ```
#![deny(missing_docs)]

mod error;
mod live;
mod scene;
mod server;
mod session;

pub use error::{Result, ViewerError};
pub use live::{
    ChaseFactory, ChaseMatch, FailurePlan, LiveFactory, LiveMatch, MatchFactory, MatchSettings,
    TeamMatch,
};
pub use scene::{Scene, SceneHeader, TrialSummary, trial_scene};
pub use server::{MAX_UPLOAD, Viewer, bind};
pub use session::{Command, MAX_SPEED, Message, Session, now_ms};
