//! The hymas robot-soccer team: world model, strategies and rules, soccer roles, skills,
//! path planning and the shooting decision, built on `hymas-agents`, `hymas-roles`,
//! `hymas-rbf` and `hymas-sim`.
//!
//! Filled by issues 5 and 7.
