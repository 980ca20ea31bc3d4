//! The assignment of greatest total benefit, priority tier by priority tier.

use serde::Serialize;

use crate::error::Result;
use crate::evaluation::Evaluation;
use crate::lsap::Solver;
use crate::matrix::Matrix;
use crate::problem::Problem;

/// One robot doing one task.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pair {
    /// Robot index.
    pub robot: usize,
    /// Task index.
    pub task: usize,
    /// Its benefit b (eq. (5)), `> 0`.
    pub benefit: f64,
}

/// Who does what: at most one task per robot and one robot per task, only pairs with a
/// benefit above 0 (a pair with b = 0 counts as unassigned).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Assignment {
    pairs: Vec<Pair>,
    total_benefit: f64,
}

impl Assignment {
    /// The pairs, sorted by robot.
    pub fn pairs(&self) -> &[Pair] {
        &self.pairs
    }

    /// The sum of the pairs' benefits (without any switching bonus).
    pub fn total_benefit(&self) -> f64 {
        self.total_benefit
    }

    /// The task of robot `robot`, if it has one.
    pub fn task_of(&self, robot: usize) -> Option<usize> {
        self.pairs.iter().find(|p| p.robot == robot).map(|p| p.task)
    }

    /// The robot doing task `task`, if any.
    pub fn robot_of(&self, task: usize) -> Option<usize> {
        self.pairs.iter().find(|p| p.task == task).map(|p| p.robot)
    }
}

/// Written here, beside the solve it runs, so evaluations know nothing of assignments.
impl Evaluation {
    /// The assignment of greatest total benefit, tier by tier, without hysteresis (see
    /// [`crate::RoleAssigner`] for that). `problem` is the one evaluated.
    pub fn assign(&self, problem: &Problem) -> Result<Assignment> {
        assign_by_tiers(problem, self, &[], 0.0, &mut Solver::new())
    }
}

/// Solves tier after tier (lowest first): each tier's tasks get the assignment of greatest
/// total benefit among the robots no lower tier took. `current[robot]` is the task a robot
/// holds now; a current pair that still has b > 0 counts `bonus` more in the solve.
pub(crate) fn assign_by_tiers(
    problem: &Problem,
    evaluation: &Evaluation,
    current: &[Option<usize>],
    bonus: f64,
    solver: &mut Solver,
) -> Result<Assignment> {
    let robots = evaluation.robots();
    let mut tiers: Vec<u32> = problem.tasks().iter().map(|t| t.tier()).collect();
    tiers.sort_unstable();
    tiers.dedup();
    let mut taken = vec![false; robots];
    let mut pairs = Vec::new();
    let mut free_robots = Vec::with_capacity(robots);
    let mut tier_tasks = Vec::new();
    let mut table = Vec::new();
    for tier in tiers {
        tier_tasks.clear();
        tier_tasks.extend(
            (problem.tasks().iter().enumerate())
                .filter(|(_, t)| t.tier() == tier)
                .map(|(k, _)| k),
        );
        free_robots.clear();
        free_robots.extend((0..robots).filter(|&r| !taken[r]));
        if free_robots.is_empty() {
            break;
        }
        table.clear();
        for &r in &free_robots {
            for &t in &tier_tasks {
                let b = evaluation.benefit(r, t);
                let holds = current.get(r).copied().flatten() == Some(t);
                table.push(if holds && b > 0.0 { b + bonus } else { b });
            }
        }
        let matrix = Matrix::new(
            free_robots.len(),
            tier_tasks.len(),
            std::mem::take(&mut table),
            "tier benefits",
        )?;
        for (row, col) in solver.maximize(&matrix)? {
            let (robot, task) = (free_robots[row], tier_tasks[col]);
            let benefit = evaluation.benefit(robot, task);
            if benefit > 0.0 {
                taken[robot] = true;
                pairs.push(Pair {
                    robot,
                    task,
                    benefit,
                });
            }
        }
        table = matrix.into_data();
    }
    pairs.sort_by_key(|p| p.robot);
    let total_benefit = pairs.iter().map(|p| p.benefit).sum();
    Ok(Assignment {
        pairs,
        total_benefit,
    })
}
