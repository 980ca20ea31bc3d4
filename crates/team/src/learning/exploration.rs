//! How a learner explores: at its n-th shot it shoots at a uniformly random angle instead
//! of its best one with probability `max(floor, start * 0.5^(n / half_life))`, so that it
//! learns from nothing at first and mostly exploits later.

use std::ops::Bound::{Excluded, Unbounded};

use serde::{Deserialize, Serialize};

use crate::Result;
use crate::check::in_range;
use crate::error::parameter;

/// The exploration schedule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Exploration {
    /// The probability at the first shot.
    pub start: f64,
    /// Shots over which it halves.
    pub half_life: f64,
    /// The least it falls to.
    pub floor: f64,
}

impl Default for Exploration {
    fn default() -> Self {
        Self {
            start: 1.0,
            half_life: 500.0,
            floor: 0.1,
        }
    }
}

impl Exploration {
    /// The probability of exploring at shot `n` (from 0).
    pub fn rate(&self, n: u64) -> f64 {
        (self.start * 0.5f64.powf(n as f64 / self.half_life)).max(self.floor)
    }

    /// Why the schedule is not one, in a sentence.
    ///
    /// # Errors
    ///
    /// A start or floor outside 0 to 1, or a half-life that is not a positive number.
    pub fn check(&self) -> Result<()> {
        let probability = |p: f64| in_range(p, 0.0..=1.0);
        if !(probability(self.start) && probability(self.floor)) {
            return Err(parameter(
                "exploration",
                format!(
                    "start {} and floor {} must be probabilities (0 to 1)",
                    self.start, self.floor
                ),
            ));
        }
        if !in_range(self.half_life, (Excluded(0.0), Unbounded)) {
            return Err(parameter(
                "exploration",
                format!(
                    "the half-life must be a positive number of shots, not {}",
                    self.half_life
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_schedule_names_what_is_wrong() {
        let schedule = Exploration::default();
        assert!(schedule.check().is_ok());
        let flat = Exploration {
            half_life: 0.0,
            ..schedule
        };
        assert!(flat.check().unwrap_err().to_string().contains("half-life"));
        let certain = Exploration {
            floor: 1.5,
            ..schedule
        };
        assert!(
            certain
                .check()
                .unwrap_err()
                .to_string()
                .contains("probabilities")
        );
    }
}
