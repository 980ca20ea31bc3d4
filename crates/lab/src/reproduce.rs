//! The whole shooting experiment in one go: collect, train, evaluate every policy on the
//! same fresh scenarios, bound them with the oracle, and compare.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::experiment::{ExperimentConfig, collect, run_experiment};
use crate::models::{ShotModel, Training};
use crate::policy::{CenterPolicy, GapPolicy, RandomPolicy, ShotPolicy};
use crate::stats::{Rate, mcnemar_exact};
use crate::store::{ExperimentMeta, Store};
use crate::streams::Split;
use crate::trial::{ShootArena, TrialRecord};

/// Reports the progress of long steps.
pub trait Progress: Sync {
    /// A step of `total` units starts.
    fn start(&self, step: &str, total: u64);
    /// One unit is done.
    fn tick(&self);
    /// The step is done.
    fn finish(&self);
}

/// No progress reports.
impl Progress for () {
    fn start(&self, _: &str, _: u64) {}
    fn tick(&self) {}
    fn finish(&self) {}
}

/// What `reproduce` runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReproduceOptions {
    /// The run seed.
    pub seed: u64,
    /// Collection trials (the paper's 1000).
    pub collect_trials: u64,
    /// Evaluation trials per policy.
    pub eval_trials: u64,
    /// The paper's 300: rates are also given over the first this many evaluation trials.
    pub first: u64,
    /// Whether to run the oracle.
    pub oracle: bool,
    /// Candidate angles the oracle tries per scenario.
    pub oracle_candidates: usize,
}

impl Default for ReproduceOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            collect_trials: 1000,
            eval_trials: 3000,
            first: 300,
            oracle: false,
            oracle_candidates: 32,
        }
    }
}

/// One policy's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolicyReport {
    /// Over every evaluation trial.
    #[serde(flatten)]
    pub rate: Rate,
    /// Successes among the first `first` evaluation trials.
    pub successes_300: u64,
    /// Their rate.
    pub rate_300: f64,
    /// The experiment's id in the store.
    pub experiment: i64,
}

/// Everything `reproduce` measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReproduceReport {
    /// The run seed.
    pub seed: u64,
    /// The random-angle collection (the paper's 597/1000).
    pub collection: Rate,
    /// Its experiment id.
    pub collection_experiment: i64,
    /// How the two networks were trained.
    pub training: BTreeMap<String, Training>,
    /// Every policy, by name, over the same evaluation scenarios.
    pub policies: BTreeMap<String, PolicyReport>,
    /// McNemar's exact p-value of rbf-success against each other policy on the paired trials.
    pub mcnemar_p: BTreeMap<String, f64>,
    /// The policies in the order of the paper's table.
    pub order: Vec<String>,
}

/// The trained networks, returned with the report for figures.
pub struct Reproduction {
    /// The numbers.
    pub report: ReproduceReport,
    /// The paper's regression.
    pub rbf_paper: ShotModel,
    /// The success model.
    pub rbf_success: ShotModel,
    /// Each policy's evaluation trials, by name.
    pub trials: BTreeMap<String, Vec<TrialRecord>>,
}

/// Runs the experiment end to end, storing every experiment in `store`.
pub fn reproduce(
    store: &mut Store,
    config: &ExperimentConfig,
    options: &ReproduceOptions,
    progress: &dyn Progress,
) -> Result<Reproduction> {
    let arena = config.arena()?;
    progress.start("collecting", options.collect_trials);
    let collection = collect(store, config, options.seed, options.collect_trials, &|| {
        progress.tick()
    })?;
    progress.finish();
    let collection_rate = Rate::new(
        collection.trials.iter().filter(|t| t.success).count() as u64,
        collection.trials.len() as u64,
    );

    progress.start("training rbf-paper and rbf-success", 2);
    let (rbf_paper, paper_training) = ShotModel::train_paper(&collection.trials, options.seed)?;
    progress.tick();
    let (rbf_success, success_training) =
        ShotModel::train_success(&collection.trials, options.seed)?;
    progress.tick();
    progress.finish();

    let gap = GapPolicy::new(&arena);
    let policies: [(&dyn ShotPolicy, Option<&ShotModel>); 5] = [
        (&RandomPolicy, None),
        (&rbf_paper, Some(&rbf_paper)),
        (&CenterPolicy, None),
        (&gap, None),
        (&rbf_success, Some(&rbf_success)),
    ];
    let mut reports = BTreeMap::new();
    let mut trials = BTreeMap::new();
    let mut order = Vec::new();
    for (policy, model) in policies {
        progress.start(
            &format!("evaluating {}", policy.name()),
            options.eval_trials,
        );
        let outcome = run_experiment(
            store,
            config,
            &arena,
            "eval",
            Split::Evaluation,
            options.seed,
            options.eval_trials,
            policy,
            model.map(ShotModel::to_json).transpose()?,
            &|| progress.tick(),
        )?;
        progress.finish();
        reports.insert(
            policy.name().to_owned(),
            policy_report(&outcome.trials, options.first, outcome.id),
        );
        order.push(policy.name().to_owned());
        trials.insert(policy.name().to_owned(), outcome.trials);
    }
    if options.oracle {
        let count = options.first.min(options.eval_trials);
        progress.start("oracle", count);
        let records = oracle(
            &arena,
            options.seed,
            count,
            options.oracle_candidates,
            progress,
        )?;
        progress.finish();
        let meta = ExperimentMeta {
            kind: "oracle".to_owned(),
            policy: "oracle".to_owned(),
            seed: options.seed,
            split: Split::Evaluation,
            config: config.to_json(),
            program_version: crate::experiment::PROGRAM_VERSION.to_owned(),
            model: None,
        };
        let id = store.insert_experiment(&meta, &records)?;
        reports.insert("oracle".to_owned(), policy_report(&records, count, id));
        order.push("oracle".to_owned());
        trials.insert("oracle".to_owned(), records);
    }
    let best = &trials["rbf-success"];
    let mcnemar_p = trials
        .iter()
        .filter(|(name, _)| *name != "rbf-success" && *name != "oracle")
        .map(|(name, other)| {
            let only_best = best
                .iter()
                .zip(other)
                .filter(|(a, b)| a.success && !b.success)
                .count();
            let only_other = best
                .iter()
                .zip(other)
                .filter(|(a, b)| !a.success && b.success)
                .count();
            (
                name.clone(),
                mcnemar_exact(only_best as u64, only_other as u64),
            )
        })
        .collect();
    let training = BTreeMap::from([
        ("rbf-paper".to_owned(), paper_training),
        ("rbf-success".to_owned(), success_training),
    ]);
    Ok(Reproduction {
        report: ReproduceReport {
            seed: options.seed,
            collection: collection_rate,
            collection_experiment: collection.id,
            training,
            policies: reports,
            mcnemar_p,
            order,
        },
        rbf_paper,
        rbf_success,
        trials,
    })
}

fn policy_report(trials: &[TrialRecord], first: u64, experiment: i64) -> PolicyReport {
    let successes = trials.iter().filter(|t| t.success).count() as u64;
    let head = &trials[..(first as usize).min(trials.len())];
    let successes_300 = head.iter().filter(|t| t.success).count() as u64;
    PolicyReport {
        rate: Rate::new(successes, trials.len() as u64),
        successes_300,
        rate_300: if head.is_empty() {
            0.0
        } else {
            successes_300 as f64 / head.len() as f64
        },
        experiment,
    }
}

/// For each of the first `count` evaluation scenarios, tries `candidates` angles evenly
/// across the goal mouth and keeps the first that scores (or the last miss): an upper
/// bound for any policy choosing among those angles.
pub fn oracle(
    arena: &ShootArena,
    seed: u64,
    count: u64,
    candidates: usize,
    progress: &dyn Progress,
) -> Result<Vec<TrialRecord>> {
    let n = candidates.max(2);
    (0..count)
        .into_par_iter()
        .map(|index| {
            let mut last = None;
            for k in 0..n {
                let trial = arena.run(
                    seed,
                    Split::Evaluation,
                    index,
                    |view| view.mouth.0 + (view.mouth.1 - view.mouth.0) * k as f64 / (n - 1) as f64,
                    false,
                )?;
                let scored = trial.success;
                last = Some(trial);
                if scored {
                    break;
                }
            }
            progress.tick();
            Ok(last.expect("at least two candidates"))
        })
        .collect()
}
