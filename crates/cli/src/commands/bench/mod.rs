//! `hymas bench sim`, `bench shoot` and `bench match`: the simulator against bare rapier2d,
//! the shooting experiment and a match, timed on this machine; the work is in the crates.

#[cfg(feature = "net")]
pub(crate) mod kill;
pub(crate) mod serve;

use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Subcommand};
use hymas_lab::experiments::{time_collection, time_reproduction};
use hymas_lab::report::median;
use hymas_sim::League;
use hymas_sim::bench::{bare_rapier_realtime_factor, chase_realtime_factor};
use serde::Serialize;

use crate::support::say::{say, tell};
use hymas_lab::config::Config;

/// `hymas bench ...`
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Simulated seconds per wall second on one thread: 3v3 and 5v5 chases, and bare rapier2d.
    Sim(SimBenchArgs),
    /// Wall time of the shooting experiment on every core: 1000 collection trials, and the
    /// whole `shoot reproduce` (without the oracle) into a scratch database.
    Shoot(ShootBenchArgs),
    /// Wall time of a 5-minute 5v5 middle-league match, hymas (blue) against simple
    /// (yellow), on one thread.
    Match(MatchBenchArgs),
    /// `sim serve` in lockstep driven over loopback UDP by a Rust client, 3v3 and 5v5,
    /// beside the same chase in process.
    Serve(crate::commands::bench::serve::ServeBenchArgs),
    /// A robot process of a launched 5v5 match killed (or hung) round after round: how
    /// soon its master marks it lost and hands its role on, p50 and p99.
    #[cfg(feature = "net")]
    Kill(crate::commands::bench::kill::KillBenchArgs),
    /// A robot process of a launched match killed round after round (built with
    /// `--features net`).
    #[cfg(not(feature = "net"))]
    Kill(crate::commands::without_net::WithoutNet),
}

/// Flags of `hymas bench match`.
#[derive(Debug, Args)]
pub struct MatchBenchArgs {
    /// Matches to time (seeds 1..=rounds); the median is reported.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=1000))]
    rounds: u32,
    /// Also time, beside each match, the same seed played by a team that learns while it
    /// plays, from the blue shots of ten matches (seeds 101..110) played first.
    #[arg(long)]
    learning: bool,
    /// Also time, beside each match, the same seed with both sides' attackers shooting by
    /// this model (`hymas shoot train`), as `hymas match --shot-model` does, and report it
    /// against the geometric rule.
    #[arg(long, value_name = "MODEL")]
    shot_model: Option<std::path::PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct MatchBenchReport {
    rounds: u32,
    simulated_seconds: f64,
    median_wall_seconds: f64,
    min_wall_seconds: f64,
    max_wall_seconds: f64,
    realtime_factor: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    learning: Option<LearningBench>,
    #[serde(skip_serializing_if = "Option::is_none")]
    shot_model: Option<ShotModelBench>,
}

impl MatchBenchReport {
    /// The report as text.
    fn say(&self) {
        say!(
            "5-minute 5v5 match, hymas vs simple, one thread, {} rounds: median {:.3} s \
             (min {:.3}, max {:.3}), {:.0}x real time",
            self.rounds,
            self.median_wall_seconds,
            self.min_wall_seconds,
            self.max_wall_seconds,
            self.realtime_factor
        );
        if let Some(l) = &self.learning {
            say!(
                "the same seeds, blue learning from {} shots: median {:.3} s (min {:.3}, max \
                 {:.3}), {} models trained, {} cycles waited for one; paired by seed, {:.2} \
                 times the frozen match (median)",
                l.experience,
                l.median_wall_seconds,
                l.min_wall_seconds,
                l.max_wall_seconds,
                l.model_versions,
                l.waits,
                l.paired_ratio
            );
        }
        if let Some(m) = &self.shot_model {
            say!(
                "the same seeds, both sides shooting by {}: median {:.3} s (min {:.3}, max \
                 {:.3}), {:.2} times the geometric rule's; paired by seed, {:.2} times (median)",
                m.model,
                m.median_wall_seconds,
                m.min_wall_seconds,
                m.max_wall_seconds,
                m.ratio,
                m.paired_ratio
            );
        }
    }
}

/// The matches with a shot model, timed beside the geometric rule's.
#[derive(Serialize)]
struct ShotModelBench {
    model: String,
    median_wall_seconds: f64,
    min_wall_seconds: f64,
    max_wall_seconds: f64,
    /// The median with the model over the median with the geometric rule.
    ratio: f64,
    /// The median over seeds of each seed's time with the model over its time with the
    /// geometric rule, played one after the other: steadier than `ratio` on a busy machine,
    /// and blind to the seeds' spread.
    paired_ratio: f64,
}

/// One 5-minute 5v5 middle-league match of `seed` with `shot`; its wall time and
/// simulated seconds.
fn timed_match(
    config: &Config,
    seed: u64,
    shot: std::sync::Arc<dyn hymas_team::shooting::ShotDecision>,
) -> anyhow::Result<(f64, f64)> {
    let setup = hymas_team::matches::MatchSetup::new(League::Middle, 5, seed);
    let game = hymas_team::matches::Match::new(&config.sim, &config.team, &setup, shot)?;
    let started = Instant::now();
    let report = game.play()?;
    Ok((started.elapsed().as_secs_f64(), report.seconds))
}

/// The median over rounds of `times` over `baseline`, round by round.
fn paired_ratio(times: &[f64], baseline: &[f64]) -> f64 {
    let ratios: Vec<f64> = times.iter().zip(baseline).map(|(t, b)| t / b).collect();
    median(&ratios)
}

/// The least, median and greatest of `times`.
fn spread(times: &[f64]) -> (f64, f64, f64) {
    (
        times.iter().copied().fold(f64::INFINITY, f64::min),
        median(times),
        times.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// The learning team's matches, timed beside the frozen ones.
#[derive(Serialize)]
struct LearningBench {
    /// Shots of experience each learning match started from.
    experience: usize,
    median_wall_seconds: f64,
    min_wall_seconds: f64,
    max_wall_seconds: f64,
    /// Models trained over the rounds, and the cycles that waited for one.
    model_versions: u32,
    waits: u64,
    /// The median over seeds of each seed's learning time over its frozen time.
    paired_ratio: f64,
}

/// The blue shots of the ten matches a learning bench starts from.
fn bench_experience(config: &Config) -> anyhow::Result<Vec<hymas_team::learning::ShotRecord>> {
    let setup = hymas_team::matches::MatchSetup::new(League::Middle, 5, 101);
    let shot: std::sync::Arc<dyn hymas_team::shooting::ShotDecision> =
        std::sync::Arc::new(hymas_team::shooting::GeometricShot);
    let reports = hymas_team::matches::play_series(&config.sim, &config.team, &setup, &shot, 10)?;
    Ok(reports
        .into_iter()
        .flat_map(|r| r.blue.shot_records)
        .collect())
}

/// One learning match of `seed` from `experience`: its wall time, models and waits.
fn learning_round(
    config: &Config,
    seed: u64,
    experience: &[hymas_team::learning::ShotRecord],
) -> anyhow::Result<(f64, u32, u64)> {
    let setup = hymas_team::matches::MatchSetup::new(League::Middle, 5, seed);
    let start = hymas_team::matches::LearningStart {
        experience: experience.to_vec(),
        seed,
        ahead: None,
        attacks: Vec::new(),
    };
    let started = Instant::now();
    let game = hymas_team::matches::Match::learning(
        &config.sim,
        &config.team,
        &setup,
        std::sync::Arc::new(hymas_team::shooting::GeometricShot),
        &start,
    )?;
    let report = game.play()?;
    let wall = started.elapsed().as_secs_f64();
    let tally = report.blue.learning.unwrap_or_default();
    Ok((wall, tally.model_versions, tally.waits))
}

fn match_bench(args: MatchBenchArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let mut times = Vec::new();
    let mut simulated = 0.0;
    let experience = if args.learning {
        bench_experience(config)?
    } else {
        Vec::new()
    };
    let (mut learning_times, mut models, mut waits) = (Vec::new(), 0, 0);
    let model = args
        .shot_model
        .as_deref()
        .map(|path| crate::commands::r#match::args::shot_decision(Some(path)))
        .transpose()?;
    let mut model_times = Vec::new();
    for seed in 1..=u64::from(args.rounds) {
        if args.learning {
            let (wall, versions, waited) = learning_round(config, seed, &experience)?;
            learning_times.push(wall);
            models += versions;
            waits += waited;
        }
        if let Some(model) = &model {
            model_times.push(timed_match(config, seed, std::sync::Arc::clone(model))?.0);
        }
        let geometric = std::sync::Arc::new(hymas_team::shooting::GeometricShot);
        let (wall, seconds) = timed_match(config, seed, geometric)?;
        times.push(wall);
        simulated = seconds;
    }
    let (min, median, max) = spread(&times);
    let shot_model = args.shot_model.as_ref().map(|path| {
        let (min, median_model, max) = spread(&model_times);
        ShotModelBench {
            model: path.display().to_string(),
            median_wall_seconds: median_model,
            min_wall_seconds: min,
            max_wall_seconds: max,
            ratio: median_model / median,
            paired_ratio: paired_ratio(&model_times, &times),
        }
    });
    let report = MatchBenchReport {
        rounds: args.rounds,
        simulated_seconds: simulated,
        median_wall_seconds: median,
        min_wall_seconds: min,
        max_wall_seconds: max,
        realtime_factor: simulated / median,
        learning: args.learning.then(|| {
            let (min, median, max) = spread(&learning_times);
            LearningBench {
                experience: experience.len(),
                median_wall_seconds: median,
                min_wall_seconds: min,
                max_wall_seconds: max,
                model_versions: models,
                waits,
                paired_ratio: paired_ratio(&learning_times, &times),
            }
        }),
        shot_model,
    };
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        report.say();
    }
    Ok(ExitCode::SUCCESS)
}

/// Flags of `hymas bench shoot`.
#[derive(Debug, Args)]
pub struct ShootBenchArgs {
    /// Rounds of the 1000-trial collection; the median is reported.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=1000))]
    rounds: u32,
    /// Rounds of the whole reproduction.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    reproduce_rounds: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct ShootBenchReport {
    threads: usize,
    collect_1000_seconds: f64,
    reproduce_seconds: f64,
}

fn shoot_bench(args: ShootBenchArgs, config: &Config) -> anyhow::Result<ExitCode> {
    let experiment = config.experiment();
    let arena = experiment.arena()?;
    let collect = (0..args.rounds)
        .map(|_| time_collection(&arena, 1000))
        .collect::<Result<Vec<f64>, _>>()?;
    let scratch = std::env::temp_dir().join(format!("hymas-bench-{}", std::process::id()));
    std::fs::create_dir_all(&scratch)?;
    let figures = scratch.join("figures");
    let whole = (0..args.reproduce_rounds)
        .map(|round| {
            let db = scratch.join(format!("bench-{round}.db"));
            time_reproduction(&experiment, &arena, &db, &figures)
        })
        .collect::<Result<Vec<f64>, _>>()?;
    std::fs::remove_dir_all(&scratch)?;
    let report = ShootBenchReport {
        threads: rayon::current_num_threads(),
        collect_1000_seconds: median(&collect),
        reproduce_seconds: median(&whole),
    };
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        say!("shooting experiment on {} threads", report.threads);
        say!(
            "collect 1000 trials (median of {}): {:.3} s",
            args.rounds,
            report.collect_1000_seconds
        );
        say!(
            "shoot reproduce, no oracle (median of {}): {:.2} s",
            args.reproduce_rounds,
            report.reproduce_seconds
        );
    }
    Ok(ExitCode::SUCCESS)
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

// The configuration's path is for the processes `bench kill` starts.
#[cfg_attr(not(feature = "net"), allow(unused_variables))]
pub fn run(
    command: BenchCommand,
    config_path: Option<&std::path::Path>,
    config: &Config,
) -> anyhow::Result<ExitCode> {
    match command {
        BenchCommand::Sim(args) => sim_bench(args, config),
        BenchCommand::Shoot(args) => shoot_bench(args, config),
        BenchCommand::Match(args) => match_bench(args, config),
        BenchCommand::Serve(args) => crate::commands::bench::serve::run(&args, config),
        #[cfg(feature = "net")]
        BenchCommand::Kill(args) => crate::commands::bench::kill::run(&args, config_path),
        #[cfg(not(feature = "net"))]
        BenchCommand::Kill(_) => crate::commands::without_net::refuse("bench kill"),
    }
}

fn sim_bench(args: SimBenchArgs, config: &Config) -> anyhow::Result<ExitCode> {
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
            tell!(
                "round {round}/{}: 3v3 {:.0}x, 5v5 {:.0}x, bare rapier2d 3v3 {:.0}x",
                args.rounds,
                three[three.len() - 1],
                five[five.len() - 1],
                bare[bare.len() - 1]
            );
        }
    }
    let (three, five, bare) = (median(&three), median(&five), median(&bare));
    let report = SimBenchReport {
        physics_hz: sim.physics.control_hz * f64::from(sim.physics.substeps),
        rounds: args.rounds,
        seconds_per_round: args.seconds,
        realtime_factor_3v3: three,
        realtime_factor_5v5: five,
        rapier_only_3v3: bare,
        ratio_to_rapier_3v3: three / bare,
    };
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_sim_bench(&report);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_sim_bench(report: &SimBenchReport) {
    say!(
        "chase on the middle-league field, physics at {} Hz, one thread, median of {} rounds of {} simulated s",
        report.physics_hz,
        report.rounds,
        report.seconds_per_round
    );
    say!("{:<28} {:>14}", "workload", "x real time");
    say!("{:<28} {:>14.0}", "hymas 3v3", report.realtime_factor_3v3);
    say!("{:<28} {:>14.0}", "hymas 5v5", report.realtime_factor_5v5);
    say!(
        "{:<28} {:>14.0}",
        "bare rapier2d 3v3",
        report.rapier_only_3v3
    );
    say!(
        "{:<28} {:>14.2}",
        "hymas / bare rapier2d, 3v3",
        report.ratio_to_rapier_3v3
    );
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_paired_ratio_is_the_median_of_each_rounds_own() {
        // Round by round 2, 3 and 1: the median is 2, where the medians' ratio is 3 / 1.
        let ratio = super::paired_ratio(&[2.0, 3.0, 10.0], &[1.0, 1.0, 10.0]);
        assert_eq!(ratio, 2.0);
    }
}
