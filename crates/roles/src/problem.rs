//! A validated role-assignment problem and its evaluation: who is qualified for what, at
//! which cost and reward, for which benefit.

use crate::ability::AbilitySet;
use crate::assignment::{Assignment, assign_by_tiers};
use crate::benefit::{Cost, Reward, benefit};
use crate::error::{Error, Result};
use crate::lsap::Solver;
use crate::matrix::Matrix;
use crate::qualification::{Qualification, Shortfall};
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

    /// Qualification, cost, reward and benefit (eq. (5)) of every (robot, task) pair. Fails
    /// if a cost, reward or their difference is not finite.
    pub fn evaluate(&self, reward: &impl Reward, cost: &impl Cost) -> Result<Evaluation> {
        let mut entries = Vec::with_capacity(self.robots.len() * self.tasks.len());
        for (r, robot) in self.robots.iter().enumerate() {
            for (t, task) in self.tasks.iter().enumerate() {
                let shortfall = self.qualification.check(
                    &self.abilities,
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
            tasks: self.tasks.len(),
            entries,
        })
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
    if let Some((row, col, value)) = matrix.first_negative() {
        return Err(Error::Negative {
            place: format!("{place}, stage {row}, ability {col}"),
            value,
        });
    }
    Ok(())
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

    /// The assignment of greatest total benefit, tier by tier, without hysteresis (see
    /// [`crate::RoleAssigner`] for that). `problem` is the one evaluated.
    pub fn assign(&self, problem: &Problem) -> Result<Assignment> {
        assign_by_tiers(problem, self, &[], 0.0, &mut Solver::new())
    }
}
