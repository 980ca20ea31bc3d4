//! `hymas sweep run --grid FILE`: a series for every combination of settings and every
//! seed, one row a cell; split by cell with `--part I/K --out FILE` (a learning series
//! too: a cell is never split) and merged by `hymas merge` to what one machine prints.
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
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context, bail};
use clap::Args;
use hymas_lab::config::Config;
use hymas_team::matches::{
    LearningSummary, LearningWatch, MatchReport, MatchSetup, SeriesReport, TeamKind,
    play_learning_series, play_series_watched,
};
use hymas_team::shooting::{GeometricShot, ShotDecision};
use hymas_watch::Watching;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::commands::parts::{self, MergeOutput, Part, PartSpec, part_spec, write_part};
use crate::support::output::{self, Kind};
use crate::support::say::{say, tell};

/// Flags of `hymas sweep run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The grid: the series every cell plays and the settings it varies (TOML).
    #[arg(long, value_name = "FILE")]
    pub(crate) grid: PathBuf,
    /// Play only part I of K of the cells and write it to --out, for `hymas merge`.
    #[arg(long, value_name = "I/K", value_parser = part_spec)]
    pub(crate) part: Option<PartSpec>,
    /// With --part: the part file to write.
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write --out over a file of another kind.
    #[arg(long)]
    pub(crate) force: bool,
}

/// The grid file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Grid {
    matches: u32,
    #[serde(default = "first_seed")]
    seeds: Vec<u64>,
    #[serde(default = "five_minutes")]
    minutes: f64,
    #[serde(default = "middle")]
    league: String,
    #[serde(default = "hymas")]
    blue: String,
    #[serde(default = "simple")]
    yellow: String,
    #[serde(default)]
    learn: bool,
    #[serde(default)]
    settings: BTreeMap<String, Vec<toml::Value>>,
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

/// One cell: its settings and seed, and the series it played.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Row {
    settings: BTreeMap<String, serde_json::Value>,
    seed: u64,
    series: SeriesReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    learning: Option<LearningSummary>,
}

/// A part of a grid, as written to its file.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct GridPart {
    build: String,
    command: String,
    arguments: Vec<String>,
    settings: String,
    cells: u32,
    part: u32,
    parts: u32,
    first_cell: u32,
    rows: Vec<Row>,
}

impl Part for GridPart {
    fn build(&self) -> &str {
        &self.build
    }

    fn place(&self) -> (u32, u32) {
        (self.part, self.parts)
    }

    fn run(&self) -> String {
        format!(
            "{} {} {} {}",
            self.command, self.settings, self.cells, self.parts
        )
    }

    fn difference(&self, first: &Self) -> String {
        if self.parts != first.parts {
            return format!("split in {} parts against {}", self.parts, first.parts);
        }
        format!(
            "another grid or configuration: {:?} against {:?}",
            self.arguments, first.arguments
        )
    }

    fn check_units(&self) -> Result<(), String> {
        let range = PartSpec {
            index: self.part,
            count: self.parts,
        }
        .range(u64::from(self.cells));
        if u64::from(self.first_cell) != range.start
            || self.rows.len() as u64 != range.end - range.start
        {
            return Err(format!(
                "it holds cells {} to {}; part {} of {} of {} cells holds {} to {}",
                self.first_cell + 1,
                self.first_cell as usize + self.rows.len(),
                self.part,
                self.parts,
                self.cells,
                range.start + 1,
                range.end
            ));
        }
        Ok(())
    }
}

/// Reads the grid file and the cells it makes, each with its configuration.
fn cells(path: &Path, base: Option<&Path>) -> anyhow::Result<(Grid, Vec<Cell>, String)> {
    let shown = path.display();
    let text =
        std::fs::read_to_string(path).with_context(|| format!("--grid: cannot read {shown}"))?;
    let grid: Grid = toml::from_str(&text).map_err(|e| anyhow::anyhow!("--grid {shown}: {e}"))?;
    if !(1..=10_000).contains(&grid.matches) {
        bail!(
            "--grid {shown}: matches = {}: a series is 1 to 10000 matches",
            grid.matches
        );
    }
    if grid.seeds.is_empty() {
        bail!("--grid {shown}: seeds is empty: give at least one first seed");
    }
    let base_text = match base {
        Some(path) => std::fs::read_to_string(path)
            .with_context(|| format!("--config: cannot read {}", path.display()))?,
        None => String::new(),
    };
    let base_table: toml::Table = toml::from_str(&base_text).context("--config")?;
    let mut combos: Vec<BTreeMap<String, toml::Value>> = vec![BTreeMap::new()];
    for (key, values) in &grid.settings {
        if values.is_empty() {
            bail!("--grid {shown}: settings \"{key}\" lists no value");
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
    let mut out = Vec::new();
    for combo in combos {
        let mut table = base_table.clone();
        for (key, value) in &combo {
            set(&mut table, key, value.clone())
                .map_err(|e| anyhow::anyhow!("--grid {shown}: {e}"))?;
        }
        let name = format!("--grid {shown}, cell {}", describe(&combo));
        let config = Config::parse(&toml::to_string(&table)?, &name)?;
        for &seed in &grid.seeds {
            out.push(Cell {
                settings: combo.clone(),
                config: config.clone(),
                seed,
            });
        }
    }
    if out.len() > 10_000 {
        bail!(
            "--grid {shown}: {} cells; a grid runs at most 10000 (split it into grids)",
            out.len()
        );
    }
    let key = format!(
        "{:x}",
        Sha256::digest(format!("{text}\n--config\n{base_text}").as_bytes())
    );
    Ok((grid, out, key))
}

/// How many cells the grid at `path` makes, for `hymas sweep slurm`.
pub(crate) fn cell_count(path: &Path, config: Option<&Path>) -> anyhow::Result<u32> {
    Ok(cells(path, config)?.1.len() as u32)
}

/// One cell to play.
struct Cell {
    settings: BTreeMap<String, toml::Value>,
    config: Config,
    seed: u64,
}

fn describe(settings: &BTreeMap<String, toml::Value>) -> String {
    if settings.is_empty() {
        return "(the defaults)".into();
    }
    let parts: Vec<String> = settings.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    parts.join(", ")
}

/// Sets the dotted `key` of `table` to `value`, making the tables on its way.
fn set(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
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

/// Plays `cell`'s series.
fn play(grid: &Grid, cell: &Cell) -> anyhow::Result<Row> {
    let config = &cell.config;
    let league = grid
        .league
        .parse()
        .map_err(|e: hymas_sim::UnknownLeague| anyhow::anyhow!("--grid: league: {e}"))?;
    let team_size = config.sim.league_spec(league).team_size;
    let mut setup = MatchSetup::new(league, team_size, cell.seed);
    setup.minutes = grid.minutes;
    let kind = |name: &str, text: &str| -> anyhow::Result<TeamKind> {
        match text.parse::<TeamKind>() {
            Ok(TeamKind::External) | Err(_) => {
                bail!("--grid: {name} = {text:?}: a side is \"hymas\" or \"simple\"")
            }
            Ok(kind) => Ok(kind),
        }
    };
    setup.blue = kind("blue", &grid.blue)?;
    setup.yellow = kind("yellow", &grid.yellow)?;
    let shot: Arc<dyn ShotDecision> = Arc::new(GeometricShot);
    let n = u64::from(grid.matches);
    let stop = Watching {
        done: |_: &MatchReport| {},
        stop: crate::support::interrupt::requested,
    };
    let reports = if grid.learn {
        let mut keep = |_: u64, _: &MatchReport| -> Result<(), hymas_team::TeamError> { Ok(()) };
        let mut watch = LearningWatch {
            keep: &mut keep,
            watch: &stop,
        };
        play_learning_series(
            &config.sim,
            &config.team,
            &setup,
            &shot,
            n,
            Vec::new(),
            &mut watch,
        )?
    } else {
        play_series_watched(&config.sim, &config.team, &setup, &shot, n, &stop)?
    };
    if reports.len() < grid.matches as usize {
        return Err(hymas_lab::LabError::Interrupted.into());
    }
    Ok(Row {
        settings: (cell.settings.iter())
            .map(|(k, v)| Ok((k.clone(), serde_json::to_value(v)?)))
            .collect::<anyhow::Result<_>>()?,
        seed: cell.seed,
        series: SeriesReport::of(&setup, &reports),
        learning: grid.learn.then(|| LearningSummary::of(&reports)),
    })
}

pub fn run(args: &RunArgs, config_file: Option<&Path>) -> anyhow::Result<ExitCode> {
    let (grid, cells, key) = cells(&args.grid, config_file)?;
    if args.out.is_some() && args.part.is_none() {
        bail!("--out writes a part of the grid; add --part I/K");
    }
    let range = match args.part {
        Some(part) if part.count as usize > cells.len() => bail!(
            "--part {}/{}: {} cells split into at most {} parts",
            part.index,
            part.count,
            cells.len(),
            cells.len()
        ),
        Some(part) => part.range(cells.len() as u64),
        None => 0..cells.len() as u64,
    };
    if let (Some(_), None) = (args.part, &args.out) {
        bail!("--part writes the part's cells to a file: add --out FILE");
    }
    if let Some(out) = &args.out {
        output::check(
            "--out",
            out,
            &Kind::Part,
            &[("--grid", args.grid.as_path())],
            args.force,
        )?;
    }
    crate::support::interrupt::catch("cell");
    let bar = indicatif::ProgressBar::new(range.end - range.start);
    bar.set_style(
        indicatif::ProgressStyle::with_template("cells [{bar:40}] {pos}/{len}, {eta} left")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    let mut rows = Vec::new();
    for cell in &cells[range.start as usize..range.end as usize] {
        match play(&grid, cell) {
            Err(e) if matches!(e.downcast_ref(), Some(hymas_lab::LabError::Interrupted)) => {
                bar.abandon();
                tell!(
                    "interrupted: {} of {} cells played, nothing written",
                    rows.len(),
                    range.end - range.start
                );
                return Ok(crate::support::interrupt::exit_code());
            }
            row => rows.push(row?),
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    if let (Some(part), Some(out)) = (args.part, &args.out) {
        let written = GridPart {
            build: parts::build_id().to_owned(),
            command: "sweep run".into(),
            arguments: parts::command_line(),
            settings: key,
            cells: cells.len() as u32,
            part: part.index,
            parts: part.count,
            first_cell: range.start as u32,
            rows,
        };
        write_part(&written, out)?;
        tell!(
            "part {}/{} of the grid's {} cells written to {}",
            part.index,
            part.count,
            cells.len(),
            out.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    report(&rows, args.json)?;
    Ok(ExitCode::SUCCESS)
}

/// `hymas merge` of a grid's parts.
pub(crate) fn merge(paths: &[PathBuf], output: &MergeOutput) -> anyhow::Result<ExitCode> {
    let parts: Vec<GridPart> = parts::read_parts(paths)?;
    let rows: Vec<Row> = parts.into_iter().flat_map(|part| part.rows).collect();
    report(&rows, output.json)?;
    Ok(ExitCode::SUCCESS)
}

/// Prints the grid: a row a cell.
fn report(rows: &[Row], json: bool) -> anyhow::Result<()> {
    if json {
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
        say!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "rows": rows }))?
        );
        return Ok(());
    }
    let keys: Vec<&String> = rows
        .first()
        .map(|r| r.settings.keys().collect())
        .unwrap_or_default();
    let mut header = String::from("|");
    for key in &keys {
        header += &format!(" {key} |");
    }
    header += " seed | goal difference (95%) | W / D / L |";
    say!("{header}");
    say!("|{}", "---|".repeat(keys.len() + 3));
    for row in rows {
        let mut line = String::from("|");
        for key in &keys {
            line += &format!(" {} |", row.settings[*key]);
        }
        let s = &row.series;
        let gd = s.goal_difference;
        line += &format!(
            " {} | {:.3} [{:.3}, {:.3}] | {} / {} / {} |",
            row.seed, gd.mean, gd.low, gd.high, s.wins, s.draws, s.losses
        );
        say!("{line}");
    }
    Ok(())
}
