//! One module a command, each with its flags, its handlers and its tables: a command parses
//! its flags, calls the library crates and prints; the work is in the crates.

#[cfg(feature = "net")]
pub(crate) mod agent;
pub(crate) mod bench;
#[cfg(feature = "net")]
pub(crate) mod certs;
pub(crate) mod config;
#[cfg(feature = "net")]
pub(crate) mod launch;
pub(crate) mod r#match;
pub(crate) mod merge;
pub(crate) mod parts;
pub(crate) mod play;
pub(crate) mod rbf;
pub(crate) mod roles;
pub(crate) mod serve;
pub(crate) mod shoot;
pub(crate) mod sim;
pub(crate) mod sweep;
pub(crate) mod without_net;
