//! The `shots` table: the team's shooting experience from matches, one row a committed
//! shot ([`ShotRecord`]), each match's written in one transaction with the match's seed.

use hymas_sim::{Pose, Team};
use hymas_team::learning::{ShotOutcome, ShotRecord};
use hymas_team::matches::TeamKind;
use hymas_team::shooting::ShotFeatures;
use rusqlite::{Row, params};
use serde::{Deserialize, Serialize};

use super::database::{Store, store_error};
use super::schema::PROGRAM_VERSION;
use crate::error::{LabError, Result};

/// A stored shot: the match it was played in, and the record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StoredShot {
    /// The match's seed.
    pub match_seed: u64,
    /// The side that shot.
    pub side: Team,
    /// The team that played it.
    pub team: TeamKind,
    /// The shot.
    pub record: ShotRecord,
}

impl Store {
    /// Stores the shots of `side`, played by `team`, in the match of `match_seed`, in one
    /// transaction; returns how many.
    pub fn insert_shots(
        &mut self,
        match_seed: u64,
        side: Team,
        team: TeamKind,
        records: &[ShotRecord],
    ) -> Result<usize> {
        let path = self.path.clone();
        let fail = |error: rusqlite::Error| store_error(&path, &error);
        let transaction = self.connection.transaction().map_err(fail)?;
        insert_shot_rows(&transaction, &path, match_seed, side, team, records)?;
        transaction.commit().map_err(fail)?;
        Ok(records.len())
    }

    /// Every stored shot, in the order stored. A file older than schema 3 has none.
    pub fn shots(&self) -> Result<Vec<StoredShot>> {
        if self.schema < 3 {
            return Ok(Vec::new());
        }
        let fail = |error: rusqlite::Error| store_error(&self.path, &error);
        // A schema 3 file opened read-only has no `explored`: none of its shots explored.
        let explored = if self.schema >= 4 { "explored" } else { "0" };
        let mut select = self
            .connection
            .prepare(&format!(
                "SELECT match_seed, side, team, shooter, time, ball_x, ball_y, d1_x, d1_y,
                        d1_theta, d2_x, d2_y, d2_theta, d1, theta_d1, d2, theta_d2, mouth_low,
                        mouth_high, theta_s, model, model_version, outcome, ended, {explored}
                 FROM shots ORDER BY id"
            ))
            .map_err(fail)?;
        let rows = select.query_map([], shot_row).map_err(fail)?;
        let mut shots = Vec::new();
        for row in rows {
            shots.push(row.map_err(fail)??);
        }
        Ok(shots)
    }
}

fn shot_row(row: &Row<'_>) -> rusqlite::Result<Result<StoredShot>> {
    let side: String = row.get(1)?;
    let outcome: String = row.get(22)?;
    let pose = |k: usize| -> rusqlite::Result<Pose> {
        Ok(Pose::new(row.get(k)?, row.get(k + 1)?, row.get(k + 2)?))
    };
    let Some(outcome) = ShotOutcome::from_name(&outcome) else {
        return Ok(Err(LabError::Protocol(format!(
            "a stored shot has the unknown outcome `{outcome}`"
        ))));
    };
    let Ok(side) = side.parse::<Team>() else {
        return Ok(Err(LabError::Protocol(format!(
            "a stored shot has the unknown side `{side}`"
        ))));
    };
    let team: String = row.get(2)?;
    let Ok(team) = team.parse::<TeamKind>() else {
        return Ok(Err(LabError::Protocol(format!(
            "a stored shot has the unknown team `{team}`"
        ))));
    };
    let seed: i64 = row.get(0)?;
    Ok(Ok(StoredShot {
        match_seed: seed as u64,
        side,
        team,
        record: ShotRecord {
            shooter: row.get(3)?,
            time: row.get(4)?,
            ball: [row.get(5)?, row.get(6)?],
            defenders: [pose(7)?, pose(10)?],
            features: ShotFeatures {
                d1: row.get(13)?,
                theta_d1: row.get(14)?,
                d2: row.get(15)?,
                theta_d2: row.get(16)?,
            },
            mouth: (row.get(17)?, row.get(18)?),
            theta_s: row.get(19)?,
            model: row.get(20)?,
            model_version: row.get(21)?,
            explored: row.get(24)?,
            outcome,
            ended: row.get(23)?,
        },
    }))
}

/// The column value of `match_seed`, or why it cannot be stored.
pub(super) fn seed_column(path: &std::path::Path, match_seed: u64) -> Result<i64> {
    i64::try_from(match_seed).map_err(|_| LabError::Store {
        path: path.display().to_string(),
        message: format!(
            "match seed {match_seed} is above {}, the largest stored",
            i64::MAX
        ),
    })
}

/// Writes `records` of `side`, played by `team`, in the match of `match_seed`, inside
/// `transaction`.
pub(super) fn insert_shot_rows(
    transaction: &rusqlite::Transaction<'_>,
    path: &std::path::Path,
    match_seed: u64,
    side: Team,
    team: TeamKind,
    records: &[ShotRecord],
) -> Result<()> {
    let seed = seed_column(path, match_seed)?;
    let fail = |error: rusqlite::Error| store_error(path, &error);
    let mut insert = transaction
        .prepare(
            "INSERT INTO shots (match_seed, side, team, shooter, time, ball_x, ball_y,
                 d1_x, d1_y, d1_theta, d2_x, d2_y, d2_theta, d1, theta_d1, d2, theta_d2,
                 mouth_low, mouth_high, theta_s, model, model_version, outcome, ended,
                 program_version, explored)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15,
                 ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26)",
        )
        .map_err(fail)?;
    for r in records {
        let [a, b] = r.defenders;
        let f = r.features;
        insert
            .execute(params![
                seed,
                side.to_string(),
                team.to_string(),
                r.shooter,
                r.time,
                r.ball[0],
                r.ball[1],
                a.x,
                a.y,
                a.theta,
                b.x,
                b.y,
                b.theta,
                f.d1,
                f.theta_d1,
                f.d2,
                f.theta_d2,
                r.mouth.0,
                r.mouth.1,
                r.theta_s,
                r.model,
                r.model_version,
                r.outcome.name(),
                r.ended,
                PROGRAM_VERSION,
                r.explored
            ])
            .map_err(fail)?;
    }
    Ok(())
}
