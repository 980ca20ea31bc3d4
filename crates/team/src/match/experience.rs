//! A side's shooting experience in a match (Sec. 2 (3): agents learn from their own
//! experience): a record of every shot its attackers commit to, with what the shooting
//! decision saw, the angle, the shooter, the time, the model that chose it, and how the
//! shot ended.
//!
//! An attacker in shooting range asks its [`ShotDecision`] for an angle every cycle; each
//! robot's decision is handed out by its side's [`ShotLog`], which keeps its latest
//! answer. The shot is committed in the cycle the robot then touches the ball, and it ends
//! at the first of: a goal, an opponent's touch, the ball against the end wall outside the
//! posts, a teammate's touch or a restart, or
//! [`TeamConfig::shot_timeout`](crate::TeamConfig) seconds.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, PoisonError};

use hymas_sim::Pose;
use serde::{Deserialize, Serialize};

use crate::shot::{ShotDecision, ShotFeatures, ShotSituation, within_mouth};

/// How a shot ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShotOutcome {
    /// The side scored.
    Goal,
    /// An opponent touched the ball.
    Touched,
    /// The ball hit the end wall outside the posts.
    Missed,
    /// None of the others within the shot timeout.
    TimedOut,
    /// A teammate touched the ball first, or play restarted (half time, a goal against).
    PlayedOn,
}

impl ShotOutcome {
    /// The name, as stored.
    pub fn name(self) -> &'static str {
        match self {
            ShotOutcome::Goal => "goal",
            ShotOutcome::Touched => "touched",
            ShotOutcome::Missed => "missed",
            ShotOutcome::TimedOut => "timed_out",
            ShotOutcome::PlayedOn => "played_on",
        }
    }

    /// The outcome named `name` ([`ShotOutcome::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        [
            ShotOutcome::Goal,
            ShotOutcome::Touched,
            ShotOutcome::Missed,
            ShotOutcome::TimedOut,
            ShotOutcome::PlayedOn,
        ]
        .into_iter()
        .find(|outcome| outcome.name() == name)
    }
}

/// One committed shot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShotRecord {
    /// The shooter's number.
    pub shooter: u8,
    /// When the decision was taken (s).
    pub time: f64,
    /// The ball as the decision saw it, in the frame where the attacked goal is on the
    /// right (m).
    pub ball: [f64; 2],
    /// The two defenders as it saw them, in that frame, defender 1 first.
    pub defenders: [Pose; 2],
    /// <d1, theta_d1, d2, theta_d2> from them.
    pub features: ShotFeatures,
    /// The goal mouth's shot angles (rad).
    pub mouth: (f64, f64),
    /// The angle shot (rad).
    pub theta_s: f64,
    /// The decision's name.
    pub model: String,
    /// The decision's version.
    pub model_version: u32,
    /// How it ended.
    pub outcome: ShotOutcome,
    /// When it ended (s).
    pub ended: f64,
}

impl ShotRecord {
    /// What the decision saw.
    pub fn situation(&self) -> ShotSituation {
        ShotSituation {
            ball: self.ball,
            defenders: self.defenders,
            features: self.features,
            mouth: self.mouth,
        }
    }
}

/// A robot's shooting decision as it was taken.
#[derive(Debug, Clone, PartialEq)]
pub struct DecidedShot {
    /// What the decision saw.
    pub situation: ShotSituation,
    /// The angle it chose, inside the mouth (rad).
    pub theta_s: f64,
    /// The decision's name.
    pub model: Arc<str>,
    /// Its version.
    pub model_version: u32,
}

/// The latest decision of each robot of a side, kept by the decisions
/// [`ShotLog::for_robot`] hands out.
#[derive(Debug, Clone, Default)]
pub struct ShotLog(Arc<Mutex<BTreeMap<u8, DecidedShot>>>);

impl ShotLog {
    /// Robot `robot`'s decision: `shot`, each of its answers kept in this log.
    pub fn for_robot(&self, shot: Arc<dyn ShotDecision>, robot: u8) -> Arc<dyn ShotDecision> {
        Arc::new(LoggedShot {
            name: shot.name().into(),
            inner: shot,
            robot,
            log: self.clone(),
        })
    }

    /// The decisions taken since the last call: each robot's latest.
    pub fn take(&self) -> BTreeMap<u8, DecidedShot> {
        std::mem::take(&mut *self.0.lock().unwrap_or_else(PoisonError::into_inner))
    }
}

struct LoggedShot {
    inner: Arc<dyn ShotDecision>,
    /// The inner decision's name, copied once rather than at every answer.
    name: Arc<str>,
    robot: u8,
    log: ShotLog,
}

impl ShotDecision for LoggedShot {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn version(&self) -> u32 {
        self.inner.version()
    }

    fn shot_angle(&self, situation: &ShotSituation) -> f64 {
        let theta_s = self.inner.shot_angle(situation);
        let decision = DecidedShot {
            situation: *situation,
            theta_s: within_mouth(theta_s, situation.mouth),
            model: Arc::clone(&self.name),
            model_version: self.inner.version(),
        };
        (self.log.0.lock().unwrap_or_else(PoisonError::into_inner)).insert(self.robot, decision);
        theta_s
    }
}

/// A side's shots: the one under way, and those ended.
#[derive(Debug, Clone, Default)]
pub(crate) struct ShotBook {
    open: Option<ShotRecord>,
    ended: Vec<ShotRecord>,
}

impl ShotBook {
    /// Robot `shooter` touched the ball at `time` after deciding `decision` at
    /// `decided`: the shot under way ends as played on, and this one starts.
    pub fn commit(&mut self, shooter: u8, decided: f64, decision: DecidedShot, time: f64) {
        self.end(ShotOutcome::PlayedOn, time);
        let s = decision.situation;
        self.open = Some(ShotRecord {
            shooter,
            time: decided,
            ball: s.ball,
            defenders: s.defenders,
            features: s.features,
            mouth: s.mouth,
            theta_s: decision.theta_s,
            model: decision.model.to_string(),
            model_version: decision.model_version,
            outcome: ShotOutcome::TimedOut,
            ended: time,
        });
    }

    /// The shot under way, if any, ends with `outcome` at `time`.
    pub fn end(&mut self, outcome: ShotOutcome, time: f64) {
        if let Some(mut record) = self.open.take() {
            record.outcome = outcome;
            record.ended = time;
            self.ended.push(record);
        }
    }

    /// The shot under way, if it was decided at or before `time - timeout`, times out.
    pub fn time_out(&mut self, time: f64, timeout: f64) {
        if self.open.as_ref().is_some_and(|r| time - r.time >= timeout) {
            self.end(ShotOutcome::TimedOut, time);
        }
    }

    /// Whether a shot is under way.
    pub fn is_open(&self) -> bool {
        self.open.is_some()
    }

    /// Every shot at `time`: those ended, then the one under way as timed out (the match
    /// ended before it did).
    pub fn records_at(&self, time: f64) -> Vec<ShotRecord> {
        let mut book = self.clone();
        book.end(ShotOutcome::TimedOut, time);
        book.ended
    }
}
