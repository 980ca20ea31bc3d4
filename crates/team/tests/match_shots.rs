//! The shots' records of a match: every committed shot carries what the decision saw and
//! the angle it chose, ends after it starts and by a rule the records can be checked
//! against, and a match replays to the same records.

use std::sync::Arc;

use hymas_sim::{League, SimConfig};
use hymas_team::learning::ShotOutcome;
use hymas_team::matches::{
    Match, MatchReport, MatchSetup, SeriesReport, TeamConfig, TeamKind, ValidTeamConfig,
};
use hymas_team::shooting::GeometricShot;

fn play(seed: u64) -> MatchReport {
    let mut setup = MatchSetup::new(League::Middle, 5, seed);
    setup.minutes = 1.0;
    setup.blue = TeamKind::Hymas;
    setup.yellow = TeamKind::Simple;
    let team = ValidTeamConfig::default();
    Match::new(
        &SimConfig::default(),
        &team,
        &setup,
        Arc::new(GeometricShot),
    )
    .unwrap()
    .play()
    .unwrap()
}

#[test]
fn every_committed_shot_is_recorded_with_its_decision_and_its_end() {
    let report = play(4);
    let records = &report.blue.shot_records;
    assert!(!records.is_empty(), "no shot in a minute: {report:?}");
    let timeout = TeamConfig::default().shot_timeout;
    for r in records.iter().chain(&report.yellow.shot_records) {
        assert_eq!(r.model, "geometric");
        assert!(r.mouth.0 <= r.theta_s && r.theta_s <= r.mouth.1, "{r:?}");
        assert!(
            r.time <= r.ended && r.ended <= report.seconds + 1e-9,
            "{r:?}"
        );
        assert!(r.ended - r.time <= timeout + 0.1, "{r:?}");
        if r.outcome == ShotOutcome::TimedOut && r.ended < report.seconds - 1e-9 {
            assert!(r.ended - r.time >= timeout - 1e-9, "{r:?}");
        }
        assert!(r.shooter < 5);
        let features = r.situation().features;
        assert!(features.d1 > 0.0 && features.d2 > 0.0, "{r:?}");
    }
    // Shots start in the order played, each after the one before it ended.
    for pair in records.windows(2) {
        assert!(pair[0].ended <= pair[1].ended, "{pair:?}");
    }
    // A shot that scored ended at one of the side's goals.
    for r in records.iter().filter(|r| r.outcome == ShotOutcome::Goal) {
        let at_goal = report
            .goals
            .iter()
            .any(|(t, team)| *team == hymas_sim::Team::Blue && (t - r.ended).abs() < 1e-9);
        assert!(at_goal, "{r:?} {:?}", report.goals);
    }
    assert_eq!(
        play(4).blue.shot_records,
        *records,
        "the same seed, the same shots"
    );

    let series = SeriesReport::of(
        &MatchSetup::new(League::Middle, 5, 4),
        std::slice::from_ref(&report),
    );
    let tally = series.blue_shots_by_match[0];
    assert_eq!(tally.shots, records.len());
    let goals = records
        .iter()
        .filter(|r| r.outcome == ShotOutcome::Goal)
        .count();
    assert_eq!(tally.goals_from_shots, goals);
    // The match's line, for comparisons paired by seed.
    let line = series.by_match[0];
    assert_eq!(line.seed, 4);
    let sides = [report.blue.goals, report.yellow.goals, report.blue.shots];
    assert_eq!([line.blue_goals, line.yellow_goals, line.blue_shots], sides);
    assert_eq!(line.yellow_shots, report.yellow.shots);
}

#[test]
fn a_shot_timeout_out_of_range_is_refused() {
    let team = TeamConfig {
        shot_timeout: 0.0,
        ..TeamConfig::default()
    };
    let Err(error) = team.check() else {
        panic!("a zero shot timeout was accepted");
    };
    assert!(error.to_string().contains("team.shot_timeout"), "{error}");
}
