//! Generic role assignment for robot teams (Section 3 of the paper): which robot does which
//! task, from what each task needs, what each robot can do, what it costs and what it earns.
//! It knows nothing of soccer; a warehouse or rescue team uses it as it is.
//!
//! A [`Problem`] holds the [`AbilitySet`] (named unitary abilities c_j), the [`Task`]s with
//! their requirement matrices A_t (stages x abilities, eq. (3)) and priority tiers, and the
//! [`Robot`]s with one ability matrix A_r per task (eq. (4)). [`Problem::evaluate`] applies
//! the [`Qualification`] rule and the caller's [`Cost`] and [`Reward`] to get each pair's
//! benefit (eq. (5)); [`Evaluation::assign`] or a [`RoleAssigner`] (with hysteresis) then
//! finds the assignment of greatest total benefit with the exact [`Solver`], and a
//! [`Report`] explains it.
//!
//! ```
//! use hymas_roles::{AbilitySet, Matrix, Problem, Robot, RoleAssigner, Task};
//!
//! let abilities = AbilitySet::new(["speed", "goalkeeping"])?;
//! let keeper = Task::new("keeper", Matrix::from_rows(&[[0.0, 0.8]], "keeper")?);
//! let striker = Task::new("striker", Matrix::from_rows(&[[0.6, 0.0], [0.9, 0.0]], "striker")?)
//!     .with_tier(1);
//! // Each robot has the same abilities at every stage of every task here.
//! let robot = |name: &str, speed: f64, keeping: f64| -> hymas_roles::Result<Robot> {
//!     let row = [speed, keeping];
//!     let (one, two) = (Matrix::from_rows(&[row], name)?, Matrix::from_rows(&[row, row], name)?);
//!     Ok(Robot::new(name, vec![one, two]))
//! };
//! let robots = vec![robot("a", 1.0, 0.9)?, robot("b", 0.7, 0.9)?];
//! let problem = Problem::new(abilities, vec![keeper, striker], robots)?;
//!
//! // Reward 2 for any task; cost is robot a's distance to the ball, 1 for b.
//! let evaluation = problem.evaluate(&|_, _| 2.0, &|robot, _| if robot == 0 { 0.5 } else { 1.0 })?;
//! let mut assigner = RoleAssigner::new(0.1)?;
//! let assignment = assigner.reassign(&problem, &evaluation)?;
//! // The keeper tier goes first (a is cheaper), and b is too slow for stage 1 of striker.
//! assert_eq!(assignment.task_of(0), Some(0));
//! assert_eq!(assignment.task_of(1), None);
//! assert_eq!(assignment.total_benefit(), 1.5);
//! # Ok::<(), hymas_roles::Error>(())
//! ```
#![deny(missing_docs)]

mod ability;
mod assigner;
mod assignment;
mod benefit;
mod error;
mod evaluation;
mod lsap;
mod matrix;
mod problem;
mod problem_file;
mod qualification;
mod range;
mod report;
mod robot;
mod task;

pub use ability::AbilitySet;
pub use assigner::RoleAssigner;
pub use assignment::{Assignment, Pair};
pub use benefit::{Cost, Reward, benefit};
pub use error::{Error, Result};
pub use evaluation::{Entry, Evaluation};
pub use lsap::{Solver, linear_sum_assignment};
pub use matrix::Matrix;
pub use problem::Problem;
pub use problem_file::ProblemFile;
pub use qualification::{Qualification, Shortfall};
pub use range::MAX_MAGNITUDE;
pub use report::{FailedRequirement, NamedPair, Report, RobotExplanation, TaskExplanation};
pub use robot::Robot;
pub use task::Task;

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
