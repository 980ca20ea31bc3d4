//! Replays the page opens: by path from under one folder, or uploaded; bounded in size, in
//! number opened at once and in time; never held in memory. Opening one indexes its lines
//! ([`hymas_sim::ReplayIndex`]); the page then fetches frames by range.

use std::collections::VecDeque;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use axum::body::Body;
use http_body_util::BodyExt;
use hymas_sim::{IndexLimits, IndexedEvent, ReplayFrame, ReplayIndex};
use serde::Serialize;
use tokio::io::AsyncWriteExt;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

use crate::error::{Result, ViewerError};
use crate::scene::SceneHeader;

/// The largest replay [`ReplayLimits::default`] takes: 4 GiB, hours of 5v5 at 60 Hz.
pub const DEFAULT_MAX_REPLAY_BYTES: u64 = 4 << 30;

/// How long [`ReplayLimits::default`] gives one replay to open (or an upload to send its
/// next bytes).
pub const DEFAULT_REPLAY_TIME_LIMIT: Duration = Duration::from_secs(10);

/// How many replays may be opening (being indexed) at once; more wait their turn.
pub const MAX_OPENING: usize = 4;

/// How many uploads may be arriving at once.
pub const MAX_UPLOADING: usize = 4;

/// How many opened replays the server keeps; opening one more closes the oldest.
pub const MAX_OPEN: usize = 8;

/// The most frames one request may ask for.
pub const MAX_FRAMES_PER_REQUEST: usize = 600;

/// The most bytes of frames one request reads; a request for more gets fewer frames.
const MAX_BYTES_PER_REQUEST: u64 = 32 << 20;

/// Where replays may be opened from, and how large and slow they may be.
#[derive(Debug, Clone)]
pub struct ReplayLimits {
    /// Replays by path only from under this folder.
    pub root: PathBuf,
    /// The largest replay, by path or uploaded (bytes).
    pub max_bytes: u64,
    /// How long opening one may take.
    pub time_limit: Duration,
}

impl Default for ReplayLimits {
    /// The current directory, 4 GiB, 10 s.
    fn default() -> Self {
        Self {
            root: PathBuf::from("."),
            max_bytes: DEFAULT_MAX_REPLAY_BYTES,
            time_limit: DEFAULT_REPLAY_TIME_LIMIT,
        }
    }
}

/// What the page gets on opening a replay: enough to draw the field, the timeline and the
/// events list, and the id to fetch frames with.
#[derive(Debug, Clone, Serialize)]
pub struct OpenedReplay {
    /// The id for `/api/replay/{id}/frames`.
    pub id: u64,
    /// Header and walls.
    #[serde(flatten)]
    pub header: SceneHeader,
    /// How many frames the replay has.
    pub frame_count: usize,
    /// The referee's events, with the frame each is in.
    pub events: Vec<IndexedEvent>,
    /// Events past the index's limit, not listed.
    pub events_left_out: usize,
    /// What was wrong with the file that did not stop it opening.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warning: Option<String>,
}

/// A range of frames.
#[derive(Debug, Clone, Serialize)]
pub struct FramePage {
    /// The first frame's index, from 0.
    pub from: usize,
    /// The frames, in order.
    pub frames: Vec<ReplayFrame>,
}

struct Open {
    index: ReplayIndex,
    file: Mutex<File>,
    /// An upload's temporary file, removed with this.
    _upload: Option<tempfile::NamedTempFile>,
}

/// The open replays by id, least recently used first, and the last id given.
#[derive(Default)]
struct OpenList {
    last_id: u64,
    entries: VecDeque<(u64, Arc<Open>)>,
}

/// The replays a server has open.
pub(crate) struct Replays {
    limits: ReplayLimits,
    opening: Arc<Semaphore>,
    uploading: Arc<Semaphore>,
    open: Mutex<OpenList>,
}

impl Replays {
    /// Replays under `limits`; the root must be a folder.
    pub fn new(mut limits: ReplayLimits) -> Result<Self> {
        limits.root = std::fs::canonicalize(&limits.root)
            .and_then(|root| {
                if root.is_dir() {
                    Ok(root)
                } else {
                    Err(std::io::Error::other("it is not a folder"))
                }
            })
            .map_err(|reason| ViewerError::ReplayFolder {
                path: limits.root.display().to_string(),
                reason,
            })?;
        Ok(Self {
            limits,
            opening: Arc::new(Semaphore::new(MAX_OPENING)),
            uploading: Arc::new(Semaphore::new(MAX_UPLOADING)),
            open: Mutex::new(OpenList::default()),
        })
    }

    pub fn limits(&self) -> &ReplayLimits {
        &self.limits
    }

    /// Opens the replay at `requested` (relative to the root, or absolute).
    pub async fn open_path(self: &Arc<Self>, requested: String) -> Result<OpenedReplay> {
        let this = self.clone();
        self.open_with(move |deadline| this.open_file(&requested, deadline))
            .await
    }

    /// Receives an upload into a temporary file, then opens it.
    pub async fn open_upload(
        self: &Arc<Self>,
        declared_length: Option<u64>,
        body: Body,
    ) -> Result<OpenedReplay> {
        let _uploading = acquire(&self.uploading, MAX_UPLOADING, self.limits.time_limit).await?;
        let max = self.limits.max_bytes;
        if declared_length.is_some_and(|length| length > max) {
            return Err(too_large("the upload", max));
        }
        let temp = tempfile::Builder::new()
            .prefix("hymas-upload-")
            .suffix(".jsonl")
            .tempfile()
            .map_err(ViewerError::Server)?;
        let written = self.receive(&temp, body).await?;
        self.open_with(move |deadline| {
            let file = temp.reopen().map_err(ViewerError::Server)?;
            index(file, written, deadline, Some(temp))
        })
        .await
    }

    /// Writes `body` to `temp`, at most the size limit, each chunk within the time limit.
    async fn receive(&self, temp: &tempfile::NamedTempFile, mut body: Body) -> Result<u64> {
        let limit = self.limits.time_limit;
        let mut out = tokio::fs::File::from_std(temp.reopen().map_err(ViewerError::Server)?);
        let mut written = 0u64;
        loop {
            let next = tokio::time::timeout(limit, body.frame())
                .await
                .map_err(|_| ViewerError::TimedOut {
                    what: "waiting for the upload's next bytes",
                    seconds: limit.as_secs_f64(),
                })?;
            let Some(frame) = next else { break };
            let frame =
                frame.map_err(|e| ViewerError::BadRequest(format!("the upload broke off: {e}")))?;
            let Ok(data) = frame.into_data() else {
                continue;
            };
            written += data.len() as u64;
            if written > self.limits.max_bytes {
                return Err(too_large("the upload", self.limits.max_bytes));
            }
            out.write_all(&data).await.map_err(ViewerError::Server)?;
        }
        out.flush().await.map_err(ViewerError::Server)?;
        Ok(written)
    }

    /// Runs `open` on a blocking thread once a turn is free, within the time limit, and
    /// keeps what it opened.
    async fn open_with(
        self: &Arc<Self>,
        open: impl FnOnce(Instant) -> Result<Open> + Send + 'static,
    ) -> Result<OpenedReplay> {
        let limit = self.limits.time_limit;
        let turn = acquire(&self.opening, MAX_OPENING, limit).await?;
        let deadline = Instant::now() + limit;
        let work = tokio::task::spawn_blocking(move || {
            let _turn = turn;
            open(deadline)
        });
        // The blocking work stops itself at the deadline; this bounds the wait regardless.
        let opened = tokio::time::timeout(limit + Duration::from_secs(1), work)
            .await
            .map_err(|_| ViewerError::TimedOut {
                what: "opening the replay",
                seconds: limit.as_secs_f64(),
            })?
            .map_err(|e| ViewerError::Server(std::io::Error::other(e)))?
            .map_err(|error| match error {
                ViewerError::Replay(hymas_sim::IndexError::TimedOut) => ViewerError::TimedOut {
                    what: "opening the replay",
                    seconds: limit.as_secs_f64(),
                },
                other => other,
            })?;
        Ok(self.keep(opened))
    }

    fn keep(&self, opened: Open) -> OpenedReplay {
        let index = &opened.index;
        let summary = |id| OpenedReplay {
            id,
            header: SceneHeader::new(index.header().clone()),
            frame_count: index.frame_count(),
            events: index.events().to_vec(),
            events_left_out: index.events_left_out(),
            warning: index.warning().map(|w| w.to_string()),
        };
        let mut open = self.open.lock().unwrap_or_else(PoisonError::into_inner);
        open.last_id += 1;
        let id = open.last_id;
        let reply = summary(id);
        open.entries.push_back((id, Arc::new(opened)));
        while open.entries.len() > MAX_OPEN {
            open.entries.pop_front();
        }
        reply
    }

    /// Frames `from..from + count` of replay `id`.
    pub async fn frames(&self, id: u64, from: usize, count: usize) -> Result<FramePage> {
        if !(1..=MAX_FRAMES_PER_REQUEST).contains(&count) {
            return Err(ViewerError::BadRequest(format!(
                "count must be 1 to {MAX_FRAMES_PER_REQUEST} frames, not {count}"
            )));
        }
        let replay = {
            let mut open = self.open.lock().unwrap_or_else(PoisonError::into_inner);
            let at = open
                .entries
                .iter()
                .position(|(open_id, _)| *open_id == id)
                .ok_or(ViewerError::NotOpen { id, kept: MAX_OPEN })?;
            // The most recently used stays open longest.
            let entry = open
                .entries
                .remove(at)
                .ok_or(ViewerError::NotOpen { id, kept: MAX_OPEN })?;
            let replay = entry.1.clone();
            open.entries.push_back(entry);
            replay
        };
        let frames = tokio::task::spawn_blocking(move || {
            let mut file = replay.file.lock().unwrap_or_else(PoisonError::into_inner);
            replay
                .index
                .read_frames(&mut *file, from, count, MAX_BYTES_PER_REQUEST)
        })
        .await
        .map_err(|e| ViewerError::Server(std::io::Error::other(e)))??;
        Ok(FramePage { from, frames })
    }

    /// Opens a file by path: under the root, a regular file, within the size limit.
    fn open_file(&self, requested: &str, deadline: Instant) -> Result<Open> {
        let no_such = || ViewerError::NoSuchReplay {
            path: requested.to_owned(),
            root: self.limits.root.display().to_string(),
        };
        let candidate = Path::new(requested);
        let joined = if candidate.is_absolute() {
            candidate.to_path_buf()
        } else {
            self.limits.root.join(candidate)
        };
        // Symlinks resolved: one leading out of the root is outside it.
        let path = std::fs::canonicalize(joined)
            .ok()
            .filter(|path| path.starts_with(&self.limits.root))
            .ok_or_else(no_such)?;
        let file = open_without_blocking(&path).map_err(|reason| match reason.kind() {
            std::io::ErrorKind::NotFound => no_such(),
            _ => ViewerError::Io {
                path: requested.to_owned(),
                reason,
            },
        })?;
        let metadata = file.metadata().map_err(|reason| ViewerError::Io {
            path: requested.to_owned(),
            reason,
        })?;
        if !metadata.is_file() {
            return Err(ViewerError::NotAFile {
                path: requested.to_owned(),
            });
        }
        if metadata.len() > self.limits.max_bytes {
            return Err(too_large(requested, self.limits.max_bytes));
        }
        index(file, metadata.len(), deadline, None)
    }
}

fn too_large(what: &str, limit: u64) -> ViewerError {
    ViewerError::TooLarge {
        what: what.to_owned(),
        limit,
    }
}

/// A turn from `turns`, waiting at most `limit`.
async fn acquire(
    turns: &Arc<Semaphore>,
    total: usize,
    limit: Duration,
) -> Result<OwnedSemaphorePermit> {
    match tokio::time::timeout(limit, turns.clone().acquire_owned()).await {
        Ok(Ok(permit)) => Ok(permit),
        _ => Err(ViewerError::Busy(total)),
    }
}

/// Indexes the first `length` bytes of `file`.
fn index(
    file: File,
    length: u64,
    deadline: Instant,
    upload: Option<tempfile::NamedTempFile>,
) -> Result<Open> {
    let limits = IndexLimits {
        deadline: Some(deadline),
        ..IndexLimits::default()
    };
    let index = ReplayIndex::build(std::io::Read::take(&file, length), &limits)?;
    Ok(Open {
        index,
        file: Mutex::new(file),
        _upload: upload,
    })
}

/// Opens for reading without waiting for a writer (a FIFO would block) and without
/// following a symlink swapped in after the path was resolved.
#[cfg(unix)]
fn open_without_blocking(path: &Path) -> std::io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_NOFOLLOW)
        .open(path)
}

#[cfg(not(unix))]
fn open_without_blocking(path: &Path) -> std::io::Result<File> {
    File::open(path)
}
