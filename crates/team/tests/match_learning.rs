//! A team that learns to shoot while it plays: its series repeats for its seeds whatever
//! the thread count, a series resumed from its first matches ends as one played straight
//! through, and the models the master shares make the attackers' decisions.

use std::sync::Arc;

use hymas_sim::{League, SimConfig};
use hymas_team::TeamError;
use hymas_team::learning::LearningConfig;
use hymas_team::matches::{
    LearningStart, LearningSummary, LearningWatch, Match, MatchReport, MatchSetup, TeamConfig,
    TeamKind, ValidTeamConfig, play_learning_series,
};
use hymas_team::shooting::{GeometricShot, ShotDecision};
use hymas_watch::Unwatched;

fn team() -> ValidTeamConfig {
    let team = TeamConfig {
        learning: LearningConfig {
            first_model_after: 40,
            retrain_every: 8,
            delay_cycles: 30,
            ..LearningConfig::default()
        },
        ..TeamConfig::default()
    };
    team.check().unwrap()
}

fn setup(threads: usize) -> MatchSetup {
    let mut setup = MatchSetup::new(League::Middle, 5, 1);
    setup.minutes = 5.0;
    setup.blue = TeamKind::Hymas;
    setup.yellow = TeamKind::Simple;
    setup.threads = threads;
    setup
}

fn series(threads: usize, n: u64, before: Vec<MatchReport>) -> Vec<MatchReport> {
    series_of(&team(), threads, n, before)
}

/// [`series`] of `team`.
fn series_of(
    team: &ValidTeamConfig,
    threads: usize,
    n: u64,
    before: Vec<MatchReport>,
) -> Vec<MatchReport> {
    let shot: Arc<dyn ShotDecision> = Arc::new(GeometricShot);
    let mut keep = |_: u64, _: &MatchReport| Ok::<(), TeamError>(());
    let mut watch = LearningWatch {
        keep: &mut keep,
        watch: &Unwatched,
    };
    let sim = SimConfig::default();
    play_learning_series(&sim, team, &setup(threads), &shot, n, before, &mut watch).unwrap()
}

/// The reports without the waits, which depend on the machine's speed.
fn without_waits(mut reports: Vec<MatchReport>) -> Vec<MatchReport> {
    for report in &mut reports {
        if let Some(learning) = &mut report.blue.learning {
            learning.waits = 0;
        }
    }
    reports
}

#[test]
fn a_learning_series_repeats_across_thread_counts_and_resumes_to_the_same_end() {
    let straight = without_waits(series(1, 6, Vec::new()));
    let summary = LearningSummary::of(&straight);
    assert!(summary.model_versions >= 2, "{summary:?}");
    assert_eq!(summary.failed_retrains, 0, "{summary:?}");
    assert!(
        summary.exploration_rate > 0.2 && summary.exploration_rate < 0.8,
        "{summary:?}"
    );
    // The models made decisions: later shots name rbf-success and its versions, which
    // count up within each match.
    let records: Vec<_> = straight.iter().flat_map(|r| &r.blue.shot_records).collect();
    assert!(
        records
            .iter()
            .any(|r| r.model == "rbf-success" && r.model_version >= 1 && !r.explored),
        "no shot by a learned model"
    );
    for report in &straight {
        let versions: Vec<u32> = report
            .blue
            .shot_records
            .iter()
            .map(|r| r.model_version)
            .collect();
        assert!(versions.windows(2).all(|w| w[0] <= w[1]), "{versions:?}");
        // Every shot that ended before the match did reached the master.
        let ended = report.blue.shot_records.len().saturating_sub(1);
        let reports = report.blue.learning.as_ref().unwrap().reports;
        assert!(
            reports == ended || reports == ended + 1,
            "{reports} of {ended}"
        );
    }
    assert_eq!(without_waits(series(2, 6, Vec::new())), straight);
    let resumed = series(1, 6, straight[..3].to_vec());
    assert_eq!(without_waits(resumed), straight);
    // The series runs a match's first grid search ahead, beside the match before (here the
    // sixth match's: the fifth is the first to start with a model); the matches played one
    // by one, each learner searching for itself, end the same.
    assert_eq!(without_waits(one_by_one(6)), straight);
}

/// `n` learning matches played one after another, each from the shots of those before,
/// outside a series.
fn one_by_one(n: u64) -> Vec<MatchReport> {
    let sim = SimConfig::default();
    let mut experience = Vec::new();
    let mut reports = Vec::new();
    for k in 0..n {
        let mut setup = setup(1);
        setup.seed += k;
        let start = LearningStart {
            experience: experience.clone(),
            seed: setup.seed,
            ahead: None,
            attacks: Vec::new(),
        };
        let report = Match::learning(&sim, &team(), &setup, Arc::new(GeometricShot), &start)
            .unwrap()
            .play()
            .unwrap();
        experience.extend(report.blue.shot_records.iter().cloned());
        reports.push(report);
    }
    reports
}

#[test]
fn learning_both_shots_and_attackers_repeats_across_thread_counts_and_reports_both() {
    let mut team = team().into_inner();
    team.learning.attackers = true;
    team.learning.trial_minutes = 1.0;
    team.claimed_ball_control.insert("handler".into(), 0.4);
    let team = team.check().unwrap();
    let run = |threads: usize| without_waits(series_of(&team, threads, 3, Vec::new()));
    let straight = run(1);
    assert_eq!(run(2), straight);
    let summary = LearningSummary::of(&straight);
    // Both learners got their reports: the shot learner its shots, the attack learner
    // five minutes of attack a match (the attacker's role is always held).
    assert!(summary.experience > 0, "{summary:?}");
    for line in &summary.by_match {
        assert!(line.attack.attack_minutes > 4.0, "{line:?}");
        // The handlers, claimed below the attacker's need, are on trial and qualified.
        assert!(
            line.attack.attacker_ball_control["handler"] >= 0.5,
            "{line:?}"
        );
    }
    let attacks: f64 = straight
        .iter()
        .flat_map(|r| &r.blue.attack_records)
        .map(|a| a.seconds)
        .sum();
    let minutes: f64 = summary
        .by_match
        .iter()
        .map(|l| l.attack.attack_minutes)
        .sum();
    assert!(
        (attacks / 60.0 - minutes).abs() < 1e-6,
        "{attacks} s against {minutes} min"
    );
}
