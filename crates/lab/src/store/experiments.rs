//! The experiments and their trials: written one experiment in one transaction, read back
//! by id, kind or trial.

use hymas_sim::Pose;
use hymas_team::shooting::ShotFeatures;
use rusqlite::{Row, params};
use serde::{Deserialize, Serialize};

use super::database::{Store, store_error};
use super::schema::SEEN_COLUMNS;
use crate::error::{LabError, Result};
use crate::policies::PolicyKind;
use crate::protocol::{Reason, SeenAtStep1, Split, TrialRecord};

/// What an experiment was.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentMeta {
    /// `collect`, `eval`, `oracle`, `learn` or `calibrate`.
    pub kind: String,
    /// The policy that chose the shot angles.
    pub policy: PolicyKind,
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

impl Store {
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
                    meta.policy.name(),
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
    let policy: String = row.get(2)?;
    let split: String = row.get(4)?;
    Ok(Experiment {
        id: row.get(0)?,
        meta: ExperimentMeta {
            kind: row.get(1)?,
            policy: policy
                .parse()
                .map_err(|_| unknown_value(2, "experiments.policy", &policy))?,
            seed: row.get::<_, i64>(3)? as u64,
            split: split
                .parse()
                .map_err(|_| unknown_value(4, "experiments.split", &split))?,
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
        split: split
            .parse()
            .map_err(|_| unknown_value(1, "trials.split", &split))?,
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

/// A stored value this version does not know: the row is reported, not guessed at.
fn unknown_value(column: usize, name: &str, value: &str) -> rusqlite::Error {
    rusqlite::Error::FromSqlConversionFailure(
        column,
        rusqlite::types::Type::Text,
        format!("{name} holds \"{value}\", which this version of hymas does not know").into(),
    )
}
