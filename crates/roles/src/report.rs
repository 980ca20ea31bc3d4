//! The explanation of a decision, by name, for people and for JSON.

use std::fmt;

use serde::Serialize;

use crate::assignment::Assignment;
use crate::evaluation::Evaluation;
use crate::problem::Problem;

/// A solved problem explained: the assignment by name, the total benefit, and for every
/// robot its cost, reward and benefit per task and the first requirement it fails.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The pairs, by robot order.
    pub assignment: Vec<NamedPair>,
    /// Sum of the pairs' benefits.
    pub total_benefit: f64,
    /// One per robot, in robot order.
    pub explanations: Vec<RobotExplanation>,
}

/// One robot doing one task, by name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NamedPair {
    /// The robot.
    pub robot: String,
    /// Its task.
    pub task: String,
    /// Its benefit b.
    pub benefit: f64,
}

/// Why a robot got what it got.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotExplanation {
    /// The robot.
    pub robot: String,
    /// Its task, or `None` when unassigned.
    pub assigned: Option<String>,
    /// Every task, in task order.
    pub tasks: Vec<TaskExplanation>,
}

/// One (robot, task) pair explained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskExplanation {
    /// The task.
    pub task: String,
    /// Whether every stage requirement is met.
    pub qualified: bool,
    /// The first requirement that is not, if any.
    pub failed_requirement: Option<FailedRequirement>,
    /// f(rewd).
    pub reward: f64,
    /// f(cost).
    pub cost: f64,
    /// b of eq. (5).
    pub benefit: f64,
}

/// An unmet stage requirement, by name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailedRequirement {
    /// The stage, from 0.
    pub stage: usize,
    /// The ability that falls short; `None` when the stage's weighted sum does.
    pub ability: Option<String>,
    /// t_ij (or T_i).
    pub required: f64,
    /// r_ij (or R_i).
    pub available: f64,
}

impl Report {
    /// Explains `assignment` of the evaluated `problem`.
    pub fn new(problem: &Problem, evaluation: &Evaluation, assignment: &Assignment) -> Self {
        let robot_name = |r: usize| problem.robots()[r].name().to_owned();
        let task_name = |t: usize| problem.tasks()[t].name().to_owned();
        let pairs = assignment.pairs().iter();
        let assignment_by_name = pairs.map(|p| NamedPair {
            robot: robot_name(p.robot),
            task: task_name(p.task),
            benefit: p.benefit,
        });
        let explanations = (0..problem.robots().len())
            .map(|r| RobotExplanation {
                robot: robot_name(r),
                assigned: assignment.task_of(r).map(task_name),
                tasks: (0..problem.tasks().len())
                    .map(|t| {
                        let entry = evaluation.entry(r, t);
                        TaskExplanation {
                            task: task_name(t),
                            qualified: entry.shortfall.is_none(),
                            failed_requirement: entry.shortfall.map(|s| FailedRequirement {
                                stage: s.stage,
                                ability: s.ability.map(|j| problem.abilities().names()[j].clone()),
                                required: s.required,
                                available: s.available,
                            }),
                            reward: entry.reward,
                            cost: entry.cost,
                            benefit: entry.benefit,
                        }
                    })
                    .collect(),
            })
            .collect();
        Self {
            assignment: assignment_by_name.collect(),
            total_benefit: assignment.total_benefit(),
            explanations,
        }
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "assignment (total benefit {}):", self.total_benefit)?;
        for pair in &self.assignment {
            writeln!(
                f,
                "  {} -> {} (benefit {})",
                pair.robot, pair.task, pair.benefit
            )?;
        }
        for robot in &self.explanations {
            if robot.assigned.is_none() {
                writeln!(f, "  {} -> unassigned", robot.robot)?;
            }
        }
        writeln!(f, "explanations:")?;
        for robot in &self.explanations {
            writeln!(f, "  {}:", robot.robot)?;
            for task in &robot.tasks {
                let why = match &task.failed_requirement {
                    None if task.reward < task.cost => "qualified, but reward < cost".to_owned(),
                    None => "qualified".to_owned(),
                    Some(failed) => match &failed.ability {
                        Some(ability) => format!(
                            "not qualified: stage {} needs {ability} {}, has {}",
                            failed.stage,
                            num(failed.required),
                            num(failed.available)
                        ),
                        None => format!(
                            "not qualified: stage {} needs weighted sum {}, has {}",
                            failed.stage,
                            num(failed.required),
                            num(failed.available)
                        ),
                    },
                };
                writeln!(
                    f,
                    "    {}: {why}; reward {}, cost {}, benefit {}",
                    task.task,
                    num(task.reward),
                    num(task.cost),
                    num(task.benefit)
                )?;
            }
        }
        Ok(())
    }
}

/// A number for people: at most 6 decimals, no trailing zeros (0.1 - 0.0 prints as 0.1,
/// not 0.09999999999999998). JSON output keeps every digit.
fn num(x: f64) -> String {
    let text = format!("{x:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".to_owned()
    } else {
        text.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers_print_without_float_noise() {
        assert_eq!(num(1.2 - 1.1), "0.1");
        assert_eq!(num(2.0), "2");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(0.125), "0.125");
    }
}
