//! What a learning series reports beyond the series itself: each frozen arm played on the
//! same seeds beside the learner, compared at both ends of the series and paired by seed.

use serde::Serialize;

use crate::matches::series::{LearningSummary, MeanInterval, SeriesReport, ShotTally};

/// One frozen arm beside the learner, at both ends of the series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmComparison {
    /// The arm's shooting decision.
    pub arm: String,
    /// Its conversion over the first matches, and the learner's.
    pub first: EndComparison,
    /// The same over the last matches.
    pub last: EndComparison,
}

/// Conversion (goals from shots / shots, pooled) over one end of the series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EndComparison {
    /// Matches pooled.
    pub matches: usize,
    /// The learner's conversion over them.
    pub learner: f64,
    /// The arm's.
    pub arm: f64,
    /// The learner's per-match conversion minus the arm's, paired by seed.
    pub paired_difference: MeanInterval,
}

fn pooled(tallies: &[ShotTally]) -> f64 {
    let shots: usize = tallies.iter().map(|t| t.shots).sum();
    let goals: usize = tallies.iter().map(|t| t.goals_from_shots).sum();
    if shots == 0 {
        0.0
    } else {
        goals as f64 / shots as f64
    }
}

fn end_comparison(learner: &[ShotTally], arm: &[ShotTally]) -> EndComparison {
    let differences: Vec<f64> = learner
        .iter()
        .zip(arm)
        .map(|(l, a)| l.conversion - a.conversion)
        .collect();
    EndComparison {
        matches: learner.len(),
        learner: pooled(learner),
        arm: pooled(arm),
        paired_difference: MeanInterval::of(&differences),
    }
}

impl ArmComparison {
    /// Matches at each end of a series of `n` that the comparison pools: 50, or half the
    /// series when it is shorter than 100.
    pub fn window(n: usize) -> usize {
        if n >= 100 { 50 } else { (n / 2).max(1) }
    }

    /// The arm `name`'s tallies against the learner's, match for match on the same seeds,
    /// at each end of the series.
    pub fn of(name: &str, learner: &[ShotTally], arm: &[ShotTally]) -> ArmComparison {
        let w = Self::window(learner.len());
        let n = learner.len();
        ArmComparison {
            arm: name.to_owned(),
            first: end_comparison(&learner[..w], &arm[..w]),
            last: end_comparison(&learner[n - w..], &arm[n - w..]),
        }
    }
}

/// A learning series as `hymas match --series N --learn --json` prints it: the series,
/// then its learning and comparison.
#[derive(Serialize)]
pub struct LearningSeriesReport<'a> {
    /// The series.
    #[serde(flatten)]
    pub series: &'a SeriesReport,
    /// What blue learned, match by match.
    pub learning: LearningSummary,
    /// Matches taken from the store rather than played.
    pub resumed: usize,
    /// The frozen arms beside the learner, if any were played.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub comparison: Vec<ArmComparison>,
    /// Whether Ctrl-C stopped the series early.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub interrupted: bool,
}
