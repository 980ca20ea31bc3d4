//! The soccer roles the master assigns, by name in the rules file, traces and replays.

use serde::{Deserialize, Serialize};

use crate::error::TeamError;
use crate::names::unknown_name;

/// A soccer role: a task of the role-assignment model (its requirement matrix and reward
/// are in [`crate::master::ROLES`]).
// Serialised by `name` and read back by `FromStr`: one spelling for every format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
pub enum Role {
    /// Keeps the goal line and clears the ball from the goal area.
    Goalkeeper,
    /// Approaches the ball from behind, dribbles and shoots.
    Attacker,
    /// Holds the middle of the wall across the own goal and blocks.
    Defender,
    /// Holds a flank of the wall and plays a ball from further away.
    Supporter,
    /// Holds the other flank of the wall.
    Sweeper,
    /// Waits beside the attacker on the far side of the field.
    Wing,
}

hymas_sim::text_form!(Role, TeamError, |text| unknown_name("role", &Role::ALL, Role::name, text), [
    Goalkeeper => "goalkeeper",
    Attacker => "attacker",
    Defender => "defender",
    Supporter => "supporter",
    Sweeper => "sweeper",
    Wing => "wing",
]);

impl From<Role> for &'static str {
    fn from(role: Role) -> Self {
        role.name()
    }
}

impl TryFrom<String> for Role {
    type Error = TeamError;
    fn try_from(name: String) -> Result<Self, TeamError> {
        name.parse()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_role_reads_back_from_its_name_and_a_typo_is_an_error() {
        for role in Role::ALL {
            assert_eq!(role.to_string().parse::<Role>().unwrap(), role);
        }
        let error = "goalie".parse::<Role>().unwrap_err().to_string();
        assert!(
            error.contains("goalie") && error.contains("goalkeeper"),
            "{error}"
        );
    }

    #[test]
    fn a_role_serialises_as_its_name() {
        let json = serde_json::to_string(&Role::Goalkeeper).unwrap();
        assert_eq!(json, "\"goalkeeper\"");
        assert_eq!(
            serde_json::from_str::<Role>(&json).unwrap(),
            Role::Goalkeeper
        );
        assert!(serde_json::from_str::<Role>("\"goalie\"").is_err());
    }
}
