//! `hymas merge PART...`: the parts of a series merged into the report one machine prints,
//! byte for byte (the text table, `--json`, the figure, the store's rows in order).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use hymas_lab::store::Store;

use crate::commands::r#match::{SeriesOutput, report_series};
use crate::commands::parts::read_series_parts;
use crate::support::output;

/// Flags of `hymas merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The part files, or folders of them (every `*.part.json` inside).
    #[arg(required = true, value_name = "PART")]
    parts: Vec<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Draw the goal differences as an SVG histogram into FILE.
    #[arg(long, value_name = "FILE")]
    figure: Option<PathBuf>,
    /// Store each match whole in this database, in the order one machine would.
    #[arg(long, value_name = "FILE")]
    db: Option<PathBuf>,
    /// Write --figure even over a file of another kind.
    #[arg(long)]
    force: bool,
}

pub fn run(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    let parts = read_series_parts(&args.parts)?;
    if let Some(path) = &args.figure {
        let inputs: Vec<(&str, &std::path::Path)> =
            args.parts.iter().map(|p| ("PART", p.as_path())).collect();
        output::check_svg("--figure", path, &inputs, args.force)?;
    }
    let mut store = args.db.as_deref().map(Store::open).transpose()?;
    let first = &parts[0];
    let (setup, series, settings) = (first.setup.clone(), first.series, first.settings.clone());
    let reports: Vec<_> = parts.into_iter().flat_map(|part| part.reports).collect();
    let out = SeriesOutput {
        json: args.json,
        figure: args.figure.as_deref(),
    };
    report_series(
        &out,
        &setup,
        &reports,
        series,
        store.as_mut().map(|s| (s, settings)),
    )
}
