//! The match's timetable of breakdowns and joins: each event fires once, at the first
//! control cycle at or after its time.

use crate::matches::spec::{Failure, Join};

/// Something that happens at a time into the match.
trait Timed {
    /// When (s).
    fn at(&self) -> f64;
}

impl Timed for Failure {
    fn at(&self) -> f64 {
        self.at
    }
}

impl Timed for Join {
    fn at(&self) -> f64 {
        self.at
    }
}

/// The events of one match, and how far it has got through them.
#[derive(Debug, Clone)]
pub(crate) struct Schedule {
    failures: Vec<Failure>,
    joins: Vec<Join>,
    /// Events at or before this time (s) have fired.
    fired: f64,
}

/// The events of `events` due in the cycle at `time`, `fired` being the previous cycle's.
fn due<T: Timed + Copy>(events: &[T], fired: f64, time: f64) -> Vec<T> {
    events
        .iter()
        .copied()
        .filter(|e| e.at() <= time && e.at() > fired)
        .collect()
}

impl Schedule {
    /// A timetable of `failures` and `joins`, none fired.
    pub(crate) fn new(failures: Vec<Failure>, joins: Vec<Join>) -> Self {
        Self {
            failures,
            joins,
            fired: f64::NEG_INFINITY,
        }
    }

    /// The failures and joins due in the cycle at `time`; each is returned once.
    pub(crate) fn due(&mut self, time: f64) -> (Vec<Failure>, Vec<Join>) {
        let due_now = (
            due(&self.failures, self.fired, time),
            due(&self.joins, self.fired, time),
        );
        self.fired = time;
        due_now
    }
}
