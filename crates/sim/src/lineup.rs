//! Who plays: the robot types of each team, and where they stand at kick-off.

use serde::{Deserialize, Serialize};

use crate::config::RobotType;
use crate::field::{FieldGeometry, Side};
use hymas_geom::Pose;

/// The largest team a field holds in the kick-off formation.
pub const MAX_TEAM_SIZE: usize = 11;

/// The robot types of both teams, by robot number.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lineup {
    /// Blue's robot types; robot k is `blue[k]`.
    pub blue: Vec<String>,
    /// Yellow's robot types.
    pub yellow: Vec<String>,
}

impl Lineup {
    /// `team_size` standard robots a side.
    pub fn uniform(team_size: usize) -> Self {
        let team = vec![RobotType::STANDARD.to_owned(); team_size];
        Self {
            blue: team.clone(),
            yellow: team,
        }
    }
}

/// Where robot `index` of a team of `team_size` defending `side` stands at kick-off:
/// robot 0 keeps goal, the others stand in columns of up to three across their own half,
/// all facing the opponent's goal.
pub fn kickoff_pose(field: &FieldGeometry, side: Side, index: usize, team_size: usize) -> Pose {
    let s = side.sign();
    let theta = if s < 0.0 { 0.0 } else { std::f64::consts::PI };
    let half = field.length / 2.0;
    if index == 0 {
        return Pose::new(s * (half - 0.08), 0.0, theta);
    }
    let players = team_size.saturating_sub(1).max(1);
    let columns = players.div_ceil(3);
    let k = index - 1;
    let column = k / 3;
    let in_column = (players - column * 3).min(3);
    let row = k % 3;
    // Columns from deep (near the goal) to shallow (near the centre line).
    let depth = if columns == 1 {
        0.5
    } else {
        column as f64 / (columns - 1) as f64
    };
    let x = s * (half * (0.7 - 0.55 * depth));
    let y = (row as f64 + 1.0) / (in_column as f64 + 1.0) * field.width - field.width / 2.0;
    Pose::new(x, y, theta)
}

#[cfg(test)]
mod tests {
    use hymas_geom::distance;

    use super::*;

    #[test]
    fn kickoff_formation_keeps_robots_apart_and_in_their_half() {
        for field in [
            FieldGeometry::middle_league(),
            FieldGeometry::small_league(),
        ] {
            for n in 1..=MAX_TEAM_SIZE {
                let poses: Vec<_> = (0..n)
                    .map(|i| kickoff_pose(&field, Side::Left, i, n))
                    .collect();
                for (i, a) in poses.iter().enumerate() {
                    assert!(
                        a.x < -0.1 && field.contains(a.position(), 0.05),
                        "{n} {a:?}"
                    );
                    for b in &poses[i + 1..] {
                        assert!(
                            distance(a.position(), b.position()) > 0.12,
                            "{n}: {a:?} {b:?}"
                        );
                    }
                }
            }
        }
    }
}
