//! A grid of settings times seeds: a series for every combination of configuration keys'
//! values and every first seed, one row a cell. The command line (`hymas sweep run`) and
//! the Python package (`hymas.ray.sweep`) both read the grid and play its cells here, so
//! that a cell plays the same wherever it runs.
//!
//! The grid file is TOML:
//!
//! ```toml
//! matches = 40                 # each cell's series
//! seeds = [1, 101]             # its first seeds: each cell is played on each
//! minutes = 5.0                # optional, as `hymas match`
//! league = "middle"            # optional
//! blue = "hymas"               # optional
//! yellow = "simple"            # optional
//! learn = false                # optional: blue learns over each cell's series
//!
//! [settings]                   # configuration keys (`hymas config show`), a list each
//! "team.learning.retrain_every" = [25, 50]
//! ```

use std::collections::BTreeMap;
use std::sync::Arc;

use hymas_team::matches::{
    LearningSummary, LearningWatch, MatchReport, MatchSetup, SeriesReport, TeamKind,
    play_learning_series, play_series_watched,
};
use hymas_team::shooting::{GeometricShot, ShotDecision};
use hymas_watch::Watch;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::config::Config;
use crate::error::{LabError, Result};

/// The most cells a grid makes.
pub const MAX_CELLS: usize = 10_000;

/// A grid file, read.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Each cell's series.
    pub matches: u32,
    /// The first seeds each combination is played on.
    #[serde(default = "first_seed")]
    pub seeds: Vec<u64>,
    /// Each match's length.
    #[serde(default = "five_minutes")]
    pub minutes: f64,
    /// The league, by name.
    #[serde(default = "middle")]
    pub league: String,
    /// Blue's team.
    #[serde(default = "hymas")]
    pub blue: String,
    /// Yellow's team.
    #[serde(default = "simple")]
    pub yellow: String,
    /// Whether blue learns over each cell's series.
    #[serde(default)]
    pub learn: bool,
    /// Configuration keys and their values.
    #[serde(default)]
    pub settings: BTreeMap<String, Vec<toml::Value>>,
}

fn first_seed() -> Vec<u64> {
    vec![1]
}
fn five_minutes() -> f64 {
    5.0
}
fn middle() -> String {
    "middle".into()
}
fn hymas() -> String {
    "hymas".into()
}
fn simple() -> String {
    "simple".into()
}

/// One cell to play: its settings, its configuration and its first seed.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The keys it sets and their values.
    pub settings: BTreeMap<String, toml::Value>,
    /// The configuration with them set.
    pub config: Config,
    /// The series' first seed.
    pub seed: u64,
}

/// A cell played: its settings and seed, and its series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridRow {
    /// The keys it set and their values.
    pub settings: BTreeMap<String, serde_json::Value>,
    /// The series' first seed.
    pub seed: u64,
    /// The series.
    pub series: SeriesReport,
    /// With `learn = true`: what blue learned.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub learning: Option<LearningSummary>,
}

/// A grid and every cell it makes, read from its file's `text` over the configuration
/// `base` (the text of a `--config` file, or empty); `name` starts every error.
#[derive(Debug, Clone)]
pub struct GridCells {
    /// The grid.
    pub grid: Grid,
    /// Its cells: every combination of the settings (keys in order), each on each seed.
    pub cells: Vec<Cell>,
    /// A hash of the grid's text and the base configuration: equal for one run's parts.
    pub key: String,
}

impl GridCells {
    /// Reads the grid and checks every cell's configuration.
    pub fn read(text: &str, base: &str, name: &str) -> Result<Self> {
        let wrong = |message: String| LabError::Grid {
            file: name.to_owned(),
            message,
        };
        let grid: Grid = toml::from_str(text).map_err(|e| wrong(e.to_string()))?;
        if !(1..=10_000).contains(&grid.matches) {
            return Err(wrong(format!(
                "matches = {}: a series is 1 to 10000 matches",
                grid.matches
            )));
        }
        if grid.seeds.is_empty() {
            return Err(wrong("seeds is empty: give at least one first seed".into()));
        }
        let base_table: toml::Table =
            toml::from_str(base).map_err(|e| wrong(format!("the configuration: {e}")))?;
        let mut combos: Vec<BTreeMap<String, toml::Value>> = vec![BTreeMap::new()];
        for (key, values) in &grid.settings {
            if values.is_empty() {
                return Err(wrong(format!("settings \"{key}\" lists no value")));
            }
            combos = combos
                .into_iter()
                .flat_map(|combo| {
                    values.iter().map(move |value| {
                        let mut next = combo.clone();
                        next.insert(key.clone(), value.clone());
                        next
                    })
                })
                .collect();
        }
        if combos.len().saturating_mul(grid.seeds.len()) > MAX_CELLS {
            return Err(wrong(format!(
                "{} cells; a grid plays at most {MAX_CELLS} (split it into grids)",
                combos.len().saturating_mul(grid.seeds.len())
            )));
        }
        let mut cells = Vec::new();
        for combo in combos {
            let mut table = base_table.clone();
            for (key, value) in &combo {
                set(&mut table, key, value.clone()).map_err(wrong)?;
            }
            let text = toml::to_string(&table).map_err(|e| wrong(e.to_string()))?;
            let config = Config::parse(&text, &format!("{name}, cell {}", describe(&combo)))?;
            for &seed in &grid.seeds {
                cells.push(Cell {
                    settings: combo.clone(),
                    config: config.clone(),
                    seed,
                });
            }
        }
        let key = format!(
            "{:x}",
            Sha256::digest(format!("{text}\n--config\n{base}").as_bytes())
        );
        Ok(Self { grid, cells, key })
    }

    /// Plays `cell`'s series, watched by `watch` (asked before each match whether to stop:
    /// a cell stopped on the way is [`LabError::Interrupted`]).
    pub fn play(&self, cell: &Cell, watch: &(dyn Watch<MatchReport> + Sync)) -> Result<GridRow> {
        let grid = &self.grid;
        let config = &cell.config;
        let wrong = |message: String| LabError::Grid {
            file: "the grid".to_owned(),
            message,
        };
        let league = (grid.league.parse())
            .map_err(|e: hymas_sim::UnknownLeague| wrong(format!("league: {e}")))?;
        let team_size = config.sim.league_spec(league).team_size;
        let mut setup = MatchSetup::new(league, team_size, cell.seed);
        setup.minutes = grid.minutes;
        let kind = |name: &str, text: &str| match text.parse::<TeamKind>() {
            Ok(TeamKind::External) | Err(_) => Err(wrong(format!(
                "{name} = {text:?}: a side is \"hymas\" or \"simple\""
            ))),
            Ok(kind) => Ok(kind),
        };
        setup.blue = kind("blue", &grid.blue)?;
        setup.yellow = kind("yellow", &grid.yellow)?;
        let shot: Arc<dyn ShotDecision> = Arc::new(GeometricShot);
        let n = u64::from(grid.matches);
        let reports = if grid.learn {
            let mut keep =
                |_: u64, _: &MatchReport| -> std::result::Result<(), LabError> { Ok(()) };
            let mut learning = LearningWatch {
                keep: &mut keep,
                watch,
            };
            play_learning_series(
                &config.sim,
                &config.team,
                &setup,
                &shot,
                n,
                Vec::new(),
                &mut learning,
            )?
        } else {
            play_series_watched(&config.sim, &config.team, &setup, &shot, n, watch)?
        };
        if reports.len() < grid.matches as usize {
            return Err(LabError::Interrupted);
        }
        let settings = (cell.settings.iter())
            .map(|(k, v)| {
                (
                    k.clone(),
                    serde_json::to_value(v).expect("a TOML value is JSON"),
                )
            })
            .collect();
        Ok(GridRow {
            settings,
            seed: cell.seed,
            series: SeriesReport::of(&setup, &reports),
            learning: grid.learn.then(|| LearningSummary::of(&reports)),
        })
    }
}

/// The rows as `hymas sweep run --json` prints them: `{"rows": [{"settings", "seed",
/// "series", "learning"}]}`.
pub fn grid_json(rows: &[GridRow]) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = rows
        .iter()
        .map(|row| {
            let mut value = serde_json::json!({
                "settings": row.settings,
                "seed": row.seed,
                "series": row.series.to_json(false),
            });
            if let Some(learning) = &row.learning {
                value["learning"] = serde_json::to_value(learning).expect("a summary is JSON");
            }
            value
        })
        .collect();
    serde_json::json!({ "rows": rows })
}

fn describe(settings: &BTreeMap<String, toml::Value>) -> String {
    if settings.is_empty() {
        return "(the defaults)".into();
    }
    let parts: Vec<String> = settings.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    parts.join(", ")
}

/// Sets the dotted `key` of `table` to `value`, making the tables on its way.
fn set(table: &mut toml::Table, key: &str, value: toml::Value) -> std::result::Result<(), String> {
    let mut names = key.split('.').peekable();
    let mut here = table;
    while let Some(name) = names.next() {
        if names.peek().is_none() {
            here.insert(name.to_owned(), value);
            return Ok(());
        }
        let next = here
            .entry(name.to_owned())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        here = next
            .as_table_mut()
            .ok_or_else(|| format!("settings \"{key}\": {name} is not a table"))?;
    }
    Err(format!("settings \"{key}\" names no key"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cells_are_every_combination_on_every_seed_seeds_innermost() {
        let text = "matches = 2\nseeds = [1, 9]\n[settings]\n\"team.switching_bonus\" = [0.0, 0.5]\n\"sim.vision.noise_scale\" = [1.0, 2.0, 3.0]\n";
        let grid = GridCells::read(text, "", "g.toml").unwrap();
        assert_eq!(grid.cells.len(), 12);
        assert_eq!(grid.cells[1].seed, 9);
        assert_eq!(grid.cells[2].config.team.switching_bonus, 0.5);
        assert_eq!(grid.cells[11].config.sim.vision.noise_scale, 3.0);
        let error = GridCells::read(
            "matches = 2\n[settings]\n\"team.nope\" = [1]\n",
            "",
            "g.toml",
        )
        .unwrap_err();
        assert!(error.to_string().contains("team.nope = 1"), "{error}");
        let error = GridCells::read("matches = 0\n", "", "g.toml").unwrap_err();
        assert!(
            error.to_string().contains("a series is 1 to 10000"),
            "{error}"
        );
    }
}
