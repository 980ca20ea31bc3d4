//! `hymas match`: a match between two teams, or a seeded series of them.

pub(crate) mod args;
pub(crate) mod learn;
pub(crate) mod tables;

use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context, bail};
use hymas_lab::store::{Store, match_settings_key};
use hymas_team::matches::{
    BlueKnowledge, IndexRange, Match, MatchReport, MatchSetup, SeriesReport, play_series_of_blue,
};
use hymas_team::shooting::ShotDecision;
use hymas_watch::Watching;

use crate::commands::r#match::args::{MatchArgs, inputs, setup, with_flag};
use crate::commands::r#match::tables::{print_match, print_series};
use crate::commands::parts::{self, PartOf, PartSpec, SeriesPart};
use crate::support::output::{self, Kind};
use crate::support::say::{say, tell};
use hymas_lab::config::Config;

pub fn run(args: MatchArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let (setup, shot, blue) = setup(&args, config)?;
    // Opened first, so that a database that cannot take the shots fails before the play.
    let mut store = args.db.as_deref().map(Store::open).transpose()?;
    check_flag_pairs(&args)?;
    if let Some(n) = args.series {
        if args.learn {
            return crate::commands::r#match::learn::run(
                &args,
                config,
                &setup,
                &shot,
                n,
                store.as_mut(),
            );
        }
        return series(
            &args,
            config,
            &setup,
            (&shot, blue.as_ref()),
            n,
            store.as_mut(),
        );
    }
    if args.figure.is_some() {
        anyhow::bail!("--figure draws a series; add --series N");
    }
    if let Some(path) = &args.record {
        let inputs = inputs(&args);
        output::check("--record", path, &Kind::Replay, &inputs, args.force)?;
        output::check(
            "--record",
            &partial_path(path),
            &Kind::Replay,
            &inputs,
            args.force,
        )?;
    }
    let game = Match::with_blue(&config.sim, &config.team, &setup, shot, blue.as_ref())
        .map_err(with_flag)?;
    let report = match &args.record {
        Some(path) => record(game, path)?,
        None => game.play()?,
    };
    if let Some(store) = store.as_mut() {
        let settings = settings_key(&args, config, &setup)?;
        store_matches(store, &settings, std::slice::from_ref(&report))?;
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_match(&report);
    }
    Ok(ExitCode::SUCCESS)
}

/// Refuses flags given without the ones they go with.
fn check_flag_pairs(args: &MatchArgs) -> anyhow::Result<()> {
    if args.learn && args.series.is_none() {
        anyhow::bail!("--learn learns over a series of matches; add --series N");
    }
    if args.part.is_some() && args.series.is_none() {
        anyhow::bail!("--part plays a part of a series; add --series N");
    }
    if args.part.is_some() && args.learn {
        anyhow::bail!(
            "--part cannot split a learning series: each match learns from the shots of those \
             before it, so they play in order on one machine"
        );
    }
    if args.out.is_some() && args.part.is_none() {
        anyhow::bail!("--out writes a part of a series; add --part I/K");
    }
    if !args.learn && args.save_knowledge.is_some() {
        anyhow::bail!(
            "--save-knowledge writes what a learning series learned; add --series N --learn"
        );
    }
    if args.compare_window.is_some()
        && (args.learning_figure.is_none() && args.compare_model.is_none())
    {
        anyhow::bail!(
            "--compare-window sizes the comparison with the frozen arms; add --learning-figure FILE or --compare-model MODEL"
        );
    }
    if !args.learn && (args.learning_figure.is_some() || args.compare_model.is_some()) {
        anyhow::bail!(
            "--learning-figure and --compare-model go with a learning series; add --series N --learn"
        );
    }
    Ok(())
}

/// The store's key of the settings of the matches `args` play from `setup`.
fn settings_key(args: &MatchArgs, config: &Config, setup: &MatchSetup) -> anyhow::Result<String> {
    let model =
        match (&args.shot_model, &args.knowledge) {
            (Some(path), _) => Some(std::fs::read(path).map_err(|e| {
                anyhow::anyhow!("--shot-model: cannot read {}: {e}", path.display())
            })?),
            (None, Some(path)) if !args.learn => Some(knowledge_key(path)?),
            (None, _) => None,
        };
    Ok(match_settings_key(config, setup, model.as_deref()))
}

/// What a frozen blue's knowledge in `path` decides by, for the store's key: its model (the
/// same model, the same key as `--shot-model`) and its verdicts on attackers.
fn knowledge_key(path: &Path) -> anyhow::Result<Vec<u8>> {
    let knowledge = crate::commands::r#match::args::read_knowledge(path)?;
    let mut key = match &knowledge.model {
        Some(model) => model.to_json()?.into_bytes(),
        None => Vec::new(),
    };
    if !knowledge.attackers.is_empty() {
        key.extend(b"\nblue's attackers: ");
        key.extend(serde_json::to_vec(&knowledge.attackers)?);
    }
    Ok(key)
}

/// Stores each of `reports` whole (its report and both sides' shots in one transaction),
/// but those stored already with the same seed and settings, which it counts; a failure
/// says which were stored.
fn store_matches(store: &mut Store, settings: &str, reports: &[MatchReport]) -> anyhow::Result<()> {
    let mut skipped = 0;
    for (k, report) in reports.iter().enumerate() {
        match store.insert_match(settings, report) {
            Ok(true) => {}
            Ok(false) => skipped += 1,
            Err(error) => bail!("{error}; {}", stored_until(reports, k)),
        }
    }
    if skipped > 0 {
        tell!(
            "{skipped} of {} matches were in the store already, with the same seeds and \
             settings: not stored again",
            reports.len()
        );
    }
    Ok(())
}

/// What is stored when storing match `k` (from 0) of `reports` failed.
fn stored_until(reports: &[MatchReport], k: usize) -> String {
    let seeds = |count: usize| IndexRange::starting_at(reports[0].seed, count as u64);
    match (k, reports.len()) {
        (_, 1) => format!("the match of seed {} was not stored", reports[0].seed),
        (0, n) => format!("none of the {n} matches was stored (seeds {})", seeds(n)),
        (k, n) => format!(
            "matches {} of {n} stored (seeds {}); {} and later not stored",
            IndexRange::starting_at(1, k as u64),
            seeds(k),
            k + 1
        ),
    }
}

/// Plays the series with a progress bar, stopping on Ctrl-C after the matches under way.
fn play_with_a_bar(
    config: &Config,
    setup: &MatchSetup,
    shot: Shooting<'_>,
    n: u32,
) -> anyhow::Result<Vec<MatchReport>> {
    crate::support::interrupt::catch("match");
    let bar = indicatif::ProgressBar::new(u64::from(n));
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "playing [{bar:40}] {pos}/{len} matches, {eta} left",
        )
        .expect("the template is valid")
        .progress_chars("=> "),
    );
    let watch = Watching {
        done: |_: &MatchReport| bar.inc(1),
        stop: crate::support::interrupt::requested,
    };
    let reports = play_series_of_blue(&config.sim, &config.team, setup, shot, n.into(), &watch)
        .map_err(with_flag)?;
    bar.finish_and_clear();
    Ok(reports)
}

/// `--series N`: plays the series and prints (and draws) its summary; with `--part I/K`,
/// plays that part of it and writes it to `--out`.
/// The attackers' shooting decision, and blue's own knowledge when it plays by some.
type Shooting<'a> = (&'a Arc<dyn ShotDecision>, Option<&'a BlueKnowledge>);

fn series(
    args: &MatchArgs,
    config: &Config,
    setup: &MatchSetup,
    shot: Shooting<'_>,
    n: u32,
    store: Option<&mut Store>,
) -> anyhow::Result<ExitCode> {
    if args.record.is_some() {
        anyhow::bail!("--record writes one match; leave it out with --series");
    }
    let last_seed = setup.seed.saturating_add(u64::from(n) - 1);
    if last_seed > crate::support::number_arg::MAX_SEED {
        anyhow::bail!(
            "--series {n} from --seed {} would reach seed {last_seed}, above {}, the largest seed",
            setup.seed,
            crate::support::number_arg::MAX_SEED
        );
    }
    if let Some(part) = args.part {
        return play_part(args, config, setup, shot, n, part);
    }
    if let Some(path) = &args.figure {
        output::check_svg("--figure", path, &inputs(args), args.force)?;
    }
    let reports = play_with_a_bar(config, setup, shot, n)?;
    let settings = match store {
        Some(store) => Some((store, settings_key(args, config, setup)?)),
        None => None,
    };
    let out = SeriesOutput {
        json: args.json,
        figure: args.figure.as_deref(),
    };
    report_series(&out, setup, &reports, n, settings)
}

/// Where a series' report goes.
pub(crate) struct SeriesOutput<'a> {
    pub json: bool,
    pub figure: Option<&'a Path>,
}

/// Stores, prints and draws the series of `n` matches from `setup` whose first matches
/// `reports` are (fewer than `n` when it was interrupted): what one machine does after its
/// play, and what `hymas merge` does with the parts' matches.
pub(crate) fn report_series(
    out: &SeriesOutput<'_>,
    setup: &MatchSetup,
    reports: &[MatchReport],
    n: u32,
    store: Option<(&mut Store, String)>,
) -> anyhow::Result<ExitCode> {
    let interrupted = reports.len() < n as usize;
    if reports.is_empty() {
        if out.json {
            say!(
                "{}",
                serde_json::json!({ "interrupted": true, "matches": 0 })
            );
        }
        tell!("interrupted before the first match was over: nothing to report");
        return Ok(crate::support::interrupt::exit_code());
    }
    if let Some((store, settings)) = store {
        store_matches(store, &settings, reports)?;
    }
    let series = SeriesReport::of(setup, reports);
    let seeds = format!(
        "seeds {}",
        IndexRange::starting_at(setup.seed, reports.len() as u64)
    );
    if let Some(path) = out.figure {
        let gd = series.goal_difference;
        hymas_lab::report::goal_difference_figure(
            path,
            &format!(
                "{} (blue) vs {} (yellow), {} matches, {seeds}",
                series.blue, series.yellow, series.matches,
            ),
            &reports
                .iter()
                .map(MatchReport::goal_difference)
                .collect::<Vec<_>>(),
            (gd.mean, gd.low, gd.high),
        )?;
    }
    if out.json {
        say!(
            "{}",
            serde_json::to_string_pretty(&series.to_json(interrupted))?
        );
    } else {
        print_series(&series, &seeds);
    }
    if interrupted {
        tell!(
            "interrupted: {} of {n} matches played ({seeds}), reported above",
            reports.len()
        );
        return Ok(crate::support::interrupt::exit_code());
    }
    Ok(ExitCode::SUCCESS)
}

/// `--part I/K --out FILE`: plays the part's matches of the series and writes them whole,
/// for `hymas merge`; nothing is written when it is interrupted.
fn play_part(
    args: &MatchArgs,
    config: &Config,
    setup: &MatchSetup,
    shot: Shooting<'_>,
    n: u32,
    part: PartSpec,
) -> anyhow::Result<ExitCode> {
    let Some(path) = &args.out else {
        anyhow::bail!("--part writes the part's matches to a file: add --out FILE");
    };
    for (flag, given) in [
        ("--db", args.db.is_some()),
        ("--figure", args.figure.is_some()),
    ] {
        if given {
            anyhow::bail!(
                "{flag} goes to `hymas merge`, which stores and draws the whole series; leave \
                 it out of a part"
            );
        }
    }
    if part.count > n {
        anyhow::bail!(
            "--part {}/{}: a series of {n} splits into at most {n} parts",
            part.index,
            part.count
        );
    }
    output::check("--out", path, &Kind::Part, &inputs(args), args.force)?;
    let range = part.range(u64::from(n));
    let mut first = setup.clone();
    first.seed = setup.seed + range.start;
    let count = (range.end - range.start) as u32;
    let reports = play_with_a_bar(config, &first, shot, count)?;
    let seeds = IndexRange::starting_at(first.seed, count.into());
    if reports.len() < count as usize {
        tell!(
            "interrupted: part {}/{} (seeds {seeds}) not written",
            part.index,
            part.count
        );
        return Ok(crate::support::interrupt::exit_code());
    }
    let written = SeriesPart {
        head: PartOf::new("match", settings_key(args, config, setup)?, part),
        series: n,
        seed: setup.seed,
        setup: setup.clone(),
        reports,
    };
    parts::write_part(&written, path)?;
    tell!(
        "part {}/{} of the series of {n}: {count} matches (seeds {seeds}) written to {}",
        part.index,
        part.count,
        path.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Where `--record FILE` writes while the match runs: renamed to FILE at its end.
pub(crate) fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".partial");
    PathBuf::from(name)
}

/// How often the replay reaches the disk while the match runs.
pub(crate) const RECORD_FLUSH: std::time::Duration = std::time::Duration::from_secs(1);

/// Plays `game` to the end, writing every frame to `FILE.partial` in whole lines, flushed
/// every second, and renames it to `path` at the end. A match stopped on the way leaves
/// the `.partial` replay, which opens with every whole frame.
fn record(mut game: Match, path: &Path) -> anyhow::Result<MatchReport> {
    let partial = partial_path(path);
    let shown = partial.display();
    let file = std::fs::File::create(&partial)
        .with_context(|| format!("--record: cannot create {shown}"))?;
    let header = game.replay_header(&format!("hymas {}", env!("CARGO_PKG_VERSION")));
    let mut writer = hymas_sim::ReplayWriter::new(BufWriter::new(file), &header)
        .with_context(|| format!("--record {shown}"))?;
    let mut flushed = std::time::Instant::now();
    while !game.is_over() {
        if let Some(frame) = game.step(true)? {
            writer
                .frame(&frame)
                .with_context(|| format!("--record {shown}"))?;
            if flushed.elapsed() >= RECORD_FLUSH {
                writer
                    .flush()
                    .with_context(|| format!("--record {shown}"))?;
                flushed = std::time::Instant::now();
            }
        }
    }
    let file = writer
        .finish()
        .with_context(|| format!("--record {shown}"))?
        .into_inner()
        .map_err(|e| anyhow::anyhow!("--record {shown}: {}", e.error()))?;
    file.sync_all()
        .with_context(|| format!("--record {shown}"))?;
    std::fs::rename(&partial, path)
        .with_context(|| format!("--record: cannot rename {shown} to {}", path.display()))?;
    Ok(game.report())
}
