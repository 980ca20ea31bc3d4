//! The `series_matches` table: the matches of a learning series (`hymas match --series N
//! --learn --db FILE`), one row a match with its report, keyed by the series' settings, so
//! that a stopped series resumes where it stopped and nothing played is lost. A match's row
//! and its shots are written in one transaction.

use hymas_sim::Team;
use hymas_team::matches::{MatchReport, MatchSetup};
use rusqlite::params;

use super::database::{Store, store_error};
use super::schema::PROGRAM_VERSION;
use super::shots::{insert_shot_rows, seed_column};
use crate::config::Config;
use crate::error::{LabError, Result};

/// Writes both sides' shots of `report` inside `transaction`.
pub(super) fn insert_report_shots(
    transaction: &rusqlite::Transaction<'_>,
    path: &std::path::Path,
    report: &MatchReport,
) -> Result<()> {
    for (side, played) in [(Team::Blue, &report.blue), (Team::Yellow, &report.yellow)] {
        insert_shot_rows(
            transaction,
            path,
            report.seed,
            side,
            played.team,
            &played.shot_records,
        )?;
    }
    Ok(())
}

/// A learning series' identity in the store: everything that shapes its matches (the setup,
/// the team's and the simulator's settings, the decision it starts from, the model file),
/// so that a resumed series continues only the one it was.
pub fn learning_series_key(
    config: &Config,
    setup: &MatchSetup,
    start: &str,
    shot_model: Option<&std::path::Path>,
) -> String {
    serde_json::json!({
        "learn": true,
        "setup": setup,
        "team": config.team,
        "sim": config.sim,
        "start": start,
        "shot_model": shot_model.map(|p| p.display().to_string()),
    })
    .to_string()
}

impl Store {
    /// Stores match `index` (from 0) of the series `series` (its settings, as text) with
    /// both sides' shots, in one transaction. A match already stored is refused.
    pub fn insert_series_match(
        &mut self,
        series: &str,
        index: u64,
        report: &MatchReport,
    ) -> Result<()> {
        let path = self.path.clone();
        let fail = |error: rusqlite::Error| store_error(&path, &error);
        let json = serde_json::to_string(report).map_err(|e| LabError::Store {
            path: path.display().to_string(),
            message: format!("cannot write match {index}'s report: {e}"),
        })?;
        let seed = seed_column(&path, report.seed)?;
        let transaction = self.connection.transaction().map_err(fail)?;
        transaction
            .execute(
                "INSERT INTO series_matches (series, match_index, match_seed, report,
                     program_version) VALUES (?1, ?2, ?3, ?4, ?5)",
                params![
                    series,
                    seed_column(&path, index)?,
                    seed,
                    json,
                    PROGRAM_VERSION
                ],
            )
            .map_err(fail)?;
        insert_report_shots(&transaction, &path, report)?;
        transaction.commit().map_err(fail)
    }

    /// How many matches of learning series the file holds, over every series.
    pub fn series_match_count(&self) -> Result<usize> {
        if self.schema < 4 {
            return Ok(0);
        }
        let count: i64 = self
            .connection
            .query_row("SELECT COUNT(*) FROM series_matches", [], |row| row.get(0))
            .map_err(|e| store_error(&self.path, &e))?;
        Ok(count as usize)
    }

    /// The stored matches of the series `series`, from match 0 on without a gap.
    pub fn series_matches(&self, series: &str) -> Result<Vec<MatchReport>> {
        if self.schema < 4 {
            return Ok(Vec::new());
        }
        let fail = |error: rusqlite::Error| store_error(&self.path, &error);
        let mut select = self
            .connection
            .prepare(
                "SELECT match_index, report FROM series_matches WHERE series = ?1
                 ORDER BY match_index",
            )
            .map_err(fail)?;
        let rows = select
            .query_map([series], |row| {
                Ok((row.get::<_, i64>(0)?, row.get::<_, String>(1)?))
            })
            .map_err(fail)?;
        let mut reports = Vec::new();
        for row in rows {
            let (index, json) = row.map_err(fail)?;
            if index != reports.len() as i64 {
                break;
            }
            let report = serde_json::from_str(&json).map_err(|e| LabError::Store {
                path: self.path.display().to_string(),
                message: format!("match {index} of the series has an unreadable report: {e}"),
            })?;
            reports.push(report);
        }
        Ok(reports)
    }
}
