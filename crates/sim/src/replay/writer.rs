//! Writing a replay, one whole line at a time.

use std::io::Write;

use serde::Serialize;

use super::format::{ReplayError, ReplayFrame, ReplayHeader};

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
