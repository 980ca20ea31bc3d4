//! The experiment database: every trial, success and failure, under an experiment row that
//! holds the full configuration and the program version (the paper's "database, according
//! to success and failure"), in an embedded SQLite file.
//!
//! An experiment and all its trials are written in one transaction, so a failure part way
//! (a full disk, a lock) leaves the earlier experiments exactly as they were. The team's
//! shots in matches have a table of their own (`shots`), a match's written the same way.

use std::path::{Path, PathBuf};
use std::time::Duration;

use rusqlite::{Connection, ErrorCode, OpenFlags};

use super::schema::{self, SCHEMA_VERSION};
use crate::error::{LabError, Result};

/// How long a write waits for another process's lock before giving up.
const BUSY_TIMEOUT: Duration = Duration::from_millis(1500);

/// An open experiment database.
pub struct Store {
    pub(super) connection: Connection,
    pub(super) path: PathBuf,
    /// The file's schema once prepared: a schema 1 file opened read-only stays at 1.
    pub(super) schema: i64,
}

impl Store {
    /// Opens the database at `path`, creating it and its tables when absent. A file whose
    /// permissions forbid writing is opened read-only, so reading works and writing fails
    /// with a clear error.
    pub fn open(path: &Path) -> Result<Self> {
        let read_only = std::fs::metadata(path)
            .map(|m| m.permissions().readonly())
            .unwrap_or(false);
        let flags = if read_only {
            OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX
        } else {
            OpenFlags::SQLITE_OPEN_READ_WRITE
                | OpenFlags::SQLITE_OPEN_CREATE
                | OpenFlags::SQLITE_OPEN_NO_MUTEX
        };
        Self::connect(path, flags, read_only)
    }

    /// A connection with `flags`, its schema made or checked.
    fn connect(path: &Path, flags: OpenFlags, read_only: bool) -> Result<Self> {
        let fail = |error: rusqlite::Error| store_error(path, &error);
        let connection = Connection::open_with_flags(path, flags).map_err(fail)?;
        connection.busy_timeout(BUSY_TIMEOUT).map_err(fail)?;
        let mut store = Self {
            connection,
            path: path.to_owned(),
            schema: 0,
        };
        store.schema = store.prepare_schema(read_only)?;
        Ok(store)
    }

    /// Opens the database at `path` for reading, failing when there is none: a command
    /// that only reads never leaves an empty database behind.
    pub fn open_existing(path: &Path) -> Result<Self> {
        if !path.is_file() {
            return Err(LabError::Store {
                path: path.display().to_string(),
                message: "no such database (`hymas shoot collect` makes one)".into(),
            });
        }
        let flags = OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        Self::connect(path, flags, true)
    }

    /// Makes or upgrades the tables; returns the schema the file is at.
    fn prepare_schema(&self, read_only: bool) -> Result<i64> {
        let fail = |error: rusqlite::Error| store_error(&self.path, &error);
        let version: i64 = self
            .connection
            .query_row("PRAGMA user_version", [], |row| row.get(0))
            .map_err(fail)?;
        if version > schema::SCHEMA_VERSION {
            return Err(LabError::Store {
                path: self.path.display().to_string(),
                message: format!(
                    "was written by a newer hymas (schema {version}; this one reads {SCHEMA_VERSION})"
                ),
            });
        }
        if version == schema::SCHEMA_VERSION || read_only {
            return Ok(version);
        }
        let upgrade = schema::upgrade_from(version);
        let batch = format!(
            "BEGIN; {upgrade} {} {} {} PRAGMA user_version = {SCHEMA_VERSION}; COMMIT;",
            schema::CREATE_SHOTS,
            schema::CREATE_SERIES_MATCHES,
            schema::CREATE_MATCHES
        );
        self.connection.execute_batch(&batch).map_err(fail)?;
        Ok(schema::SCHEMA_VERSION)
    }

    /// The database file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// One sentence for what went wrong with the database at `path`.
pub(super) fn store_error(path: &Path, error: &rusqlite::Error) -> LabError {
    let message = match error.sqlite_error_code() {
        Some(ErrorCode::NotADatabase) => {
            "is not a hymas database (the file is corrupt or of another kind); no data was changed"
                .to_owned()
        }
        Some(ErrorCode::DatabaseBusy | ErrorCode::DatabaseLocked) => {
            "is locked by another process; the write under way was not made, try again when \
             it is done"
                .to_owned()
        }
        Some(ErrorCode::ReadOnly) => {
            "is read-only; the write under way was not made (make it writable or use --db \
             with another file)"
                .to_owned()
        }
        Some(ErrorCode::CannotOpen) => "cannot be opened (does its folder exist?)".to_owned(),
        Some(ErrorCode::DiskFull) => {
            "is on a full disk; the write under way was not made".to_owned()
        }
        _ => error.to_string(),
    };
    LabError::Store {
        path: path.display().to_string(),
        message,
    }
}
