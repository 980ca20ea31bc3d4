//! What a learning series reports beyond the series itself: each frozen arm played on the
//! same seeds beside the learner, compared at both ends of the series and paired by seed.

use serde::Serialize;

use crate::matches::series::{LearningSummary, MatchLine, MeanInterval, SeriesReport, ShotTally};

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

/// Conversion (goals from shots / shots, pooled) and goal difference over one end of the
/// series.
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
    /// The learner's mean goal difference over them.
    pub learner_goal_difference: f64,
    /// The arm's.
    pub arm_goal_difference: f64,
    /// The learner's goal difference minus the arm's, match by match, paired by seed.
    pub paired_goal_difference: MeanInterval,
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

fn mean(values: impl ExactSizeIterator<Item = f64>) -> f64 {
    let n = values.len();
    if n == 0 {
        0.0
    } else {
        values.sum::<f64>() / n as f64
    }
}

/// One end of the series: each side's tallies and lines of the same matches.
type End<'a> = (&'a [ShotTally], &'a [MatchLine]);

fn end_comparison((learner, learner_lines): End<'_>, (arm, arm_lines): End<'_>) -> EndComparison {
    let differences: Vec<f64> = learner
        .iter()
        .zip(arm)
        .map(|(l, a)| l.conversion - a.conversion)
        .collect();
    let goal_differences: Vec<f64> = learner_lines
        .iter()
        .zip(arm_lines)
        .map(|(l, a)| l.goal_difference() - a.goal_difference())
        .collect();
    EndComparison {
        matches: learner.len(),
        learner: pooled(learner),
        arm: pooled(arm),
        paired_difference: MeanInterval::of(&differences),
        learner_goal_difference: mean(learner_lines.iter().map(MatchLine::goal_difference)),
        arm_goal_difference: mean(arm_lines.iter().map(MatchLine::goal_difference)),
        paired_goal_difference: MeanInterval::of(&goal_differences),
    }
}

impl ArmComparison {
    /// Matches at each end of a series of `n` that the comparison pools: 50, or half the
    /// series when it is shorter than 100.
    pub fn window(n: usize) -> usize {
        if n >= 100 { 50 } else { (n / 2).max(1) }
    }

    /// The arm `name`'s series against the learner's, match for match on the same seeds,
    /// at each end of the series ([`ArmComparison::window`] matches).
    pub fn of(name: &str, learner: &SeriesReport, arm: &SeriesReport) -> ArmComparison {
        Self::of_window(name, learner, arm, None)
    }

    /// [`ArmComparison::of`] over `window` matches at each end, when given (at most half
    /// the series, at least one).
    pub fn of_window(
        name: &str,
        learner: &SeriesReport,
        arm: &SeriesReport,
        window: Option<usize>,
    ) -> ArmComparison {
        let (tallies, lines) = (&learner.blue_shots_by_match, &learner.by_match);
        let (arm_tallies, arm_lines) = (&arm.blue_shots_by_match, &arm.by_match);
        let n = tallies.len().min(arm_tallies.len());
        let w = window.map_or_else(|| Self::window(n), |w| w.clamp(1, (n / 2).max(1)));
        ArmComparison {
            arm: name.to_owned(),
            first: end_comparison(
                (&tallies[..w], &lines[..w]),
                (&arm_tallies[..w], &arm_lines[..w]),
            ),
            last: end_comparison(
                (&tallies[n - w..n], &lines[n - w..n]),
                (&arm_tallies[n - w..n], &arm_lines[n - w..n]),
            ),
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
