//! Who plays: a team colour and a player's number in it, with their one text form
//! (`blue`, `blue:2`), which every command, file and page reads and writes.

use std::fmt;
use std::str::FromStr;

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

crate::text_form!(Team, PlayerParseError, PlayerParseError::UnknownColour, [
    Blue => "blue",
    Yellow => "yellow",
]);

/// Text that is not a team colour or a player.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlayerParseError {
    /// A colour other than blue or yellow.
    #[error("unknown team colour \"{0}\"; expected blue or yellow")]
    UnknownColour(String),
    /// Not `TEAM:NUMBER`.
    #[error("\"{0}\" is not TEAM:ROBOT, for example blue:2")]
    NotPlayer(String),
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

/// `blue:2`: robot 2 of blue.
impl FromStr for PlayerId {
    type Err = PlayerParseError;
    fn from_str(s: &str) -> Result<Self, PlayerParseError> {
        let (team, number) = s
            .split_once(':')
            .ok_or_else(|| PlayerParseError::NotPlayer(s.to_owned()))?;
        let number = number
            .parse()
            .map_err(|_| PlayerParseError::NotPlayer(s.to_owned()))?;
        Ok(PlayerId::new(team.parse()?, number))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_player_reads_back_what_it_prints() {
        for team in Team::ALL {
            let player = PlayerId::new(team, 3);
            assert_eq!(player.to_string().parse::<PlayerId>(), Ok(player));
            assert_eq!(team.to_string().parse::<Team>(), Ok(team));
        }
    }

    #[test]
    fn bad_players_say_what_was_expected() {
        let colour = "red".parse::<Team>().unwrap_err().to_string();
        assert!(colour.contains("expected blue or yellow"), "{colour}");
        assert!(matches!(
            "red:1".parse::<PlayerId>(),
            Err(PlayerParseError::UnknownColour(_))
        ));
        for bad in ["blue", "blue:", "blue:x", "blue:300", "Blue:1"] {
            assert!(bad.parse::<PlayerId>().is_err(), "{bad}");
        }
    }
}
