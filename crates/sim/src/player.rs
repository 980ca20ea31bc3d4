//! Who plays: a team colour and a player's number in it.

use std::fmt;

use serde::{Deserialize, Serialize};

/// A team colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Team {
    /// The blue team.
    Blue,
    /// The yellow team.
    Yellow,
}

impl Team {
    /// The other team.
    pub fn opponent(self) -> Team {
        match self {
            Team::Blue => Team::Yellow,
            Team::Yellow => Team::Blue,
        }
    }
}

impl fmt::Display for Team {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Team::Blue => "blue",
            Team::Yellow => "yellow",
        })
    }
}

/// A robot on the field: its team and its number in the team, counting from 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct PlayerId {
    /// The robot's team.
    pub team: Team,
    /// Its number in the team, from 0.
    pub number: u8,
}

impl PlayerId {
    /// Robot `number` of `team`.
    pub fn new(team: Team, number: u8) -> Self {
        Self { team, number }
    }
}

impl fmt::Display for PlayerId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.team, self.number)
    }
}
