//! The events file of a team process: one JSON object a line, appended and flushed as they
//! happen, so a process killed at any moment leaves every line it wrote whole.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use hymas_agents::AgentId;
use serde::{Deserialize, Serialize};

/// Milliseconds since the Unix epoch.
pub fn unix_ms(at: SystemTime) -> f64 {
    at.duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64() * 1000.0)
}

/// One line of an events file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Event {
    /// The process is up: its agents run and its liveliness tokens are declared.
    Started {
        /// When (Unix ms).
        t_ms: f64,
        /// The process, like `blue/r2` or `blue/master`.
        process: String,
        /// Its operating-system process id.
        pid: u32,
    },
    /// An agent's decision, at the start of the cycle that took it.
    Decision {
        /// When (Unix ms): the start of the cycle.
        t_ms: f64,
        /// The agent, like `blue/r2/reasoning`.
        agent: String,
        /// The cycle.
        cycle: u64,
        /// The decision, in words.
        text: String,
    },
    /// The counts so far (the last line of a process has its final counts).
    Stats {
        /// When (Unix ms).
        t_ms: f64,
        /// The process.
        process: String,
        /// Deadlines missed so far, per agent.
        deadline_misses: BTreeMap<String, u64>,
        /// Cycles run so far, per agent.
        cycles: BTreeMap<String, u64>,
        /// Round trips to each robot process and back since the last stats line (ms).
        round_trips_ms: Vec<f64>,
        /// Camera frames taken in so far.
        frames: u64,
        /// Envelopes dropped so far as forged (their payload belied their key).
        #[serde(default)]
        forged: u64,
    },
}

/// An events file open for appending.
pub struct EventLog {
    out: Option<BufWriter<File>>,
}

impl EventLog {
    /// Appends to `path`, or writes nowhere without one.
    ///
    /// # Errors
    ///
    /// A file that cannot be opened for appending, with its path.
    pub fn open(path: Option<&Path>) -> io::Result<Self> {
        let out = match path {
            Some(path) => {
                let file = OpenOptions::new()
                    .create(true)
                    .append(true)
                    .open(path)
                    .map_err(|e| io::Error::new(e.kind(), format!("{}: {e}", path.display())))?;
                Some(BufWriter::new(file))
            }
            None => None,
        };
        Ok(Self { out })
    }

    /// Writes `event` as one line and flushes it.
    ///
    /// # Errors
    ///
    /// A failed write (a full disk).
    pub fn write(&mut self, event: &Event) -> io::Result<()> {
        let Some(out) = &mut self.out else {
            return Ok(());
        };
        let mut line = serde_json::to_vec(event).map_err(io::Error::other)?;
        line.push(b'\n');
        out.write_all(&line)?;
        out.flush()
    }

    /// Reads every whole line of an events file (a torn last line is skipped).
    ///
    /// # Errors
    ///
    /// A file that cannot be read.
    pub fn read(path: &Path) -> io::Result<Vec<Event>> {
        let text = std::fs::read_to_string(path)?;
        Ok(text
            .lines()
            .filter_map(|line| serde_json::from_str(line).ok())
            .collect())
    }
}

/// The name of `agent` of `team` in reports: `blue/master`, `blue/r2/reasoning`.
pub fn agent_name(team: &str, agent: AgentId) -> String {
    match agent {
        AgentId::Master => format!("{team}/master"),
        AgentId::Reasoning(r) => format!("{team}/{r}/reasoning"),
        AgentId::Actuator(r) => format!("{team}/{r}/actuator"),
    }
}
