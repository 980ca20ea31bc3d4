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
//! [`TeamConfig::shot_timeout`](crate::matches::TeamConfig) seconds.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, PoisonError, RwLock};

use hymas_sim::Pose;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::learning::Exploration;
use crate::shooting::{ShotDecision, ShotFeatures, ShotSituation, within_mouth};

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
    /// Whether the angle was an exploring draw rather than the decision's own.
    #[serde(default)]
    pub explored: bool,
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
    /// Whether the angle was an exploring draw rather than the decision's own.
    pub explored: bool,
}

/// How a side's robots explore while their team learns: the schedule, over the team's
/// shots so far, and the seed of the draws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Explore {
    /// The schedule.
    pub schedule: Exploration,
    /// The seed the draws come from.
    pub seed: u64,
}

/// What a side's robots share of their shots.
#[derive(Debug, Default)]
struct LogState {
    /// Each robot's latest decision since the match last took them.
    decided: BTreeMap<u8, DecidedShot>,
    /// Each robot's shots that ended, until it reports them.
    ended: BTreeMap<u8, Vec<ShotRecord>>,
    /// Shots each robot has committed to in this match.
    committed: BTreeMap<u8, u64>,
    /// Each robot's draw for its next shot: the shot it is for and, when it explores, the
    /// angle's place across the mouth (0 to 1).
    draws: BTreeMap<u8, (u64, Option<f64>)>,
    /// Each robot's angle for the shot it is lining up (the shot, the place across the
    /// mouth), which its next decision holds unless another angle is clearly better.
    held: BTreeMap<u8, (u64, f64)>,
    explore: Option<Explore>,
    /// The team's shots before and in this match, which the schedule runs on.
    team_shots: u64,
}

impl LogState {
    /// The number of the shot robot `robot` is deciding: the shots it committed so far.
    fn shot(&self, robot: u8) -> u64 {
        self.committed.get(&robot).copied().unwrap_or_default()
    }

    /// Where across the mouth robot `robot` last aimed the shot it is lining up.
    fn held(&self, robot: u8) -> Option<f64> {
        let shot = self.shot(robot);
        self.held
            .get(&robot)
            .filter(|(for_shot, _)| *for_shot == shot)
            .map(|&(_, place)| place)
    }

    /// Robot `robot` aims its shot under way at `theta_s` in `mouth`.
    fn hold(&mut self, robot: u8, mouth: (f64, f64), theta_s: f64) {
        let width = mouth.1 - mouth.0;
        if !(theta_s.is_finite() && width > 0.0) {
            return;
        }
        let place = ((theta_s - mouth.0) / width).clamp(0.0, 1.0);
        let shot = self.shot(robot);
        self.held.insert(robot, (shot, place));
    }

    /// Robot `robot`'s exploring draw for the shot it is deciding: drawn at the shot's
    /// first decision, from the seed, the robot and the shot's number, so that a decision
    /// asked every cycle explores once per shot and a match repeats for its seed.
    fn draw(&mut self, robot: u8) -> Option<f64> {
        let explore = self.explore?;
        let shot = self.shot(robot);
        if let Some(&(for_shot, draw)) = self.draws.get(&robot)
            && for_shot == shot
        {
            return draw;
        }
        let mut key = [0u8; 32];
        for (chunk, word) in
            key.chunks_exact_mut(8)
                .zip([explore.seed, u64::from(robot), shot, self.team_shots])
        {
            chunk.copy_from_slice(&word.to_le_bytes());
        }
        let mut rng = ChaCha8Rng::from_seed(key);
        let draw = (rng.random::<f64>() < explore.schedule.rate(self.team_shots))
            .then(|| rng.random::<f64>());
        self.draws.insert(robot, (shot, draw));
        draw
    }
}

/// A side's shooting decisions and experience: the latest decision of each robot (kept by
/// the decisions [`ShotLog::robot`] hands out), the shots that ended until their shooters
/// report them, and the exploration draws, one per shot.
#[derive(Debug, Clone, Default)]
pub struct ShotLog(Arc<Mutex<LogState>>);

impl ShotLog {
    /// A log whose robots explore as `explore` says, their team having shot `team_shots`
    /// times before.
    pub fn exploring(explore: Explore, team_shots: u64) -> Self {
        Self(Arc::new(Mutex::new(LogState {
            explore: Some(explore),
            team_shots,
            ..LogState::default()
        })))
    }

    fn state(&self) -> std::sync::MutexGuard<'_, LogState> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Robot `robot`'s decision: `shot`, each of its answers kept in this log.
    pub fn for_robot(&self, shot: Arc<dyn ShotDecision>, robot: u8) -> Arc<dyn ShotDecision> {
        self.robot(shot, robot).decision()
    }

    /// Robot `robot`'s line to the log, deciding with `shot` until the team learns better.
    pub fn robot(&self, shot: Arc<dyn ShotDecision>, robot: u8) -> RobotShots {
        RobotShots(Arc::new(LoggedShot {
            name: shot.name().into(),
            current: RwLock::new((shot.name().into(), shot)),
            robot,
            log: self.clone(),
        }))
    }

    /// The decisions taken since the last call: each robot's latest.
    pub fn take(&self) -> BTreeMap<u8, DecidedShot> {
        std::mem::take(&mut self.state().decided)
    }

    /// Robot `robot` committed to a shot: its next decision is for the next shot.
    pub(crate) fn committed(&self, robot: u8) {
        let mut state = self.state();
        *state.committed.entry(robot).or_default() += 1;
        state.team_shots += 1;
    }

    /// A shot ended, for its shooter to report.
    pub(crate) fn ended(&self, record: ShotRecord) {
        self.state()
            .ended
            .entry(record.shooter)
            .or_default()
            .push(record);
    }
}

/// A robot's line to its side's [`ShotLog`]: the decision it asks, which a model the
/// master shares replaces, and the records of its shots that ended, for it to report.
#[derive(Clone)]
pub struct RobotShots(Arc<LoggedShot>);

impl RobotShots {
    /// The decision to ask.
    pub fn decision(&self) -> Arc<dyn ShotDecision> {
        self.0.clone()
    }

    /// From now on the robot decides with `shot`.
    pub fn replace(&self, shot: Arc<dyn ShotDecision>) {
        *self
            .0
            .current
            .write()
            .unwrap_or_else(PoisonError::into_inner) = (shot.name().into(), shot);
    }

    /// The robot's shots that ended since the last call.
    pub fn take_ended(&self) -> Vec<ShotRecord> {
        let log = &self.0.log;
        log.state().ended.remove(&self.0.robot).unwrap_or_default()
    }
}

struct LoggedShot {
    /// The first decision's name, the side's.
    name: Arc<str>,
    /// The decision in force, and its name, copied once rather than at every answer.
    current: RwLock<(Arc<str>, Arc<dyn ShotDecision>)>,
    robot: u8,
    log: ShotLog,
}

impl ShotDecision for LoggedShot {
    fn name(&self) -> &str {
        &self.name
    }

    fn version(&self) -> u32 {
        let current = self.current.read().unwrap_or_else(PoisonError::into_inner);
        current.1.version()
    }

    fn shot_angle(&self, situation: &ShotSituation) -> f64 {
        let (name, inner) = self
            .current
            .read()
            .unwrap_or_else(PoisonError::into_inner)
            .clone();
        let (draw, held) = {
            let mut state = self.log.state();
            (state.draw(self.robot), state.held(self.robot))
        };
        let (low, high) = situation.mouth;
        let theta_s = match (draw, held) {
            (Some(place), _) => low + (high - low) * place,
            (None, Some(place)) => inner.held_shot_angle(situation, low + (high - low) * place),
            (None, None) => inner.shot_angle(situation),
        };
        let decision = DecidedShot {
            situation: *situation,
            theta_s: within_mouth(theta_s, situation.mouth),
            model: name,
            model_version: inner.version(),
            explored: draw.is_some(),
        };
        let mut state = self.log.state();
        state.hold(self.robot, situation.mouth, theta_s);
        state.decided.insert(self.robot, decision);
        theta_s
    }
}

/// A side's shots: the one under way, and those ended, each also handed to the side's
/// [`ShotLog`] for its shooter to report.
#[derive(Debug, Clone, Default)]
pub(crate) struct ShotBook {
    open: Option<ShotRecord>,
    ended: Vec<ShotRecord>,
    log: ShotLog,
}

impl ShotBook {
    /// The shots of the side whose decisions `log` keeps.
    pub fn new(log: ShotLog) -> Self {
        Self {
            open: None,
            ended: Vec::new(),
            log,
        }
    }

    /// Robot `shooter` touched the ball at `time` after deciding `decision` at
    /// `decided`: the shot under way ends as played on, and this one starts.
    pub fn commit(&mut self, shooter: u8, decided: f64, decision: DecidedShot, time: f64) {
        self.end(ShotOutcome::PlayedOn, time);
        self.log.committed(shooter);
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
            explored: decision.explored,
            outcome: ShotOutcome::TimedOut,
            ended: time,
        });
    }

    /// The shot under way, if any, ends with `outcome` at `time`.
    pub fn end(&mut self, outcome: ShotOutcome, time: f64) {
        if let Some(mut record) = self.open.take() {
            record.outcome = outcome;
            record.ended = time;
            self.log.ended(record.clone());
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
        let mut records = self.ended.clone();
        if let Some(open) = &self.open {
            records.push(ShotRecord {
                outcome: ShotOutcome::TimedOut,
                ended: time,
                ..open.clone()
            });
        }
        records
    }
}

#[cfg(test)]
mod tests {
    use hymas_sim::FieldGeometry;

    use super::*;
    use crate::shooting::GeometricShot;

    fn situation(ball_y: f64) -> ShotSituation {
        let field = FieldGeometry::middle_league();
        let defenders = [Pose::new(0.6, -0.1, 0.0), Pose::new(0.6, 0.1, 0.0)];
        ShotSituation::seen(&field, [0.2, ball_y], defenders, 0.02)
    }

    fn always(seed: u64) -> Explore {
        Explore {
            schedule: Exploration {
                start: 1.0,
                half_life: 1e9,
                floor: 1.0,
            },
            seed,
        }
    }

    #[test]
    fn an_exploring_robot_draws_once_per_shot_and_the_draws_repeat_for_the_seed() {
        let angles = |seed: u64| {
            let log = ShotLog::exploring(always(seed), 0);
            let shot = log.for_robot(Arc::new(GeometricShot), 2);
            let mut per_shot = Vec::new();
            for _ in 0..3 {
                // The same situation asked on three cycles: the same place in the mouth.
                let s = situation(0.0);
                let first = shot.shot_angle(&s);
                assert_eq!(shot.shot_angle(&s), first);
                let moved = situation(0.05);
                let place = |s: &ShotSituation, a: f64| (a - s.mouth.0) / (s.mouth.1 - s.mouth.0);
                let again = shot.shot_angle(&moved);
                assert!((place(&moved, again) - place(&s, first)).abs() < 1e-12);
                assert!(log.take()[&2].explored);
                log.committed(2);
                per_shot.push(first);
            }
            per_shot
        };
        let shots = angles(7);
        assert_eq!(shots, angles(7));
        assert_ne!(shots, angles(8));
        assert!(shots[0] != shots[1] && shots[1] != shots[2], "{shots:?}");
    }

    #[test]
    fn a_log_that_does_not_explore_asks_its_decision_and_a_replaced_one_takes_over() {
        let never = Explore {
            schedule: Exploration {
                start: 0.0,
                half_life: 1.0,
                floor: 0.0,
            },
            seed: 1,
        };
        for log in [ShotLog::default(), ShotLog::exploring(never, 0)] {
            let shots = log.robot(Arc::new(GeometricShot), 0);
            let s = situation(0.0);
            let angle = shots.decision().shot_angle(&s);
            assert_eq!(angle, GeometricShot.shot_angle(&s));
            assert!(!log.take()[&0].explored);
            struct Post;
            impl ShotDecision for Post {
                fn name(&self) -> &str {
                    "post"
                }
                fn shot_angle(&self, s: &ShotSituation) -> f64 {
                    s.mouth.1
                }
                fn version(&self) -> u32 {
                    4
                }
            }
            shots.replace(Arc::new(Post));
            assert_eq!(shots.decision().shot_angle(&s), s.mouth.1);
            let decided = &log.take()[&0];
            assert_eq!((&*decided.model, decided.model_version), ("post", 4));
        }
    }
}
