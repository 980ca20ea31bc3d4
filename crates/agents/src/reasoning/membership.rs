//! Whether the master counts a robot in.

use serde::Serialize;

/// Whether the master counts the robot in.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Membership {
    /// In the team: sends heartbeats, takes roles.
    Member,
    /// Asking to join.
    Candidate,
    /// Refused, with the master's reason; stands still.
    Refused(String),
    /// Reported a fault; stands still until it joins again.
    Faulted(String),
}
