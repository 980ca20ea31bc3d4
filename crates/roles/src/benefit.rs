//! Cost and reward functions and the benefit of eq. (5).

use crate::matrix::Matrix;

/// f(cost): what it costs robot `robot` to do task `task` (time, energy, ...). Indices are
/// into the problem's robots and tasks. Any `Fn(usize, usize) -> f64` is a `Cost`, and so is
/// a robots x tasks [`Matrix`].
pub trait Cost {
    /// The cost; must be finite.
    fn cost(&self, robot: usize, task: usize) -> f64;
}

/// f(rewd): what robot `robot` earns by doing task `task`. Any `Fn(usize, usize) -> f64`
/// is a `Reward`, and so is a robots x tasks [`Matrix`].
pub trait Reward {
    /// The reward; must be finite.
    fn reward(&self, robot: usize, task: usize) -> f64;
}

impl<F: Fn(usize, usize) -> f64> Cost for F {
    fn cost(&self, robot: usize, task: usize) -> f64 {
        self(robot, task)
    }
}

impl<F: Fn(usize, usize) -> f64> Reward for F {
    fn reward(&self, robot: usize, task: usize) -> f64 {
        self(robot, task)
    }
}

/// A robots x tasks table; panics if the table is smaller than the problem.
impl Cost for Matrix {
    fn cost(&self, robot: usize, task: usize) -> f64 {
        self.get(robot, task)
    }
}

/// A robots x tasks table; panics if the table is smaller than the problem.
impl Reward for Matrix {
    fn reward(&self, robot: usize, task: usize) -> f64 {
        self.get(robot, task)
    }
}

/// Eq. (5): b = f(rewd) - f(cost) if the robot is qualified (A_r(i) >= A_t(i) for every
/// stage) and f(rewd) >= f(cost), else 0. Never negative.
pub fn benefit(qualified: bool, reward: f64, cost: f64) -> f64 {
    if qualified && reward >= cost {
        reward - cost
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn benefit_needs_both_qualification_and_reward_at_least_cost() {
        assert_eq!(benefit(true, 3.0, 1.0), 2.0);
        assert_eq!(benefit(false, 3.0, 1.0), 0.0);
        assert_eq!(benefit(true, 1.0, 3.0), 0.0);
        assert_eq!(benefit(true, 2.0, 2.0), 0.0);
    }

    #[test]
    fn closures_and_tables_are_costs_and_rewards() {
        let table = Matrix::from_rows(&[[1.0, 2.0]], "t").unwrap();
        assert_eq!(Cost::cost(&table, 0, 1), 2.0);
        let closure = |r: usize, t: usize| (r + t) as f64;
        assert_eq!(Reward::reward(&closure, 2, 3), 5.0);
    }
}
