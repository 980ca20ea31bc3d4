//! What a match reports: per side, goals, possession, shots, role changes, how fast the
//! master went on without a failed robot, and the first roles of robots that joined.

use hymas_sim::Team;
use serde::{Deserialize, Serialize};

use crate::learning::{AttackRecord, LearningTally, ShotRecord};
use crate::master::Role;
use crate::matches::setup::TeamKind;

/// What happened to one side.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SideReport {
    /// The team that played it.
    pub team: TeamKind,
    /// Goals scored.
    pub goals: u32,
    /// Share of the time the side touched the ball last, in [0, 1].
    pub possession: f64,
    /// Shots: the ball leaving a robot of the side toward the goal mouth at speed.
    pub shots: u32,
    /// Role changes of its robots (hymas only), not counting the first roles.
    pub role_changes: u32,
    /// Role changes per minute.
    pub role_changes_per_minute: f64,
    /// For each failure of one of its robots that held a role: seconds until the master's
    /// assignment went on without it (its role held by another, or dropped when fewer
    /// robots play without it).
    pub reassignment_latencies: Vec<f64>,
    /// For each robot that joined: its number, and its first role (none if refused).
    pub joined: Vec<(u8, Option<Role>)>,
    /// Every shot its attackers committed to, with what the decision saw and how it ended.
    #[serde(default)]
    pub shot_records: Vec<ShotRecord>,
    /// Every attack its robots reported, when its master learned which types attack well.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub attack_records: Vec<AttackRecord>,
    /// What its learning counted, when it learned during play.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learning: Option<LearningTally>,
}

/// What a side counts itself (the match counts goals, possession and shots).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SideTally {
    /// See [`SideReport::role_changes`].
    pub role_changes: u32,
    /// See [`SideReport::reassignment_latencies`].
    pub reassignment_latencies: Vec<f64>,
    /// See [`SideReport::joined`].
    pub joined: Vec<(u8, Option<Role>)>,
}

/// A played match.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MatchReport {
    /// The seed.
    pub seed: u64,
    /// Simulated seconds.
    pub seconds: f64,
    /// Blue's side.
    pub blue: SideReport,
    /// Yellow's side.
    pub yellow: SideReport,
    /// Goals in order: (time, scoring team).
    pub goals: Vec<(f64, Team)>,
}

impl MatchReport {
    /// Blue's goals minus yellow's.
    pub fn goal_difference(&self) -> i64 {
        i64::from(self.blue.goals) - i64::from(self.yellow.goals)
    }
}
