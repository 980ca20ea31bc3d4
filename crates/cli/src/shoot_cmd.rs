//! `hymas shoot ...`: the shooting experiment of Section 4.3 of the paper.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, Subcommand};
use hymas_lab::experiments::{
    CalibrationTarget, EvalRequest, ExperimentConfig, LearnOptions, Outcome, Progress,
    ReproduceOptions, ReproduceReport, TrainRequest, Trained, VariantsOptions, calibrate,
    check_replay, collect, evaluate, learn, paper_variants, replay_trial, reproduce, train,
};
use hymas_lab::policies::PolicyKind;
use hymas_lab::protocol::{Split, TrialRecord};
use hymas_lab::report::{FIGURE_FILES, learning_figure, write_figures};
use hymas_lab::store::Store;
use hymas_lab::{LabError, Watch};
use hymas_team::learning::Exploration;
use hymas_team::shooting::{ModelKind, PaperVariant, ShotModel};
use indicatif::{ProgressBar, ProgressStyle};

use crate::config::Config;
use crate::interrupt;
use crate::number_arg::number_in;
use crate::output::{self, Kind};
use crate::say::say;

/// `hymas shoot ...`
#[derive(Debug, Subcommand)]
pub enum ShootCommand {
    /// Step 1 with random angles: the paper's data collection, stored in the database.
    Collect(CollectArgs),
    /// Train rbf-paper or rbf-success on the newest collection in the database.
    Train(TrainArgs),
    /// Score a policy on fresh evaluation scenarios.
    Eval(EvalArgs),
    /// Everything: collect, train, evaluate every policy, print the paper's table, draw
    /// the figures.
    Reproduce(ReproduceArgs),
    /// The paper's regression with one open choice changed at a time (`--variant`), each
    /// scored on the same evaluation scenarios: why rbf-paper lands short of 74.7%.
    Variants(VariantsArgs),
    /// Learn while shooting: from no data, the geometric rule and exploration, retraining
    /// rbf-success on the learner's own shots; then scored beside offline rbf-success.
    Learn(LearnArgs),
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
    #[arg(long, default_value_t = 1, value_parser = crate::number_arg::seed)]
    seed: u64,
    #[command(flatten)]
    db: DbArgs,
}

/// The policies `eval` can score (the oracle is a bound that `reproduce --oracle` runs).
const EVAL_POLICIES: [PolicyKind; 5] = [
    PolicyKind::Random,
    PolicyKind::Center,
    PolicyKind::Gap,
    PolicyKind::RbfPaper,
    PolicyKind::RbfSuccess,
];

/// The policies `train` can fit.
const LEARNED_POLICIES: [PolicyKind; 2] = [PolicyKind::RbfPaper, PolicyKind::RbfSuccess];

/// A `--policy` value: one of `kinds`, each listed with what it does in `--help`.
fn policy_parser(kinds: &'static [PolicyKind]) -> impl TypedValueParser<Value = PolicyKind> {
    let values = kinds
        .iter()
        .map(|kind| PossibleValue::new(kind.name()).help(kind.description()));
    PossibleValuesParser::new(values).map(|name| {
        name.parse::<PolicyKind>()
            .expect("a possible value names a policy")
    })
}

/// `--policy` of `train`: a learned policy, as its model.
fn model_parser() -> impl TypedValueParser<Value = ModelKind> {
    policy_parser(&LEARNED_POLICIES).map(|kind| kind.model().expect("a learned policy has a model"))
}

/// A `--paper-variant` or `--variant` value, each listed with what it changes in `--help`.
fn variant_parser() -> impl TypedValueParser<Value = PaperVariant> {
    let values = PaperVariant::ALL
        .iter()
        .map(|variant| PossibleValue::new(variant.name()).help(variant.description()));
    PossibleValuesParser::new(values).map(|name| {
        name.parse::<PaperVariant>()
            .expect("a possible value names a variant")
    })
}

/// Flags of `hymas shoot train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// The model to train.
    #[arg(long, value_parser = model_parser())]
    policy: ModelKind,
    /// Where to write the model (JSON).
    #[arg(long, value_name = "MODEL.json")]
    out: PathBuf,
    /// The collection experiment to learn from [default: the newest].
    #[arg(long)]
    experiment: Option<i64>,
    /// Write --out even over the database or a file that is not a model.
    #[arg(long)]
    force: bool,
    /// Seed of k-means and the cross-validation folds.
    #[arg(long, default_value_t = 1, value_parser = crate::number_arg::seed)]
    seed: u64,
    /// How rbf-paper learns (see `hymas shoot variants`).
    #[arg(long, default_value = "paper", value_parser = variant_parser())]
    paper_variant: PaperVariant,
    #[command(flatten)]
    db: DbArgs,
}

/// Flags of `hymas shoot variants`.
#[derive(Debug, Args)]
pub struct VariantsArgs {
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::number_arg::seed)]
    seed: u64,
    /// A variant to score, repeatable [default: every one]; `paper` is always scored.
    #[arg(long = "variant", value_parser = variant_parser())]
    variants: Vec<PaperVariant>,
    /// Collection trials (the paper's 1000).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(20..=10_000_000))]
    collect_trials: u64,
    /// Trials each variant is scored on.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    eval_trials: u64,
    /// Score on fresh scenarios (evaluation) or on the collection's own, the first
    /// --collect-trials of which the networks learned from (collection).
    #[arg(long, default_value = "evaluation", value_parser = scenarios_parser())]
    scenarios: Split,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    db: DbArgs,
}

/// Flags of `hymas shoot learn`.
#[derive(Debug, Args)]
pub struct LearnArgs {
    /// Collection scenarios the learner plays, in order.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(20..=1_000_000))]
    trials: u64,
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::number_arg::seed)]
    seed: u64,
    /// Shots between retrainings, and the window of the learning curve.
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(20..=1_000_000))]
    retrain_every: u64,
    /// Probability of a random angle at the first shot ...
    #[arg(long, default_value_t = 1.0, value_parser = number_in(0.0, 1.0))]
    explore_start: f64,
    /// ... halving every this many shots ...
    #[arg(long, default_value_t = 500.0, value_parser = number_in(1.0, 1e9))]
    explore_half_life: f64,
    /// ... down to this floor.
    #[arg(long, default_value_t = 0.1, value_parser = number_in(0.0, 1.0))]
    explore_floor: f64,
    /// Evaluation scenarios the learner and offline rbf-success are scored on.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    eval_trials: u64,
    /// Random-angle trials offline rbf-success learns from (the paper's 1000).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(20..=10_000_000))]
    offline_trials: u64,
    /// Draw the learning curve as SVG into FILE.
    #[arg(long, value_name = "FILE.svg")]
    figure: Option<PathBuf>,
    /// Write --figure even over a file that is not SVG.
    #[arg(long)]
    force: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    db: DbArgs,
}

/// A `--scenarios` value: the evaluation or the collection split.
fn scenarios_parser() -> impl TypedValueParser<Value = Split> {
    PossibleValuesParser::new(["evaluation", "collection"]).map(|name| match name.as_str() {
        "collection" => Split::Collection,
        _ => Split::Evaluation,
    })
}

/// Flags of `hymas shoot reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::number_arg::seed)]
    seed: u64,
    /// Also run the oracle (32 candidate angles on every evaluation scenario).
    #[arg(long)]
    oracle: bool,
    /// Collection trials (the paper's 1000).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(20..=10_000_000))]
    collect_trials: u64,
    /// Evaluation trials per policy.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    eval_trials: u64,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// Where to write the figures (SVG).
    #[arg(long, default_value = "hymas-figures")]
    figures: PathBuf,
    /// Write the figures even over files there that are not SVG.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    db: DbArgs,
}

/// Flags of `hymas shoot eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Trials to play.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    trials: u64,
    /// The policy to score.
    #[arg(long, value_parser = policy_parser(&EVAL_POLICIES))]
    policy: PolicyKind,
    /// The model file of rbf-paper or rbf-success (from `hymas shoot train`).
    #[arg(long, value_name = "MODEL.json")]
    model: Option<PathBuf>,
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::number_arg::seed)]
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
    /// The success rate to reach, in percent (1 to 99).
    #[arg(long, default_value_t = 59.7, value_parser = number_in(1.0, 99.0))]
    target: f64,
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::number_arg::seed)]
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
    let experiment = config.experiment();
    let long = matches!(
        command,
        ShootCommand::Collect(_)
            | ShootCommand::Eval(_)
            | ShootCommand::Reproduce(_)
            | ShootCommand::Variants(_)
            | ShootCommand::Learn(_)
            | ShootCommand::Calibrate(_)
    );
    if long {
        interrupt::catch("trial");
    }
    let json = match &command {
        ShootCommand::Reproduce(args) => args.json,
        ShootCommand::Variants(args) => args.json,
        ShootCommand::Learn(args) => args.json,
        _ => false,
    };
    let stores = !matches!(&command, ShootCommand::Calibrate(_));
    let done = match command {
        ShootCommand::Collect(args) => collect_trials(&args, &experiment),
        ShootCommand::Eval(args) => evaluate_policy(&args, &experiment),
        ShootCommand::Train(args) => train_model(&args),
        ShootCommand::Reproduce(args) => reproduce_paper(&args, &experiment),
        ShootCommand::Variants(args) => score_variants(&args, &experiment),
        ShootCommand::Learn(args) => learn_while_shooting(&args, &experiment),
        ShootCommand::Calibrate(args) => calibrate_defenders(&args, &experiment),
        ShootCommand::Show(args) => show_trial(&args),
    };
    match done {
        Err(error) if matches!(error.downcast_ref(), Some(LabError::Interrupted)) => {
            if json {
                say!("{}", serde_json::json!({ "interrupted": true }));
            }
            if stores {
                eprintln!(
                    "interrupted: every experiment finished before Ctrl-C is stored; the one \
                     under way was not (an experiment is stored whole)"
                );
            } else {
                eprintln!("interrupted: the steps above were measured; the one under way was not");
            }
            Ok(interrupt::exit_code())
        }
        Err(error) => Err(error),
        Ok(()) => Ok(ExitCode::SUCCESS),
    }
}

/// A progress bar that also passes on Ctrl-C.
struct BarWatch<'a>(&'a ProgressBar);

impl Watch for BarWatch<'_> {
    fn tick(&self) {
        self.0.inc(1);
    }
    fn stopped(&self) -> bool {
        interrupt::requested()
    }
}

fn collect_trials(args: &CollectArgs, experiment: &ExperimentConfig) -> anyhow::Result<()> {
    let mut store = Store::open(&args.db.db)?;
    let bar = progress_bar(args.trials, "collecting");
    let outcome = collect(
        &mut store,
        experiment,
        args.seed,
        args.trials,
        &BarWatch(&bar),
    )?;
    bar.finish_and_clear();
    print_rate("collection (random)", &outcome);
    Ok(())
}

fn evaluate_policy(args: &EvalArgs, experiment: &ExperimentConfig) -> anyhow::Result<()> {
    let mut store = Store::open(&args.db.db)?;
    let model = args.model.as_deref().map(load_model).transpose()?;
    let request = EvalRequest {
        policy: args.policy,
        model,
        seed: args.seed,
        trials: args.trials,
    };
    let bar = progress_bar(args.trials, "evaluating");
    let outcome = evaluate(&mut store, experiment, request, &BarWatch(&bar)).map_err(|error| {
        // The library names the policies; say which flags to change.
        match (error, &args.model) {
            (LabError::MissingModel { policy }, _) => anyhow::anyhow!(
                "--policy {policy} needs --model MODEL.json (see `hymas shoot train`)"
            ),
            (LabError::WrongModel { found, wanted }, Some(path)) => {
                anyhow::anyhow!("{} holds a {found} model, not {wanted}", path.display())
            }
            (other, _) => other.into(),
        }
    })?;
    bar.finish_and_clear();
    print_rate(args.policy.name(), &outcome);
    Ok(())
}

fn train_model(args: &TrainArgs) -> anyhow::Result<()> {
    output::check(
        "--out",
        &args.out,
        &Kind::Model,
        &[("the database (--db)", &args.db.db)],
        args.force,
    )?;
    let store = Store::open_existing(&args.db.db)?;
    let request = TrainRequest {
        model: args.policy,
        experiment: args.experiment,
        seed: args.seed,
        paper_variant: args.paper_variant,
    };
    let Trained {
        model,
        training,
        experiment,
    } = train(&store, &request)?;
    output::write("--out", &args.out, model.to_json()?.as_bytes())?;
    let variant = match model.kind() {
        ModelKind::RbfPaper if model.variant() != PaperVariant::Paper => {
            format!(" ({})", model.variant())
        }
        ModelKind::RbfSuccess if model.is_factored() => " (factored)".to_owned(),
        _ => String::new(),
    };
    let network = if model.is_factored() {
        " in its defender network"
    } else {
        ""
    };
    say!(
        "{}{variant} trained on {} trials of experiment {experiment}: {} centres{network}, cross-validated {} {:.4}; written to {}",
        model.kind().name(),
        training.trials,
        training.centres,
        model.kind().objective_name(),
        training.cv_score,
        args.out.display()
    );
    Ok(())
}

fn reproduce_paper(args: &ReproduceArgs, experiment: &ExperimentConfig) -> anyhow::Result<()> {
    check_figures(&args.figures, &args.db.db, args.force)?;
    let mut store = Store::open(&args.db.db)?;
    let options = ReproduceOptions {
        seed: args.seed,
        oracle: args.oracle,
        collect_trials: args.collect_trials,
        eval_trials: args.eval_trials,
        ..ReproduceOptions::default()
    };
    let bars = Bars::default();
    let started = std::time::Instant::now();
    let reproduction = reproduce(&mut store, experiment, &options, &bars)?;
    let figures = write_figures(&experiment.arena()?, &reproduction, &args.figures)?;
    let report = &reproduction.report;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&json_report(report))?);
        return Ok(());
    }
    print_table(report, args.oracle, options.first.min(options.eval_trials));
    let figures: Vec<String> = figures.iter().map(|p| p.display().to_string()).collect();
    say!("figures: {}", figures.join(", "));
    say!(
        "database: {}; {:.1} s",
        args.db.db.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn score_variants(args: &VariantsArgs, experiment: &ExperimentConfig) -> anyhow::Result<()> {
    let mut store = Store::open(&args.db.db)?;
    let options = VariantsOptions {
        seed: args.seed,
        collect_trials: args.collect_trials,
        eval_trials: args.eval_trials,
        scenarios: args.scenarios,
        variants: if args.variants.is_empty() {
            PaperVariant::ALL.to_vec()
        } else {
            args.variants.clone()
        },
        ..VariantsOptions::default()
    };
    let report = paper_variants(&mut store, experiment, &options, &Bars::default())?;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    crate::shoot_tables::print_variants(&report, options.first.min(options.eval_trials));
    say!("database: {}", args.db.db.display());
    Ok(())
}

fn learn_while_shooting(args: &LearnArgs, experiment: &ExperimentConfig) -> anyhow::Result<()> {
    if let Some(path) = &args.figure {
        let db = [("the database (--db)", args.db.db.as_path())];
        output::check_svg("--figure", path, &db, args.force)?;
    }
    let mut store = Store::open(&args.db.db)?;
    let options = LearnOptions {
        seed: args.seed,
        trials: args.trials,
        retrain_every: args.retrain_every,
        exploration: Exploration {
            start: args.explore_start,
            half_life: args.explore_half_life,
            floor: args.explore_floor,
        },
        eval_trials: args.eval_trials,
        offline_trials: args.offline_trials,
    };
    let report = learn(&mut store, experiment, &options, &Bars::default())?;
    if let Some(path) = &args.figure {
        learning_figure(path, &report)?;
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    crate::shoot_tables::print_learning(&report);
    if let Some(path) = &args.figure {
        say!("figure: {}", path.display());
    }
    say!("database: {}", args.db.db.display());
    Ok(())
}

/// Before any work: the figures' folder exists (or is made) and takes files, and every
/// figure already there is an SVG.
fn check_figures(folder: &Path, db: &Path, force: bool) -> anyhow::Result<()> {
    std::fs::create_dir_all(folder).map_err(|e| {
        anyhow::anyhow!(
            "--figures {}: cannot make the folder: {e}",
            folder.display()
        )
    })?;
    for name in FIGURE_FILES {
        let path = folder.join(name);
        output::check(
            "--figures",
            &path,
            &Kind::Svg,
            &[("the database (--db)", db)],
            force,
        )?;
    }
    Ok(())
}

fn calibrate_defenders(args: &CalibrateArgs, experiment: &ExperimentConfig) -> anyhow::Result<()> {
    let target = CalibrationTarget {
        rate: args.target / 100.0,
        trials: args.trials,
        seed: args.seed,
        ..CalibrationTarget::default()
    };
    say!(
        "bisecting shoot.defender_max_wheel_speed for {:.1}% with random angles, {} trials a step",
        args.target,
        args.trials
    );
    let bar = progress_bar(args.trials, "step 1");
    let mut measured = 0;
    let search = calibrate(
        &experiment.sim,
        &experiment.shoot,
        &target,
        &BarWatch(&bar),
        &mut |step| {
            measured += 1;
            bar.suspend(|| {
                say!(
                    "  defenders at {:.5} m/s: {:.2}%",
                    step.defender_max_wheel_speed,
                    step.rate * 100.0
                );
            });
            bar.reset();
            bar.set_message(format!("step {}", measured + 1));
        },
    );
    bar.finish_and_clear();
    let search = search?;
    match search.closest {
        Some(best) => say!(
            "closest: shoot.defender_max_wheel_speed = {:.5} ({:.2}%)",
            best.defender_max_wheel_speed,
            best.rate * 100.0
        ),
        None => say!("no step was measured"),
    }
    if search.interrupted {
        return Err(LabError::Interrupted.into());
    }
    Ok(())
}

fn show_trial(args: &ShowArgs) -> anyhow::Result<()> {
    let store = Store::open_existing(&args.db.db)?;
    let (stored, rerun) = replay_trial(&store, args.experiment, args.trial)?;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&rerun)?);
    } else {
        print_trial(&stored, &rerun);
    }
    check_replay(&stored, &rerun)?;
    Ok(())
}

fn load_model(path: &std::path::Path) -> anyhow::Result<ShotModel> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow::anyhow!("cannot read model {}: {e}", path.display()))?;
    ShotModel::from_json(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
}

/// Progress bars on stderr for `reproduce`'s steps.
#[derive(Default)]
struct Bars {
    current: std::sync::Mutex<Option<ProgressBar>>,
}

impl Progress for Bars {
    fn start(&self, step: &str, total: u64) {
        let bar = progress_bar(total, step);
        *self.current.lock().unwrap_or_else(|e| e.into_inner()) = Some(bar);
    }

    fn tick(&self) {
        if let Some(bar) = &*self.current.lock().unwrap_or_else(|e| e.into_inner()) {
            bar.inc(1);
        }
    }

    fn stopped(&self) -> bool {
        interrupt::requested()
    }

    fn finish(&self) {
        if let Some(bar) = self
            .current
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
        {
            bar.finish_and_clear();
        }
    }
}

/// The JSON `reproduce --json` prints: `collection`, `policies` (each with the collection's
/// keys plus `successes_300` and `rate_300`), `mcnemar_p`, the training details and, with
/// `--oracle`, `oracle_3000`: the oracle's rate over every evaluation scenario.
fn json_report(report: &ReproduceReport) -> serde_json::Value {
    let mut json = serde_json::json!({
        "seed": report.seed,
        "collection": report.collection,
        "policies": report.policies,
        "mcnemar_p": report.mcnemar_p,
        "training": report.training,
    });
    if let Some(oracle) = report.policies.get(&PolicyKind::Oracle) {
        json["oracle_3000"] = serde_json::to_value(oracle.rate).expect("a rate is JSON");
    }
    json
}

fn print_table(report: &ReproduceReport, oracle: bool, first: u64) {
    let paper = |policy: PolicyKind| match policy.paper_result() {
        Some((successes, trials)) => format!(
            "{successes}/{trials} ({:.1}%)",
            successes as f64 / trials as f64 * 100.0
        ),
        None => "-".to_owned(),
    };
    let c = report.collection;
    say!(
        "collection (random angles, seed {}): {}/{} = {:.1}% (95% CI {:.1}-{:.1}%); paper 597/1000 (59.7%)",
        report.seed,
        c.successes,
        c.trials,
        c.rate * 100.0,
        c.ci95_low * 100.0,
        c.ci95_high * 100.0
    );
    let evaluated = (report.policies.get(&PolicyKind::Random)).map_or(0, |p| p.rate.trials);
    say!();
    say!(
        "| {:<11} | {:<16} | {:<16} | {:<26} | {:<12} |",
        "policy",
        "paper",
        format!("hymas, first {first}"),
        format!("hymas, {evaluated} (95% CI)"),
        "McNemar p"
    );
    say!(
        "|{:-<13}|{:-<18}|{:-<18}|{:-<28}|{:-<14}|",
        "",
        "",
        "",
        "",
        ""
    );
    for name in &report.order {
        let p = &report.policies[name];
        let head = format!("{}/{first} ({:.1}%)", p.successes_300, p.rate_300 * 100.0);
        let all = format!(
            "{:.1}% ({:.1}-{:.1}%)",
            p.rate.rate * 100.0,
            p.rate.ci95_low * 100.0,
            p.rate.ci95_high * 100.0
        );
        let mcnemar = report
            .mcnemar_p
            .get(name)
            .map_or("-".to_owned(), |p| format!("{p:.2e}"));
        say!(
            "| {name:<11} | {:<16} | {head:<16} | {all:<26} | {mcnemar:<12} |",
            paper(*name)
        );
    }
    if !oracle {
        say!("(oracle: run with --oracle)");
    }
    say!("McNemar p: rbf-success against that policy on the same {evaluated} scenarios.");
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

fn print_rate(what: &str, outcome: &Outcome) {
    let rate = outcome.rate();
    say!(
        "{what}: {}/{} goals, {:.1}% (95% CI {:.1}-{:.1}%), stored as experiment {}",
        rate.successes,
        rate.trials,
        rate.rate * 100.0,
        rate.ci95_low * 100.0,
        rate.ci95_high * 100.0,
        outcome.id
    );
}

fn print_trial(stored: &TrialRecord, rerun: &TrialRecord) {
    say!(
        "trial {} ({}): theta_s = {:+.4} rad ({:+.2} deg)",
        stored.index,
        stored.split.name(),
        stored.theta_s,
        stored.theta_s.to_degrees()
    );
    let f = stored.step1;
    say!(
        "  step 1 (seen): d1 = {:.3} m, theta_d1 = {:+.4} rad, d2 = {:.3} m, theta_d2 = {:+.4} rad",
        f.d1,
        f.theta_d1,
        f.d2,
        f.theta_d2
    );
    match stored.step3 {
        Some(f) => say!(
            "  step 3 (true): d1 = {:.3} m, theta_d1 = {:+.4} rad, d2 = {:.3} m, theta_d2 = {:+.4} rad; turns A = {:+.1}, {:+.1} deg",
            f.d1,
            f.theta_d1,
            f.d2,
            f.theta_d2,
            stored.turns[0].to_degrees(),
            stored.turns[1].to_degrees()
        ),
        None => say!("  step 3: the ball never came within the trigger distance"),
    }
    say!(
        "  stored: {} after {:.3} s; re-run: {} after {:.3} s",
        stored.reason.name(),
        stored.duration,
        rerun.reason.name(),
        rerun.duration
    );
    for event in rerun.events.iter().flatten() {
        say!(
            "  event: {}",
            serde_json::to_string(event).unwrap_or_default()
        );
    }
    say!(
        "  {:>6} {:>15} {:>22} {:>22}",
        "t s",
        "ball",
        "defender 1",
        "defender 2"
    );
    for frame in rerun.trace.iter().flatten().step_by(6) {
        say!(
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
