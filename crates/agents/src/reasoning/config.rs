//! The reasoning agent's parameters.

use serde::{Deserialize, Serialize};

use crate::check::check_range;
use crate::error::Result;

/// Reasoning parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReasoningConfig {
    /// Robot radius, metres (`> 0`).
    pub radius: f64,
    /// Whether conflicting paths are negotiated (off: every robot keeps its own plan).
    pub negotiation: bool,
    /// How far ahead paths are compared, seconds (`> 0`).
    pub horizon: f64,
    /// Two robots closer than two radii plus this margin (metres) conflict.
    pub safety_margin: f64,
    /// The yielder keeps this much farther (metres) from the other's path than the conflict
    /// distance, so that once it waits it no longer conflicts.
    pub keep_out_extra: f64,
    /// A proposal unanswered for this long (seconds) times out: the proposer yields.
    pub negotiation_timeout: f64,
    /// An agreement ends after this long (seconds) without a predicted conflict.
    pub release_after: f64,
    /// A teammate's intention older than this (seconds) is ignored.
    pub intention_timeout: f64,
    /// Send a heartbeat every this many cycles (0: never).
    pub heartbeat_every: u32,
    /// Deliberate every this many cycles (the actuator runs every cycle regardless).
    pub period: u32,
    /// Repeat an unanswered join request after this long, seconds.
    pub join_retry: f64,
    /// The master unheard for this long (seconds) is noted as silent; the robot keeps its
    /// last role.
    pub master_timeout: f64,
}

impl Default for ReasoningConfig {
    fn default() -> Self {
        Self {
            radius: 0.04,
            negotiation: true,
            horizon: 2.0,
            safety_margin: 0.04,
            keep_out_extra: 0.05,
            negotiation_timeout: 0.2,
            release_after: 0.3,
            intention_timeout: 0.5,
            heartbeat_every: 1,
            period: 1,
            join_retry: 0.5,
            master_timeout: 1.0,
        }
    }
}

impl ReasoningConfig {
    /// Checks every parameter's range.
    pub fn check(&self) -> Result<()> {
        let s = "seconds, finite and >= 0";
        let metres = "metres >= 0";
        check_range("radius", self.radius, 1e-6, 1e3, "metres > 0")?;
        check_range("horizon", self.horizon, 1e-6, 1e3, "seconds > 0")?;
        check_range("safety_margin", self.safety_margin, 0.0, 1e3, metres)?;
        check_range("keep_out_extra", self.keep_out_extra, 0.0, 1e3, metres)?;
        check_range("negotiation_timeout", self.negotiation_timeout, 0.0, 1e6, s)?;
        check_range("release_after", self.release_after, 0.0, 1e6, s)?;
        check_range("intention_timeout", self.intention_timeout, 0.0, 1e6, s)?;
        check_range("join_retry", self.join_retry, 0.0, 1e6, s)?;
        check_range("master_timeout", self.master_timeout, 0.0, 1e6, s)?;
        let cycles = "a whole number of cycles >= 1";
        check_range(
            "period",
            f64::from(self.period),
            1.0,
            f64::from(u32::MAX),
            cycles,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_zero_period_is_refused() {
        let config = ReasoningConfig {
            period: 0,
            ..ReasoningConfig::default()
        };
        assert!(config.check().is_err());
    }
}
