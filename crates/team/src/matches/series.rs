//! A seeded series of matches: each played on its own thread, then summed up as means with
//! 95% confidence intervals (Student's t); or, when blue learns, played in order, each
//! match starting from the shots of those before.

use std::sync::Arc;

use hymas_sim::{SimConfig, Team};
use hymas_watch::{Unwatched, Watch};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Result, TeamError};
use crate::learning::{
    AttackRecord, AttackTally, LearningTally, SearchesAhead, ShotOutcome, ShotRecord,
};
use crate::matches::game::Match;
use crate::matches::report::MatchReport;
use crate::matches::setup::{MatchSetup, TeamKind, ValidTeamConfig};
use crate::matches::side::BlueKnowledge;
use crate::matches::side::LearningStart;
use crate::shooting::ShotDecision;

/// A sample's mean and its 95% confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanInterval {
    /// Number of values.
    pub n: usize,
    /// Their mean.
    pub mean: f64,
    /// Lower end of the 95% interval of the mean.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl MeanInterval {
    /// The mean and interval of `values` (the interval is the mean itself for fewer than
    /// two values).
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        if n == 0 {
            return Self {
                n,
                mean: f64::NAN,
                low: f64::NAN,
                high: f64::NAN,
            };
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        if n < 2 {
            return Self {
                n,
                mean,
                low: mean,
                high: mean,
            };
        }
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let half = t_975(n - 1) * (var / n as f64).sqrt();
        Self {
            n,
            mean,
            low: mean - half,
            high: mean + half,
        }
    }
}

/// The 97.5% quantile of Student's t with `df` degrees of freedom.
fn t_975(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => TABLE[df - 1],
        31..=40 => 2.021,
        41..=60 => 2.000,
        61..=120 => 1.980,
        _ => 1.960,
    }
}

/// A series' results: means over the matches, blue's side first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesReport {
    /// Matches played.
    pub matches: usize,
    /// Blue's team.
    pub blue: TeamKind,
    /// Yellow's team.
    pub yellow: TeamKind,
    /// Blue's goals minus yellow's.
    pub goal_difference: MeanInterval,
    /// Blue's goals.
    pub blue_goals: MeanInterval,
    /// Yellow's goals.
    pub yellow_goals: MeanInterval,
    /// Blue's share of possession.
    pub blue_possession: MeanInterval,
    /// Blue's shots.
    pub blue_shots: MeanInterval,
    /// Yellow's shots.
    pub yellow_shots: MeanInterval,
    /// Blue's role changes per minute.
    pub blue_role_changes_per_minute: MeanInterval,
    /// Seconds from a blue robot's breakdown until another robot held its role, over every
    /// breakdown of the series whose role was refilled (absent without blue breakdowns).
    pub blue_reassignment_latency: Option<MeanInterval>,
    /// Blue breakdowns scheduled within the matches.
    pub blue_breakdowns: usize,
    /// How many of those had their role refilled.
    pub blue_roles_refilled: usize,
    /// Matches blue won.
    pub wins: usize,
    /// Matches drawn.
    pub draws: usize,
    /// Matches blue lost.
    pub losses: usize,
    /// For each match in order, blue's committed shots and how many scored.
    pub blue_shots_by_match: Vec<ShotTally>,
    /// Each match in order: its seed and both sides' goals, for comparisons paired by seed.
    #[serde(default)]
    pub by_match: Vec<MatchLine>,
}

/// One match of a series, for comparisons paired by seed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MatchLine {
    /// The match's seed.
    pub seed: u64,
    /// Blue's goals.
    pub blue_goals: u32,
    /// Yellow's goals.
    pub yellow_goals: u32,
    /// Blue's shots.
    pub blue_shots: u32,
    /// Yellow's shots.
    pub yellow_shots: u32,
    /// Blue's share of possession.
    pub blue_possession: f64,
}

impl MatchLine {
    /// Blue's goals minus yellow's.
    pub fn goal_difference(&self) -> f64 {
        f64::from(self.blue_goals) - f64::from(self.yellow_goals)
    }
}

/// A side's committed shots in one match ([`SideReport::shot_records`](crate::matches::SideReport)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShotTally {
    /// Shots committed.
    pub shots: usize,
    /// Those that ended in a goal.
    pub goals_from_shots: usize,
    /// goals_from_shots / shots; 0 without shots.
    pub conversion: f64,
}

impl ShotTally {
    /// The tally of `records`.
    pub fn of(records: &[ShotRecord]) -> Self {
        let shots = records.len();
        let goals_from_shots = records
            .iter()
            .filter(|r| r.outcome == ShotOutcome::Goal)
            .count();
        Self {
            shots,
            goals_from_shots,
            conversion: if shots == 0 {
                0.0
            } else {
                goals_from_shots as f64 / shots as f64
            },
        }
    }
}

/// Plays `n` matches of `setup` with seeds `setup.seed` to `setup.seed + n - 1`, in
/// parallel; the reports come in seed order whatever the thread count.
pub fn play_series(
    sim: &SimConfig,
    team: &ValidTeamConfig,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    n: u64,
) -> Result<Vec<MatchReport>> {
    play_series_watched(sim, team, setup, shot, n, &Unwatched)
}

/// [`play_series`], watched. Stopped, it returns the matches played from the first seed
/// on without a gap (a match still running is finished first), so the seeds reported stay
/// `setup.seed..`; fewer than `n` tell it was stopped.
pub fn play_series_watched(
    sim: &SimConfig,
    team: &ValidTeamConfig,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    n: u64,
    watch: &(dyn Watch<MatchReport> + Sync),
) -> Result<Vec<MatchReport>> {
    play_series_of_blue(sim, team, setup, (shot, None), n, watch)
}

/// [`play_series_watched`] with blue playing by its own knowledge, when given.
pub fn play_series_of_blue(
    sim: &SimConfig,
    team: &ValidTeamConfig,
    setup: &MatchSetup,
    (shot, blue): (&Arc<dyn ShotDecision>, Option<&BlueKnowledge>),
    n: u64,
    watch: &(dyn Watch<MatchReport> + Sync),
) -> Result<Vec<MatchReport>> {
    if n > 0 && setup.seed.checked_add(n - 1).is_none() {
        return Err(crate::TeamError::Match {
            field: crate::MatchField::Seed,
            message: format!(
                "a series of {n} from seed {} would pass the largest seed, {}",
                setup.seed,
                u64::MAX
            ),
        });
    }
    let played: Vec<Option<MatchReport>> = (0..n)
        .into_par_iter()
        .map(|k| {
            if watch.stopped() {
                return Ok(None);
            }
            let mut s = setup.clone();
            s.seed = setup.seed + k;
            let report = Match::with_blue(sim, team, &s, shot.clone(), blue)?.play()?;
            watch.done(&report);
            Ok(Some(report))
        })
        .collect::<Result<_>>()?;
    Ok(played.into_iter().map_while(|report| report).collect())
}

/// What blue's learning did over a learning series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearningSummary {
    /// Models trained and shared, over every match.
    pub model_versions: u64,
    /// Shot records at the end: the experience the next match would start from.
    pub experience: usize,
    /// Share of those shots that explored.
    pub exploration_rate: f64,
    /// Control cycles that waited for a retrain not ready when due.
    pub waits: u64,
    /// Retrains that failed (their shots kept for the next).
    pub failed_retrains: u64,
    /// Shot reports the master could not read.
    pub unreadable_reports: usize,
    /// Why the last failed retrain failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last_failure: Option<String>,
    /// Each match in order: what it learned from and what it learned.
    #[serde(default)]
    pub by_match: Vec<LearningMatch>,
}

/// What one match of a learning series learned, from which experience, and its result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearningMatch {
    /// The match's seed.
    pub seed: u64,
    /// Shots the team knew at kick-off: its knowledge's and the earlier matches'.
    pub experience: usize,
    /// Shots its attackers committed to and reported in the match.
    pub shots: usize,
    /// Those that explored a random angle.
    pub explored: usize,
    /// Goals from them.
    pub goals_from_shots: usize,
    /// Models the master trained and shared in the match.
    pub model_versions: u32,
    /// Retrains that failed.
    pub failed_retrains: u32,
    /// What the attack learner counted in the match, when the master learns which types
    /// attack.
    #[serde(flatten)]
    pub attack: AttackTally,
    /// Blue's goals minus yellow's.
    pub goal_difference: i64,
}

impl LearningSummary {
    /// The summary of a learning series' `reports`.
    pub fn of(reports: &[MatchReport]) -> Self {
        Self::after(0, reports)
    }

    /// [`LearningSummary::of`] a series whose team knew `known` shots before its first
    /// match (`--knowledge`).
    pub fn after(known: usize, reports: &[MatchReport]) -> Self {
        let tallies: Vec<&LearningTally> = reports
            .iter()
            .filter_map(|r| r.blue.learning.as_ref())
            .collect();
        let shots: Vec<&ShotRecord> = reports.iter().flat_map(|r| &r.blue.shot_records).collect();
        let explored = shots.iter().filter(|r| r.explored).count();
        let mut experience = known;
        let by_match = reports
            .iter()
            .map(|r| {
                let records = &r.blue.shot_records;
                let tally = r.blue.learning.clone().unwrap_or_default();
                let line = LearningMatch {
                    seed: r.seed,
                    experience,
                    shots: records.len(),
                    explored: records.iter().filter(|s| s.explored).count(),
                    goals_from_shots: ShotTally::of(records).goals_from_shots,
                    model_versions: tally.model_versions,
                    failed_retrains: tally.failed_retrains,
                    attack: tally.attack,
                    goal_difference: r.goal_difference(),
                };
                experience += records.len();
                line
            })
            .collect();
        Self {
            by_match,
            model_versions: tallies.iter().map(|t| u64::from(t.model_versions)).sum(),
            experience: known + shots.len(),
            exploration_rate: if shots.is_empty() {
                0.0
            } else {
                explored as f64 / shots.len() as f64
            },
            waits: tallies.iter().map(|t| t.waits).sum(),
            failed_retrains: tallies.iter().map(|t| u64::from(t.failed_retrains)).sum(),
            unreadable_reports: tallies.iter().map(|t| t.unreadable_reports).sum(),
            last_failure: tallies.iter().rev().find_map(|t| t.last_failure.clone()),
        }
    }
}

/// What a learning series does with each match as it ends: `keep` it (to store it, with
/// its index from 0) before the next starts, then tell `watch`, which is also asked before
/// each match whether to stop.
pub struct LearningWatch<'a, E> {
    /// Called with each match's index and report; an error stops the series.
    pub keep: &'a mut dyn FnMut(u64, &MatchReport) -> std::result::Result<(), E>,
    /// Told of each match kept; asked whether to start the next.
    pub watch: &'a dyn Watch<MatchReport>,
}

/// Plays matches `before.len()` to `n - 1` of a series in which blue learns, in order,
/// each from the blue shots of every match before it (`before` holds those already
/// played, from a store), each handed to `watch` as it ends. Returns every match,
/// `before`'s first.
///
/// # Errors
///
/// A setup the match refuses, or what `watch.keep` returns.
pub fn play_learning_series<E: From<TeamError>>(
    sim: &SimConfig,
    team: &ValidTeamConfig,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    n: u64,
    before: Vec<MatchReport>,
    watch: &mut LearningWatch<'_, E>,
) -> std::result::Result<Vec<MatchReport>, E> {
    play_learning_series_from(sim, team, setup, shot, (n, (&[], &[])), before, watch)
}

/// [`play_learning_series`] of a team that knows `known` before its first match: the
/// shots and the attacks of its earlier series ([`Knowledge`](crate::learning::Knowledge)),
/// as if they were those of matches before this series.
///
/// # Errors
///
/// As [`play_learning_series`].
pub fn play_learning_series_from<E: From<TeamError>>(
    sim: &SimConfig,
    team: &ValidTeamConfig,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    (n, (known, known_attacks)): (u64, (&[ShotRecord], &[AttackRecord])),
    before: Vec<MatchReport>,
    watch: &mut LearningWatch<'_, E>,
) -> std::result::Result<Vec<MatchReport>, E> {
    let mut reports = before;
    let mut experience: Vec<ShotRecord> = known
        .iter()
        .cloned()
        .chain(
            reports
                .iter()
                .flat_map(|r| r.blue.shot_records.iter().cloned()),
        )
        .collect();
    let mut attacks: Vec<AttackRecord> = known_attacks
        .iter()
        .copied()
        .chain(
            reports
                .iter()
                .flat_map(|r| r.blue.attack_records.iter().copied()),
        )
        .collect();
    let ahead = SearchesAhead::default();
    for k in reports.len() as u64..n {
        if watch.watch.stopped() {
            break;
        }
        let mut s = setup.clone();
        s.seed = setup.seed + k;
        let next_seed = (k + 1 < n).then(|| s.seed + 1);
        let start = LearningStart {
            experience,
            attacks,
            seed: s.seed,
            ahead: Some((ahead.clone(), next_seed)),
        };
        let report = Match::learning(sim, team, &s, shot.clone(), &start)?.play()?;
        experience = start.experience;
        experience.extend(report.blue.shot_records.iter().cloned());
        attacks = start.attacks;
        attacks.extend(report.blue.attack_records.iter().copied());
        (watch.keep)(k, &report)?;
        watch.watch.done(&report);
        reports.push(report);
    }
    Ok(reports)
}

impl SeriesReport {
    /// The series as `hymas match --series N --json` prints it: every field, in the order
    /// of their names, and `interrupted: true` when Ctrl-C stopped it early.
    pub fn to_json(&self, interrupted: bool) -> serde_json::Value {
        let mut json = serde_json::to_value(self).expect("a series report is plain data");
        if interrupted && let Some(fields) = json.as_object_mut() {
            fields.insert("interrupted".into(), true.into());
        }
        json
    }

    /// The summary of `reports`, played from `setup`.
    pub fn of(setup: &MatchSetup, reports: &[MatchReport]) -> Self {
        let of = |f: &dyn Fn(&MatchReport) -> f64| {
            MeanInterval::of(&reports.iter().map(f).collect::<Vec<_>>())
        };
        let latencies: Vec<f64> = reports
            .iter()
            .flat_map(|r| r.blue.reassignment_latencies.iter().copied())
            .collect();
        let seconds = setup.minutes * 60.0;
        let breakdowns = setup
            .failures
            .iter()
            .filter(|f| f.team == Team::Blue && f.at < seconds)
            .count()
            * reports.len();
        Self {
            matches: reports.len(),
            blue: setup.blue,
            yellow: setup.yellow,
            goal_difference: of(&|r| r.goal_difference() as f64),
            blue_goals: of(&|r| f64::from(r.blue.goals)),
            yellow_goals: of(&|r| f64::from(r.yellow.goals)),
            blue_possession: of(&|r| r.blue.possession),
            blue_shots: of(&|r| f64::from(r.blue.shots)),
            yellow_shots: of(&|r| f64::from(r.yellow.shots)),
            blue_role_changes_per_minute: of(&|r| r.blue.role_changes_per_minute),
            blue_reassignment_latency: (!latencies.is_empty())
                .then(|| MeanInterval::of(&latencies)),
            blue_breakdowns: breakdowns,
            blue_roles_refilled: latencies.len(),
            wins: reports.iter().filter(|r| r.goal_difference() > 0).count(),
            draws: reports.iter().filter(|r| r.goal_difference() == 0).count(),
            losses: reports.iter().filter(|r| r.goal_difference() < 0).count(),
            blue_shots_by_match: reports
                .iter()
                .map(|r| ShotTally::of(&r.blue.shot_records))
                .collect(),
            by_match: reports
                .iter()
                .map(|r| MatchLine {
                    seed: r.seed,
                    blue_goals: r.blue.goals,
                    yellow_goals: r.yellow.goals,
                    blue_shots: r.blue.shots,
                    yellow_shots: r.yellow.shots,
                    blue_possession: r.blue.possession,
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interval_of_a_known_sample() {
        let m = MeanInterval::of(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(m.mean, 3.0);
        // s = sqrt(2.5), t(4) = 2.776.
        assert!((m.high - 3.0 - 2.776 * (2.5f64 / 5.0).sqrt()).abs() < 1e-9);
    }
}
