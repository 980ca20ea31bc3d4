//! The experiment database: every trial, success and failure, under an experiment row that
//! holds the full configuration and the program version (the paper's "database, according
//! to success and failure"), in an embedded SQLite file.
//!
//! An experiment and all its trials are written in one transaction, so a failure part way
//! (a full disk, a lock) leaves the earlier experiments exactly as they were. The team's
//! shots in matches have a table of their own (`shots`), a match's written the same way.

use std::path::{Path, PathBuf};
use std::time::Duration;

use rusqlite::{Connection, ErrorCode, OpenFlags, Row, params};
use serde::{Deserialize, Serialize};

mod series;
mod shots;

pub use shots::StoredShot;

use crate::error::{LabError, Result};
use crate::scenario::ShotFeatures;
use crate::streams::Split;
use crate::trial::{Reason, SeenAtStep1, TrialRecord};
use hymas_sim::Pose;

/// The schema this build writes; a newer file is refused rather than misread. Schema 2
/// added what the camera saw at Step 1 (`seen_*`); a schema 1 file gains those columns,
/// empty for its trials, when it is opened for writing. Schema 3 added the `shots` table
/// (the team's shots in matches), which an older file gains the same way. Schema 4 added
/// whether a shot explored (`shots.explored`, 0 for older shots) and the
/// `series_matches` table (the matches of learning series, for resuming them).
const SCHEMA_VERSION: i64 = 4;
/// The Step 1 columns of schema 2: ball, defender 1, defender 2.
const SEEN_COLUMNS: &str = "seen_ball_x, seen_ball_y, seen_d1_x, seen_d1_y, seen_d1_theta, \
                            seen_d2_x, seen_d2_y, seen_d2_theta";
/// How long a write waits for another process's lock before giving up.
const BUSY_TIMEOUT: Duration = Duration::from_millis(1500);

/// What an experiment was.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentMeta {
    /// `collect`, `eval`, `oracle`, `learn` or `calibrate`.
    pub kind: String,
    /// The policy that chose the shot angles.
    pub policy: String,
    /// The run seed the trials' streams derive from.
    pub seed: u64,
    /// The split the trials were drawn from.
    pub split: Split,
    /// The full configuration, as JSON.
    pub config: String,
    /// The program that ran it, e.g. `hymas 0.1.0`.
    pub program_version: String,
    /// The decision model used, as JSON, if any.
    pub model: Option<String>,
}

/// A stored experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Its id in the database.
    pub id: i64,
    /// What it was.
    pub meta: ExperimentMeta,
    /// How many trials it holds.
    pub trials: u64,
    /// How many of them succeeded.
    pub successes: u64,
}

/// An open experiment database.
pub struct Store {
    connection: Connection,
    path: PathBuf,
    /// The file's schema once prepared: a schema 1 file opened read-only stays at 1.
    schema: i64,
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
        if version > SCHEMA_VERSION {
            return Err(LabError::Store {
                path: self.path.display().to_string(),
                message: format!(
                    "was written by a newer hymas (schema {version}; this one reads {SCHEMA_VERSION})"
                ),
            });
        }
        if version == SCHEMA_VERSION || read_only {
            return Ok(version);
        }
        let upgrade = match version {
            3 => "ALTER TABLE shots ADD COLUMN explored INTEGER NOT NULL DEFAULT 0;",
            2 => "",
            1 => {
                "ALTER TABLE trials ADD COLUMN seen_ball_x REAL;
             ALTER TABLE trials ADD COLUMN seen_ball_y REAL;
             ALTER TABLE trials ADD COLUMN seen_d1_x REAL;
             ALTER TABLE trials ADD COLUMN seen_d1_y REAL;
             ALTER TABLE trials ADD COLUMN seen_d1_theta REAL;
             ALTER TABLE trials ADD COLUMN seen_d2_x REAL;
             ALTER TABLE trials ADD COLUMN seen_d2_y REAL;
             ALTER TABLE trials ADD COLUMN seen_d2_theta REAL;"
            }
            _ => {
                "CREATE TABLE IF NOT EXISTS experiments (
                 id INTEGER PRIMARY KEY,
                 kind TEXT NOT NULL,
                 policy TEXT NOT NULL,
                 seed INTEGER NOT NULL,
                 split TEXT NOT NULL,
                 config TEXT NOT NULL,
                 program_version TEXT NOT NULL,
                 model TEXT
             );
             CREATE TABLE IF NOT EXISTS trials (
                 experiment_id INTEGER NOT NULL REFERENCES experiments(id),
                 trial_index INTEGER NOT NULL,
                 seed INTEGER NOT NULL,
                 split TEXT NOT NULL,
                 theta_s REAL NOT NULL,
                 d1 REAL NOT NULL, theta_d1 REAL NOT NULL,
                 d2 REAL NOT NULL, theta_d2 REAL NOT NULL,
                 mouth_low REAL NOT NULL, mouth_high REAL NOT NULL,
                 step3_d1 REAL, step3_theta_d1 REAL,
                 step3_d2 REAL, step3_theta_d2 REAL,
                 turn_a1 REAL NOT NULL, turn_a2 REAL NOT NULL,
                 success INTEGER NOT NULL,
                 reason TEXT NOT NULL,
                 duration REAL NOT NULL,
                 seen_ball_x REAL, seen_ball_y REAL,
                 seen_d1_x REAL, seen_d1_y REAL, seen_d1_theta REAL,
                 seen_d2_x REAL, seen_d2_y REAL, seen_d2_theta REAL,
                 PRIMARY KEY (experiment_id, trial_index)
             );"
            }
        };
        let batch = format!(
            "BEGIN; {upgrade} {} {} PRAGMA user_version = {SCHEMA_VERSION}; COMMIT;",
            shots::CREATE_SHOTS,
            series::CREATE_SERIES_MATCHES
        );
        self.connection.execute_batch(&batch).map_err(fail)?;
        Ok(SCHEMA_VERSION)
    }

    /// Stores an experiment with all its trials in one transaction and returns its id.
    pub fn insert_experiment(
        &mut self,
        meta: &ExperimentMeta,
        trials: &[TrialRecord],
    ) -> Result<i64> {
        let path = self.path.clone();
        let seed = i64::try_from(meta.seed).map_err(|_| LabError::Store {
            path: path.display().to_string(),
            message: format!(
                "seed {} is above {}, the largest the database stores",
                meta.seed,
                i64::MAX
            ),
        })?;
        let fail = |error: rusqlite::Error| store_error(&path, &error);
        let transaction = self.connection.transaction().map_err(fail)?;
        transaction
            .execute(
                "INSERT INTO experiments (kind, policy, seed, split, config, program_version, model)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                params![
                    meta.kind,
                    meta.policy,
                    seed,
                    meta.split.name(),
                    meta.config,
                    meta.program_version,
                    meta.model
                ],
            )
            .map_err(fail)?;
        let id = transaction.last_insert_rowid();
        {
            let mut insert = transaction
                .prepare(
                    "INSERT INTO trials VALUES
                     (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18,
                      ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28)",
                )
                .map_err(fail)?;
            for trial in trials {
                let s3 = trial.step3;
                let seen = trial.seen;
                let d = |k: usize| seen.map(|v| v.defenders[k]);
                insert
                    .execute(params![
                        id,
                        trial.index as i64,
                        seed,
                        trial.split.name(),
                        trial.theta_s,
                        trial.step1.d1,
                        trial.step1.theta_d1,
                        trial.step1.d2,
                        trial.step1.theta_d2,
                        trial.mouth[0],
                        trial.mouth[1],
                        s3.map(|f| f.d1),
                        s3.map(|f| f.theta_d1),
                        s3.map(|f| f.d2),
                        s3.map(|f| f.theta_d2),
                        trial.turns[0],
                        trial.turns[1],
                        trial.success,
                        trial.reason.name(),
                        trial.duration,
                        seen.map(|v| v.ball[0]),
                        seen.map(|v| v.ball[1]),
                        d(0).map(|p| p.x),
                        d(0).map(|p| p.y),
                        d(0).map(|p| p.theta),
                        d(1).map(|p| p.x),
                        d(1).map(|p| p.y),
                        d(1).map(|p| p.theta)
                    ])
                    .map_err(fail)?;
            }
        }
        transaction.commit().map_err(fail)?;
        Ok(id)
    }

    /// The database file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Every experiment, oldest first.
    pub fn experiments(&self) -> Result<Vec<Experiment>> {
        self.select_experiments("", [])
    }

    /// Experiment `id`.
    pub fn experiment(&self, id: i64) -> Result<Experiment> {
        self.select_experiments("WHERE e.id = ?1", [id])?
            .pop()
            .ok_or_else(|| {
                LabError::NotFound(format!("no experiment {id} in {}", self.path.display()))
            })
    }

    /// The newest experiment of `kind`, if any.
    pub fn latest(&self, kind: &str) -> Result<Option<Experiment>> {
        Ok(self.select_experiments("WHERE e.kind = ?1", [kind])?.pop())
    }

    /// The experiments matching `condition` (a `WHERE` clause or nothing), oldest first.
    fn select_experiments(
        &self,
        condition: &str,
        params: impl rusqlite::Params,
    ) -> Result<Vec<Experiment>> {
        let sql = format!(
            "SELECT e.id, e.kind, e.policy, e.seed, e.split, e.config, e.program_version,
                    e.model, COUNT(t.trial_index), COALESCE(SUM(t.success), 0)
             FROM experiments e LEFT JOIN trials t ON t.experiment_id = e.id
             {condition} GROUP BY e.id ORDER BY e.id"
        );
        self.select(&sql, params, experiment_from_row)
    }

    /// Trial `index` of experiment `id`, if it has one (without its trace).
    pub fn trial(&self, id: i64, index: u64) -> Result<Option<TrialRecord>> {
        Ok(self
            .select_trials("AND trial_index = ?2", (id, index as i64))?
            .pop())
    }

    /// The trials of experiment `id`, in trial order (without traces).
    pub fn trials(&self, id: i64) -> Result<Vec<TrialRecord>> {
        self.select_trials("", [id])
    }

    /// The trials of experiment `?1` that also match `condition` (`AND ...` or nothing).
    fn select_trials(
        &self,
        condition: &str,
        params: impl rusqlite::Params,
    ) -> Result<Vec<TrialRecord>> {
        // A schema 1 file opened read-only has no Step 1 columns.
        let seen = if self.schema >= 2 {
            SEEN_COLUMNS
        } else {
            "NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL"
        };
        let sql = format!(
            "SELECT trial_index, split, theta_s, d1, theta_d1, d2, theta_d2,
                    step3_d1, step3_theta_d1, step3_d2, step3_theta_d2,
                    turn_a1, turn_a2, success, reason, duration, mouth_low, mouth_high, {seen}
             FROM trials WHERE experiment_id = ?1 {condition} ORDER BY trial_index"
        );
        self.select(&sql, params, trial_from_row)
    }

    /// Every row `sql` selects, each read by `read`.
    fn select<T>(
        &self,
        sql: &str,
        params: impl rusqlite::Params,
        read: impl FnMut(&Row<'_>) -> rusqlite::Result<T>,
    ) -> Result<Vec<T>> {
        let fail = |error: rusqlite::Error| store_error(&self.path, &error);
        let mut query = self.connection.prepare(sql).map_err(fail)?;
        let rows = query.query_map(params, read).map_err(fail)?;
        rows.collect::<std::result::Result<_, _>>().map_err(fail)
    }
}

/// An experiment from a row of [`Store::select_experiments`]'s query.
fn experiment_from_row(row: &Row<'_>) -> rusqlite::Result<Experiment> {
    let split: String = row.get(4)?;
    Ok(Experiment {
        id: row.get(0)?,
        meta: ExperimentMeta {
            kind: row.get(1)?,
            policy: row.get(2)?,
            seed: row.get::<_, i64>(3)? as u64,
            split: split_named(&split)
                .ok_or_else(|| unknown_value(4, "experiments.split", &split))?,
            config: row.get(5)?,
            program_version: row.get(6)?,
            model: row.get(7)?,
        },
        trials: row.get::<_, i64>(8)? as u64,
        successes: row.get::<_, i64>(9)? as u64,
    })
}

/// The Step 1 view from the eight columns from `first` on, if they hold one.
fn seen_from_row(row: &Row<'_>, first: usize) -> rusqlite::Result<Option<SeenAtStep1>> {
    let mut values = [0.0; 8];
    for (k, value) in values.iter_mut().enumerate() {
        match row.get::<_, Option<f64>>(first + k)? {
            Some(v) => *value = v,
            None => return Ok(None),
        }
    }
    let [bx, by, x1, y1, t1, x2, y2, t2] = values;
    Ok(Some(SeenAtStep1 {
        ball: [bx, by],
        defenders: [Pose::new(x1, y1, t1), Pose::new(x2, y2, t2)],
    }))
}

/// A trial from a row of [`Store::select_trials`]'s query.
fn trial_from_row(row: &Row<'_>) -> rusqlite::Result<TrialRecord> {
    let split: String = row.get(1)?;
    let reason: String = row.get(14)?;
    let step3 = match (
        row.get::<_, Option<f64>>(7)?,
        row.get::<_, Option<f64>>(8)?,
        row.get::<_, Option<f64>>(9)?,
        row.get::<_, Option<f64>>(10)?,
    ) {
        (Some(d1), Some(theta_d1), Some(d2), Some(theta_d2)) => Some(ShotFeatures {
            d1,
            theta_d1,
            d2,
            theta_d2,
        }),
        _ => None,
    };
    let reason =
        Reason::from_name(&reason).ok_or_else(|| unknown_value(14, "trials.reason", &reason))?;
    Ok(TrialRecord {
        split: split_named(&split).ok_or_else(|| unknown_value(1, "trials.split", &split))?,
        index: row.get::<_, i64>(0)? as u64,
        theta_s: row.get(2)?,
        step1: ShotFeatures {
            d1: row.get(3)?,
            theta_d1: row.get(4)?,
            d2: row.get(5)?,
            theta_d2: row.get(6)?,
        },
        mouth: [row.get(16)?, row.get(17)?],
        seen: seen_from_row(row, 18)?,
        step3,
        turns: [row.get(11)?, row.get(12)?],
        success: row.get(13)?,
        reason,
        duration: row.get(15)?,
        trace: None,
        events: None,
    })
}

fn split_named(name: &str) -> Option<Split> {
    match name {
        "collection" => Some(Split::Collection),
        "calibration" => Some(Split::Calibration),
        "evaluation" => Some(Split::Evaluation),
        _ => None,
    }
}

/// A stored value this version does not know: the row is reported, not guessed at.
fn unknown_value(column: usize, name: &str, value: &str) -> rusqlite::Error {
    rusqlite::Error::FromSqlConversionFailure(
        column,
        rusqlite::types::Type::Text,
        format!("{name} holds \"{value}\", which this version of hymas does not know").into(),
    )
}

/// One sentence for what went wrong with the database at `path`.
fn store_error(path: &Path, error: &rusqlite::Error) -> LabError {
    let message = match error.sqlite_error_code() {
        Some(ErrorCode::NotADatabase) => {
            "is not a hymas database (the file is corrupt or of another kind); no data was changed"
                .to_owned()
        }
        Some(ErrorCode::DatabaseBusy | ErrorCode::DatabaseLocked) => {
            "is locked by another process; nothing was written, try again when it is done"
                .to_owned()
        }
        Some(ErrorCode::ReadOnly) => {
            "is read-only; nothing was written (make it writable or use --db with another file)"
                .to_owned()
        }
        Some(ErrorCode::CannotOpen) => "cannot be opened (does its folder exist?)".to_owned(),
        Some(ErrorCode::DiskFull) => "is on a full disk; nothing was written".to_owned(),
        _ => error.to_string(),
    };
    LabError::Store {
        path: path.display().to_string(),
        message,
    }
}
