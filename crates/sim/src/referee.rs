//! The software referee: goals, touches, a stuck ball and the time limit.
//!
//! It watches the true state, never the camera, and reports each event once, on the step
//! where it happens.

use serde::{Deserialize, Serialize};

use crate::config::RefereeConfig;
use crate::field::{FieldGeometry, Side};
use crate::player::{PlayerId, Team};

/// Something the referee saw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum RefereeEvent {
    /// The whole ball crossed the goal line between the posts at `side`.
    Goal {
        /// Simulated time (s).
        time: f64,
        /// The goal the ball went into.
        side: Side,
        /// The team that scored (the one attacking that goal).
        scored_by: Team,
    },
    /// A robot started touching the ball.
    BallTouched {
        /// Simulated time (s).
        time: f64,
        /// Which robot.
        robot: PlayerId,
    },
    /// The ball has not moved for the configured time.
    BallStuck {
        /// Simulated time (s).
        time: f64,
        /// Where it lies (m).
        position: [f64; 2],
    },
    /// The time limit was reached.
    Timeout {
        /// Simulated time (s).
        time: f64,
    },
}

impl RefereeEvent {
    /// When it happened (s).
    pub fn time(&self) -> f64 {
        match *self {
            RefereeEvent::Goal { time, .. }
            | RefereeEvent::BallTouched { time, .. }
            | RefereeEvent::BallStuck { time, .. }
            | RefereeEvent::Timeout { time } => time,
        }
    }
}

/// The referee's memory between steps.
#[derive(Debug, Clone, Default)]
pub(crate) struct Referee {
    ball_in_goal: Option<Side>,
    still_since: Option<f64>,
    stuck_called: bool,
    timeout_called: bool,
    /// Per robot (world order): touching the ball at the last check.
    touching: Vec<bool>,
}

impl Referee {
    pub(crate) fn new(robots: usize) -> Self {
        Self {
            touching: vec![false; robots],
            ..Self::default()
        }
    }

    pub(crate) fn add_robot(&mut self) {
        self.touching.push(false);
    }

    /// Forgets goals, stuck-ball and touch history, as after a kick-off.
    pub(crate) fn reset_play(&mut self) {
        self.ball_in_goal = None;
        self.still_since = None;
        self.stuck_called = false;
        self.touching.fill(false);
    }

    /// Called on every physics substep with the robots touching the ball.
    pub(crate) fn watch_touches(
        &mut self,
        time: f64,
        touching: impl Iterator<Item = (usize, PlayerId, bool)>,
        events: &mut Vec<RefereeEvent>,
    ) {
        for (index, robot, now) in touching {
            if now && !self.touching[index] {
                events.push(RefereeEvent::BallTouched { time, robot });
            }
            self.touching[index] = now;
        }
    }

    /// Called on every physics substep with the ball's centre.
    pub(crate) fn watch_goal(
        &mut self,
        time: f64,
        field: &FieldGeometry,
        ball: [f64; 2],
        radius: f64,
        blue_defends: Side,
        events: &mut Vec<RefereeEvent>,
    ) {
        let inside = [Side::Left, Side::Right]
            .into_iter()
            .find(|&side| field.ball_in_goal(side, ball, radius));
        if let Some(side) = inside
            && self.ball_in_goal != Some(side)
        {
            let scored_by = if side == blue_defends {
                Team::Yellow
            } else {
                Team::Blue
            };
            events.push(RefereeEvent::Goal {
                time,
                side,
                scored_by,
            });
        }
        self.ball_in_goal = inside;
    }

    /// Called once per control step with the ball's state.
    pub(crate) fn watch_play(
        &mut self,
        time: f64,
        ball: [f64; 2],
        ball_speed: f64,
        config: &RefereeConfig,
        events: &mut Vec<RefereeEvent>,
    ) {
        if ball_speed < config.stuck_speed {
            let since = *self.still_since.get_or_insert(time);
            if !self.stuck_called && time - since >= config.stuck_seconds {
                self.stuck_called = true;
                events.push(RefereeEvent::BallStuck {
                    time,
                    position: ball,
                });
            }
        } else {
            self.still_since = None;
            self.stuck_called = false;
        }
        if let Some(limit) = config.time_limit
            && !self.timeout_called
            && time >= limit - 1e-9
        {
            self.timeout_called = true;
            events.push(RefereeEvent::Timeout { time });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_goal_is_reported_once_and_credited_to_the_attackers() {
        let field = FieldGeometry::middle_league();
        let mut referee = Referee::new(0);
        let mut events = Vec::new();
        let inside = [field.length / 2.0 + 0.05, 0.0];
        for _ in 0..3 {
            referee.watch_goal(1.0, &field, inside, 0.02135, Side::Left, &mut events);
        }
        assert_eq!(
            events,
            vec![RefereeEvent::Goal {
                time: 1.0,
                side: Side::Right,
                scored_by: Team::Blue
            }]
        );
    }

    #[test]
    fn stuck_ball_and_timeout_are_called_after_their_time() {
        let config = RefereeConfig {
            time_limit: Some(2.0),
            stuck_seconds: 1.0,
            stuck_speed: 0.01,
        };
        let mut referee = Referee::new(0);
        let mut events = Vec::new();
        for step in 0..=150 {
            referee.watch_play(
                f64::from(step) / 60.0,
                [0.1, 0.2],
                0.0,
                &config,
                &mut events,
            );
        }
        let kinds: Vec<_> = events.iter().map(|e| (e.time() * 60.0).round()).collect();
        assert_eq!(kinds, vec![60.0, 120.0]);
        assert!(matches!(events[0], RefereeEvent::BallStuck { .. }));
        assert!(matches!(events[1], RefereeEvent::Timeout { .. }));
    }
}
