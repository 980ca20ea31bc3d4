//! `hymas sweep run --grid FILE`: a series for every combination of settings and every
//! seed (the grid file and its cells: [`hymas_lab::grid`]), one row a cell; split by cell
//! with `--part I/K --out FILE` (a learning series too: a cell is never split) and merged
//! by `hymas merge` to what one machine prints.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::Args;
use hymas_lab::grid::{GridCells, GridRow, grid_json};
use hymas_team::matches::MatchReport;
use hymas_watch::Watching;
use serde::{Deserialize, Serialize};

use crate::commands::parts::{
    MergeOutput, Part, PartOf, PartSpec, part_spec, read_parts, write_part,
};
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

/// A part of a grid, as written to its file.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct GridPart {
    head: PartOf,
    cells: u32,
    first_cell: u32,
    rows: Vec<GridRow>,
}

impl Part for GridPart {
    fn head(&self) -> &PartOf {
        &self.head
    }

    fn units(&self) -> String {
        format!("a grid of {} cells", self.cells)
    }

    fn check_units(&self) -> Result<(), String> {
        let (part, parts) = (self.head.part, self.head.parts);
        let range = PartSpec {
            index: part,
            count: parts,
        }
        .range(u64::from(self.cells));
        let held = (u64::from(self.first_cell), self.rows.len() as u64);
        if held != (range.start, range.end - range.start) {
            return Err(format!(
                "it holds cells {} to {}; part {part} of {parts} of {} cells holds {} to {}",
                held.0 + 1,
                held.0 + held.1,
                self.cells,
                range.start + 1,
                range.end
            ));
        }
        Ok(())
    }
}

/// Reads the grid file over the configuration file, if any.
fn cells(path: &Path, base: Option<&Path>) -> anyhow::Result<GridCells> {
    let shown = path.display();
    let text =
        std::fs::read_to_string(path).with_context(|| format!("--grid: cannot read {shown}"))?;
    let base_text = match base {
        Some(path) => std::fs::read_to_string(path)
            .with_context(|| format!("--config: cannot read {}", path.display()))?,
        None => String::new(),
    };
    Ok(GridCells::read(
        &text,
        &base_text,
        &format!("--grid {shown}"),
    )?)
}

/// How many cells the grid at `path` makes, for `hymas sweep slurm`.
pub(crate) fn cell_count(path: &Path, config: Option<&Path>) -> anyhow::Result<u32> {
    Ok(cells(path, config)?.cells.len() as u32)
}

pub fn run(args: &RunArgs, config_file: Option<&Path>) -> anyhow::Result<ExitCode> {
    let grid = cells(&args.grid, config_file)?;
    let cells = &grid.cells;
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
    let watch = Watching {
        done: |_: &MatchReport| {},
        stop: crate::support::interrupt::requested,
    };
    for cell in &cells[range.start as usize..range.end as usize] {
        match grid.play(cell, &watch) {
            Err(hymas_lab::LabError::Interrupted) => {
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
            head: PartOf::new("sweep run", grid.key.clone(), part),
            cells: cells.len() as u32,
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
    let parts: Vec<GridPart> = read_parts(paths)?;
    let rows: Vec<GridRow> = parts.into_iter().flat_map(|part| part.rows).collect();
    report(&rows, output.json)?;
    Ok(ExitCode::SUCCESS)
}

/// Prints the grid: a row a cell.
fn report(rows: &[GridRow], json: bool) -> anyhow::Result<()> {
    if json {
        say!("{}", serde_json::to_string_pretty(&grid_json(rows))?);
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
