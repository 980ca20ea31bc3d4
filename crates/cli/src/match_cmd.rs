//! `hymas match`: a match between two teams, or a seeded series of them.

use std::io::BufWriter;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use clap::Args;
use hymas_team::{
    Failure, GeometricShot, Join, Match, MatchReport, MatchSetup, MeanInterval, ShotDecision,
    TeamKind, parse_duration,
};
use rayon::prelude::*;
use serde::Serialize;

use crate::config::Config;
use crate::league_args::LeagueArgs;

/// Flags of `hymas match`.
#[derive(Debug, Args)]
pub struct MatchArgs {
    #[command(flatten)]
    league: LeagueArgs,
    /// Length of the match in minutes (two halves).
    #[arg(long, default_value_t = 5.0)]
    minutes: f64,
    /// Seed of the match (the first of a series).
    #[arg(long, default_value_t = 1)]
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
    shot_model: Option<PathBuf>,
    /// Write the match as a replay (JSON Lines) to FILE.
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
    /// With --series: draw the goal differences as an SVG histogram into FILE.
    #[arg(long, value_name = "FILE")]
    figure: Option<PathBuf>,
    /// Play N matches with seeds seed..seed+N-1 and report means with 95% intervals.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=10000))]
    series: Option<u32>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// The setup and shooting decision from the flags.
pub fn setup(
    args: &MatchArgs,
    config: &Config,
) -> anyhow::Result<(MatchSetup, Arc<dyn ShotDecision>)> {
    let (league, team_size) = args.league.resolve(&config.sim);
    let mut setup = MatchSetup::new(league, team_size, args.seed);
    setup.minutes = args.minutes;
    setup.blue = args.blue.parse::<TeamKind>().context("--blue")?;
    setup.yellow = args.yellow.parse::<TeamKind>().context("--yellow")?;
    setup.failures = args
        .fail
        .iter()
        .map(|s| s.parse::<Failure>())
        .collect::<Result<_, _>>()?;
    setup.joins = args
        .join
        .iter()
        .map(|s| s.parse::<Join>())
        .collect::<Result<_, _>>()?;
    setup.loss = args.loss;
    setup.latency = parse_duration(&args.latency, "--latency")?;
    setup.noise = args.noise;
    setup.hysteresis = !args.no_hysteresis;
    let shot: Arc<dyn ShotDecision> = match &args.shot_model {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("--shot-model: cannot read {}", path.display()))?;
            Arc::new(
                hymas_lab::ShotModel::from_json(&text)
                    .map_err(|e| anyhow::anyhow!("--shot-model {}: {e}", path.display()))?,
            )
        }
        None => Arc::new(GeometricShot),
    };
    Ok((setup, shot))
}

#[derive(Serialize)]
struct SeriesReport {
    matches: usize,
    blue: String,
    yellow: String,
    goal_difference: MeanInterval,
    blue_goals: MeanInterval,
    yellow_goals: MeanInterval,
    blue_possession: MeanInterval,
    blue_shots: MeanInterval,
    yellow_shots: MeanInterval,
    blue_role_changes_per_minute: MeanInterval,
    /// Seconds from a blue robot's breakdown until another robot held its role, over every
    /// breakdown of the series whose role was refilled (absent without `--fail blue:...`).
    blue_reassignment_latency: Option<MeanInterval>,
    /// Blue breakdowns scheduled within the matches, and how many had their role refilled.
    blue_breakdowns: usize,
    blue_roles_refilled: usize,
    wins: usize,
    draws: usize,
    losses: usize,
}

pub fn run(args: MatchArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let (setup, shot) = setup(&args, config)?;
    if let Some(n) = args.series {
        if args.record.is_some() {
            anyhow::bail!("--record writes one match; leave it out with --series");
        }
        if let Some(path) = &args.figure
            && path.extension().is_none_or(|e| e != "svg")
        {
            anyhow::bail!(
                "--figure {}: the figure is SVG; name a .svg file",
                path.display()
            );
        }
        let reports: Vec<MatchReport> = (0..u64::from(n))
            .into_par_iter()
            .map(|k| {
                let mut s = setup.clone();
                s.seed = setup.seed + k;
                Match::new(&config.sim, &config.team, &s, shot.clone())?.play()
            })
            .collect::<Result<_, _>>()?;
        let of = |f: &dyn Fn(&MatchReport) -> f64| {
            MeanInterval::of(&reports.iter().map(f).collect::<Vec<_>>())
        };
        let latencies: Vec<f64> = reports
            .iter()
            .flat_map(|r| r.blue.reassignment_latencies.iter().copied())
            .collect();
        let minutes = setup.minutes * 60.0;
        let breakdowns = setup
            .failures
            .iter()
            .filter(|f| f.team == hymas_sim::Team::Blue && f.at < minutes)
            .count()
            * reports.len();
        let series = SeriesReport {
            matches: reports.len(),
            blue: setup.blue.to_string(),
            yellow: setup.yellow.to_string(),
            goal_difference: of(&|r| r.goal_difference() as f64),
            blue_goals: of(&|r| f64::from(r.blue.goals)),
            yellow_goals: of(&|r| f64::from(r.yellow.goals)),
            blue_possession: of(&|r| r.blue.possession),
            blue_shots: of(&|r| f64::from(r.blue.shots)),
            yellow_shots: of(&|r| f64::from(r.yellow.shots)),
            blue_role_changes_per_minute: of(&|r| r.blue.role_changes_per_minute),
            blue_reassignment_latency: (!latencies.is_empty())
                .then(|| MeanInterval::of(&latencies)),
            blue_breakdowns: breakdowns,
            blue_roles_refilled: latencies.len(),
            wins: reports.iter().filter(|r| r.goal_difference() > 0).count(),
            draws: reports.iter().filter(|r| r.goal_difference() == 0).count(),
            losses: reports.iter().filter(|r| r.goal_difference() < 0).count(),
        };
        if let Some(path) = &args.figure {
            let gd = series.goal_difference;
            hymas_lab::goal_difference_figure(
                path,
                &format!(
                    "{} (blue) vs {} (yellow), {} matches, seeds {}..{}",
                    series.blue,
                    series.yellow,
                    series.matches,
                    setup.seed,
                    setup.seed + u64::from(n) - 1
                ),
                &reports
                    .iter()
                    .map(MatchReport::goal_difference)
                    .collect::<Vec<_>>(),
                (gd.mean, gd.low, gd.high),
            )?;
        }
        if args.json {
            println!("{}", serde_json::to_string_pretty(&series)?);
        } else {
            let line = |name: &str, m: MeanInterval| {
                println!("{name:<28} {:>7.3}  [{:.3}, {:.3}]", m.mean, m.low, m.high);
            };
            println!(
                "{} matches, {} (blue) vs {} (yellow), seeds {}..{}",
                series.matches,
                series.blue,
                series.yellow,
                setup.seed,
                setup.seed + u64::from(n) - 1
            );
            println!("{:<28} {:>7}  95% interval", "", "mean");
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
                println!(
                    "blue breakdowns {}, roles refilled {}",
                    series.blue_breakdowns, series.blue_roles_refilled
                );
            }
            println!(
                "blue wins {}, draws {}, losses {}",
                series.wins, series.draws, series.losses
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    if args.figure.is_some() {
        anyhow::bail!("--figure draws a series; add --series N");
    }
    let mut game = Match::new(&config.sim, &config.team, &setup, shot)?;
    let report = if let Some(path) = &args.record {
        let file = std::fs::File::create(path)
            .with_context(|| format!("--record: cannot create {}", path.display()))?;
        let header = game.replay_header(&format!("hymas {}", env!("CARGO_PKG_VERSION")));
        let mut writer = hymas_sim::ReplayWriter::new(BufWriter::new(file), &header)
            .with_context(|| format!("--record {}", path.display()))?;
        while !game.is_over() {
            if let Some(frame) = game.step(true)? {
                writer
                    .frame(&frame)
                    .with_context(|| format!("--record {}", path.display()))?;
            }
        }
        writer
            .finish()
            .with_context(|| format!("--record {}", path.display()))?;
        game.report()
    } else {
        game.play()?
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{} (blue) {} - {} {} (yellow), {:.0} s, seed {}",
        report.blue.team,
        report.blue.goals,
        report.yellow.goals,
        report.yellow.team,
        report.seconds,
        report.seed
    );
    for (name, side) in [("blue", &report.blue), ("yellow", &report.yellow)] {
        println!(
            "{name:<7} possession {:>5.1}%  shots {:>3}  role changes {:>4} ({:.2}/min)",
            100.0 * side.possession,
            side.shots,
            side.role_changes,
            side.role_changes_per_minute
        );
        for latency in &side.reassignment_latencies {
            println!("        a failed robot's role reassigned after {latency:.3} s");
        }
        for (number, role) in &side.joined {
            println!(
                "        robot {number} joined: {}",
                role.as_deref().unwrap_or("no role")
            );
        }
    }
    for (time, team) in &report.goals {
        println!("goal  {time:>7.2} s  {team}");
    }
    Ok(ExitCode::SUCCESS)
}
