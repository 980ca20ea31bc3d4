//! Dynamic reassignment with hysteresis.

use crate::assignment::{Assignment, assign_by_tiers};
use crate::error::Result;
use crate::evaluation::Evaluation;
use crate::lsap::Solver;
use crate::problem::Problem;
use crate::range::{Range, check};

/// Keeps the team's current assignment and reassigns when states change. Each current
/// (robot, task) pair that still has a benefit above 0 counts `switching_bonus` more in the
/// next solve, so roles change only when the gain beats the bonus: two robots whose
/// benefits differ by sensor noise do not swap roles every frame. Robots and tasks are
/// remembered by name, so robots may join, leave or be reordered between solves.
#[derive(Debug, Clone)]
pub struct RoleAssigner {
    switching_bonus: f64,
    current: Vec<(String, String)>,
    solver: Solver,
    holds: Vec<Option<usize>>,
}

impl RoleAssigner {
    /// An assigner with no current assignment; `switching_bonus` is finite and `>= 0`, in
    /// the units of the benefit.
    pub fn new(switching_bonus: f64) -> Result<Self> {
        check(switching_bonus, Range::Weight, || {
            "switching bonus".to_owned()
        })?;
        Ok(Self {
            switching_bonus,
            current: Vec::new(),
            solver: Solver::new(),
            holds: Vec::new(),
        })
    }

    /// The bonus given to current pairs.
    pub fn switching_bonus(&self) -> f64 {
        self.switching_bonus
    }

    /// The current assignment as (robot name, task name) pairs.
    pub fn current(&self) -> &[(String, String)] {
        &self.current
    }

    /// Replaces the current assignment (say, roles restored after a restart). Names that
    /// match no robot or task in a later solve are ignored there.
    pub fn set_current(&mut self, pairs: Vec<(String, String)>) {
        self.current = pairs;
    }

    /// The assignment of greatest total benefit plus switching bonus, tier by tier, for the
    /// evaluated `problem`; it becomes the current one. The reported benefits are the real
    /// ones, without the bonus.
    pub fn reassign(&mut self, problem: &Problem, evaluation: &Evaluation) -> Result<Assignment> {
        self.holds.clear();
        self.holds.resize(problem.robots().len(), None);
        for (robot, task) in &self.current {
            if let (Some(r), Some(t)) = (problem.robot_index(robot), problem.task_index(task)) {
                self.holds[r] = Some(t);
            }
        }
        let assignment = assign_by_tiers(
            problem,
            evaluation,
            &self.holds,
            self.switching_bonus,
            &mut self.solver,
        )?;
        self.current.clear();
        self.current.extend(assignment.pairs().iter().map(|p| {
            (
                problem.robots()[p.robot].name().to_owned(),
                problem.tasks()[p.task].name().to_owned(),
            )
        }));
        Ok(assignment)
    }
}
