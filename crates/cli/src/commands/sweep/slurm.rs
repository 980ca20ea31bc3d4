//! `hymas sweep slurm -- match --series N ...` (or `-- shoot reproduce --seeds LIST ...`):
//! the work as a Slurm job array, one task a part. It writes the `sbatch` script into the run's folder, submits it, follows the
//! parts with a progress bar (from `squeue` and the part files: clusters without
//! accounting have no `sacct`), submits again a part whose task ended without its file
//! (failed, cancelled, timed out), and merges when every part is there. The cluster needs
//! nothing but this `hymas` binary on a path every node sees.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Duration;

use anyhow::{Context, bail};
use clap::{Args, Parser};

use crate::commands::r#match::args::MatchArgs;
use crate::commands::merge::merge;
use crate::commands::parts::MergeOutput;
use crate::commands::parts::PART_SUFFIX;
use crate::commands::shoot::ShootCommand;
use crate::commands::shoot::seeds::splittable;
use crate::commands::sweep::grid::{RunArgs, cell_count};
use crate::support::say::{say, tell};

/// Flags of `hymas sweep slurm`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// Parts to split the work into: one array task each.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=10000))]
    parts: u32,
    /// The partition to submit to (the cluster's default without).
    #[arg(long)]
    partition: Option<String>,
    /// Each part's time limit, as sbatch takes it (e.g. 30:00).
    #[arg(long)]
    time: Option<String>,
    /// CPUs a part asks for; its matches are played on that many threads.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1024))]
    cpus_per_task: u32,
    /// Times a part whose task ended without its file is submitted again.
    #[arg(long, default_value_t = 2)]
    retries: u32,
    /// Write and print the sbatch script, submit nothing: submit it by hand, then `hymas
    /// merge FOLDER/parts`.
    #[arg(long)]
    dry_run: bool,
    /// The run's folder: its script, the parts' logs and files (by default
    /// hymas-slurm-SECONDS in the current folder).
    #[arg(long, value_name = "DIR")]
    folder: Option<PathBuf>,
    /// Seconds between two looks at the queue.
    #[arg(long, default_value_t = 1.0, hide = true)]
    poll: f64,
    /// The hymas command to split, after `--`: `match --series N [flags]`, `shoot
    /// reproduce --seeds LIST [flags]` or `sweep run --grid FILE`. --json, --figure(s), --db and --force go to the
    /// merge.
    #[arg(last = true, required = true, value_name = "COMMAND")]
    command: Vec<String>,
}

/// The trailing command, parsed as hymas would.
#[derive(Debug, Parser)]
#[command(name = "hymas", no_binary_name = true)]
enum Sweepable {
    Match(Box<MatchArgs>),
    #[command(subcommand)]
    Shoot(ShootCommand),
    #[command(subcommand)]
    Sweep(GridCommand),
}

/// `hymas sweep run`, the one sweep a sweep splits.
#[derive(Debug, clap::Subcommand)]
enum GridCommand {
    Run(RunArgs),
}

/// The run: where its files go and what each part runs.
struct Run {
    folder: PathBuf,
    script: PathBuf,
    parts: u32,
}

impl Run {
    fn part_file(&self, part: u32) -> PathBuf {
        self.folder
            .join("parts")
            .join(format!("part-{part}{PART_SUFFIX}"))
    }

    fn log_file(&self, part: u32) -> PathBuf {
        self.folder.join("logs").join(format!("part-{part}.log"))
    }
}

pub fn run(args: &SlurmArgs, config: Option<&Path>) -> anyhow::Result<ExitCode> {
    let (part_command, output, units) = split_command(&args.command, config)?;
    if args.parts > units {
        bail!(
            "--parts {}: {units} matches or seeds split into at most {units} parts",
            args.parts
        );
    }
    let folder = match &args.folder {
        Some(folder) => folder.clone(),
        None => {
            let now = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs());
            PathBuf::from(format!("hymas-slurm-{now}"))
        }
    };
    let parts_dir = folder.join("parts");
    if parts_dir.is_dir() && std::fs::read_dir(&parts_dir)?.next().is_some() {
        bail!(
            "--folder {}: it holds parts of an earlier run; merge them (`hymas merge {}`) or \
             name another folder",
            folder.display(),
            parts_dir.display()
        );
    }
    for sub in ["parts", "logs"] {
        std::fs::create_dir_all(folder.join(sub))
            .with_context(|| format!("--folder: cannot make {}", folder.join(sub).display()))?;
    }
    let folder = std::fs::canonicalize(&folder)?;
    let run = Run {
        script: folder.join("job.sbatch"),
        folder,
        parts: args.parts,
    };
    let script = sbatch_script(args, &run, config, &part_command)?;
    hymas_lab::write_whole(&run.script, script.as_bytes())
        .with_context(|| format!("cannot write {}", run.script.display()))?;
    if args.dry_run {
        say!("{}", script.trim_end());
        tell!(
            "written to {}; submit it with `sbatch {}`, then `hymas merge {}`",
            run.script.display(),
            run.script.display(),
            run.folder.join("parts").display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let job = submit(&run.script, None)?;
    tell!(
        "submitted job {job}: {} parts, files in {}",
        run.parts,
        run.folder.display()
    );
    crate::support::interrupt::catch("poll of the queue");
    if !follow(args, &run, &job)? {
        tell!(
            "stopped following; the job keeps running (scancel {job} stops it): `hymas merge {}` \
             once squeue no longer lists it",
            run.folder.join("parts").display()
        );
        return Ok(crate::support::interrupt::exit_code());
    }
    merge(&[run.folder.join("parts")], &output)
}

/// The part's command (without its outputs) and the merge's outputs, from the trailing
/// command; refuses what cannot be split.
fn split_command(
    command: &[String],
    config: Option<&Path>,
) -> anyhow::Result<(Vec<String>, MergeOutput, u32)> {
    let parsed = Sweepable::try_parse_from(command)
        .map_err(|e| anyhow::anyhow!("the command after --: {}", first_line(&e.to_string())))?;
    let units = match parsed {
        Sweepable::Match(args) => {
            let Some(series) = args.series else {
                bail!(
                    "the command after -- plays one match; a sweep splits a series: add --series N"
                );
            };
            if args.learn {
                bail!(
                    "a learning series cannot be split: each match learns from the shots of \
                     those before it, so they play in order on one machine"
                );
            }
            if args.part.is_some() || args.out.is_some() || args.record.is_some() {
                bail!(
                    "the command after -- names --part, --out or --record; the sweep sets the parts"
                );
            }
            series
        }
        Sweepable::Shoot(ShootCommand::Reproduce(args)) => splittable(&args)?,
        Sweepable::Sweep(GridCommand::Run(args)) => {
            if args.part.is_some() || args.out.is_some() {
                bail!("the command after -- names --part or --out; the sweep sets the parts");
            }
            cell_count(&args.grid, config)?
        }
        Sweepable::Shoot(_) => {
            bail!("the command after --: of `hymas shoot`, a sweep splits `reproduce --seeds LIST`")
        }
    };
    let mut part = Vec::with_capacity(command.len());
    let mut output = MergeOutput::default();
    let mut words = command.iter();
    while let Some(word) = words.next() {
        let (flag, inline) = match word.split_once('=') {
            Some((flag, value)) if flag.starts_with("--") => (flag, Some(value.to_owned())),
            _ => (word.as_str(), None),
        };
        let mut value = || {
            inline
                .clone()
                .or_else(|| words.next().cloned())
                .map(PathBuf::from)
        };
        match flag {
            "--json" => output.json = true,
            "--force" => output.force = true,
            "--figure" => output.figure = value(),
            "--figures" => output.figures = value(),
            "--db" => output.db = value(),
            _ => part.push(word.clone()),
        }
    }
    Ok((part, output, units))
}

fn first_line(text: &str) -> String {
    text.lines()
        .next()
        .unwrap_or("")
        .trim_start_matches("error: ")
        .to_owned()
}

/// A word as the shell reads it literally.
fn quoted(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

/// The job array's script: each task plays its part into the run's folder.
fn sbatch_script(
    args: &SlurmArgs,
    run: &Run,
    config: Option<&Path>,
    part_command: &[String],
) -> anyhow::Result<String> {
    let binary = std::env::current_exe().context("cannot find this hymas binary")?;
    let here = std::env::current_dir()?;
    let mut lines = vec![
        "#!/bin/bash".to_owned(),
        format!(
            "# hymas {}'s series in {} parts (hymas sweep slurm)",
            env!("CARGO_PKG_VERSION"),
            run.parts
        ),
        "#SBATCH --job-name=hymas-sweep".to_owned(),
        format!("#SBATCH --array=1-{}", run.parts),
        format!("#SBATCH --output={}/logs/part-%a.log", run.folder.display()),
        format!("#SBATCH --chdir={}", here.display()),
        "#SBATCH --open-mode=append".to_owned(),
        "#SBATCH --ntasks=1".to_owned(),
        format!("#SBATCH --cpus-per-task={}", args.cpus_per_task),
    ];
    if let Some(partition) = &args.partition {
        lines.push(format!("#SBATCH --partition={partition}"));
    }
    if let Some(time) = &args.time {
        lines.push(format!("#SBATCH --time={time}"));
    }
    lines.push("set -eu".to_owned());
    lines.push(format!(
        "export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-{}}}\"",
        args.cpus_per_task
    ));
    lines.push(format!(
        "echo \"hymas part $SLURM_ARRAY_TASK_ID/{} on node ${{SLURMD_NODENAME:-$(hostname)}}\" >&2",
        run.parts
    ));
    let mut command = vec![quoted(&binary.to_string_lossy())];
    if let Some(config) = config {
        let config = std::fs::canonicalize(config)
            .with_context(|| format!("--config: cannot find {}", config.display()))?;
        command.push("--config".into());
        command.push(quoted(&config.to_string_lossy()));
    }
    command.extend(part_command.iter().map(|w| quoted(w)));
    command.push("--part".into());
    command.push(format!("\"$SLURM_ARRAY_TASK_ID/{}\"", run.parts));
    command.push("--out".into());
    let parts = run.folder.join("parts");
    command.push(format!(
        "{}/part-\"$SLURM_ARRAY_TASK_ID\"{PART_SUFFIX}",
        quoted(&parts.to_string_lossy())
    ));
    lines.push(format!("exec {}", command.join(" ")));
    Ok(lines.join("\n") + "\n")
}

/// Submits `script`, the whole array or only `task`; the job's id.
fn submit(script: &Path, task: Option<u32>) -> anyhow::Result<String> {
    let mut sbatch = Command::new("sbatch");
    sbatch.arg("--parsable");
    if let Some(task) = task {
        sbatch.arg(format!("--array={task}"));
    }
    let output = sbatch.arg(script).output().map_err(|e| {
        anyhow::anyhow!("cannot run sbatch ({e}): is this a Slurm cluster's login node?")
    })?;
    if !output.status.success() {
        bail!(
            "sbatch refused the job: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    let text = String::from_utf8_lossy(&output.stdout);
    // `--parsable` prints the id, and the cluster's name after a `;` on a federation.
    let id = text.trim().split(';').next().unwrap_or("").to_owned();
    if id.is_empty() {
        bail!("sbatch printed no job id");
    }
    Ok(id)
}

/// The array tasks the queue still holds (pending, running, completing), as
/// `(job, task)`, for the jobs `jobs`.
fn queued(jobs: &[&str]) -> anyhow::Result<Vec<(String, u32)>> {
    let output = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i %T", "-j", &jobs.join(",")])
        .output()
        .map_err(|e| anyhow::anyhow!("cannot run squeue: {e}"))?;
    let text = String::from_utf8_lossy(&output.stdout);
    if !output.status.success() {
        let error = String::from_utf8_lossy(&output.stderr);
        // A job gone from the controller's memory is no longer queued.
        if error.contains("Invalid job id") {
            return Ok(Vec::new());
        }
        bail!("squeue failed: {}", error.trim());
    }
    Ok(text
        .lines()
        .filter_map(|line| {
            let (id, _state) = line.split_once(' ')?;
            let (job, task) = id.split_once('_')?;
            Some((job.to_owned(), task.parse().ok()?))
        })
        .collect())
}

/// Follows the run until every part's file is there, submitting again a part whose task
/// left the queue without one; false when Ctrl-C stopped it.
fn follow(args: &SlurmArgs, run: &Run, job: &str) -> anyhow::Result<bool> {
    let bar = indicatif::ProgressBar::new(u64::from(run.parts));
    bar.set_style(
        indicatif::ProgressStyle::with_template("parts [{bar:40}] {pos}/{len} done, {elapsed}")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    // Each part's job and how many times it was submitted.
    let mut jobs: BTreeMap<u32, (String, u32)> =
        (1..=run.parts).map(|k| (k, (job.to_owned(), 1))).collect();
    let poll = Duration::from_secs_f64(args.poll.clamp(0.05, 60.0));
    loop {
        let done = (1..=run.parts)
            .filter(|k| run.part_file(*k).exists())
            .count();
        bar.set_position(done as u64);
        if done == run.parts as usize {
            bar.finish_and_clear();
            return Ok(true);
        }
        if crate::support::interrupt::requested() {
            bar.abandon();
            return Ok(false);
        }
        let ids: Vec<&str> = {
            let mut ids: Vec<&str> = jobs.values().map(|(job, _)| job.as_str()).collect();
            ids.sort_unstable();
            ids.dedup();
            ids
        };
        let live = queued(&ids)?;
        for (part, (part_job, tries)) in &mut jobs {
            let queued = live.iter().any(|(j, t)| j == part_job && t == part);
            if queued || run.part_file(*part).exists() {
                continue;
            }
            if *tries > args.retries {
                bar.abandon();
                bail!(
                    "part {part} ended without its file {} times (see {}); the others are in {}",
                    tries,
                    run.log_file(*part).display(),
                    run.folder.join("parts").display()
                );
            }
            let again = submit(&run.script, Some(*part))?;
            bar.suspend(|| {
                tell!(
                    "part {part} left the queue without its file (see {}): submitted again as \
                     job {again}",
                    run.log_file(*part).display()
                );
            });
            *part_job = again;
            *tries += 1;
        }
        std::thread::sleep(poll);
    }
}
