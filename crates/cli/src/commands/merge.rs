//! `hymas merge PART...`: the parts of a series (or of the experiment over seeds) merged into
//! what one machine prints, byte for byte (the text, `--json`, the figures, the store's rows
//! in order).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use hymas_lab::store::Store;

use crate::commands::r#match::{SeriesOutput, report_series};
use crate::commands::parts::{MergeOutput, SeriesPart, command_of, part_paths, read_parts};
use crate::support::output;

/// Flags of `hymas merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The part files, or folders of them (every `*.part.json` inside).
    #[arg(required = true, value_name = "PART")]
    parts: Vec<PathBuf>,
    #[command(flatten)]
    output: MergeOutput,
}

pub fn run(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    merge(&args.parts, &args.output)
}

/// Merges the parts `paths` name, of whichever command wrote them, and reports as `output`
/// says.
pub(crate) fn merge(paths: &[PathBuf], output: &MergeOutput) -> anyhow::Result<ExitCode> {
    let paths = part_paths(paths)?;
    if paths.is_empty() {
        anyhow::bail!("no part to merge");
    }
    let command = command_of(&paths[0])?;
    match command.as_str() {
        "match" => merge_series(&paths, output),
        "shoot reproduce" => crate::commands::shoot::seeds::merge(&paths, output),
        "sweep run" => crate::commands::sweep::grid::merge(&paths, output),
        other => anyhow::bail!(
            "{} is a part of `{other}`, which this hymas does not merge",
            paths[0].display()
        ),
    }
}

/// Merges a series' parts.
fn merge_series(paths: &[PathBuf], output: &MergeOutput) -> anyhow::Result<ExitCode> {
    let parts: Vec<SeriesPart> = read_parts(paths)?;
    if let Some(path) = &output.figure {
        let inputs: Vec<(&str, &Path)> = paths.iter().map(|p| ("PART", p.as_path())).collect();
        output::check_svg("--figure", path, &inputs, output.force)?;
    }
    let mut store = output.db.as_deref().map(Store::open).transpose()?;
    let first = &parts[0];
    let (setup, series, settings) = (
        first.setup.clone(),
        first.series,
        first.head.settings.clone(),
    );
    let reports: Vec<_> = parts.into_iter().flat_map(|part| part.reports).collect();
    let out = SeriesOutput {
        json: output.json,
        figure: output.figure.as_deref(),
    };
    report_series(
        &out,
        &setup,
        &reports,
        series,
        store.as_mut().map(|s| (s, settings)),
    )
}
