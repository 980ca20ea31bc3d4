//! `hymas bench sim`: the simulator's speed, side by side with bare rapier2d in one run.

use std::process::ExitCode;

use clap::{Args, Subcommand};
use hymas_sim::League;
use hymas_sim::bench::{bare_rapier_realtime_factor, chase_realtime_factor};
use serde::Serialize;

use crate::config::Config;

/// `hymas bench ...`
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Simulated seconds per wall second on one thread: 3v3 and 5v5 chases, and bare rapier2d.
    Sim(SimBenchArgs),
}

/// Flags of `hymas bench sim`.
#[derive(Debug, Args)]
pub struct SimBenchArgs {
    /// Rounds; each runs the three workloads in turn, and the medians are reported.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=1000))]
    rounds: u32,
    /// Simulated seconds per workload and round.
    #[arg(long, default_value_t = 20)]
    seconds: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct SimBenchReport {
    physics_hz: f64,
    rounds: u32,
    seconds_per_round: u32,
    realtime_factor_3v3: f64,
    realtime_factor_5v5: f64,
    rapier_only_3v3: f64,
    ratio_to_rapier_3v3: f64,
}

pub fn run(command: BenchCommand, config: &Config) -> anyhow::Result<ExitCode> {
    let BenchCommand::Sim(args) = command;
    let sim = &config.sim;
    let seconds = f64::from(args.seconds.max(1));
    let (mut three, mut five, mut bare) = (Vec::new(), Vec::new(), Vec::new());
    // Warm caches and the CPU's clock before timing.
    chase_realtime_factor(sim, League::Middle, 3, 1.0)?;
    for round in 1..=args.rounds {
        three.push(chase_realtime_factor(sim, League::Middle, 3, seconds)?);
        five.push(chase_realtime_factor(sim, League::Middle, 5, seconds)?);
        bare.push(bare_rapier_realtime_factor(sim, League::Middle, 3, seconds));
        if !args.json {
            eprintln!(
                "round {round}/{}: 3v3 {:.0}x, 5v5 {:.0}x, bare rapier2d 3v3 {:.0}x",
                args.rounds,
                three[three.len() - 1],
                five[five.len() - 1],
                bare[bare.len() - 1]
            );
        }
    }
    let report = SimBenchReport {
        physics_hz: sim.physics.control_hz * f64::from(sim.physics.substeps),
        rounds: args.rounds,
        seconds_per_round: args.seconds,
        realtime_factor_3v3: median(&mut three),
        realtime_factor_5v5: median(&mut five),
        rapier_only_3v3: median(&mut bare),
        ratio_to_rapier_3v3: 0.0,
    };
    let report = SimBenchReport {
        ratio_to_rapier_3v3: report.realtime_factor_3v3 / report.rapier_only_3v3,
        ..report
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "chase on the middle-league field, physics at {} Hz, one thread, median of {} rounds of {} simulated s",
            report.physics_hz, report.rounds, report.seconds_per_round
        );
        println!("{:<28} {:>14}", "workload", "x real time");
        println!("{:<28} {:>14.0}", "hymas 3v3", report.realtime_factor_3v3);
        println!("{:<28} {:>14.0}", "hymas 5v5", report.realtime_factor_5v5);
        println!(
            "{:<28} {:>14.0}",
            "bare rapier2d 3v3", report.rapier_only_3v3
        );
        println!(
            "{:<28} {:>14.2}",
            "hymas / bare rapier2d, 3v3", report.ratio_to_rapier_3v3
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    if values.len() % 2 == 1 {
        values[mid]
    } else {
        (values[mid - 1] + values[mid]) / 2.0
    }
}
