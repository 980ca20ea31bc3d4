//! A replay read without holding it: one pass notes where each frame's line starts and
//! collects the referee's events, then frames are read from the file on demand. Memory stays
//! a few bytes per frame however long the match, and a file cut by a crash opens with every
//! complete frame.
//!
//! Its errors name the line and what was expected there, never a value read from the file,
//! so a server can show them to whoever asked (the viewer does).

use std::fmt;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::format::{REPLAY_FORMAT_VERSION, ReplayFrame, ReplayHeader};
use crate::referee::RefereeEvent;

/// The longest line [`IndexLimits::default`] accepts: a frame is a few kilobytes.
pub const DEFAULT_MAX_LINE_BYTES: usize = 16 << 20;

/// The most referee events [`IndexLimits::default`] keeps (later ones are only counted).
pub const DEFAULT_MAX_EVENTS: usize = 20_000;

/// What one pass over a replay may take, so a damaged or hostile file cannot take unbounded
/// memory or time.
#[derive(Debug, Clone, Copy)]
pub struct IndexLimits {
    /// The longest line accepted (bytes).
    pub max_line_bytes: usize,
    /// The most referee events kept in the index.
    pub max_events: usize,
    /// When the pass must have finished.
    pub deadline: Option<Instant>,
}

impl Default for IndexLimits {
    fn default() -> Self {
        Self {
            max_line_bytes: DEFAULT_MAX_LINE_BYTES,
            max_events: DEFAULT_MAX_EVENTS,
            deadline: None,
        }
    }
}

/// Why a line could not be read, said without any of its content.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expected {
    /// The file has no such line.
    Missing,
    /// The line is not JSON from this column on.
    Json {
        /// The column, from 1.
        column: usize,
    },
    /// The line is JSON, but its fields or their types are not the format's.
    Fields {
        /// The column where it stopped, from 1.
        column: usize,
    },
    /// The line ends before its JSON does.
    Incomplete,
}

impl Expected {
    fn of(error: &serde_json::Error) -> Self {
        match error.classify() {
            serde_json::error::Category::Data => Self::Fields {
                column: error.column(),
            },
            serde_json::error::Category::Eof => Self::Incomplete,
            serde_json::error::Category::Syntax | serde_json::error::Category::Io => Self::Json {
                column: error.column(),
            },
        }
    }
}

impl fmt::Display for Expected {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Missing => write!(f, "the file is empty"),
            Self::Json { column } => write!(f, "it is not JSON from column {column}"),
            Self::Fields { column } => write!(
                f,
                "its fields or their types are not the format's (column {column})"
            ),
            Self::Incomplete => write!(f, "it ends before its JSON does"),
        }
    }
}

/// A replay that could not be indexed or read. No message quotes the file.
#[derive(Debug, thiserror::Error)]
pub enum IndexError {
    /// The file could not be read.
    #[error("reading the replay: {0}")]
    Io(#[from] std::io::Error),
    /// Line 1 is not a replay header.
    #[error("line 1 is not a hymas replay header: {0}")]
    NotAHeader(Expected),
    /// Line 1 is the header of another format version.
    #[error(
        "line 1 is the header of another replay format version (this hymas reads version \
         {REPLAY_FORMAT_VERSION})"
    )]
    OtherVersion,
    /// A line after the header is not a frame.
    #[error("line {line} is not a replay frame: {expected}")]
    NotAFrame {
        /// The line's number, from 1.
        line: u64,
        /// What is wrong with it.
        expected: Expected,
    },
    /// A line is longer than [`IndexLimits::max_line_bytes`].
    #[error("line {line} is longer than {limit} bytes, far longer than a replay frame")]
    LineTooLong {
        /// The line's number, from 1.
        line: u64,
        /// The limit.
        limit: usize,
    },
    /// The pass did not finish by [`IndexLimits::deadline`].
    #[error("reading the replay took longer than its time limit")]
    TimedOut,
    /// Frames were asked for from past the last one.
    #[error("frame {from} is past the end: the replay has {frames} frames")]
    PastTheEnd {
        /// The first frame asked for, from 0.
        from: usize,
        /// The frames the replay has.
        frames: usize,
    },
}

/// Something about a replay that did not stop it opening.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum IndexWarning {
    /// The last line has no newline and is not a whole frame: the writer was cut off.
    EndsMidLine {
        /// That line's number, from 1.
        line: u64,
    },
}

impl fmt::Display for IndexWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::EndsMidLine { line } => write!(
                f,
                "replay ends mid-line at line {line}: the last frame is incomplete and was \
                 left out"
            ),
        }
    }
}

/// A referee event and the frame it is in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IndexedEvent {
    /// The frame's index, from 0.
    pub frame: usize,
    /// The event.
    pub event: RefereeEvent,
}

/// Where one frame's line is.
#[derive(Debug, Clone, Copy)]
struct FrameSpan {
    start: u64,
    len: u32,
    line: u64,
}

/// A replay's header, where its frames are, and its referee events.
#[derive(Debug, Clone)]
pub struct ReplayIndex {
    header: ReplayHeader,
    frames: Vec<FrameSpan>,
    events: Vec<IndexedEvent>,
    events_left_out: usize,
    warning: Option<IndexWarning>,
}

/// How often (in lines) the pass looks at the clock.
const CLOCK_EVERY: u64 = 256;

impl ReplayIndex {
    /// Reads `input` once. Each line is checked to be a JSON object; lines that carry
    /// referee events are parsed for them; the rest is parsed when read with
    /// [`ReplayIndex::read_frames`].
    pub fn build(input: impl Read, limits: &IndexLimits) -> Result<Self, IndexError> {
        let mut lines = LineReader::new(input, limits.max_line_bytes.min(u32::MAX as usize));
        let header = match lines.next_line()? {
            Some(line) => parse_header(line.text)?,
            None => return Err(IndexError::NotAHeader(Expected::Missing)),
        };
        let mut index = Self {
            header,
            frames: Vec::new(),
            events: Vec::new(),
            events_left_out: 0,
            warning: None,
        };
        while let Some(line) = lines.next_line()? {
            if line.number % CLOCK_EVERY == 0 && limits.deadline.is_some_and(|d| Instant::now() > d)
            {
                return Err(IndexError::TimedOut);
            }
            index.add(&line, limits)?;
        }
        Ok(index)
    }

    fn add(&mut self, line: &Line<'_>, limits: &IndexLimits) -> Result<(), IndexError> {
        let text = line.text.trim_ascii();
        if text.is_empty() {
            return Ok(());
        }
        let events = if line.complete {
            check_object(text).map_err(|expected| IndexError::NotAFrame {
                line: line.number,
                expected,
            })?;
            // A key may be spelled with escapes (`"\u0065vents"`): a line with any `\u` is
            // parsed too, so the index finds every event `Replay::read` does.
            if memchr::memmem::find(text, b"\"events\"").is_none()
                && memchr::memmem::find(text, b"\\u").is_none()
            {
                Vec::new()
            } else {
                parse_frame::<EventsOnly>(line.number, text)?.events
            }
        } else {
            // Cut off: the writer always ends a frame with a newline.
            match serde_json::from_slice::<ReplayFrame>(text) {
                Ok(frame) => frame.events,
                Err(_) => {
                    self.warning = Some(IndexWarning::EndsMidLine { line: line.number });
                    return Ok(());
                }
            }
        };
        let frame = self.frames.len();
        for event in events {
            if self.events.len() < limits.max_events {
                self.events.push(IndexedEvent { frame, event });
            } else {
                self.events_left_out += 1;
            }
        }
        self.frames.push(FrameSpan {
            start: line.start,
            // At most max_line_bytes, which is at most u32::MAX.
            len: line.text.len() as u32,
            line: line.number,
        });
        Ok(())
    }

    /// The header (line 1).
    pub fn header(&self) -> &ReplayHeader {
        &self.header
    }

    /// How many whole frames the replay has.
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// The referee's events with their frames, up to [`IndexLimits::max_events`].
    pub fn events(&self) -> &[IndexedEvent] {
        &self.events
    }

    /// Events past [`IndexLimits::max_events`], counted but not kept.
    pub fn events_left_out(&self) -> usize {
        self.events_left_out
    }

    /// What was wrong with the file that did not stop it opening.
    pub fn warning(&self) -> Option<IndexWarning> {
        self.warning
    }

    /// Frames `from..from + count` (fewer at the end, or when they would take more than
    /// `max_bytes` to read; always at least one), read from `file`, the file indexed.
    pub fn read_frames(
        &self,
        file: &mut (impl Read + Seek),
        from: usize,
        count: usize,
        max_bytes: u64,
    ) -> Result<Vec<ReplayFrame>, IndexError> {
        let Some(first) = self.frames.get(from) else {
            return Err(IndexError::PastTheEnd {
                from,
                frames: self.frames.len(),
            });
        };
        let end_of = |span: &FrameSpan| span.start + u64::from(span.len);
        let taken = self.frames[from..]
            .iter()
            .take(count.max(1))
            .enumerate()
            .take_while(|(k, span)| *k == 0 || end_of(span) - first.start <= max_bytes)
            .count();
        let spans = &self.frames[from..from + taken];
        let last = spans[spans.len() - 1];
        let mut bytes = vec![0; (end_of(&last) - first.start) as usize];
        file.seek(SeekFrom::Start(first.start))?;
        file.read_exact(&mut bytes)?;
        spans
            .iter()
            .map(|span| {
                let at = (span.start - first.start) as usize;
                parse_frame(span.line, &bytes[at..at + span.len as usize])
            })
            .collect()
    }
}

/// Only the events of a frame line.
#[derive(Deserialize)]
struct EventsOnly {
    #[serde(default)]
    events: Vec<RefereeEvent>,
}

/// Only the version of a header line.
#[derive(Deserialize)]
struct VersionOnly {
    format_version: u32,
}

fn parse_header(text: &[u8]) -> Result<ReplayHeader, IndexError> {
    match serde_json::from_slice::<ReplayHeader>(text) {
        Ok(header) if header.format_version == REPLAY_FORMAT_VERSION => Ok(header),
        Ok(_) => Err(IndexError::OtherVersion),
        Err(error) => match serde_json::from_slice::<VersionOnly>(text) {
            Ok(v) if v.format_version != REPLAY_FORMAT_VERSION => Err(IndexError::OtherVersion),
            _ => Err(IndexError::NotAHeader(Expected::of(&error))),
        },
    }
}

fn parse_frame<T: for<'de> Deserialize<'de>>(line: u64, text: &[u8]) -> Result<T, IndexError> {
    serde_json::from_slice(text).map_err(|error| IndexError::NotAFrame {
        line,
        expected: Expected::of(&error),
    })
}

/// The cheap check every line gets: it looks like one JSON object.
fn check_object(text: &[u8]) -> Result<(), Expected> {
    if text.first() != Some(&b'{') {
        return Err(Expected::Json { column: 1 });
    }
    if text.last() != Some(&b'}') {
        return Err(Expected::Incomplete);
    }
    Ok(())
}

/// One line: its text without the newline, where it starts, and whether a newline ended it.
struct Line<'a> {
    text: &'a [u8],
    start: u64,
    number: u64,
    complete: bool,
}

/// Splits input into lines no longer than a limit, keeping only the current one.
struct LineReader<R> {
    input: BufReader<R>,
    line: Vec<u8>,
    offset: u64,
    number: u64,
    max: usize,
}

impl<R: Read> LineReader<R> {
    fn new(input: R, max: usize) -> Self {
        Self {
            input: BufReader::with_capacity(1 << 20, input),
            line: Vec::new(),
            offset: 0,
            number: 0,
            max,
        }
    }

    fn next_line(&mut self) -> Result<Option<Line<'_>>, IndexError> {
        self.line.clear();
        let start = self.offset;
        self.number += 1;
        let complete = loop {
            let available = self.input.fill_buf()?;
            if available.is_empty() {
                if self.line.is_empty() {
                    return Ok(None);
                }
                break false;
            }
            let (used, newline) = match memchr::memchr(b'\n', available) {
                Some(at) => (at + 1, true),
                None => (available.len(), false),
            };
            let content = &available[..used - usize::from(newline)];
            if self.line.len() + content.len() > self.max {
                return Err(IndexError::LineTooLong {
                    line: self.number,
                    limit: self.max,
                });
            }
            self.line.extend_from_slice(content);
            self.input.consume(used);
            self.offset += used as u64;
            if newline {
                break true;
            }
        };
        Ok(Some(Line {
            text: &self.line,
            start,
            number: self.number,
            complete,
        }))
    }
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use super::*;
    use crate::replay::Replay;
    use crate::replay::tests::record;

    fn index(bytes: &[u8]) -> Result<ReplayIndex, IndexError> {
        ReplayIndex::build(bytes, &IndexLimits::default())
    }

    /// A recording of `steps` frames with a timeout event in every tenth.
    fn record_with_events(steps: usize) -> Vec<u8> {
        let mut replay = Replay::read(record(steps).as_slice()).unwrap();
        for frame in replay.frames.iter_mut().step_by(10) {
            let time = frame.state.time;
            frame.events.push(RefereeEvent::Timeout { time });
        }
        let mut writer = crate::ReplayWriter::new(Vec::new(), &replay.header).unwrap();
        for frame in &replay.frames {
            writer.frame(frame).unwrap();
        }
        writer.finish().unwrap()
    }

    #[test]
    fn frames_read_through_the_index_are_the_recorded_ones() {
        let bytes = record_with_events(40);
        let whole = Replay::read(bytes.as_slice()).unwrap();
        let index = index(&bytes).unwrap();
        assert_eq!(index.frame_count(), 40);
        assert_eq!(index.header(), &whole.header);
        assert_eq!(index.warning(), None);
        let mut file = Cursor::new(bytes.clone());
        let frames = index.read_frames(&mut file, 7, 20, u64::MAX).unwrap();
        assert_eq!(frames, whole.frames[7..27]);
        let tail = index.read_frames(&mut file, 35, 600, u64::MAX).unwrap();
        assert_eq!(tail, whole.frames[35..], "fewer at the end");
        let one = index.read_frames(&mut file, 3, 10, 1).unwrap();
        assert_eq!(one, whole.frames[3..4], "a byte cap still gives one frame");
        assert!(matches!(
            index.read_frames(&mut file, 40, 1, u64::MAX),
            Err(IndexError::PastTheEnd {
                from: 40,
                frames: 40
            })
        ));
        let events: Vec<IndexedEvent> = whole
            .frames
            .iter()
            .enumerate()
            .flat_map(|(frame, f)| {
                f.events.iter().map(move |event| IndexedEvent {
                    frame,
                    event: *event,
                })
            })
            .collect();
        assert_eq!(events.len(), 4);
        assert_eq!(index.events(), events);
    }

    #[test]
    fn a_replay_cut_mid_line_opens_with_its_whole_frames_and_a_warning() {
        let bytes = record(10);
        let cut = &bytes[..bytes.len() - 30];
        let index = index(cut).unwrap();
        assert_eq!(index.frame_count(), 9);
        let warning = index.warning().unwrap().to_string();
        assert_eq!(
            warning,
            "replay ends mid-line at line 11: the last frame is incomplete and was left out"
        );
        let unterminated = &bytes[..bytes.len() - 1];
        let index = super::tests::index(unterminated).unwrap();
        assert_eq!((index.frame_count(), index.warning()), (10, None));
    }

    #[test]
    fn errors_name_the_line_and_never_quote_the_file() {
        let text = String::from_utf8(record(3)).unwrap();
        let secret = text.replacen("\"program\":\"test\"", "\"program\":[\"SECRET-1\"]", 1);
        let error = index(secret.as_bytes()).unwrap_err().to_string();
        assert!(
            error.starts_with("line 1 is not a hymas replay header: its fields"),
            "{error}"
        );
        assert!(!error.contains("SECRET"), "{error}");
        let version = text.replacen("\"format_version\":1", "\"format_version\":7", 1);
        let error = index(version.as_bytes()).unwrap_err().to_string();
        assert!(error.contains("another replay format version"), "{error}");
        assert!(!error.contains('7'), "{error}");
        let empty = index(b"").unwrap_err().to_string();
        assert_eq!(
            empty,
            "line 1 is not a hymas replay header: the file is empty"
        );

        let lines: Vec<&str> = text.lines().collect();
        let garbage = format!("{}\nSECRET-PASSWORD\n{}\n", lines[0], lines[1]);
        let error = index(garbage.as_bytes()).unwrap_err().to_string();
        assert_eq!(
            error,
            "line 2 is not a replay frame: it is not JSON from column 1"
        );
        let event = format!(
            "{}\n{}\n",
            lines[0], r#"{"state":{},"events":[{"event":"SECRET-TOKEN-xyz"}]}"#
        );
        let error = index(event.as_bytes()).unwrap_err().to_string();
        assert!(
            error.starts_with("line 2 is not a replay frame: its fields"),
            "{error}"
        );
        assert!(!error.contains("SECRET"), "{error}");

        // A frame line that passes the cheap check fails when it is read, naming its line.
        let bad_state = format!("{}\n\n{}\n", lines[0], r#"{"state":"SECRET"}"#);
        let index = index(bad_state.as_bytes()).unwrap();
        let mut file = Cursor::new(bad_state.into_bytes());
        let error = index
            .read_frames(&mut file, 0, 1, u64::MAX)
            .unwrap_err()
            .to_string();
        assert!(
            error.starts_with("line 3 is not a replay frame: its fields"),
            "{error}"
        );
        assert!(!error.contains("SECRET"), "{error}");
    }

    #[test]
    fn limits_bound_a_line_the_events_and_the_time() {
        let bytes = record_with_events(300);
        let short = IndexLimits {
            max_line_bytes: 100,
            ..IndexLimits::default()
        };
        assert!(matches!(
            ReplayIndex::build(bytes.as_slice(), &short),
            Err(IndexError::LineTooLong {
                line: 1,
                limit: 100
            })
        ));
        let late = IndexLimits {
            deadline: Some(Instant::now()),
            ..IndexLimits::default()
        };
        assert!(matches!(
            ReplayIndex::build(bytes.as_slice(), &late),
            Err(IndexError::TimedOut)
        ));
        let all = index(&bytes).unwrap();
        assert_eq!(all.events().len(), 30);
        let one = IndexLimits {
            max_events: 1,
            ..IndexLimits::default()
        };
        let capped = ReplayIndex::build(bytes.as_slice(), &one).unwrap();
        assert_eq!(capped.events(), &all.events()[..1]);
        assert_eq!(capped.events_left_out(), all.events().len() - 1);
    }
}
