//! Replays: a recorded run, one JSON document per line, that the viewer plays back.
//!
//! Line 1 is a [`ReplayHeader`] (format version, field, lineup, rates); every further line
//! is a [`ReplayFrame`]: the true state after a control step, the camera frame when one was
//! captured, the referee's events, and what the team was thinking ([`Annotations`]: roles,
//! planned paths, notes). JSON Lines keeps a long match streamable and a damaged file
//! readable up to the damage; a bad line is reported with its number.

mod index;

use std::io::{BufRead, Write};

pub use index::{
    DEFAULT_MAX_EVENTS, DEFAULT_MAX_LINE_BYTES, Expected, IndexError, IndexLimits, IndexWarning,
    IndexedEvent, ReplayIndex,
};

use serde::{Deserialize, Serialize};

use crate::field::{FieldGeometry, League, Side};
use crate::lineup::Lineup;
use crate::player::PlayerId;
use crate::referee::RefereeEvent;
use crate::state::WorldState;
use crate::vision::VisionFrame;

/// The replay format this build writes and reads.
pub const REPLAY_FORMAT_VERSION: u32 = 1;

/// The first line of a replay.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayHeader {
    /// Always [`REPLAY_FORMAT_VERSION`] when written by this build.
    pub format_version: u32,
    /// The program that wrote it, e.g. `hymas 0.1.0`.
    pub program: String,
    /// What was recorded, in words (e.g. `match hymas vs simple, seed 3`).
    pub title: String,
    /// The league played.
    pub league: League,
    /// The field played on.
    pub field: FieldGeometry,
    /// The robot types of both teams at the start.
    pub lineup: Lineup,
    /// The goal blue defended at the start.
    pub blue_defends: Side,
    /// Control steps per second; one frame per step.
    pub control_hz: f64,
    /// The seed of the run.
    pub seed: u64,
}

/// What the team was doing at one step, for drawing over the field.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Annotations {
    /// Each robot's current role.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub roles: Vec<RoleLabel>,
    /// Each robot's planned path.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub paths: Vec<PlannedPath>,
    /// Short notes on decisions taken this step (a negotiation, a strategy change, a
    /// chosen shooting angle).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// A robot's role.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoleLabel {
    /// The robot.
    pub robot: PlayerId,
    /// Its role's name.
    pub role: String,
}

/// A robot's planned path: the points it means to pass, in order (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedPath {
    /// The robot.
    pub robot: PlayerId,
    /// The points.
    pub points: Vec<[f64; 2]>,
}

/// One recorded control step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayFrame {
    /// The true state after the step.
    pub state: WorldState,
    /// The camera frame, when it was not lost.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vision: Option<VisionFrame>,
    /// The referee's events of the step.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<RefereeEvent>,
    /// What the team was doing.
    #[serde(default)]
    pub annotations: Annotations,
}

/// A replay that could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The file could not be read or written.
    #[error("replay: {0}")]
    Io(#[from] std::io::Error),
    /// A line is not what the format says.
    #[error("replay line {line}: {message}")]
    Malformed {
        /// The line's number, from 1.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// The file is of another format version.
    #[error("replay format version {found} is not the {REPLAY_FORMAT_VERSION} this hymas reads")]
    Version {
        /// The version in the file.
        found: u32,
    },
}

/// Writes a replay line by line.
pub struct ReplayWriter<W: Write> {
    out: W,
}

impl<W: Write> ReplayWriter<W> {
    /// Starts a replay on `out` with `header`.
    pub fn new(mut out: W, header: &ReplayHeader) -> Result<Self, ReplayError> {
        write_line(&mut out, header)?;
        Ok(Self { out })
    }

    /// Appends one frame.
    pub fn frame(&mut self, frame: &ReplayFrame) -> Result<(), ReplayError> {
        write_line(&mut self.out, frame)
    }

    /// Sends what is buffered to the output: every frame written so far, in whole lines.
    pub fn flush(&mut self) -> Result<(), ReplayError> {
        self.out.flush()?;
        Ok(())
    }

    /// Flushes and returns the writer.
    pub fn finish(mut self) -> Result<W, ReplayError> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// One line in one write, so a buffered writer flushes whole lines and a file cut by a
/// crash ends at most one line short.
fn write_line<T: Serialize>(out: &mut impl Write, value: &T) -> Result<(), ReplayError> {
    let mut line = serde_json::to_vec(value).map_err(|e| ReplayError::Io(e.into()))?;
    line.push(b'\n');
    out.write_all(&line)?;
    Ok(())
}

/// A whole replay in memory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Replay {
    /// Its header.
    pub header: ReplayHeader,
    /// Its frames, in order.
    pub frames: Vec<ReplayFrame>,
}

impl Replay {
    /// Reads a replay, failing on the first malformed line with its number. A last line
    /// cut mid-way, as a crash leaves a `.partial` recording, is left out:
    /// [`Replay::read_with_warning`] says so.
    pub fn read(input: impl BufRead) -> Result<Self, ReplayError> {
        Ok(Self::read_with_warning(input)?.0)
    }

    /// [`Replay::read`], and the warning when the last line was cut and left out.
    pub fn read_with_warning(
        mut input: impl BufRead,
    ) -> Result<(Self, Option<IndexWarning>), ReplayError> {
        let mut line = Vec::new();
        if input.read_until(b'\n', &mut line)? == 0 {
            return Err(ReplayError::Malformed {
                line: 1,
                message: "the file is empty".into(),
            });
        }
        let header: ReplayHeader = parse(1, &line)?;
        if header.format_version != REPLAY_FORMAT_VERSION {
            return Err(ReplayError::Version {
                found: header.format_version,
            });
        }
        let mut frames = Vec::new();
        let mut number = 1;
        loop {
            line.clear();
            if input.read_until(b'\n', &mut line)? == 0 {
                return Ok((Self { header, frames }, None));
            }
            number += 1;
            // Blank and object lines as `ReplayIndex::build` sees them, so the two readers
            // accept the same files: only ASCII whitespace is blank (not U+00A0), and a frame
            // is a JSON object (serde would also take a struct as an array).
            let text = line.trim_ascii();
            if text.is_empty() {
                continue;
            }
            if !text.starts_with(b"{") {
                return Err(ReplayError::Malformed {
                    line: number,
                    message: "a frame is a JSON object, and this line is not one".into(),
                });
            }
            match parse(number, &line) {
                Ok(frame) => frames.push(frame),
                Err(_) if line.last() != Some(&b'\n') => {
                    let warning = IndexWarning::EndsMidLine {
                        line: number as u64,
                    };
                    return Ok((Self { header, frames }, Some(warning)));
                }
                Err(error) => return Err(error),
            }
        }
    }
}

fn parse<T: for<'de> Deserialize<'de>>(line: usize, text: &[u8]) -> Result<T, ReplayError> {
    serde_json::from_slice(text).map_err(|e| ReplayError::Malformed {
        line,
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{SimConfig, World};

    pub(super) fn record(steps: usize) -> Vec<u8> {
        let config = SimConfig::default();
        let lineup = Lineup::uniform(2);
        let mut world = World::new(&config, League::Small, &lineup, 4).unwrap();
        let header = ReplayHeader {
            format_version: REPLAY_FORMAT_VERSION,
            program: "test".into(),
            title: "two a side".into(),
            league: League::Small,
            field: world.field().clone(),
            lineup,
            blue_defends: Side::Left,
            control_hz: 60.0,
            seed: 4,
        };
        let mut writer = ReplayWriter::new(Vec::new(), &header).unwrap();
        for _ in 0..steps {
            let output = world.step(&[]).unwrap();
            writer
                .frame(&ReplayFrame {
                    state: output.state,
                    vision: output.vision,
                    events: output.events,
                    annotations: Annotations::default(),
                })
                .unwrap();
        }
        writer.finish().unwrap()
    }

    #[test]
    fn a_replay_reads_back_as_written() {
        let bytes = record(30);
        let replay = Replay::read(bytes.as_slice()).unwrap();
        assert_eq!(replay.frames.len(), 30);
        assert_eq!(replay.frames[29].state.step, 30);
        assert_eq!(replay.header.seed, 4);
    }

    #[test]
    fn a_recording_cut_mid_line_reads_with_its_whole_frames_and_a_warning() {
        let bytes = record(5);
        let (replay, warning) = Replay::read_with_warning(&bytes[..bytes.len() - 20]).unwrap();
        assert_eq!(replay.frames.len(), 4);
        assert_eq!(warning, Some(IndexWarning::EndsMidLine { line: 6 }));
        let (whole, warning) = Replay::read_with_warning(bytes.as_slice()).unwrap();
        assert_eq!((whole.frames.len(), warning), (5, None));
    }

    #[test]
    fn a_damaged_line_is_reported_by_number() {
        let mut text = String::from_utf8(record(5)).unwrap();
        text = text.replacen("\"step\":3", "\"step\":\"three\"", 1);
        let error = Replay::read(text.as_bytes()).unwrap_err().to_string();
        assert!(error.starts_with("replay line 4:"), "{error}");
        let error = Replay::read(&b""[..]).unwrap_err().to_string();
        assert!(error.contains("empty"), "{error}");
        let newer = String::from_utf8(record(1)).unwrap().replacen(
            "\"format_version\":1",
            "\"format_version\":9",
            1,
        );
        assert!(matches!(
            Replay::read(newer.as_bytes()),
            Err(ReplayError::Version { found: 9 })
        ));
    }
}
