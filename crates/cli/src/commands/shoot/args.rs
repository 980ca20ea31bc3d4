//! The flags of each `hymas shoot` subcommand, parsed into the lab's types at the edge.

use std::path::PathBuf;

use clap::Args;
use clap::builder::TypedValueParser;
use hymas_lab::policies::PolicyKind;
use hymas_lab::protocol::Split;
use hymas_team::shooting::{ModelKind, PaperVariant};

use crate::support::choice::{choice, choice_of};
use crate::support::number_arg::number_in;

/// Flags every `shoot` command shares.
#[derive(Debug, Args)]
pub(crate) struct DbArgs {
    /// The experiment database (SQLite), created if absent.
    #[arg(long, default_value = "hymas.db")]
    pub(super) db: PathBuf,
}

/// Flags of `hymas shoot collect`.
#[derive(Debug, Args)]
pub(crate) struct CollectArgs {
    /// Trials to play.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub(super) trials: u64,
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    pub(super) seed: u64,
    #[command(flatten)]
    pub(super) db: DbArgs,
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

/// `--policy` of `train`: a learned policy, as its model.
fn model_parser() -> impl TypedValueParser<Value = ModelKind> {
    choice_of(&LEARNED_POLICIES).map(|kind| kind.model().expect("a learned policy has a model"))
}

/// Flags of `hymas shoot train`.
#[derive(Debug, Args)]
pub(crate) struct TrainArgs {
    /// The model to train.
    #[arg(long, value_parser = model_parser())]
    pub(super) policy: ModelKind,
    /// Where to write the model (JSON).
    #[arg(long, value_name = "MODEL.json")]
    pub(super) out: PathBuf,
    /// The collection experiment to learn from [default: the newest].
    #[arg(long)]
    pub(super) experiment: Option<i64>,
    /// Write --out even over the database or a file that is not a model.
    #[arg(long)]
    pub(super) force: bool,
    /// Seed of k-means and the cross-validation folds.
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    pub(super) seed: u64,
    /// How rbf-paper learns (see `hymas shoot variants`).
    #[arg(long, default_value = "paper", value_parser = choice::<PaperVariant>())]
    pub(super) paper_variant: PaperVariant,
    #[command(flatten)]
    pub(super) db: DbArgs,
}

/// Flags of `hymas shoot variants`.
#[derive(Debug, Args)]
pub(crate) struct VariantsArgs {
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    pub(super) seed: u64,
    /// A variant to score, repeatable [default: every one]; `paper` is always scored.
    #[arg(long = "variant", value_parser = choice::<PaperVariant>())]
    pub(super) variants: Vec<PaperVariant>,
    /// Collection trials (the paper's 1000).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(20..=10_000_000))]
    pub(super) collect_trials: u64,
    /// Trials each variant is scored on.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub(super) eval_trials: u64,
    /// Score on fresh scenarios (evaluation) or on the collection's own, the first
    /// --collect-trials of which the networks learned from (collection).
    #[arg(long, default_value = "evaluation", value_parser = choice_of(&SCENARIOS))]
    pub(super) scenarios: Split,
    /// Print the report as JSON.
    #[arg(long)]
    pub(super) json: bool,
    #[command(flatten)]
    pub(super) db: DbArgs,
}

/// Flags of `hymas shoot learn`.
#[derive(Debug, Args)]
pub(crate) struct LearnArgs {
    /// Collection scenarios the learner plays, in order.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(20..=1_000_000))]
    pub(super) trials: u64,
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    pub(super) seed: u64,
    /// Shots between retrainings, and the window of the learning curve.
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(20..=1_000_000))]
    pub(super) retrain_every: u64,
    /// Probability of a random angle at the first shot ...
    #[arg(long, default_value_t = 1.0, value_parser = number_in(0.0, 1.0))]
    pub(super) explore_start: f64,
    /// ... halving every this many shots ...
    #[arg(long, default_value_t = 500.0, value_parser = number_in(1.0, 1e9))]
    pub(super) explore_half_life: f64,
    /// ... down to this floor.
    #[arg(long, default_value_t = 0.1, value_parser = number_in(0.0, 1.0))]
    pub(super) explore_floor: f64,
    /// Evaluation scenarios the learner and offline rbf-success are scored on.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub(super) eval_trials: u64,
    /// Random-angle trials offline rbf-success learns from (the paper's 1000).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(20..=10_000_000))]
    pub(super) offline_trials: u64,
    /// Draw the learning curve as SVG into FILE.
    #[arg(long, value_name = "FILE.svg")]
    pub(super) figure: Option<PathBuf>,
    /// Write --figure even over a file that is not SVG.
    #[arg(long)]
    pub(super) force: bool,
    /// Print the report as JSON.
    #[arg(long)]
    pub(super) json: bool,
    #[command(flatten)]
    pub(super) db: DbArgs,
}

/// The splits `--scenarios` takes.
const SCENARIOS: [Split; 2] = [Split::Evaluation, Split::Collection];

/// Flags of `hymas shoot reproduce`.
#[derive(Debug, Args)]
pub(crate) struct ReproduceArgs {
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    pub(super) seed: u64,
    /// Also run the oracle (32 candidate angles on every evaluation scenario).
    #[arg(long)]
    pub(super) oracle: bool,
    /// Collection trials (the paper's 1000).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(20..=10_000_000))]
    pub(super) collect_trials: u64,
    /// Evaluation trials per policy.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub(super) eval_trials: u64,
    /// Run the experiment on each of these seeds (e.g. 1-40, or 1,3,5-9), one after
    /// another, and report each and the mean across them; each seed's figures in
    /// FIGURES/seed-S.
    #[arg(long, value_name = "LIST", conflicts_with = "seed", value_parser = seed_list)]
    pub(super) seeds: Option<SeedList>,
    /// With --seeds: run only part I of K of the seeds and write it to --out, for `hymas
    /// merge`.
    #[arg(long, value_name = "I/K", value_parser = crate::commands::parts::part_spec)]
    pub(super) part: Option<crate::commands::parts::PartSpec>,
    /// With --part: the part file to write.
    #[arg(long, value_name = "FILE")]
    pub(super) out: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub(super) json: bool,
    /// Where to write the figures (SVG).
    #[arg(long, default_value = "hymas-figures")]
    pub(super) figures: PathBuf,
    /// Write the figures even over files there that are not SVG.
    #[arg(long)]
    pub(super) force: bool,
    #[command(flatten)]
    pub(super) db: DbArgs,
}

/// Flags of `hymas shoot eval`.
#[derive(Debug, Args)]
pub(crate) struct EvalArgs {
    /// Trials to play.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub(super) trials: u64,
    /// The policy to score.
    #[arg(long, value_parser = choice_of(&EVAL_POLICIES))]
    pub(super) policy: PolicyKind,
    /// The model file of rbf-paper or rbf-success (from `hymas shoot train`).
    #[arg(long, value_name = "MODEL.json")]
    pub(super) model: Option<PathBuf>,
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    pub(super) seed: u64,
    #[command(flatten)]
    pub(super) db: DbArgs,
}

/// Flags of `hymas shoot calibrate`.
#[derive(Debug, Args)]
pub(crate) struct CalibrateArgs {
    /// Trials per step.
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(100..=10_000_000))]
    pub(super) trials: u64,
    /// The success rate to reach, in percent (1 to 99).
    #[arg(long, default_value_t = 59.7, value_parser = number_in(1.0, 99.0))]
    pub(super) target: f64,
    /// Run seed.
    #[arg(long, default_value_t = 1, value_parser = crate::support::number_arg::seed)]
    pub(super) seed: u64,
}

/// Flags of `hymas shoot show`.
#[derive(Debug, Args)]
pub(crate) struct ShowArgs {
    /// The experiment's id (see the ids printed by `collect` and `eval`).
    #[arg(long)]
    pub(super) experiment: i64,
    /// The trial's index in it, from 0.
    #[arg(long)]
    pub(super) trial: u64,
    /// Print the whole trajectory as JSON.
    #[arg(long)]
    pub(super) json: bool,
    #[command(flatten)]
    pub(super) db: DbArgs,
}

/// The seeds `--seeds` names, in its order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct SeedList(pub Vec<u64>);

/// `--seeds`'s parser: seeds and ranges (`1-40`, `1,3,5-9`), each seed once, at most 10,000.
pub(crate) fn seed_list(text: &str) -> Result<SeedList, String> {
    let mut seeds = Vec::new();
    for item in text.split(',') {
        let item = item.trim();
        let wrong = || format!("{item:?}: --seeds takes seeds and ranges, e.g. 1-40 or 1,3,5-9");
        let (low, high) = match item.split_once('-') {
            Some((a, b)) => (
                a.trim().parse().map_err(|_| wrong())?,
                b.trim().parse().map_err(|_| wrong())?,
            ),
            None => {
                let seed: u64 = item.parse().map_err(|_| wrong())?;
                (seed, seed)
            }
        };
        if low > high || high - low >= 10_000 {
            return Err(wrong());
        }
        seeds.extend(low..=high);
    }
    if seeds.len() > 10_000 {
        return Err(format!(
            "{} seeds: --seeds takes at most 10000",
            seeds.len()
        ));
    }
    let mut sorted = seeds.clone();
    sorted.sort_unstable();
    if let Some(pair) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("seed {} is given twice", pair[0]));
    }
    Ok(SeedList(seeds))
}
