//! One handler a `hymas shoot` subcommand: each checks its inputs, runs the lab's function
//! with progress bars, and prints.

use hymas_lab::LabError;
use hymas_lab::experiments::{
    CalibrationTarget, EvalRequest, ExperimentConfig, LearnOptions, ReproduceOptions, TrainRequest,
    Trained, VariantsOptions, calibrate, check_replay, collect, evaluate, learn, paper_variants,
    replay_trial, reproduce, train,
};
use hymas_lab::report::{learning_figure, write_figures};
use hymas_lab::store::Store;
use hymas_team::learning::Exploration;
use hymas_team::shooting::{ModelKind, PaperVariant, ShotModel};

use super::args::{
    CalibrateArgs, CollectArgs, EvalArgs, LearnArgs, ReproduceArgs, ShowArgs, TrainArgs,
    VariantsArgs,
};
use super::figures::check_figures;
use super::progress::{BarWatch, Bars, progress_bar};
use super::tables::{print_learning, print_rate, print_table, print_trial, print_variants};
use crate::support::output::{self, Kind};
use crate::support::say::say;

pub(super) fn collect_trials(
    args: &CollectArgs,
    experiment: &ExperimentConfig,
) -> anyhow::Result<()> {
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

pub(super) fn evaluate_policy(
    args: &EvalArgs,
    experiment: &ExperimentConfig,
) -> anyhow::Result<()> {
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

pub(super) fn train_model(args: &TrainArgs) -> anyhow::Result<()> {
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

pub(super) fn reproduce_paper(
    args: &ReproduceArgs,
    experiment: &ExperimentConfig,
) -> anyhow::Result<()> {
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
        say!("{}", serde_json::to_string_pretty(&report.to_json())?);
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

pub(super) fn score_variants(
    args: &VariantsArgs,
    experiment: &ExperimentConfig,
) -> anyhow::Result<()> {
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
    print_variants(&report, options.first.min(options.eval_trials));
    say!("database: {}", args.db.db.display());
    Ok(())
}

pub(super) fn learn_while_shooting(
    args: &LearnArgs,
    experiment: &ExperimentConfig,
) -> anyhow::Result<()> {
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
    print_learning(&report);
    if let Some(path) = &args.figure {
        say!("figure: {}", path.display());
    }
    say!("database: {}", args.db.db.display());
    Ok(())
}

pub(super) fn calibrate_defenders(
    args: &CalibrateArgs,
    experiment: &ExperimentConfig,
) -> anyhow::Result<()> {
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

pub(super) fn show_trial(args: &ShowArgs) -> anyhow::Result<()> {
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

pub(super) fn load_model(path: &std::path::Path) -> anyhow::Result<ShotModel> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow::anyhow!("cannot read model {}: {e}", path.display()))?;
    ShotModel::from_json(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
}
