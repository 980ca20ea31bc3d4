//! Breakdowns and joins in a match: the master refills a failed goalkeeper's role within
//! three cycles of the heartbeat timeout, and a robot that joins gets a role.

use std::sync::Arc;

use hymas_sim::{League, SimConfig, Team};
use hymas_team::master::Role;
use hymas_team::matches::{Failure, Join, Match, MatchSetup, ValidTeamConfig};
use hymas_team::shooting::GeometricShot;
use hymas_team::{MatchField, TeamError};

const DT: f64 = 1.0 / 60.0;
const HEARTBEAT_TIMEOUT: f64 = 0.5;

#[test]
fn goalkeeper_is_refilled_within_three_cycles_of_the_heartbeat_timeout() {
    let mut setup = MatchSetup::new(League::Middle, 5, 3);
    setup.minutes = 0.1;
    setup.failures = vec![Failure {
        team: Team::Blue,
        number: 0,
        at: 2.0,
    }];
    let mut game = Match::new(
        &SimConfig::default(),
        &ValidTeamConfig::default(),
        &setup,
        Arc::new(GeometricShot),
    )
    .unwrap();
    while game.world().time() < 1.9 {
        game.step(false).unwrap();
    }
    assert!(
        game.assignment(Team::Blue).contains(&(0, Role::Goalkeeper)),
        "{:?}",
        game.assignment(Team::Blue)
    );
    while !game.is_over() {
        game.step(false).unwrap();
    }
    let assignment = game.assignment(Team::Blue);
    assert!(
        assignment
            .iter()
            .any(|(r, t)| *r != 0 && *t == Role::Goalkeeper),
        "{assignment:?}"
    );
    assert!(assignment.iter().all(|(r, _)| *r != 0), "{assignment:?}");
    let report = game.report();
    assert_eq!(report.blue.reassignment_latencies.len(), 1, "{report:?}");
    let latency = report.blue.reassignment_latencies[0];
    // The last heartbeat arrives one cycle after the failure; the master notices one cycle
    // after the timeout has passed.
    let after_timeout = latency - HEARTBEAT_TIMEOUT;
    assert!(
        after_timeout <= 3.0 * DT + 1e-9,
        "goalkeeper refilled {after_timeout} s after the timeout"
    );
}

#[test]
fn a_robot_joining_mid_match_gets_a_role() {
    let mut setup = MatchSetup::new(League::Middle, 4, 5);
    setup.minutes = 0.1;
    setup.joins = vec![Join {
        team: Team::Blue,
        at: 2.0,
    }];
    let report = Match::new(
        &SimConfig::default(),
        &ValidTeamConfig::default(),
        &setup,
        Arc::new(GeometricShot),
    )
    .unwrap()
    .play()
    .unwrap();
    assert_eq!(report.blue.joined.len(), 1);
    let (number, role) = &report.blue.joined[0];
    assert_eq!(*number, 4);
    assert!(role.is_some(), "the new robot got no role: {report:?}");
}

#[test]
fn a_failure_of_a_robot_not_on_the_field_is_refused_naming_the_field() {
    let mut setup = MatchSetup::new(League::Small, 3, 1);
    setup.failures = vec!["blue:7@1s".parse().unwrap()];
    let error = Match::new(
        &SimConfig::default(),
        &ValidTeamConfig::default(),
        &setup,
        Arc::new(GeometricShot),
    )
    .err()
    .unwrap();
    // The library names the setup's field; the CLI names its flag (`--fail`).
    assert!(
        matches!(
            &error,
            TeamError::Match { field: MatchField::Failures, message } if message.contains("blue:7")
        ),
        "{error}"
    );
    assert!(error.to_string().starts_with("failures"), "{error}");
}
