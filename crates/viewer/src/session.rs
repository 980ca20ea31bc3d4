//! One page's live session: the commands the page sends, the messages it gets back, and the
//! pacing that turns simulated steps into at most one drawn frame per display tick.
//!
//! At speed 1 every control step is sent (60 frames/s at the default rate). Faster, the
//! session runs `speed` steps per tick and sends the last, carrying the referee's events and
//! notes of the steps in between, so the page gets no more than it can draw. Flat out
//! (`speed` 0) it steps for most of each tick's wall time.

use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use hymas_sim::ReplayFrame;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::live::{LiveFactory, LiveMatch, MatchSettings};
use crate::scene::SceneHeader;

/// The fastest speed the page may ask for other than flat out.
pub const MAX_SPEED: f64 = 1000.0;

/// A command from the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "cmd", rename_all = "snake_case")]
pub enum Command {
    /// Start a new match.
    Start {
        /// Its settings.
        settings: MatchSettings,
    },
    /// Stop advancing.
    Pause,
    /// Advance again.
    Resume,
    /// Advance one control step (pausing first).
    Step,
    /// Simulated seconds per wall second; 0 is flat out.
    Speed {
        /// The factor, 0 or 0.1 to [`MAX_SPEED`].
        value: f64,
    },
    /// Start the last match again from its beginning.
    Reset,
}

/// A message to the page.
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Message {
    /// A new match began: draw this field.
    Header(SceneHeader),
    /// A frame to draw.
    Frame {
        /// Frames sent in this match so far, from 1.
        seq: u64,
        /// Wall clock when the frame left the simulator (ms since the Unix epoch).
        made_ms: f64,
        /// Control steps this frame stands for (more than 1 when faster than real time).
        steps: u64,
        /// The frame.
        frame: ReplayFrame,
    },
    /// Whether the match advances, and how fast.
    Status {
        /// Advancing.
        running: bool,
        /// The speed factor, 0 for flat out.
        speed: f64,
    },
    /// Something the page asked for failed.
    Error {
        /// One sentence.
        message: String,
    },
}

/// Wall clock in ms since the Unix epoch, as the page's `Date.now()` counts.
pub fn now_ms() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64() * 1000.0)
}

/// The live state of one page.
pub struct Session {
    game: Option<Box<dyn LiveMatch>>,
    settings: Option<MatchSettings>,
    running: bool,
    speed: f64,
    budget: f64,
    seq: u64,
}

impl Default for Session {
    fn default() -> Self {
        Self {
            game: None,
            settings: None,
            running: false,
            speed: 1.0,
            budget: 0.0,
            seq: 0,
        }
    }
}

impl Session {
    /// The display tick: one frame per tick at most, 60 Hz or the control rate if slower.
    pub fn tick_period(&self) -> Duration {
        let hz = self
            .game
            .as_ref()
            .map_or(60.0, |g| g.header().control_hz)
            .min(60.0);
        Duration::from_secs_f64(1.0 / hz)
    }

    /// Whether ticks should advance the match.
    pub fn running(&self) -> bool {
        self.running && self.game.is_some()
    }

    fn status(&self) -> Message {
        Message::Status {
            running: self.running,
            speed: self.speed,
        }
    }

    fn begin(&mut self, factory: &dyn LiveFactory, settings: MatchSettings) -> Result<Message> {
        let game = factory.start(&settings)?;
        let header = SceneHeader::new(game.header());
        self.game = Some(game);
        self.settings = Some(settings);
        self.running = true;
        self.budget = 0.0;
        self.seq = 0;
        Ok(Message::Header(header))
    }

    /// Applies a command; returns the messages to send.
    pub fn command(&mut self, factory: &dyn LiveFactory, command: Command) -> Vec<Message> {
        let outcome = match command {
            Command::Start { settings } => self.begin(factory, settings).map(|m| vec![m]),
            Command::Reset => match self.settings.clone() {
                Some(settings) => self.begin(factory, settings).map(|m| vec![m]),
                None => Ok(vec![Message::Error {
                    message: "no match to reset".into(),
                }]),
            },
            Command::Pause => {
                self.running = false;
                Ok(vec![])
            }
            Command::Resume => {
                self.running = true;
                Ok(vec![])
            }
            Command::Step => {
                self.running = false;
                self.advance(1).map(|m| m.into_iter().collect())
            }
            Command::Speed { value } => {
                if value == 0.0 || (0.1..=MAX_SPEED).contains(&value) {
                    self.speed = value;
                    self.budget = 0.0;
                    Ok(vec![])
                } else {
                    Ok(vec![Message::Error {
                        message: format!(
                            "speed {value} is outside 0.1 to {MAX_SPEED} (0 is flat out)"
                        ),
                    }])
                }
            }
        };
        let mut messages = outcome.unwrap_or_else(|e| {
            self.running = false;
            vec![Message::Error {
                message: e.to_string(),
            }]
        });
        messages.push(self.status());
        messages
    }

    /// One display tick: advances by the speed and returns the frame to send, if any.
    pub fn tick(&mut self) -> Vec<Message> {
        if !self.running() {
            return vec![];
        }
        let period = self.tick_period();
        let result = if self.speed == 0.0 {
            self.flat_out(period.mul_f64(0.75))
        } else {
            let hz = self.game.as_ref().map_or(60.0, |g| g.header().control_hz);
            self.budget += self.speed * hz * period.as_secs_f64();
            let steps = self.budget.floor();
            self.budget -= steps;
            self.advance(steps as u64)
        };
        match result {
            Ok(frame) => frame.into_iter().collect(),
            Err(e) => {
                self.running = false;
                vec![
                    Message::Error {
                        message: e.to_string(),
                    },
                    self.status(),
                ]
            }
        }
    }

    fn flat_out(&mut self, within: Duration) -> Result<Option<Message>> {
        let started = Instant::now();
        let mut merged: Option<(ReplayFrame, u64)> = None;
        while started.elapsed() < within {
            let next = self.advance_one()?;
            merged = Some(merge(merged, next));
        }
        Ok(merged.map(|(frame, steps)| self.frame(frame, steps)))
    }

    fn advance(&mut self, steps: u64) -> Result<Option<Message>> {
        let mut merged: Option<(ReplayFrame, u64)> = None;
        for _ in 0..steps {
            let next = self.advance_one()?;
            merged = Some(merge(merged, next));
        }
        Ok(merged.map(|(frame, steps)| self.frame(frame, steps)))
    }

    fn advance_one(&mut self) -> Result<ReplayFrame> {
        match self.game.as_mut() {
            Some(game) => game.step(),
            None => Err(crate::error::ViewerError::BadRequest(
                "no match is running".into(),
            )),
        }
    }

    fn frame(&mut self, frame: ReplayFrame, steps: u64) -> Message {
        self.seq += 1;
        Message::Frame {
            seq: self.seq,
            made_ms: now_ms(),
            steps,
            frame,
        }
    }
}

/// The most notes one merged frame carries: flat out, a tick can stand for thousands of
/// steps of a team that notes every decision, and the page only lists the latest.
const MAX_MERGED_NOTES: usize = 50;

/// Keeps the newer frame, with the events of both and the latest notes.
fn merge(older: Option<(ReplayFrame, u64)>, mut newer: ReplayFrame) -> (ReplayFrame, u64) {
    match older {
        None => (newer, 1),
        Some((old, steps)) => {
            let mut events = old.events;
            events.append(&mut newer.events);
            newer.events = events;
            let mut notes = old.annotations.notes;
            notes.append(&mut newer.annotations.notes);
            let excess = notes.len().saturating_sub(MAX_MERGED_NOTES);
            notes.drain(..excess);
            newer.annotations.notes = notes;
            (newer, steps + 1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::live::ChaseFactory;
    use hymas_sim::League;

    fn start() -> Command {
        Command::Start {
            settings: MatchSettings {
                league: League::Middle,
                team_size: 5,
                seed: 1,
                failures: String::new(),
                teams: "chase".into(),
            },
        }
    }

    fn steps_of(messages: &[Message]) -> Vec<u64> {
        messages
            .iter()
            .filter_map(|m| match m {
                Message::Frame { frame, .. } => Some(frame.state.step),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn speed_ten_sends_one_frame_per_tick_standing_for_ten_steps() {
        let factory = ChaseFactory::default();
        let mut session = Session::default();
        let sent = session.command(&factory, start());
        assert!(matches!(sent[0], Message::Header(_)));
        assert_eq!(steps_of(&session.tick()), vec![1]);
        session.command(&factory, Command::Speed { value: 10.0 });
        assert_eq!(steps_of(&session.tick()), vec![11]);
        session.command(&factory, Command::Pause);
        assert!(session.tick().is_empty());
        assert_eq!(
            steps_of(&session.command(&factory, Command::Step)),
            vec![12]
        );
        let sent = session.command(&factory, Command::Reset);
        assert!(matches!(sent[0], Message::Header(_)));
        assert_eq!(steps_of(&session.tick()), vec![10], "reset keeps the speed");
    }

    #[test]
    fn bad_commands_answer_with_an_error_not_a_crash() {
        let factory = ChaseFactory::default();
        let mut session = Session::default();
        let sent = session.command(&factory, Command::Reset);
        assert!(matches!(sent[0], Message::Error { .. }));
        let sent = session.command(&factory, Command::Speed { value: -3.0 });
        assert!(matches!(sent[0], Message::Error { .. }));
        let mut bad = start();
        if let Command::Start { settings } = &mut bad {
            settings.team_size = 40;
        }
        let sent = session.command(&factory, bad);
        assert!(matches!(sent[0], Message::Error { .. }));
        assert!(!session.running());
    }
}
