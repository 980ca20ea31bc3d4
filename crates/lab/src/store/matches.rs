//! The `matches` table: the matches of plain series and single matches (`hymas match --db
//! FILE`), one row a match with its report, under the key of its settings and its seed. A
//! match's row and both sides' shots are written in one transaction, so a failure part way
//! (a full disk) leaves every earlier match whole and this one absent, and a rerun into the
//! same file stores no match twice.

use hymas_team::matches::{MatchReport, MatchSetup};
use rusqlite::{OptionalExtension, params};
use sha2::{Digest, Sha256};

use super::database::{Store, store_error};
use super::schema::PROGRAM_VERSION;
use super::series::insert_report_shots;
use super::shots::seed_column;
use crate::config::Config;
use crate::error::{LabError, Result};

/// The key of a match's settings apart from its seed: the SHA-256, in hex, of everything
/// that shapes it (the setup with its seed left out, the team's and the simulator's
/// settings, the shot model's bytes), the same on every machine for the same settings.
pub fn match_settings_key(
    config: &Config,
    setup: &MatchSetup,
    shot_model: Option<&[u8]>,
) -> String {
    let mut unseeded = setup.clone();
    unseeded.seed = 0;
    let settings = serde_json::json!({
        "setup": unseeded,
        "team": config.team,
        "sim": config.sim,
        "shot_model": shot_model.map(|bytes| format!("{:x}", Sha256::digest(bytes))),
    });
    format!("{:x}", Sha256::digest(settings.to_string().as_bytes()))
}

impl Store {
    /// Stores `report`, played with the settings whose key is `settings`
    /// ([`match_settings_key`]), with both sides' shots, in one transaction. Returns
    /// `false`, storing nothing, when the match of that seed and settings is stored already.
    pub fn insert_match(&mut self, settings: &str, report: &MatchReport) -> Result<bool> {
        let path = self.path.clone();
        let fail = |error: rusqlite::Error| store_error(&path, &error);
        let json = serde_json::to_string(report).map_err(|e| LabError::Store {
            path: path.display().to_string(),
            message: format!(
                "cannot write the report of the match of seed {}: {e}",
                report.seed
            ),
        })?;
        let seed = seed_column(&path, report.seed)?;
        let transaction = self.connection.transaction().map_err(fail)?;
        let inserted = transaction
            .execute(
                "INSERT OR IGNORE INTO matches (settings, match_seed, report, program_version)
                 VALUES (?1, ?2, ?3, ?4)",
                params![settings, seed, json, PROGRAM_VERSION],
            )
            .map_err(fail)?;
        if inserted == 0 {
            return Ok(false);
        }
        insert_report_shots(&transaction, &path, report)?;
        transaction.commit().map_err(fail)?;
        Ok(true)
    }

    /// The stored report of the match of `seed` played with the settings `settings`.
    pub fn stored_match(&self, settings: &str, seed: u64) -> Result<Option<MatchReport>> {
        if self.schema < 5 {
            return Ok(None);
        }
        let fail = |error: rusqlite::Error| store_error(&self.path, &error);
        let json: Option<String> = self
            .connection
            .query_row(
                "SELECT report FROM matches WHERE settings = ?1 AND match_seed = ?2",
                params![settings, seed_column(&self.path, seed)?],
                |row| row.get(0),
            )
            .optional()
            .map_err(fail)?;
        json.map(|json| {
            serde_json::from_str(&json).map_err(|e| LabError::Store {
                path: self.path.display().to_string(),
                message: format!("the match of seed {seed} has an unreadable report: {e}"),
            })
        })
        .transpose()
    }
}
