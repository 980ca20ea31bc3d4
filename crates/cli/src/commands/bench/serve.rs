//! `hymas bench serve`: the server in lockstep, driven over loopback UDP by a Rust client
//! of the wire protocol, beside the same chase in process, 3v3 on the small field and 5v5
//! on the middle one.

use std::process::ExitCode;

use clap::Args;
use hymas_league::bench::{in_process, over_udp};
use hymas_sim::League;
use hymas_sim::bench::chase_realtime_factor;
use serde::Serialize;

use crate::support::say::{say, tell};
use hymas_lab::config::Config;

/// Flags of `hymas bench serve`.
#[derive(Debug, Args)]
pub struct ServeBenchArgs {
    /// Rounds; each workload's median is reported.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    rounds: u32,
    /// Simulated seconds a workload a round.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=3600))]
    seconds: u32,
    /// First of the four loopback ports the server takes (vision, commands, referee,
    /// placements).
    #[arg(long, default_value_t = 34_000, value_parser = clap::value_parser!(u16).range(1024..=65_000))]
    port: u16,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// One team size's medians.
#[derive(Debug, Serialize)]
struct Row {
    team_size: usize,
    league: &'static str,
    world_in_process: f64,
    arena_in_process: f64,
    lockstep_udp: f64,
    round_trip_p50_us: f64,
    round_trip_p99_us: f64,
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

pub fn run(args: &ServeBenchArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let sim = &config.sim;
    let seconds = f64::from(args.seconds);
    let mut rows = Vec::new();
    for (team_size, league, name) in [(3, League::Small, "small"), (5, League::Middle, "middle")] {
        let (mut world, mut arena, mut udp, mut p50, mut p99) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for round in 1..=args.rounds {
            world.push(chase_realtime_factor(sim, league, team_size, seconds)?);
            arena.push(in_process(sim, league, team_size, seconds)?);
            let timing = over_udp(sim, league, team_size, seconds, args.port)?;
            udp.push(timing.realtime_factor);
            p50.push(timing.round_trip_p50_us);
            p99.push(timing.round_trip_p99_us);
            if !args.json {
                tell!(
                    "{team_size}v{team_size} round {round}/{}: world {:.0}x, arena {:.0}x, lockstep UDP {:.0}x",
                    args.rounds,
                    world[world.len() - 1],
                    arena[arena.len() - 1],
                    udp[udp.len() - 1]
                );
            }
        }
        rows.push(Row {
            team_size,
            league: name,
            world_in_process: median(&mut world),
            arena_in_process: median(&mut arena),
            lockstep_udp: median(&mut udp),
            round_trip_p50_us: median(&mut p50),
            round_trip_p99_us: median(&mut p99),
        });
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(ExitCode::SUCCESS);
    }
    say!(
        "chase, one client sending both teams, median of {} rounds of {} simulated s (x real time)",
        args.rounds,
        args.seconds
    );
    say!(
        "| {:<13} | {:>17} | {:>17} | {:>13} | {:>21} |",
        "teams",
        "World in process",
        "Arena in process",
        "lockstep UDP",
        "round trip p50 / p99"
    );
    for r in &rows {
        say!(
            "| {:<13} | {:>16.0}x | {:>16.0}x | {:>12.0}x | {:>9.0} / {:>6.0} µs |",
            format!("{}v{} {}", r.team_size, r.team_size, r.league),
            r.world_in_process,
            r.arena_in_process,
            r.lockstep_udp,
            r.round_trip_p50_us,
            r.round_trip_p99_us
        );
    }
    Ok(ExitCode::SUCCESS)
}
