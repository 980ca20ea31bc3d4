//! The master agent's parameters.

use serde::{Deserialize, Serialize};

use crate::check::check_range;
use crate::error::Result;

/// Master parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MasterConfig {
    /// A robot unheard for longer than this (seconds) is lost (`> 0`).
    pub heartbeat_timeout: f64,
    /// Reassign every this many cycles, besides on events (0: on events only).
    pub reassign_every: u32,
    /// The assigner's switching bonus (hysteresis), in benefit units (`>= 0`).
    pub switching_bonus: f64,
    /// Re-broadcast the roles every this many cycles even if unchanged (0: only on change),
    /// so a robot that missed a message catches up.
    pub announce_every: u32,
    /// The most robots the team admits.
    pub max_team: usize,
}

impl Default for MasterConfig {
    fn default() -> Self {
        Self {
            heartbeat_timeout: 0.5,
            reassign_every: 1,
            switching_bonus: 0.2,
            announce_every: 30,
            max_team: 11,
        }
    }
}

impl MasterConfig {
    /// Checks every parameter's range.
    pub fn check(&self) -> Result<()> {
        let timeout = self.heartbeat_timeout;
        check_range("heartbeat_timeout", timeout, 1e-6, 1e6, "seconds > 0")?;
        let bonus = self.switching_bonus;
        check_range("switching_bonus", bonus, 0.0, 1e12, "a finite number >= 0")?;
        Ok(())
    }
}
