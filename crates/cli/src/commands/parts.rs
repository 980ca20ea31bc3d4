//! Work split into parts, and merged back: `hymas match --series N --part I/K --out FILE`
//! plays a fixed run of the series' matches and writes them whole to a part file; `hymas
//! merge` checks that its parts are all the parts of one run of one build, each once, and
//! feeds their matches, in order, to the report one machine prints.
//!
//! A part file is two lines of JSON: a header with the format and a checksum of the second
//! line, so that a part edited by hand or cut short is refused by name; and the part: the
//! build id (a hash of the sources, `build.rs`), the command and its arguments, the
//! settings' key (the store's [`match_settings_key`]), the series' size and seed, which
//! part of how many, the setup and the matches' whole reports.
//!
//! [`match_settings_key`]: hymas_lab::store::match_settings_key

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use hymas_team::matches::{MatchReport, MatchSetup};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The format of part files this build writes and reads.
pub(crate) const FORMAT: u32 = 1;

/// What a part file's name ends with, for `hymas merge FOLDER`.
pub(crate) const PART_SUFFIX: &str = ".part.json";

/// The program's command line, set once at its start.
static COMMAND_LINE: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();

/// Keeps the command line (without the program's name) for the part files this run writes.
pub(crate) fn keep_command_line(args: Vec<String>) {
    let _ = COMMAND_LINE.set(args);
}

/// The command line without `--part` and `--out` and their values: the run a part is of.
pub(crate) fn command_line() -> Vec<String> {
    let all = COMMAND_LINE.get().cloned().unwrap_or_default();
    let mut out = Vec::with_capacity(all.len());
    let mut skip = false;
    for arg in all {
        if std::mem::take(&mut skip) {
            continue;
        }
        match arg.as_str() {
            "--part" | "--out" => skip = true,
            _ if arg.starts_with("--part=") || arg.starts_with("--out=") => {}
            _ => out.push(arg),
        }
    }
    out
}

/// Where a merged report goes: what `hymas match --series` takes besides the play.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct MergeOutput {
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Draw the goal differences as an SVG histogram into FILE.
    #[arg(long, value_name = "FILE")]
    pub figure: Option<PathBuf>,
    /// Store each match (or experiment) whole in this database, in the order one machine
    /// would; the experiment's parts go to hymas.db without it, as `shoot reproduce`'s do.
    #[arg(long, value_name = "FILE")]
    pub db: Option<PathBuf>,
    /// The experiment's parts: the folder of each seed's figures (FIGURES/seed-S), as
    /// `shoot reproduce --figures` (hymas-figures without it).
    #[arg(long, value_name = "DIR")]
    pub figures: Option<PathBuf>,
    /// Write --figure even over a file of another kind.
    #[arg(long)]
    pub force: bool,
}

/// This build's id.
pub(crate) fn build_id() -> &'static str {
    env!("HYMAS_BUILD_ID")
}

/// Part `index` of `count` (from 1), from `--part I/K`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct PartSpec {
    pub index: u32,
    pub count: u32,
}

impl PartSpec {
    /// The indices (from 0) of the `total` units this part plays: the `index`-th of
    /// `count` runs as even as can be, the same on every machine.
    pub(crate) fn range(self, total: u64) -> std::ops::Range<u64> {
        let (i, k) = (u64::from(self.index), u64::from(self.count));
        (total * (i - 1) / k)..(total * i / k)
    }
}

/// `--part I/K`'s parser.
pub(crate) fn part_spec(text: &str) -> Result<PartSpec, String> {
    let wrong = || format!("{text:?}: a part is I/K, the I-th of K parts, 1 <= I <= K");
    let (i, k) = text.split_once('/').ok_or_else(wrong)?;
    let index: u32 = i.trim().parse().map_err(|_| wrong())?;
    let count: u32 = k.trim().parse().map_err(|_| wrong())?;
    if index == 0 || index > count {
        return Err(wrong());
    }
    Ok(PartSpec { index, count })
}

/// What every part says of itself: the build and run it is of, and its place in the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct PartOf {
    pub build: String,
    pub command: String,
    /// The command line, but `--part` and `--out`.
    pub arguments: Vec<String>,
    /// The key of the settings the run plays with.
    pub settings: String,
    pub part: u32,
    pub parts: u32,
}

impl PartOf {
    /// Part `spec` of a run of `command` with `settings`, by this build and command line.
    pub(crate) fn new(command: &str, settings: String, spec: PartSpec) -> Self {
        Self {
            build: build_id().to_owned(),
            command: command.to_owned(),
            arguments: command_line(),
            settings,
            part: spec.index,
            parts: spec.count,
        }
    }
}

/// A part of a series, as written to its file.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct SeriesPart {
    pub head: PartOf,
    pub series: u32,
    pub seed: u64,
    pub setup: MatchSetup,
    pub reports: Vec<MatchReport>,
}

/// A part file's first line: its format and the checksum of the part, its second line.
#[derive(Debug, Serialize, Deserialize)]
struct Header {
    hymas_part: u32,
    checksum: String,
}

/// Writes `part` whole to `path`: the header line, then the part's JSON line.
pub(crate) fn write_part(part: &impl Serialize, path: &Path) -> anyhow::Result<()> {
    let body = serde_json::to_string(part)?;
    let header = Header {
        hymas_part: FORMAT,
        checksum: checksum(&body),
    };
    let text = format!("{}\n{body}\n", serde_json::to_string(&header)?);
    hymas_lab::write_whole(path, text.as_bytes())
        .with_context(|| format!("--out: cannot write {}", path.display()))
}

/// What `hymas merge` needs of a part of any command.
pub(crate) trait Part: serde::de::DeserializeOwned {
    /// What it says of itself.
    fn head(&self) -> &PartOf;
    /// The run's units (a series' size and first seed, a list of seeds, a grid's cells), in
    /// words: equal for one run's parts.
    fn units(&self) -> String;
    /// Whether its units are those its place says; why not, if not.
    fn check_units(&self) -> Result<(), String>;
}

/// What makes two parts parts of one run.
fn run_of(part: &impl Part) -> (String, String, u32, String) {
    let head = part.head();
    (
        head.command.clone(),
        head.settings.clone(),
        head.parts,
        part.units(),
    )
}

/// What differs between two parts' runs, in words.
fn difference(first: &impl Part, other: &impl Part) -> String {
    let (a, b) = (first.head(), other.head());
    if a.command != b.command {
        return format!("`{}` against `{}`", b.command, a.command);
    }
    if first.units() != other.units() {
        return format!("{} against {}", other.units(), first.units());
    }
    if a.parts != b.parts {
        return format!("split in {} parts against {}", b.parts, a.parts);
    }
    format!(
        "other settings ({} against {}: {:?} against {:?})",
        b.settings, a.settings, b.arguments, a.arguments
    )
}

impl Part for SeriesPart {
    fn head(&self) -> &PartOf {
        &self.head
    }

    fn units(&self) -> String {
        format!("a series of {} from seed {}", self.series, self.seed)
    }

    fn check_units(&self) -> Result<(), String> {
        let (part, parts) = (self.head.part, self.head.parts);
        if parts > self.series {
            return Err(format!("a series of {} has no {parts} parts", self.series));
        }
        let spec = PartSpec {
            index: part,
            count: parts,
        };
        let seeds: Vec<u64> = self.reports.iter().map(|r| r.seed).collect();
        let wanted: Vec<u64> = (spec.range(u64::from(self.series)))
            .map(|k| self.seed + k)
            .collect();
        if seeds != wanted {
            return Err(format!(
                "it holds matches of seeds {seeds:?}; part {part} of {parts} of a series of {} \
                 from seed {} holds seeds {wanted:?}",
                self.series, self.seed
            ));
        }
        Ok(())
    }
}

/// The command a part file's part is of, read from its second line.
pub(crate) fn command_of(path: &Path) -> anyhow::Result<String> {
    #[derive(Deserialize)]
    struct Probe {
        head: ProbeHead,
    }
    #[derive(Deserialize)]
    struct ProbeHead {
        command: String,
    }
    let body = read_body(path)?;
    let probe: Probe = serde_json::from_str(&body)
        .map_err(|e| anyhow::anyhow!("{} is not a part file: {e}", path.display()))?;
    Ok(probe.head.command)
}

fn checksum(body: &str) -> String {
    format!("{:x}", Sha256::digest(body.as_bytes()))
}

/// A part file's second line, the part, once its header and checksum are right.
fn read_body(path: &Path) -> anyhow::Result<String> {
    let shown = path.display();
    let mut text = std::fs::read_to_string(path).with_context(|| format!("cannot read {shown}"))?;
    let not_a_part = || {
        anyhow::anyhow!(
            "{shown} is not a part file (its first line names no \"hymas_part\"): parts come \
             from --part I/K --out FILE"
        )
    };
    let split = text.find('\n').ok_or_else(not_a_part)?;
    let head: serde_json::Value = serde_json::from_str(&text[..split]).map_err(|_| not_a_part())?;
    let Some(format) = head.get("hymas_part").and_then(serde_json::Value::as_u64) else {
        return Err(not_a_part());
    };
    if format != u64::from(FORMAT) {
        bail!("{shown} is a part file of format {format}; this hymas reads format {FORMAT}");
    }
    let mut body = text.split_off(split + 1);
    drop(text);
    if body.ends_with('\n') {
        body.pop();
    }
    if head.get("checksum").and_then(serde_json::Value::as_str) != Some(checksum(&body).as_str()) {
        bail!("{shown} was changed after it was written (its checksum does not match its content)");
    }
    Ok(body)
}

/// Reads one part file, refusing one of another format, build or content than it says.
/// Only this file's text is held while its units are read.
fn read_part<P: Part>(path: &Path) -> anyhow::Result<P> {
    let shown = path.display();
    let body = read_body(path)?;
    let part: P = serde_json::from_str(&body)
        .map_err(|e| anyhow::anyhow!("{shown} is not a part file of its command: {e}"))?;
    drop(body);
    let head = part.head();
    if head.build != build_id() {
        bail!(
            "{shown} was written by another build of hymas ({}); this one is {}: merge parts \
             with the build that played them",
            head.build,
            build_id()
        );
    }
    let (index, count) = (head.part, head.parts);
    if index == 0 || index > count {
        bail!("{shown} says it is part {index} of {count}");
    }
    part.check_units()
        .map_err(|why| anyhow::anyhow!("{shown}: {why}"))?;
    Ok(part)
}

/// The part files `paths` name, a folder standing for the part files in it.
pub(crate) fn part_paths(paths: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for path in paths {
        if path.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(path)
                .with_context(|| format!("cannot read the folder {}", path.display()))?
                .filter_map(|entry| entry.ok().map(|e| e.path()))
                .filter(|p| p.to_string_lossy().ends_with(PART_SUFFIX))
                .collect();
            if found.is_empty() {
                bail!(
                    "the folder {} holds no part file (*{PART_SUFFIX})",
                    path.display()
                );
            }
            found.sort();
            out.extend(found);
        } else {
            out.push(path.clone());
        }
    }
    Ok(out)
}

/// Reads the parts `paths` name and checks that they are every part of one run, each once;
/// returns them in part order.
pub(crate) fn read_parts<P: Part>(paths: &[PathBuf]) -> anyhow::Result<Vec<P>> {
    let mut parts: Vec<(PathBuf, P)> = Vec::with_capacity(paths.len());
    for path in paths {
        let part: P = read_part(path)?;
        if let Some((first_path, first)) = parts.first()
            && run_of(&part) != run_of(first)
        {
            bail!(
                "{} is a part of another run than {}: {}",
                path.display(),
                first_path.display(),
                difference(first, &part)
            );
        }
        parts.push((path.clone(), part));
    }
    let Some((_, first)) = parts.first() else {
        bail!("no part to merge");
    };
    let count = first.head().parts;
    parts.sort_by_key(|(_, part)| part.head().part);
    for pair in parts.windows(2) {
        if pair[0].1.head().part == pair[1].1.head().part {
            bail!(
                "part {} of {count} is given twice: {} and {}",
                pair[0].1.head().part,
                pair[0].0.display(),
                pair[1].0.display()
            );
        }
    }
    let missing: Vec<String> = (1..=count)
        .filter(|k| !parts.iter().any(|(_, part)| part.head().part == *k))
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        bail!(
            "part{} {} of {count} {} missing",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            if missing.len() == 1 { "is" } else { "are" }
        );
    }
    Ok(parts.into_iter().map(|(_, part)| part).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_cover_the_series_once_in_order() {
        for (total, count) in [(40, 4), (7, 3), (1, 1), (10, 10), (1000, 7)] {
            let mut next = 0;
            for index in 1..=count {
                let range = PartSpec { index, count }.range(total);
                assert_eq!(range.start, next);
                assert!(!range.is_empty());
                next = range.end;
            }
            assert_eq!(next, total);
        }
    }

    #[test]
    fn a_part_is_i_of_k() {
        assert_eq!(part_spec("2/4"), Ok(PartSpec { index: 2, count: 4 }));
        for wrong in ["0/4", "5/4", "2", "a/b", "2/0", "-1/3"] {
            assert!(part_spec(wrong).is_err(), "{wrong}");
        }
    }
}
