//! Robots with one ability matrix A_r, eq. (4), per task.

use crate::matrix::Matrix;

/// A robot: a name and, for each task of the problem (in the problem's task order), an
/// ability matrix A_r of that task's shape (its abilities may differ per stage). The
/// matrices change at run time through [`crate::Problem::set_abilities`].
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    name: String,
    abilities: Vec<Matrix>,
}

impl Robot {
    /// A robot with one ability matrix per task; shapes and signs are checked when the robot
    /// joins a [`crate::Problem`].
    pub fn new(name: impl Into<String>, abilities: Vec<Matrix>) -> Self {
        Self {
            name: name.into(),
            abilities,
        }
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// A_r for the task with index `task`.
    pub fn abilities(&self, task: usize) -> &Matrix {
        &self.abilities[task]
    }

    /// Every task's A_r, in task order.
    pub fn all_abilities(&self) -> &[Matrix] {
        &self.abilities
    }

    pub(crate) fn abilities_mut(&mut self) -> &mut Vec<Matrix> {
        &mut self.abilities
    }
}
