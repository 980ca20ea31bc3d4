//! hymas's referee as VSSReferee runs a match: a kick-off to start each half and after
//! each goal, a free ball when the ball is stuck; before each, a window in which teams
//! send their placements, then the robots placed (a team's own placement, else the league's
//! defaults), STOP, and GAME_ON. All counted in simulator steps, so a lockstep run repeats.

use hymas_sim::{BallState, PlayerId, Pose, RefereeEvent, Team};
use serde::Serialize;

use crate::check::in_range;
use crate::referee::{Color, Foul, Half, Quadrant, VssRefCommand};

/// How long each phase of a set piece lasts (s of simulated time).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlowTimings {
    /// The placement window of a free ball or a half's kick-off.
    pub placement: f64,
    /// The placement window after a goal.
    pub after_goal: f64,
    /// From STOP to GAME_ON.
    pub stop: f64,
}

impl FlowTimings {
    /// VSSReferee's: a 4 s window, 8 s after a goal, GAME_ON 4 s after STOP.
    pub const VSSREFEREE: Self = Self {
        placement: 4.0,
        after_goal: 8.0,
        stop: 4.0,
    };

    /// Shorter, for training in lockstep, where teams answer within a step or two.
    pub const LOCKSTEP: Self = Self {
        placement: 0.25,
        after_goal: 0.5,
        stop: 0.25,
    };

    /// Refuses a negative or non-finite time, naming it.
    ///
    /// # Errors
    ///
    /// The first bad field, by name.
    pub fn check(&self) -> Result<(), TimingError> {
        for (name, value) in [
            ("placement", self.placement),
            ("after_goal", self.after_goal),
            ("stop", self.stop),
        ] {
            if !in_range(value, 0.0..) {
                return Err(TimingError { name, value });
            }
        }
        Ok(())
    }
}

/// A phase of the referee's set pieces that is not a time of 0 s or more.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("referee {name} time {value}: 0 s or more")]
pub struct TimingError {
    /// The phase, as [`FlowTimings`]' field.
    pub name: &'static str,
    /// Its time (s).
    pub value: f64,
}

/// Where the ball and robots go when a set piece starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Placements {
    /// The ball (m), at rest.
    pub ball: [f64; 2],
    /// The robots whose team sent a placement; the others go to their defaults.
    pub poses: Vec<(PlayerId, Pose)>,
}

impl Placements {
    /// Where `id` goes, if its team said.
    pub fn pose(&self, id: PlayerId) -> Option<Pose> {
        self.poses
            .iter()
            .find(|(p, _)| *p == id)
            .map(|(_, pose)| *pose)
    }
}

/// What the referee does at a step.
#[derive(Debug, Default)]
pub struct Decision {
    /// Commands to send, in order.
    pub calls: Vec<VssRefCommand>,
    /// A set piece's placement, to carry out now.
    pub place: Option<Placements>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    GameOn,
    Placing { until: u64, ball: [f64; 2] },
    Stopped { until: u64 },
    Over,
}

/// What the referee has called so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Calls {
    /// Kick-offs, those after goals included.
    pub kickoffs: u32,
    /// Kick-offs after a goal: the goals the referee announced.
    pub goals_announced: u32,
    /// Free balls.
    pub free_balls: u32,
    /// STOPs.
    pub stops: u32,
    /// GAME_ONs.
    pub game_ons: u32,
    /// HALTs.
    pub halts: u32,
}

/// VSSReferee's stuck ball (`Checker_StuckedBall`, `constants.json` at 2862742): this
/// long at or below [`STUCK_SPEED`] during GAME_ON, counted from the last command sent.
pub const STUCK_SECONDS: f64 = 5.0;

/// VSSReferee's `ballMinSpeedForStuck` (m/s).
pub const STUCK_SPEED: f64 = 0.1;

/// The referee's state through a match.
#[derive(Debug)]
pub struct Flow {
    /// Seconds of GAME_ON the ball has been at or below [`STUCK_SPEED`] since it last moved
    /// faster or a command was sent.
    stuck_for: f64,
    timings: FlowTimings,
    dt: f64,
    duration: f64,
    phase: Phase,
    half: Half,
    started: bool,
    received: Vec<(PlayerId, Pose)>,
    field: [f64; 2],
    calls: Calls,
}

fn color(team: Team) -> Color {
    match team {
        Team::Blue => Color::Blue,
        Team::Yellow => Color::Yellow,
    }
}

/// The quadrant the ball lies in: 1 top right, then anticlockwise.
pub fn quadrant(position: [f64; 2]) -> Quadrant {
    match (position[0] >= 0.0, position[1] >= 0.0) {
        (true, true) => Quadrant::Quadrant1,
        (false, true) => Quadrant::Quadrant2,
        (false, false) => Quadrant::Quadrant3,
        (true, false) => Quadrant::Quadrant4,
    }
}

impl Flow {
    /// A match of `duration` s on a field of `length` x `width` m, stepped every `dt` s.
    pub fn new(timings: FlowTimings, dt: f64, duration: f64, length: f64, width: f64) -> Self {
        Self {
            timings,
            dt,
            duration,
            phase: Phase::GameOn,
            half: Half::FirstHalf,
            started: false,
            stuck_for: 0.0,
            received: Vec::new(),
            field: [length, width],
            calls: Calls::default(),
        }
    }

    /// What it has called so far.
    pub fn calls(&self) -> Calls {
        self.calls
    }

    /// Whether the robots may move.
    pub fn playing(&self) -> bool {
        self.phase == Phase::GameOn
    }

    /// The half under way.
    pub fn half(&self) -> Half {
        self.half
    }

    /// A team's placement, kept when a window is open.
    pub fn take_placement(&mut self, team: Team, poses: Vec<(PlayerId, Pose)>) {
        if matches!(self.phase, Phase::Placing { .. }) {
            self.received.retain(|(id, _)| id.team != team);
            self.received.extend(poses);
        }
    }

    fn steps(&self, seconds: f64) -> u64 {
        (seconds / self.dt).round() as u64
    }

    fn call(&mut self, step: u64, foul: Foul, team: Color, quadrant: Quadrant) -> VssRefCommand {
        // VSSReferee restarts its stuck-ball check at every command it sends.
        self.stuck_for = 0.0;
        let c = &mut self.calls;
        match foul {
            Foul::Kickoff => c.kickoffs += 1,
            Foul::FreeBall => c.free_balls += 1,
            Foul::Stop => c.stops += 1,
            Foul::GameOn => c.game_ons += 1,
            Foul::Halt => c.halts += 1,
            Foul::FreeKick | Foul::PenaltyKick | Foul::GoalKick => {}
        }
        let time = step as f64 * self.dt;
        let half_start = match self.half {
            Half::SecondHalf => self.duration / 2.0,
            _ => 0.0,
        };
        VssRefCommand {
            foul: foul as i32,
            teamcolor: team as i32,
            foul_quadrant: quadrant as i32,
            timestamp: (time - half_start).max(0.0),
            game_half: self.half as i32,
        }
    }

    /// Opens a set piece: the call, then the placement window.
    fn open(
        &mut self,
        step: u64,
        foul: Foul,
        team: Color,
        ball: [f64; 2],
        window: f64,
    ) -> VssRefCommand {
        let quadrant = if foul == Foul::FreeBall {
            quadrant(ball)
        } else {
            Quadrant::NoQuadrant
        };
        self.received.clear();
        self.phase = Phase::Placing {
            until: step + self.steps(window),
            ball,
        };
        self.call(step, foul, team, quadrant)
    }

    /// The free-ball mark of the quadrant the ball is in: a quarter of the length from the
    /// centre line, 0.25 m in from the side wall.
    fn free_ball_mark(&self, ball: [f64; 2]) -> [f64; 2] {
        let [length, width] = self.field;
        [
            (length / 4.0).copysign(ball[0]),
            (width / 2.0 - 0.25).copysign(ball[1]),
        ]
    }

    /// Moves the referee on to `step` (the world's step count after it), given the events
    /// of the step just run (a goal) and the ball. The world's own stuck-ball events are
    /// not used: the ball is stuck by VSSReferee's rule ([`STUCK_SECONDS`]).
    pub fn advance(&mut self, step: u64, ball: &BallState, events: &[RefereeEvent]) -> Decision {
        let mut decision = Decision::default();
        let time = step as f64 * self.dt;
        if self.phase == Phase::Over {
            return decision;
        }
        let none = (Color::None, Quadrant::NoQuadrant);
        if time >= self.duration - 1e-9 {
            self.phase = Phase::Over;
            decision
                .calls
                .push(self.call(step, Foul::Halt, none.0, none.1));
            return decision;
        }
        if let Some(call) = self.kickoff_of_a_half(step, time) {
            decision.calls.push(call);
            return decision;
        }
        match self.phase {
            Phase::GameOn => decision.calls.extend(self.during_play(step, ball, events)),
            Phase::Placing { until, ball } if step >= until => {
                decision.place = Some(Placements {
                    ball,
                    poses: std::mem::take(&mut self.received),
                });
                self.phase = Phase::Stopped {
                    until: step + self.steps(self.timings.stop),
                };
                decision
                    .calls
                    .push(self.call(step, Foul::Stop, none.0, none.1));
            }
            Phase::Stopped { until } if step >= until => {
                self.phase = Phase::GameOn;
                decision
                    .calls
                    .push(self.call(step, Foul::GameOn, none.0, none.1));
            }
            _ => {}
        }
        decision
    }

    /// The kick-off that starts the match (blue's) or the second half (yellow's).
    fn kickoff_of_a_half(&mut self, step: u64, time: f64) -> Option<VssRefCommand> {
        let team = if !self.started {
            self.started = true;
            Color::Blue
        } else if self.half == Half::FirstHalf && time >= self.duration / 2.0 - 1e-9 {
            self.half = Half::SecondHalf;
            Color::Yellow
        } else {
            return None;
        };
        let window = self.timings.placement;
        Some(self.open(step, Foul::Kickoff, team, [0.0, 0.0], window))
    }

    /// A goal (kick-off for the team that conceded) or a stuck ball (a free ball).
    fn during_play(
        &mut self,
        step: u64,
        ball: &BallState,
        events: &[RefereeEvent],
    ) -> Option<VssRefCommand> {
        let goal = events.iter().find_map(|event| match *event {
            RefereeEvent::Goal { scored_by, .. } => Some(scored_by),
            _ => None,
        });
        if let Some(scored_by) = goal {
            self.calls.goals_announced += 1;
            let window = self.timings.after_goal;
            let team = color(scored_by.opponent());
            return Some(self.open(step, Foul::Kickoff, team, [0.0, 0.0], window));
        }
        let [vx, vy] = ball.velocity;
        if vx.hypot(vy) <= STUCK_SPEED {
            self.stuck_for += self.dt;
        } else {
            self.stuck_for = 0.0;
        }
        if self.stuck_for < STUCK_SECONDS - 1e-9 {
            return None;
        }
        let mark = self.free_ball_mark(ball.position);
        let window = self.timings.placement;
        Some(self.open(step, Foul::FreeBall, Color::None, mark, window))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1.0 / 60.0;

    /// A 10-minute match in lockstep's timings.
    fn flow() -> Flow {
        Flow::new(FlowTimings::LOCKSTEP, DT, 600.0, 1.5, 1.3)
    }

    fn ball(speed: f64) -> BallState {
        BallState {
            position: [0.3, 0.2],
            velocity: [speed, 0.0],
        }
    }

    /// Runs `flow` from `from` for `steps` steps with the ball at `speed`, `events` at the
    /// first; each call with the step it came at.
    fn run(
        flow: &mut Flow,
        from: u64,
        steps: u64,
        speed: f64,
        events: &[RefereeEvent],
    ) -> Vec<(u64, Foul)> {
        let mut calls = Vec::new();
        for step in from..from + steps {
            let now = if step == from { events } else { &[] };
            for call in flow.advance(step, &ball(speed), now).calls {
                calls.push((step, Foul::try_from(call.foul).unwrap()));
            }
        }
        calls
    }

    fn game_on_at(calls: &[(u64, Foul)]) -> u64 {
        calls
            .iter()
            .rev()
            .find(|(_, f)| *f == Foul::GameOn)
            .unwrap()
            .0
    }

    fn free_ball_at(calls: &[(u64, Foul)]) -> Option<u64> {
        calls
            .iter()
            .find(|(_, f)| *f == Foul::FreeBall)
            .map(|c| c.0)
    }

    #[test]
    fn a_ball_left_still_is_a_free_ball_vssreferees_time_after_game_on_not_counting_stop() {
        let mut flow = flow();
        let calls = run(&mut flow, 0, 60 * 20, 0.0, &[]);
        let game_on = game_on_at(&calls[..3]);
        assert_eq!(
            calls[..3].iter().map(|c| c.1).collect::<Vec<_>>(),
            [Foul::Kickoff, Foul::Stop, Foul::GameOn]
        );
        let stuck = (STUCK_SECONDS / DT).round() as u64;
        assert_eq!(free_ball_at(&calls), Some(game_on + stuck));
    }

    #[test]
    fn a_ball_slower_than_the_threshold_is_stuck_and_a_faster_one_is_not() {
        let mut slow = flow();
        let calls = run(&mut slow, 0, 60 * 20, STUCK_SPEED * 0.9, &[]);
        let stuck = (STUCK_SECONDS / DT).round() as u64;
        assert_eq!(free_ball_at(&calls), Some(game_on_at(&calls[..3]) + stuck));
        let mut fast = flow();
        let calls = run(&mut fast, 0, 60 * 20, STUCK_SPEED * 1.5, &[]);
        assert_eq!(free_ball_at(&calls), None, "{calls:?}");
    }

    #[test]
    fn a_command_in_between_restarts_the_check() {
        let mut flow = flow();
        let mut calls = run(&mut flow, 0, 60 * 3, 0.0, &[]);
        let first_game_on = game_on_at(&calls);
        // Three seconds of a still ball, then a goal: a kick-off, STOP and GAME_ON.
        let goal = RefereeEvent::Goal {
            time: 3.0,
            side: hymas_sim::Side::Right,
            scored_by: Team::Blue,
        };
        let from = 60 * 3;
        calls.extend(run(&mut flow, from, 60 * 20, 0.0, &[goal]));
        let second_game_on = game_on_at(&calls[..6]);
        assert!(second_game_on > first_game_on);
        let stuck = (STUCK_SECONDS / DT).round() as u64;
        assert_eq!(
            free_ball_at(&calls),
            Some(second_game_on + stuck),
            "{calls:?}"
        );
    }
}
