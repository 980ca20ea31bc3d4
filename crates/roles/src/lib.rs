//! Generic role assignment for robot teams (Section 3 of the paper): ability sets, task
//! requirement matrices, robot ability matrices, cost and reward, the benefit of eq. (5) and
//! the assignment that maximises the team's total benefit. It knows nothing of soccer.
//!
//! Filled by issue 3.
