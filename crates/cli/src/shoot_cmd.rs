//! `hymas shoot ...`: the shooting experiment of Section 4.3 of the paper.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand, ValueEnum};
use hymas_lab::{
    CalibrationTarget, CenterPolicy, ExperimentConfig, GapPolicy, RandomPolicy, Rate, ShotPolicy,
    Split, Store, TrialRecord, calibrate, collect, replay_trial, run_experiment,
};
use indicatif::{ProgressBar, ProgressStyle};

use crate::config::Config;

/// `hymas shoot ...`
#[derive(Debug, Subcommand)]
pub enum ShootCommand {
    /// Step 1 with random angles: the paper's data collection, stored in the database.
    Collect(CollectArgs),
    /// Score a policy on fresh evaluation scenarios.
    Eval(EvalArgs),
    /// Re-run the calibration search for the defenders' top speed and print each step.
    Calibrate(CalibrateArgs),
    /// Re-simulate one stored trial and show its trajectory and events.
    Show(ShowArgs),
}

/// Flags every `shoot` command shares.
#[derive(Debug, Args)]
pub struct DbArgs {
    /// The experiment database (SQLite), created if absent.
    #[arg(long, default_value = "hymas.db")]
    db: PathBuf,
}

/// Flags of `hymas shoot collect`.
#[derive(Debug, Args)]
pub struct CollectArgs {
    /// Trials to play.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    trials: u64,
    /// Run seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    db: DbArgs,
}

/// The policies `eval` can score.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PolicyName {
    /// Uniform over the goal mouth (the paper's baseline).
    Random,
    /// Aim at the goal's centre.
    Center,
    /// Aim at the widest angular gap the defenders cannot reach.
    Gap,
}

/// Flags of `hymas shoot eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Trials to play.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    trials: u64,
    /// The policy to score.
    #[arg(long, value_enum)]
    policy: PolicyName,
    /// Run seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    db: DbArgs,
}

/// Flags of `hymas shoot calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Trials per step.
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(100..=10_000_000))]
    trials: u64,
    /// The success rate to reach, in percent.
    #[arg(long, default_value_t = 59.7)]
    target: f64,
    /// Run seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// Flags of `hymas shoot show`.
#[derive(Debug, Args)]
pub struct ShowArgs {
    /// The experiment's id (see the ids printed by `collect` and `eval`).
    #[arg(long)]
    experiment: i64,
    /// The trial's index in it, from 0.
    #[arg(long)]
    trial: u64,
    /// Print the whole trajectory as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    db: DbArgs,
}

pub fn run(command: ShootCommand, config: &Config) -> anyhow::Result<ExitCode> {
    let experiment = ExperimentConfig {
        sim: config.sim.clone(),
        shoot: config.shoot.clone(),
    };
    match command {
        ShootCommand::Collect(args) => {
            let mut store = Store::open(&args.db.db)?;
            let bar = progress_bar(args.trials, "collecting");
            let outcome = collect(&mut store, &experiment, args.seed, args.trials, &|| {
                bar.inc(1)
            })?;
            bar.finish_and_clear();
            print_rate("collection (random)", outcome.id, &outcome.trials);
        }
        ShootCommand::Eval(args) => {
            let mut store = Store::open(&args.db.db)?;
            let arena = experiment.arena()?;
            let policy: Box<dyn ShotPolicy> = match args.policy {
                PolicyName::Random => Box::new(RandomPolicy),
                PolicyName::Center => Box::new(CenterPolicy),
                PolicyName::Gap => Box::new(GapPolicy::new(&arena)),
            };
            let bar = progress_bar(args.trials, "evaluating");
            let outcome = run_experiment(
                &mut store,
                &experiment,
                &arena,
                "eval",
                Split::Evaluation,
                args.seed,
                args.trials,
                policy.as_ref(),
                None,
                &|| bar.inc(1),
            )?;
            bar.finish_and_clear();
            print_rate(policy.name(), outcome.id, &outcome.trials);
        }
        ShootCommand::Calibrate(args) => {
            if !(args.target.is_finite() && (1.0..=99.0).contains(&args.target)) {
                anyhow::bail!(
                    "--target {} is outside the accepted range 1 to 99 (percent)",
                    args.target
                );
            }
            let target = CalibrationTarget {
                rate: args.target / 100.0,
                trials: args.trials,
                seed: args.seed,
                ..CalibrationTarget::default()
            };
            println!(
                "bisecting shoot.defender_max_wheel_speed for {:.1}% with random angles, {} trials a step",
                args.target, args.trials
            );
            let steps = calibrate(&experiment.sim, &experiment.shoot, &target, &mut |step| {
                println!(
                    "  defenders at {:.4} m/s: {:.2}%",
                    step.defender_max_wheel_speed,
                    step.rate * 100.0
                );
            })?;
            let best = steps.last().expect("calibrate returns its best step last");
            println!(
                "closest: shoot.defender_max_wheel_speed = {:.4} ({:.2}%)",
                best.defender_max_wheel_speed,
                best.rate * 100.0
            );
        }
        ShootCommand::Show(args) => {
            let store = Store::open(&args.db.db)?;
            let (stored, rerun) = replay_trial(&store, args.experiment, args.trial)?;
            if args.json {
                println!("{}", serde_json::to_string_pretty(&rerun)?);
            } else {
                print_trial(&stored, &rerun);
            }
            if (stored.success, stored.reason) != (rerun.success, rerun.reason) {
                anyhow::bail!(
                    "the re-run ended with {} but the database says {}: the trial does not reproduce",
                    rerun.reason.name(),
                    stored.reason.name()
                );
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn progress_bar(total: u64, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} trials, {eta} left")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.set_message(what.to_owned());
    bar
}

fn print_rate(what: &str, id: i64, trials: &[TrialRecord]) {
    let successes = trials.iter().filter(|t| t.success).count() as u64;
    let rate = Rate::new(successes, trials.len() as u64);
    println!(
        "{what}: {}/{} goals, {:.1}% (95% CI {:.1}-{:.1}%), stored as experiment {id}",
        rate.successes,
        rate.trials,
        rate.rate * 100.0,
        rate.ci95_low * 100.0,
        rate.ci95_high * 100.0
    );
}

fn print_trial(stored: &TrialRecord, rerun: &TrialRecord) {
    println!(
        "trial {} ({}): theta_s = {:+.4} rad ({:+.2} deg)",
        stored.index,
        stored.split.name(),
        stored.theta_s,
        stored.theta_s.to_degrees()
    );
    let f = stored.step1;
    println!(
        "  step 1 (seen): d1 = {:.3} m, theta_d1 = {:+.4} rad, d2 = {:.3} m, theta_d2 = {:+.4} rad",
        f.d1, f.theta_d1, f.d2, f.theta_d2
    );
    match stored.step3 {
        Some(f) => println!(
            "  step 3 (true): d1 = {:.3} m, theta_d1 = {:+.4} rad, d2 = {:.3} m, theta_d2 = {:+.4} rad; turns A = {:+.1}, {:+.1} deg",
            f.d1,
            f.theta_d1,
            f.d2,
            f.theta_d2,
            stored.turns[0].to_degrees(),
            stored.turns[1].to_degrees()
        ),
        None => println!("  step 3: the ball never came within the trigger distance"),
    }
    println!(
        "  stored: {} after {:.3} s; re-run: {} after {:.3} s",
        stored.reason.name(),
        stored.duration,
        rerun.reason.name(),
        rerun.duration
    );
    for event in rerun.events.iter().flatten() {
        println!(
            "  event: {}",
            serde_json::to_string(event).unwrap_or_default()
        );
    }
    println!(
        "  {:>6} {:>15} {:>22} {:>22}",
        "t s", "ball", "defender 1", "defender 2"
    );
    for frame in rerun.trace.iter().flatten().step_by(6) {
        println!(
            "  {:>6.3} ({:+.3}, {:+.3}) ({:+.3}, {:+.3}) {:<9} ({:+.3}, {:+.3}) {:<9}",
            frame.time,
            frame.ball[0],
            frame.ball[1],
            frame.defenders[0].x,
            frame.defenders[0].y,
            format!("{:?}", frame.phases[0]).to_lowercase(),
            frame.defenders[1].x,
            frame.defenders[1].y,
            format!("{:?}", frame.phases[1]).to_lowercase()
        );
    }
}
