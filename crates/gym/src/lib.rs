//! Reinforcement-learning tasks on hymas's simulator, in plain Rust: what an environment
//! observes, how an action drives the robots, what it is rewarded for and when an episode
//! ends, each seeded so that a seed replays an episode bit for bit. The Python package
//! (`crates/py`) wraps them as Gymnasium environments; nothing here knows of Python.
//!
//! - [`VssTask`]: rSoccer's `VSS-v0` on hymas's physics.
//! - [`VssMulti`]: rSoccer's `VSSMA-v0`, the three blue robots against hymas's simple team.
//! - [`VssKeeper`]: rSoccer's `VSSGk-v0`, a goalkeeper against hymas's attacker.
//! - [`VssPlayers`]: the same world with all six robots agents, for multi-agent learning.
//! - [`MatchTask`]: a full match with the blue team the agent's.
//! - [`ShootTask`]: the paper's shooting experiment, a trial an episode.
//! - [`VssBatch`]: many of them stepped together on threads, reset as Gymnasium's vector
//!   environments reset.

mod batch;
mod crew;
mod error;
mod full_match;
mod keeper;
mod multi;
mod players;
mod render;
mod shoot;
mod vss;

pub use batch::{BatchStep, VssBatch};
pub use error::{GymError, Result};
pub use full_match::{Control, MatchStep, MatchTask};
pub use hymas_lab::protocol::{Split, UnknownSplit};
pub use hymas_sim::Team;
pub use hymas_team::matches::TeamKind;
pub use keeper::{KeeperShaping, KeeperStep, VssKeeper};
pub use multi::{MultiStep, VssMulti};
pub use players::{AGENTS, PlayersStep, VssPlayers, agent_name};
pub use render::{Frame, render};
pub use shoot::{SHOOT_OBSERVATIONS, ShootStep, ShootTask, Trial};
pub use vss::{
    MAX_STEPS, OBSERVATIONS, RSOCCER_MAX_V, STEP_SECONDS, Shaping, VssStep, VssTask, vss_config,
};
