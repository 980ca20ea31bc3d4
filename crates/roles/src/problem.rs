//! A validated role-assignment problem: abilities, tasks and robots, checked once.

use crate::ability::AbilitySet;
use crate::error::{Error, Result};
use crate::matrix::Matrix;
use crate::qualification::Qualification;
use crate::range::{Range, check_all};
use crate::robot::Robot;
use crate::task::Task;

/// Abilities, tasks and robots, checked once: unique names, at least one stage per task,
/// every A_t and A_r of the right shape with weights `>= 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    abilities: AbilitySet,
    tasks: Vec<Task>,
    robots: Vec<Robot>,
    qualification: Qualification,
}

impl Problem {
    /// Checks and builds a problem; qualification is [`Qualification::Componentwise`].
    pub fn new(abilities: AbilitySet, tasks: Vec<Task>, robots: Vec<Robot>) -> Result<Self> {
        for (k, task) in tasks.iter().enumerate() {
            if tasks[..k].iter().any(|t| t.name() == task.name()) {
                return Err(Error::DuplicateName {
                    kind: "task",
                    name: task.name().to_owned(),
                });
            }
            if task.stages() == 0 {
                return Err(Error::NoStages {
                    task: task.name().to_owned(),
                });
            }
            let place = format!("task \"{}\" requirements", task.name());
            check_weights(task.requirements(), task.stages(), abilities.len(), &place)?;
        }
        // Robots join one by one so each is checked against the tasks with one message.
        let mut problem = Self {
            abilities,
            tasks,
            robots: Vec::new(),
            qualification: Qualification::default(),
        };
        for robot in robots {
            problem.add_robot(robot)?;
        }
        Ok(problem)
    }

    /// The same problem read with another qualification rule.
    pub fn with_qualification(mut self, qualification: Qualification) -> Self {
        self.qualification = qualification;
        self
    }

    /// Adds a robot (one that joins the team), checking its matrices.
    pub fn add_robot(&mut self, robot: Robot) -> Result<()> {
        if self.robots.iter().any(|r| r.name() == robot.name()) {
            return Err(Error::DuplicateName {
                kind: "robot",
                name: robot.name().to_owned(),
            });
        }
        if robot.all_abilities().len() != self.tasks.len() {
            return Err(Error::MatrixSize {
                place: format!("robot \"{}\" ability matrices (one per task)", robot.name()),
                rows: 1,
                cols: self.tasks.len(),
                found: robot.all_abilities().len(),
            });
        }
        for (task, matrix) in self.tasks.iter().zip(robot.all_abilities()) {
            let place = format!(
                "robot \"{}\" abilities for task \"{}\"",
                robot.name(),
                task.name()
            );
            check_weights(matrix, task.stages(), self.abilities.len(), &place)?;
        }
        self.robots.push(robot);
        Ok(())
    }

    /// Removes the robot called `name` (a breakdown); returns whether it was there.
    pub fn remove_robot(&mut self, name: &str) -> bool {
        let before = self.robots.len();
        self.robots.retain(|r| r.name() != name);
        self.robots.len() != before
    }

    /// Replaces robot `robot`'s A_r for task `task` (a battery draining, a broken wheel).
    pub fn set_abilities(&mut self, robot: usize, task: usize, abilities: Matrix) -> Result<()> {
        let Some(the_task) = self.tasks.get(task) else {
            return Err(Error::IndexOutOfRange {
                kind: "task",
                index: task,
                len: self.tasks.len(),
            });
        };
        let Some(the_robot) = self.robots.get(robot) else {
            return Err(Error::IndexOutOfRange {
                kind: "robot",
                index: robot,
                len: self.robots.len(),
            });
        };
        let place = format!(
            "robot \"{}\" abilities for task \"{}\"",
            the_robot.name(),
            the_task.name()
        );
        check_weights(&abilities, the_task.stages(), self.abilities.len(), &place)?;
        self.robots[robot].abilities_mut()[task] = abilities;
        Ok(())
    }

    /// The ability set.
    pub fn abilities(&self) -> &AbilitySet {
        &self.abilities
    }

    /// The tasks, in index order.
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    /// The robots, in index order.
    pub fn robots(&self) -> &[Robot] {
        &self.robots
    }

    /// The qualification rule in use.
    pub fn qualification(&self) -> Qualification {
        self.qualification
    }

    /// The index of the robot called `name`.
    pub fn robot_index(&self, name: &str) -> Option<usize> {
        self.robots.iter().position(|r| r.name() == name)
    }

    /// The index of the task called `name`.
    pub fn task_index(&self, name: &str) -> Option<usize> {
        self.tasks.iter().position(|t| t.name() == name)
    }
}

fn check_weights(matrix: &Matrix, stages: usize, abilities: usize, place: &str) -> Result<()> {
    if matrix.rows() != stages || matrix.cols() != abilities {
        return Err(Error::Shape {
            place: place.to_owned(),
            rows: matrix.rows(),
            cols: matrix.cols(),
            expected_rows: stages,
            expected_cols: abilities,
        });
    }
    check_all(matrix.as_slice(), Range::Weight, |k| {
        format!(
            "{place}, stage {}, ability {}",
            k / abilities,
            k % abilities
        )
    })?;
    Ok(())
}
