//! Reading a whole replay into memory, up to a last line cut mid-way.

use std::io::BufRead;

use serde::{Deserialize, Serialize};

use super::format::{REPLAY_FORMAT_VERSION, ReplayError, ReplayFrame, ReplayHeader};
use super::index::IndexWarning;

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
