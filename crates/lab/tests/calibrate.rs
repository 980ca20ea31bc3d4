//! Calibration of the defenders' speed: a bisection that brackets the target, reports every
//! step, refuses a target the region cannot reach, and stops between trials when asked,
//! keeping the steps already measured.

use std::sync::atomic::{AtomicU64, Ordering};

use hymas_lab::LabError;
use hymas_lab::experiments::{CalibrationTarget, calibrate};
use hymas_lab::protocol::ShootConfig;
use hymas_sim::SimConfig;
use hymas_watch::{Unwatched, Watch};

/// Stops the work once `limit` trials are done.
struct StopAfter {
    done: AtomicU64,
    limit: u64,
}

impl Watch for StopAfter {
    fn done(&self, _: &()) {
        self.done.fetch_add(1, Ordering::SeqCst);
    }
    fn stopped(&self) -> bool {
        self.done.load(Ordering::SeqCst) >= self.limit
    }
}

fn target(trials: u64) -> CalibrationTarget {
    CalibrationTarget {
        trials,
        tolerance: 0.03,
        ..CalibrationTarget::default()
    }
}

#[test]
fn bisection_brackets_the_rate_and_reports_every_step() {
    let mut told = Vec::new();
    let search = calibrate(
        &SimConfig::default(),
        &ShootConfig::default(),
        &target(200),
        &Unwatched,
        &mut |step| told.push(*step),
    )
    .unwrap();
    assert!(!search.interrupted);
    assert_eq!(told, search.steps);
    let [slowest, fastest] = [search.steps[0], search.steps[1]];
    assert!(slowest.rate > fastest.rate, "faster defenders save more");
    for step in &search.steps[2..] {
        let speed = step.defender_max_wheel_speed;
        assert!(speed > 0.02 && speed < 1.5, "{speed} lies inside the range");
    }
    let closest = search.closest.unwrap();
    assert!(search.steps.contains(&closest));
    for step in &search.steps {
        assert!((closest.rate - 0.597).abs() <= (step.rate - 0.597).abs());
    }
}

#[test]
fn a_target_the_region_cannot_reach_is_refused_after_the_two_ends() {
    let mut told = 0;
    let unreachable = CalibrationTarget {
        rate: 0.995,
        ..target(100)
    };
    let error = calibrate(
        &SimConfig::default(),
        &ShootConfig::default(),
        &unreachable,
        &Unwatched,
        &mut |_| told += 1,
    )
    .unwrap_err();
    assert!(
        matches!(&error, LabError::Protocol(m) if m.contains("unreachable")),
        "{error}"
    );
    assert_eq!(told, 2);
}

#[test]
fn a_stopped_search_keeps_the_steps_measured_and_drops_the_one_under_way() {
    let watch = StopAfter {
        done: AtomicU64::new(0),
        limit: 250,
    };
    let search = calibrate(
        &SimConfig::default(),
        &ShootConfig::default(),
        &target(100),
        &watch,
        &mut |_| {},
    )
    .unwrap();
    assert!(search.interrupted);
    assert_eq!(search.steps.len(), 2, "{:?}", search.steps);
    assert!(search.closest.is_some());
    assert!(
        watch.done.load(Ordering::SeqCst) < 300,
        "the third step stopped early"
    );
}
