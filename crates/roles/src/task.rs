//! Tasks (roles) with their requirement matrix A_t, eq. (3), and a priority tier.

use crate::matrix::Matrix;

/// A task a robot can be given: a name, the requirement matrix A_t (one row per stage, one
/// weight t_ij >= 0 per ability, 0 where the stage does not need it) and a priority tier.
/// Tiers are filled in increasing order: tier 0 (say, the goalkeeper) gets the best robots
/// for it before tier 1 is considered.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    name: String,
    requirements: Matrix,
    tier: u32,
}

impl Task {
    /// A task in tier 0. The matrix is checked (stages, shape, signs) when the task joins
    /// a [`crate::Problem`].
    pub fn new(name: impl Into<String>, requirements: Matrix) -> Self {
        Self {
            name: name.into(),
            requirements,
            tier: 0,
        }
    }

    /// The same task in another tier (lower tiers are filled first).
    pub fn with_tier(mut self, tier: u32) -> Self {
        self.tier = tier;
        self
    }

    /// The task's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// A_t: stages x abilities.
    pub fn requirements(&self) -> &Matrix {
        &self.requirements
    }

    /// Number of stages m.
    pub fn stages(&self) -> usize {
        self.requirements.rows()
    }

    /// The priority tier (0 first).
    pub fn tier(&self) -> u32 {
        self.tier
    }
}
