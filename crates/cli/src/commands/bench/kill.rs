//! `hymas bench kill`: a robot process killed (or hung) again and again in one launched
//! match, each time restarted a second later; how soon the master marks it lost and hands
//! its role to another robot.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use hymas_net::launch::{Fault, FaultKind, Hosts, LaunchOptions, Percentiles, launch};
use hymas_sim::Team;
use serde::Serialize;

use crate::support::say::{say, tell};

/// Seconds between two faults (the robot restarted halfway).
const ROUND_SECONDS: f64 = 2.0;
/// Seconds before the first fault, for every process to be up and roles handed out.
const WARM_UP_SECONDS: f64 = 4.0;

/// Flags of `hymas bench kill`.
#[derive(Debug, Args)]
pub struct KillBenchArgs {
    /// Faults, each on the next robot but the goalkeeper in turn.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=500))]
    rounds: u32,
    /// Hang the robot (SIGSTOP) rather than kill it: lost after the heartbeat timeout.
    #[arg(long)]
    hang: bool,
    /// Robots in the team (the middle league's field).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u8).range(2..=7))]
    team_size: u8,
    /// Keep the processes' events and output here [default: a temporary folder, removed].
    #[arg(long, value_name = "DIR")]
    keep: Option<PathBuf>,
    /// Plain TCP between the agents [default: mutual TLS and access control, as `hymas
    /// launch`].
    #[arg(long)]
    insecure: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct KillBenchReport {
    fault: &'static str,
    /// `tls` or `insecure`.
    links: &'static str,
    rounds: u32,
    team_size: u8,
    detected: usize,
    reassigned: usize,
    detect_ms: Percentiles,
    reassigned_ms: Percentiles,
    false_losses: usize,
    processes_left: usize,
}

/// The faults: robot 1, 2, …, n-1, 1, … at a round each, each restarted half a round on.
fn schedule(rounds: u32, team_size: u8, hang: bool) -> Vec<Fault> {
    let kind = if hang {
        FaultKind::Stop
    } else {
        FaultKind::Kill
    };
    let mut faults = Vec::new();
    for round in 0..rounds {
        let robot = 1 + (round % u32::from(team_size - 1)) as u8;
        let at_s = WARM_UP_SECONDS + f64::from(round) * ROUND_SECONDS;
        for (kind, at_s) in [
            (kind, at_s),
            (FaultKind::Restart, at_s + ROUND_SECONDS / 2.0),
        ] {
            faults.push(Fault {
                kind,
                team: Team::Blue,
                robot: Some(robot),
                at_s,
            });
        }
    }
    faults
}

pub fn run(args: &KillBenchArgs, config_path: Option<&Path>) -> anyhow::Result<ExitCode> {
    let team_size = usize::from(args.team_size);
    let temp = tempfile::tempdir()?;
    let workdir = args
        .keep
        .clone()
        .unwrap_or_else(|| temp.path().to_path_buf());
    let seconds = WARM_UP_SECONDS + f64::from(args.rounds) * ROUND_SECONDS + 1.0;
    let options = LaunchOptions {
        program: std::env::current_exe()?,
        config: config_path.map(Path::to_path_buf),
        league: hymas_sim::League::Middle,
        team_size,
        seconds,
        seed: 1,
        blue: hymas_team::matches::TeamKind::Hymas,
        yellow: hymas_team::matches::TeamKind::Simple,
        split: false,
        faults: schedule(args.rounds, args.team_size, args.hang),
        workdir,
        hosts: Hosts::default(),
        ports: None,
        insecure: args.insecure,
    };
    if !args.json {
        tell!(
            "{} rounds of {:.0} s: a {}-robot team, {:.0} s in all",
            args.rounds,
            ROUND_SECONDS,
            team_size,
            seconds
        );
    }
    crate::support::interrupt::catch("bench kill");
    let launched = launch(&options, crate::support::interrupt::flag())?;
    let faulted = if args.hang {
        &launched.stops
    } else {
        &launched.kills
    };
    let detect: Vec<f64> = faulted.iter().filter_map(|f| f.detect_ms).collect();
    let reassigned: Vec<f64> = faulted.iter().filter_map(|f| f.reassigned_ms).collect();
    let report = KillBenchReport {
        fault: if args.hang { "hang" } else { "kill" },
        links: if args.insecure { "insecure" } else { "tls" },
        rounds: args.rounds,
        team_size: args.team_size,
        detected: detect.len(),
        reassigned: reassigned.len(),
        detect_ms: Percentiles::of(detect),
        reassigned_ms: Percentiles::of(reassigned),
        false_losses: launched.false_losses,
        processes_left: launched.processes_left,
    };
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let ms = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.1}"));
        say!(
            "{} x{} over {}: lost after p50 {} ms, p99 {} ms ({} of {}); role taken after p50 {} \
             ms, p99 {} ms ({}); {} false losses, {} processes left",
            report.fault,
            report.rounds,
            report.links,
            ms(report.detect_ms.p50),
            ms(report.detect_ms.p99),
            report.detected,
            report.rounds,
            ms(report.reassigned_ms.p50),
            ms(report.reassigned_ms.p99),
            report.reassigned,
            report.false_losses,
            report.processes_left
        );
    }
    Ok(if launched.interrupted {
        crate::support::interrupt::exit_code()
    } else {
        ExitCode::SUCCESS
    })
}
