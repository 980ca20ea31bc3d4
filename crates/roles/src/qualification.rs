//! Whether a robot is qualified for a task, "A_r(i) >= A_t(i), i = 1..m" (Section 3), in
//! either of its two readings.

use serde::{Deserialize, Serialize};

use crate::ability::AbilitySet;
use crate::matrix::Matrix;

/// How "A_r(i) >= A_t(i)" is read for each stage i.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Qualification {
    /// Every ability of every stage meets its requirement: r_ij >= t_ij for all i, j. A
    /// robot that cannot shoot is never a striker however fast it is.
    #[default]
    Componentwise,
    /// Each stage's combined ability meets the combined requirement, eqs. (1)-(4) read
    /// literally: R_i = sum_j r_ij c_j >= T_i = sum_j t_ij c_j, with the values c_j of the
    /// [`AbilitySet`]. A surplus in one ability makes up for a lack in another.
    WeightedSum,
}

/// The first requirement a robot fails for a task.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Shortfall {
    /// The stage (row of A_t), from 0.
    pub stage: usize,
    /// The ability (column) that falls short; `None` for a weighted-sum failure, which is
    /// the stage's sum.
    pub ability: Option<usize>,
    /// t_ij, or T_i for a weighted sum.
    pub required: f64,
    /// r_ij, or R_i for a weighted sum.
    pub available: f64,
}

impl Qualification {
    /// `None` when `available` (A_r) meets `required` (A_t) at every stage, else the first
    /// failing stage (and ability) in row-major order. The matrices have the same shape.
    pub fn check(
        self,
        abilities: &AbilitySet,
        required: &Matrix,
        available: &Matrix,
    ) -> Option<Shortfall> {
        for stage in 0..required.rows() {
            let (need, have) = (required.row(stage), available.row(stage));
            match self {
                Self::Componentwise => {
                    if let Some(j) = need.iter().zip(have).position(|(t, r)| r < t) {
                        return Some(Shortfall {
                            stage,
                            ability: Some(j),
                            required: need[j],
                            available: have[j],
                        });
                    }
                }
                Self::WeightedSum => {
                    let weigh = |row: &[f64]| -> f64 {
                        row.iter().zip(abilities.values()).map(|(w, c)| w * c).sum()
                    };
                    let (total_need, total_have) = (weigh(need), weigh(have));
                    if total_have < total_need {
                        return Some(Shortfall {
                            stage,
                            ability: None,
                            required: total_need,
                            available: total_have,
                        });
                    }
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(rows: &[&[f64]]) -> Matrix {
        Matrix::from_rows(rows, "test").unwrap()
    }

    #[test]
    fn componentwise_names_the_first_failing_stage_and_ability() {
        let set = AbilitySet::new(["speed", "kick"]).unwrap();
        let need = m(&[&[0.5, 0.0], &[0.2, 0.8]]);
        let have = m(&[&[0.9, 0.1], &[0.9, 0.3]]);
        let failure = Qualification::Componentwise
            .check(&set, &need, &have)
            .unwrap();
        assert_eq!((failure.stage, failure.ability), (1, Some(1)));
    }

    #[test]
    fn weighted_sum_lets_surplus_make_up_for_a_lack() {
        let set = AbilitySet::new(["speed", "kick"]).unwrap();
        let need = m(&[&[0.2, 0.8]]);
        let have = m(&[&[0.9, 0.3]]);
        assert!(
            Qualification::WeightedSum
                .check(&set, &need, &have)
                .is_none()
        );
        assert!(
            Qualification::Componentwise
                .check(&set, &need, &have)
                .is_some()
        );
        let set = set.with_values(&[0.1, 1.0]).unwrap();
        let failure = Qualification::WeightedSum
            .check(&set, &need, &have)
            .unwrap();
        assert_eq!((failure.stage, failure.ability), (0, None));
    }
}
