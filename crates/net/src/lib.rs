//! The agents of `hymas-agents` over a network: [`ZenohTransport`], a `Transport` on a zenoh
//! session (the middleware of ROS 2's rmw_zenoh), with each agent's liveliness token seen
//! by the others as presence, so that a robot whose process dies is lost at once rather
//! than after the heartbeat timeout. [`NetConfig`] opens the session: peer mode, explicit
//! endpoints, multicast scouting off by default, and with a team's certificates
//! ([`certs`]) mutual TLS on every link and the team's access control ([`access`]).
//! [`process`] runs a team's processes
//! (`hymas agent master`, `hymas agent robot`), each agent on the wall clock with a camera
//! of its own.

pub mod access;
pub mod certs;
mod error;
pub mod keys;
pub mod launch;
pub mod process;
mod session;
mod transport;

pub use error::{NetError, Result};
pub use session::{DEFAULT_MASTER_ADDRESS, NetConfig};
pub use transport::{CountsHandle, TransportCounts, ZenohTransport};

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// Turns on zenoh's own log, on stderr, when `RUST_LOG` asks for it (`RUST_LOG=zenoh=debug`);
/// without it zenoh stays quiet.
pub fn zenoh_log_from_env() {
    zenoh::try_init_log_from_env();
}
