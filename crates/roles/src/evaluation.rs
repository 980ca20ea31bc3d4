//! A problem evaluated: who is qualified for what, at which cost and reward, for which
//! benefit (eq. (5)).
//!
//! [`Problem::evaluate`] is written here, not beside [`Problem`], so that a problem knows
//! nothing of its evaluations and the files depend on each other one way only.

use crate::benefit::{Cost, Reward, benefit};
use crate::error::{Error, Result};
use crate::problem::Problem;
use crate::qualification::Shortfall;

impl Problem {
    /// Qualification, cost, reward and benefit (eq. (5)) of every (robot, task) pair. Fails
    /// if a cost, reward or their difference is not finite.
    pub fn evaluate(&self, reward: &impl Reward, cost: &impl Cost) -> Result<Evaluation> {
        let mut entries = Vec::with_capacity(self.robots().len() * self.tasks().len());
        for (r, robot) in self.robots().iter().enumerate() {
            for (t, task) in self.tasks().iter().enumerate() {
                let shortfall = self.qualification().check(
                    self.abilities(),
                    task.requirements(),
                    robot.abilities(t),
                );
                let (reward, cost) = (reward.reward(r, t), cost.cost(r, t));
                for (function, value) in [
                    ("reward", reward),
                    ("cost", cost),
                    ("reward - cost", reward - cost),
                ] {
                    if !value.is_finite() {
                        return Err(Error::NonFiniteValue {
                            function,
                            robot: robot.name().to_owned(),
                            task: task.name().to_owned(),
                            value,
                        });
                    }
                }
                let benefit = benefit(shortfall.is_none(), reward, cost);
                entries.push(Entry {
                    shortfall,
                    reward,
                    cost,
                    benefit,
                });
            }
        }
        Ok(Evaluation {
            tasks: self.tasks().len(),
            entries,
        })
    }
}

/// One (robot, task) pair evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    /// The first unmet stage requirement; `None` when qualified.
    pub shortfall: Option<Shortfall>,
    /// f(rewd).
    pub reward: f64,
    /// f(cost).
    pub cost: f64,
    /// b of eq. (5), `>= 0`.
    pub benefit: f64,
}

/// Every (robot, task) pair of a problem evaluated; a snapshot, taken again whenever the
/// robots' states change.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    tasks: usize,
    entries: Vec<Entry>,
}

impl Evaluation {
    /// The pair (robot, task); panics when either is out of range, like slice indexing.
    pub fn entry(&self, robot: usize, task: usize) -> &Entry {
        assert!(task < self.tasks, "task {task} out of range");
        &self.entries[robot * self.tasks + task]
    }

    /// Number of robots.
    pub fn robots(&self) -> usize {
        self.entries.len().checked_div(self.tasks).unwrap_or(0)
    }

    /// Number of tasks.
    pub fn tasks(&self) -> usize {
        self.tasks
    }

    /// The benefit b(robot, task); panics when either is out of range.
    pub fn benefit(&self, robot: usize, task: usize) -> f64 {
        self.entry(robot, task).benefit
    }
}
