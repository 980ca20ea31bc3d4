//! `hymas shoot reproduce --seeds LIST`: the experiment on several run seeds, each seed's
//! table and one across the seeds (each policy's mean rate with its 95% interval); split
//! with `--part I/K --out FILE` and merged by `hymas merge` to what one machine prints,
//! stores and draws. A part plays its seeds into a scratch store and carries every
//! experiment it stored; the merge stores them in seed order, so that the ids are those one
//! machine gives, and draws each seed's figures from the part's models and trials.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use hymas_lab::experiments::{
    ExperimentConfig, ReproduceOptions, ReproduceReport, Reproduction, reproduce,
};
use hymas_lab::policies::PolicyKind;
use hymas_lab::protocol::TrialRecord;
use hymas_lab::report::write_figures;
use hymas_lab::store::{ExperimentMeta, Store};
use hymas_team::matches::MeanInterval;
use hymas_team::shooting::ShotModel;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::args::ReproduceArgs;
use super::figures::check_figures;
use super::progress::Bars;
use crate::commands::parts::{MergeOutput, Part, PartOf, PartSpec, read_parts, write_part};
use crate::support::output::{self, Kind};
use crate::support::say::{say, tell};

/// One seed's experiment as a part carries it: the report, every experiment it stored
/// (with its id in the part's scratch store), and the two trained models.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct SeedResult {
    report: ReproduceReport,
    experiments: Vec<(i64, ExperimentMeta, Vec<TrialRecord>)>,
    rbf_paper: String,
    rbf_success: String,
}

/// A part of `shoot reproduce --seeds`, as written to its file.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct ReproducePart {
    head: PartOf,
    seeds: Vec<u64>,
    results: Vec<SeedResult>,
}

impl Part for ReproducePart {
    fn head(&self) -> &PartOf {
        &self.head
    }

    fn units(&self) -> String {
        format!("seeds {:?}", self.seeds)
    }

    fn check_units(&self) -> Result<(), String> {
        let (part, parts) = (self.head.part, self.head.parts);
        if parts as usize > self.seeds.len() {
            return Err(format!("{} seeds have no {parts} parts", self.seeds.len()));
        }
        let range = PartSpec {
            index: part,
            count: parts,
        }
        .range(self.seeds.len() as u64);
        let wanted = &self.seeds[range.start as usize..range.end as usize];
        let held: Vec<u64> = self.results.iter().map(|r| r.report.seed).collect();
        if held != wanted {
            return Err(format!(
                "it holds seeds {held:?}; part {part} of {parts} of seeds {:?} holds {wanted:?}",
                self.seeds
            ));
        }
        Ok(())
    }
}

/// How many seeds `hymas sweep` may split `args` into; refuses a reproduction it cannot
/// split.
pub(crate) fn splittable(args: &ReproduceArgs) -> anyhow::Result<u32> {
    let Some(seeds) = &args.seeds else {
        bail!(
            "the command after -- runs one seed; a sweep splits a list of them: add --seeds LIST"
        );
    };
    if args.part.is_some() || args.out.is_some() {
        bail!("the command after -- names --part or --out; the sweep sets the parts");
    }
    Ok(seeds.0.len() as u32)
}

/// Where the reports go.
struct SeedsOutput<'a> {
    json: bool,
    figures: &'a Path,
}

/// `--seeds`: every seed in turn on this machine, or `--part`'s share of them.
pub(super) fn run(args: &ReproduceArgs, experiment: &ExperimentConfig) -> anyhow::Result<()> {
    let Some(seeds) = &args.seeds else {
        if args.part.is_some() {
            bail!("--part splits a list of seeds; add --seeds LIST");
        }
        bail!("--out writes a part of the seeds; add --seeds LIST --part I/K");
    };
    let seeds = &seeds.0;
    if args.out.is_some() && args.part.is_none() {
        bail!("--out writes a part of the seeds; add --part I/K");
    }
    if let Some(part) = args.part {
        return play_part(args, experiment, seeds, part);
    }
    check_figures(&args.figures, &args.db.db, args.force)?;
    for seed in seeds {
        check_figures(&seed_folder(&args.figures, *seed), &args.db.db, args.force)?;
    }
    let mut store = Store::open(&args.db.db)?;
    let bars = Bars::default();
    let mut done = Vec::with_capacity(seeds.len());
    for seed in seeds {
        let options = options(args, *seed);
        done.push(reproduce(&mut store, experiment, &options, &bars)?);
    }
    let out = SeedsOutput {
        json: args.json,
        figures: &args.figures,
    };
    report(&out, experiment, &done, first(args))
}

fn options(args: &ReproduceArgs, seed: u64) -> ReproduceOptions {
    ReproduceOptions {
        seed,
        oracle: args.oracle,
        collect_trials: args.collect_trials,
        eval_trials: args.eval_trials,
        ..ReproduceOptions::default()
    }
}

fn first(args: &ReproduceArgs) -> u64 {
    ReproduceOptions::default().first.min(args.eval_trials)
}

/// Where seed `seed`'s figures go.
fn seed_folder(figures: &Path, seed: u64) -> PathBuf {
    figures.join(format!("seed-{seed}"))
}

/// Draws each seed's figures, then prints each seed's line and the line across them.
fn report(
    out: &SeedsOutput<'_>,
    experiment: &ExperimentConfig,
    done: &[Reproduction],
    first: u64,
) -> anyhow::Result<()> {
    let arena = experiment.arena()?;
    for reproduction in done {
        let folder = seed_folder(out.figures, reproduction.report.seed);
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("--figures: cannot make {}", folder.display()))?;
        write_figures(&arena, reproduction, &folder)?;
    }
    let reports: Vec<&ReproduceReport> = done.iter().map(|r| &r.report).collect();
    let across = across(&reports);
    if out.json {
        let json = serde_json::json!({
            "seeds": reports.iter().map(|r| r.to_json()).collect::<Vec<_>>(),
            "across": across,
        });
        say!("{}", serde_json::to_string_pretty(&json)?);
        return Ok(());
    }
    let order = &reports[0].order;
    let mut header = format!("| {:<6} | {:<10} |", "seed", "collection");
    for policy in order {
        header += &format!(" {:<22} |", policy.name());
    }
    say!("{header}");
    say!("|{}", "---|".repeat(order.len() + 2));
    for r in &reports {
        let mut line = format!("| {:<6} | {:<10} |", r.seed, percent(r.collection.rate));
        for policy in order {
            let p = &r.policies[policy];
            line += &format!(
                " {:<22} |",
                format!(
                    "{} (first {first}: {})",
                    percent(p.rate.rate),
                    percent(p.rate_300)
                )
            );
        }
        say!("{line}");
    }
    let mut line = format!(
        "| {:<6} | {:<10} |",
        "mean",
        interval(&across["collection"])
    );
    for policy in order {
        line += &format!(" {:<22} |", interval(&across[policy.name()]));
    }
    say!("{line}");
    say!(
        "{} seeds; each policy's mean rate over them with its 95% interval; figures in {}/seed-*",
        reports.len(),
        out.figures.display()
    );
    Ok(())
}

fn percent(rate: f64) -> String {
    format!("{:.1}%", rate * 100.0)
}

fn interval(m: &MeanInterval) -> String {
    format!(
        "{:.1}% [{:.1}, {:.1}]",
        m.mean * 100.0,
        m.low * 100.0,
        m.high * 100.0
    )
}

/// The collection's and each policy's mean rate over the seeds, with its interval.
fn across(reports: &[&ReproduceReport]) -> BTreeMap<String, MeanInterval> {
    let mut out = BTreeMap::new();
    let collection: Vec<f64> = reports.iter().map(|r| r.collection.rate).collect();
    out.insert("collection".to_owned(), MeanInterval::of(&collection));
    for policy in &reports[0].order {
        let rates: Vec<f64> = reports
            .iter()
            .filter_map(|r| r.policies.get(policy).map(|p| p.rate.rate))
            .collect();
        out.insert(policy.name().to_owned(), MeanInterval::of(&rates));
    }
    out
}

/// The run's settings' key: the experiment's configuration and the options but the seed.
fn settings(args: &ReproduceArgs, experiment: &ExperimentConfig) -> anyhow::Result<String> {
    let json = serde_json::json!({
        "experiment": experiment,
        "options": options(args, 0),
    });
    Ok(format!("{:x}", Sha256::digest(json.to_string().as_bytes())))
}

/// `--part I/K --out FILE`: plays the part's seeds into a scratch store and writes them,
/// with every experiment stored, for `hymas merge`.
fn play_part(
    args: &ReproduceArgs,
    experiment: &ExperimentConfig,
    seeds: &[u64],
    part: PartSpec,
) -> anyhow::Result<()> {
    let Some(path) = &args.out else {
        bail!("--part writes the part's seeds to a file: add --out FILE");
    };
    if part.count as usize > seeds.len() {
        bail!(
            "--part {}/{}: {} seeds split into at most {} parts",
            part.index,
            part.count,
            seeds.len(),
            seeds.len()
        );
    }
    output::check("--out", path, &Kind::Part, &[], args.force)?;
    let range = part.range(seeds.len() as u64);
    let mine = &seeds[range.start as usize..range.end as usize];
    let scratch = tempfile::Builder::new()
        .prefix(".hymas-part-")
        .suffix(".db")
        .tempfile()
        .context("cannot make a scratch database")?;
    let mut store = Store::open(scratch.path())?;
    let bars = Bars::default();
    let mut results = Vec::with_capacity(mine.len());
    // The scratch store starts empty: each seed's experiments are those after the last's.
    let mut known = 0;
    for seed in mine {
        let reproduction = reproduce(&mut store, experiment, &options(args, *seed), &bars)?;
        let stored = store.experiments()?;
        let fresh = stored.len();
        let mut experiments = Vec::new();
        for stored in stored.into_iter().skip(known) {
            let trials = store.trials(stored.id)?;
            experiments.push((stored.id, stored.meta, trials));
        }
        known = fresh;
        results.push(SeedResult {
            report: reproduction.report,
            experiments,
            rbf_paper: reproduction.rbf_paper.to_json()?,
            rbf_success: reproduction.rbf_success.to_json()?,
        });
    }
    let written = ReproducePart {
        head: PartOf::new("shoot reproduce", settings(args, experiment)?, part),
        seeds: seeds.to_vec(),
        results,
    };
    write_part(&written, path)?;
    tell!(
        "part {}/{} of {} seeds: seeds {mine:?} written to {}",
        part.index,
        part.count,
        seeds.len(),
        path.display()
    );
    Ok(())
}

/// `hymas merge` of `shoot reproduce --seeds` parts: stores every experiment in seed order
/// into `--db` (its ids as one machine's), then reports as one machine does.
pub(crate) fn merge(paths: &[PathBuf], output: &MergeOutput) -> anyhow::Result<ExitCode> {
    let parts: Vec<ReproducePart> = read_parts(paths)?;
    let db = output
        .db
        .clone()
        .unwrap_or_else(|| PathBuf::from("hymas.db"));
    let figures = (output.figures.clone()).unwrap_or_else(|| PathBuf::from("hymas-figures"));
    let experiment: ExperimentConfig = {
        let meta = &parts[0].results[0].experiments[0].1;
        serde_json::from_str(&meta.config).context("a part's experiment configuration")?
    };
    check_figures(&figures, &db, output.force)?;
    let mut store = Store::open(&db)?;
    let mut done = Vec::new();
    for result in parts.into_iter().flat_map(|part| part.results) {
        let mut ids = BTreeMap::new();
        let mut trials = BTreeMap::new();
        for (old, meta, records) in result.experiments {
            let id = store.insert_experiment(&meta, &records)?;
            ids.insert(old, id);
            if meta.kind != "collect" {
                trials.insert(meta.policy, records);
            }
        }
        let mut report = result.report;
        report.collection_experiment = ids[&report.collection_experiment];
        for policy in report.policies.values_mut() {
            policy.experiment = ids[&policy.experiment];
        }
        let model = |json: &str| ShotModel::from_json(json).map_err(anyhow::Error::from);
        done.push(Reproduction {
            report,
            rbf_paper: model(&result.rbf_paper)?,
            rbf_success: model(&result.rbf_success)?,
            trials,
        });
    }
    let out = SeedsOutput {
        json: output.json,
        figures: &figures,
    };
    let first = ReproduceOptions::default()
        .first
        .min(done[0].report.policies[&PolicyKind::Random].rate.trials);
    report(&out, &experiment, &done, first)?;
    Ok(ExitCode::SUCCESS)
}
