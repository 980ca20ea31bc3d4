//! `hymas match`: a match between two teams, or a seeded series of them.

use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use clap::Args;
use hymas_lab::Store;
use hymas_sim::Team;
use hymas_team::{
    Failure, GeometricShot, Join, Match, MatchField, MatchReport, MatchSetup, MeanInterval,
    SeriesReport, SeriesWatch, ShotDecision, TeamError, TeamKind, parse_duration,
    play_series_watched,
};

use crate::config::Config;
use crate::league_args::LeagueArgs;
use crate::output::{self, Kind};
use crate::say::say;

/// Flags of `hymas match`.
#[derive(Debug, Args)]
pub struct MatchArgs {
    #[command(flatten)]
    league: LeagueArgs,
    /// Length of the match in minutes (two halves).
    #[arg(long, default_value_t = 5.0)]
    minutes: f64,
    /// Seed of the match (the first of a series).
    #[arg(long, default_value_t = 1, value_parser = crate::number_arg::seed)]
    seed: u64,
    /// Blue's team: hymas or simple.
    #[arg(long, default_value = "hymas")]
    blue: String,
    /// Yellow's team: hymas or simple.
    #[arg(long, default_value = "simple")]
    yellow: String,
    /// A breakdown, TEAM:ROBOT@TIME (robots count from 0), e.g. blue:2@30s; repeatable.
    #[arg(long)]
    fail: Vec<String>,
    /// A robot joining, TEAM@TIME, e.g. blue@60s; repeatable.
    #[arg(long)]
    join: Vec<String>,
    /// Probability that an agent message is lost.
    #[arg(long, default_value_t = 0.0)]
    loss: f64,
    /// Extra delay of agent messages, e.g. 20ms.
    #[arg(long, default_value = "0ms")]
    latency: String,
    /// Vision noise scale (1: the simulator's default noise).
    #[arg(long, default_value_t = 1.0)]
    noise: f64,
    /// Role assignment without hysteresis (switching bonus 0).
    #[arg(long)]
    no_hysteresis: bool,
    /// The attackers' shooting model (from `hymas shoot train`); the geometric rule without.
    #[arg(long, value_name = "MODEL")]
    pub(crate) shot_model: Option<PathBuf>,
    /// Store every committed shot of both sides (what the decision saw, the angle, the
    /// outcome) in the `shots` table of this database, each match in one transaction;
    /// with --learn, also each match of the series, which then resumes from the store.
    #[arg(long, value_name = "FILE")]
    pub(crate) db: Option<PathBuf>,
    /// Write the match as a replay (JSON Lines) to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) record: Option<PathBuf>,
    /// With --series: draw the goal differences as an SVG histogram into FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) figure: Option<PathBuf>,
    /// With --series: blue learns to shoot while it plays ([team.learning] in the config),
    /// the matches in order, each from the shots of those before; it starts from
    /// --shot-model's model or the geometric rule.
    #[arg(long)]
    pub(crate) learn: bool,
    /// With --learn: draw each match's conversion with a moving mean, for the learner and
    /// the frozen arms played on the same seeds, into FILE.svg.
    #[arg(long, value_name = "FILE")]
    pub(crate) learning_figure: Option<PathBuf>,
    /// With --learn: also play this model, frozen, on the same seeds, and compare the
    /// learner with it and with the frozen geometric rule.
    #[arg(long, value_name = "MODEL")]
    pub(crate) compare_model: Option<PathBuf>,
    /// Play N matches with seeds seed..seed+N-1 and report means with 95% intervals.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=10000))]
    series: Option<u32>,
    /// Print JSON.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write --record or --figure even over an input or a file of another kind.
    #[arg(long)]
    pub(crate) force: bool,
}

/// The flag that sets `field`.
fn flag(field: MatchField) -> &'static str {
    match field {
        MatchField::TeamSize => "--team-size",
        MatchField::Minutes => "--minutes",
        MatchField::Loss => "--loss",
        MatchField::Latency => "--latency",
        MatchField::Noise => "--noise",
        MatchField::Failures => "--fail",
        MatchField::Joins => "--join",
        MatchField::Seed => "--seed",
    }
}

/// A team error, with a setup field named by its flag.
pub(crate) fn with_flag(error: TeamError) -> anyhow::Error {
    match error {
        TeamError::Match { field, message } => anyhow::anyhow!("{}: {message}", flag(field)),
        other => other.into(),
    }
}

/// Each of `specs`, parsed, or an error naming `flag`.
fn parse_all<T: std::str::FromStr>(specs: &[String], flag: &str) -> anyhow::Result<Vec<T>>
where
    T::Err: std::error::Error + Send + Sync + 'static,
{
    specs
        .iter()
        .map(|s| s.parse::<T>().with_context(|| flag.to_owned()))
        .collect()
}

/// The files the match reads, which its outputs must not replace.
pub(crate) fn inputs(args: &MatchArgs) -> Vec<(&'static str, &Path)> {
    let models = args.shot_model.iter().map(|path| ("--shot-model", path));
    let compared = args
        .compare_model
        .iter()
        .map(|path| ("--compare-model", path));
    models
        .chain(compared)
        .map(|(flag, path)| (flag, path.as_path()))
        .collect()
}

/// The setup and shooting decision from the flags.
fn setup(args: &MatchArgs, config: &Config) -> anyhow::Result<(MatchSetup, Arc<dyn ShotDecision>)> {
    let (league, team_size) = args.league.resolve(&config.sim);
    let mut setup = MatchSetup::new(league, team_size, args.seed);
    setup.minutes = args.minutes;
    setup.blue = args.blue.parse::<TeamKind>().context("--blue")?;
    setup.yellow = args.yellow.parse::<TeamKind>().context("--yellow")?;
    setup.failures = parse_all::<Failure>(&args.fail, "--fail")?;
    setup.joins = parse_all::<Join>(&args.join, "--join")?;
    setup.loss = args.loss;
    setup.latency = parse_duration(&args.latency).context("--latency")?;
    setup.noise = args.noise;
    setup.hysteresis = !args.no_hysteresis;
    Ok((setup, shot_decision(args.shot_model.as_deref())?))
}

/// The attackers' shooting decision: `--shot-model`'s model, or the geometric rule.
pub(crate) fn shot_decision(
    shot_model: Option<&std::path::Path>,
) -> anyhow::Result<Arc<dyn ShotDecision>> {
    Ok(match shot_model {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("--shot-model: cannot read {}", path.display()))?;
            Arc::new(
                hymas_lab::ShotModel::from_json(&text)
                    .map_err(|e| anyhow::anyhow!("--shot-model {}: {e}", path.display()))?,
            )
        }
        None => Arc::new(GeometricShot),
    })
}

pub fn run(args: MatchArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let (setup, shot) = setup(&args, config)?;
    // Opened first, so that a database that cannot take the shots fails before the play.
    let mut store = args.db.as_deref().map(Store::open).transpose()?;
    if args.learn && args.series.is_none() {
        anyhow::bail!("--learn learns over a series of matches; add --series N");
    }
    if !args.learn && (args.learning_figure.is_some() || args.compare_model.is_some()) {
        anyhow::bail!(
            "--learning-figure and --compare-model go with a learning series; add --series N --learn"
        );
    }
    if let Some(n) = args.series {
        if args.learn {
            return crate::match_learn::run(&args, config, &setup, &shot, n, store.as_mut());
        }
        return series(&args, config, &setup, &shot, n, store.as_mut());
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
    let game = Match::new(&config.sim, &config.team, &setup, shot).map_err(with_flag)?;
    let report = match &args.record {
        Some(path) => record(game, path)?,
        None => game.play()?,
    };
    if let Some(store) = store.as_mut() {
        store_shots(store, &setup, std::slice::from_ref(&report))?;
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_match(&report);
    }
    Ok(ExitCode::SUCCESS)
}

/// Stores both sides' shots of each of `reports`, played from `setup`, a match a
/// transaction.
fn store_shots(
    store: &mut Store,
    setup: &MatchSetup,
    reports: &[MatchReport],
) -> anyhow::Result<()> {
    for report in reports {
        for (side, kind, played) in [
            (Team::Blue, setup.blue, &report.blue),
            (Team::Yellow, setup.yellow, &report.yellow),
        ] {
            store.insert_shots(report.seed, side, &kind.to_string(), &played.shot_records)?;
        }
    }
    Ok(())
}

/// Plays the series with a progress bar, stopping on Ctrl-C after the matches under way.
fn play_with_a_bar(
    config: &Config,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    n: u32,
) -> anyhow::Result<Vec<MatchReport>> {
    crate::interrupt::catch("match");
    let bar = indicatif::ProgressBar::new(u64::from(n));
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "playing [{bar:40}] {pos}/{len} matches, {eta} left",
        )
        .expect("the template is valid")
        .progress_chars("=> "),
    );
    let watch = SeriesWatch {
        played: Some(&|| bar.inc(1)),
        stop: Some(&crate::interrupt::requested),
    };
    let reports = play_series_watched(&config.sim, &config.team, setup, shot, u64::from(n), &watch)
        .map_err(with_flag)?;
    bar.finish_and_clear();
    Ok(reports)
}

/// `--series N`: plays the series and prints (and draws) its summary.
fn series(
    args: &MatchArgs,
    config: &Config,
    setup: &MatchSetup,
    shot: &Arc<dyn ShotDecision>,
    n: u32,
    store: Option<&mut Store>,
) -> anyhow::Result<ExitCode> {
    if args.record.is_some() {
        anyhow::bail!("--record writes one match; leave it out with --series");
    }
    let last_seed = setup.seed.saturating_add(u64::from(n) - 1);
    if last_seed > crate::number_arg::MAX_SEED {
        anyhow::bail!(
            "--series {n} from --seed {} would reach seed {last_seed}, above {}, the largest seed",
            setup.seed,
            crate::number_arg::MAX_SEED
        );
    }
    if let Some(path) = &args.figure {
        output::check_svg("--figure", path, &inputs(args), args.force)?;
    }
    let reports = play_with_a_bar(config, setup, shot, n)?;
    let interrupted = reports.len() < n as usize;
    if reports.is_empty() {
        if args.json {
            say!(
                "{}",
                serde_json::json!({ "interrupted": true, "matches": 0 })
            );
        }
        eprintln!("interrupted before the first match was over: nothing to report");
        return Ok(crate::interrupt::exit_code());
    }
    if let Some(store) = store {
        store_shots(store, setup, &reports)?;
    }
    let series = SeriesReport::of(setup, &reports);
    let seeds = format!(
        "seeds {}..{}",
        setup.seed,
        setup.seed + reports.len() as u64 - 1
    );
    if let Some(path) = &args.figure {
        let gd = series.goal_difference;
        hymas_lab::goal_difference_figure(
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
    if args.json {
        let mut json = serde_json::to_value(&series)?;
        if interrupted && let Some(fields) = json.as_object_mut() {
            fields.insert("interrupted".into(), true.into());
        }
        say!("{}", serde_json::to_string_pretty(&json)?);
    } else {
        print_series(&series, &seeds);
    }
    if interrupted {
        eprintln!(
            "interrupted: {} of {n} matches played ({seeds}), reported above",
            reports.len()
        );
        return Ok(crate::interrupt::exit_code());
    }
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

pub(crate) fn print_series(series: &SeriesReport, seeds: &str) {
    let line = |name: &str, m: MeanInterval| {
        say!("{name:<28} {:>7.3}  [{:.3}, {:.3}]", m.mean, m.low, m.high);
    };
    say!(
        "{} matches, {} (blue) vs {} (yellow), {seeds}",
        series.matches,
        series.blue,
        series.yellow,
    );
    say!("{:<28} {:>7}  95% interval", "", "mean");
    line("goal difference (blue)", series.goal_difference);
    line("blue goals", series.blue_goals);
    line("yellow goals", series.yellow_goals);
    line("blue possession", series.blue_possession);
    line("blue shots", series.blue_shots);
    line("yellow shots", series.yellow_shots);
    line(
        "blue role changes / min",
        series.blue_role_changes_per_minute,
    );
    if let Some(latency) = series.blue_reassignment_latency {
        line("blue reassignment (s)", latency);
    }
    if series.blue_breakdowns > 0 {
        say!(
            "blue breakdowns {}, roles refilled {}",
            series.blue_breakdowns,
            series.blue_roles_refilled
        );
    }
    say!(
        "blue wins {}, draws {}, losses {}",
        series.wins,
        series.draws,
        series.losses
    );
}

fn print_match(report: &MatchReport) {
    say!(
        "{} (blue) {} - {} {} (yellow), {:.0} s, seed {}",
        report.blue.team,
        report.blue.goals,
        report.yellow.goals,
        report.yellow.team,
        report.seconds,
        report.seed
    );
    for (name, side) in [("blue", &report.blue), ("yellow", &report.yellow)] {
        say!(
            "{name:<7} possession {:>5.1}%  shots {:>3}  role changes {:>4} ({:.2}/min)",
            100.0 * side.possession,
            side.shots,
            side.role_changes,
            side.role_changes_per_minute
        );
        for latency in &side.reassignment_latencies {
            say!("        a failed robot's role reassigned after {latency:.3} s");
        }
        for (number, role) in &side.joined {
            say!(
                "        robot {number} joined: {}",
                role.map_or("no role", |r| r.name())
            );
        }
    }
    for (time, team) in &report.goals {
        say!("goal  {time:>7.2} s  {team}");
    }
}
