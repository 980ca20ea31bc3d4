//! `hymas shoot ...`: the shooting experiment of Section 4.3 of the paper. The flags
//! (`args`), one handler a subcommand (`handlers`), the progress bars (`progress`) and the
//! tables (`tables`).

mod args;
mod figures;
mod handlers;
mod progress;
pub(crate) mod seeds;
mod tables;

use std::process::ExitCode;

use clap::Subcommand;
use hymas_lab::LabError;

use crate::support::interrupt;
use crate::support::say::{say, tell};
use args::{
    CalibrateArgs, CollectArgs, EvalArgs, LearnArgs, ReproduceArgs, ShowArgs, TrainArgs,
    VariantsArgs,
};
use handlers::{
    calibrate_defenders, collect_trials, evaluate_policy, learn_while_shooting, reproduce_paper,
    score_variants, show_trial, train_model,
};
use hymas_lab::config::Config;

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
        ShootCommand::Reproduce(args)
            if args.seeds.is_some() || args.part.is_some() || args.out.is_some() =>
        {
            seeds::run(&args, &experiment)
        }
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
                tell!(
                    "interrupted: every experiment finished before Ctrl-C is stored; the one \
                     under way was not (an experiment is stored whole)"
                );
            } else {
                tell!("interrupted: the steps above were measured; the one under way was not");
            }
            Ok(interrupt::exit_code())
        }
        Err(error) => Err(error),
        Ok(()) => Ok(ExitCode::SUCCESS),
    }
}
