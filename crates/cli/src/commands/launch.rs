//! `hymas launch`: a match with every agent in a process of its own over zenoh, faults
//! injected on schedule. Parsing and printing only; the launcher is in `hymas-net`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use hymas_net::launch::{Fault, FaultKind, Hosts, LaunchOptions, LaunchReport, launch};
use hymas_sim::League;
use hymas_team::matches::{Failure, Join, TeamKind};

use crate::support::choice::{PLAYED_BY_HYMAS, choice, choice_of, text_form};
use crate::support::league_args::team_size;
use crate::support::number_arg::number_in;
use crate::support::say::say;
use hymas_lab::config::Config;

/// Flags of `hymas launch`.
#[derive(Debug, Args)]
pub struct LaunchArgs {
    /// The field.
    #[arg(long, default_value = "small", value_parser = choice::<League>())]
    league: League,
    /// Robots a side [default: 3 on the small field, 5 on the middle one].
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=7))]
    team_size: Option<u8>,
    /// Wall seconds to play.
    #[arg(long, default_value_t = 60.0, value_parser = number_in(1.0, 3600.0))]
    seconds: f64,
    /// The world's seed (a run on the wall clock does not repeat all the same).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Who plays blue.
    #[arg(long, default_value = "hymas", value_parser = choice_of(&PLAYED_BY_HYMAS))]
    blue: TeamKind,
    /// Who plays yellow.
    #[arg(long, default_value = "simple", value_parser = choice_of(&PLAYED_BY_HYMAS))]
    yellow: TeamKind,
    /// One process per agent (reasoning and actuator apart) rather than per robot.
    #[arg(long)]
    split: bool,
    /// SIGKILL a robot's processes: TEAM:ROBOT@TIME, like blue:2@20s (repeatable).
    #[arg(long, value_name = "TEAM:ROBOT@TIME", value_parser = text_form::<Failure>)]
    kill: Vec<Failure>,
    /// SIGSTOP a robot's processes (a robot that hangs): TEAM:ROBOT@TIME (repeatable).
    #[arg(long, value_name = "TEAM:ROBOT@TIME", value_parser = text_form::<Failure>)]
    stop: Vec<Failure>,
    /// Start a new process for a robot, which asks to join: TEAM:ROBOT@TIME (repeatable).
    #[arg(long, value_name = "TEAM:ROBOT@TIME", value_parser = text_form::<Failure>)]
    restart: Vec<Failure>,
    /// SIGKILL a team's master: TEAM@TIME, like blue@40s (repeatable).
    #[arg(long, value_name = "TEAM@TIME", value_parser = text_form::<Join>)]
    kill_master: Vec<Join>,
    /// Start a new master for a team: TEAM@TIME (repeatable).
    #[arg(long, value_name = "TEAM@TIME", value_parser = text_form::<Join>)]
    restart_master: Vec<Join>,
    /// Keep the processes' events and output in this new or empty folder [default: a
    /// temporary folder, removed].
    #[arg(long, value_name = "DIR")]
    keep: Option<PathBuf>,
    /// Plain TCP between the agents, no certificates: any process that reaches them can
    /// read and forge their messages [default: a fresh authority and certificates per team
    /// for this run, mutual TLS and access control on every link].
    #[arg(long)]
    insecure: bool,
    /// Print a JSON report at the end.
    #[arg(long)]
    json: bool,
}

pub fn run(
    args: &LaunchArgs,
    config_path: Option<&std::path::Path>,
    config: &Config,
) -> anyhow::Result<ExitCode> {
    let league = args.league;
    let team_size = team_size(&config.sim, league, args.team_size);
    let mut faults = Vec::new();
    for (kind, robots) in [
        (FaultKind::Kill, &args.kill),
        (FaultKind::Stop, &args.stop),
        (FaultKind::Restart, &args.restart),
    ] {
        faults.extend(robots.iter().map(|&at| Fault::robot(kind, at)));
    }
    for (kind, masters) in [
        (FaultKind::KillMaster, &args.kill_master),
        (FaultKind::RestartMaster, &args.restart_master),
    ] {
        faults.extend(masters.iter().map(|&at| Fault::master(kind, at)));
    }
    let temp = tempfile::tempdir()?;
    let workdir = args
        .keep
        .clone()
        .unwrap_or_else(|| temp.path().to_path_buf());
    let options = LaunchOptions {
        program: std::env::current_exe()?,
        config: config_path.map(std::path::Path::to_path_buf),
        league: args.league,
        team_size,
        seconds: args.seconds,
        seed: args.seed,
        blue: args.blue,
        yellow: args.yellow,
        split: args.split,
        faults,
        workdir,
        hosts: Hosts::default(),
        ports: None,
        insecure: args.insecure,
    };
    crate::support::interrupt::catch("launch");
    let report = launch(&options, crate::support::interrupt::flag())?;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_summary(&report);
    }
    Ok(if report.interrupted {
        crate::support::interrupt::exit_code()
    } else {
        ExitCode::SUCCESS
    })
}

fn ms(value: Option<f64>) -> String {
    value.map_or_else(|| "never".to_owned(), |v| format!("{v:.0} ms"))
}

fn print_summary(report: &LaunchReport) {
    say!(
        "blue {} - {} yellow after {:.1} s",
        report.score.blue,
        report.score.yellow,
        report.seconds
    );
    for (what, list) in [("killed", &report.kills), ("hung", &report.stops)] {
        for f in list {
            say!(
                "{} {what} at {:.1} s: lost after {}, its role ({}) taken after {}",
                f.robot,
                f.at_s,
                ms(f.detect_ms),
                f.role.as_deref().unwrap_or("none"),
                ms(f.reassigned_ms)
            );
        }
    }
    for r in &report.master_restart {
        say!(
            "{} master restarted at {:.1} s: every robot had a role after {}",
            r.team,
            r.at_s,
            ms(r.all_roles_ms)
        );
    }
    for loss in report
        .losses
        .iter()
        .filter(|l| !l.reason.contains("process gone"))
    {
        say!(
            "{} lost at {:.1} s ({}); back after {}",
            loss.robot,
            loss.at_s,
            loss.reason,
            ms(loss.back_after_ms)
        );
    }
    for p in &report.usage {
        say!(
            "{:<20} peak {:>6.1} MiB, {:>5.1}% of a core",
            p.process,
            p.peak_rss_mib,
            p.cpu_percent
        );
    }
    let misses: u64 = report.deadline_misses.values().sum();
    say!(
        "round trip master-robot p50 {} p99 {}; {} deadlines missed; {} false losses; {} processes left",
        ms(report.round_trip_ms.p50),
        ms(report.round_trip_ms.p99),
        misses,
        report.false_losses,
        report.processes_left
    );
}
