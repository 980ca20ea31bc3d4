//! The whole shooting experiment in one go: collect, train, evaluate every policy on the
//! same fresh scenarios, bound them with the oracle, and compare.

use std::collections::BTreeMap;

use hymas_team::shooting::{PaperVariant, ShotModel, Training};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::experiments::experiment::store_outcome;
use crate::experiments::{ExperimentConfig, ExperimentPlan, Outcome, collect, run_experiment};
use crate::policies::{
    CenterPolicy, GapPolicy, PolicyKind, RandomPolicy, ShotPolicy, fit_paper, fit_success,
};
use crate::protocol::{
    ShootArena, Split, TrialRecord, outcome_pairs, run_trials_each, success_count,
};
use crate::report::{Rate, mcnemar_paired};
use crate::store::Store;
use hymas_watch::{Unwatched, Watch};

/// Watches work of several steps: told as each starts and ends, and, as a [`Watch`], of
/// each unit of it done (a trial, a network trained) and asked whether to stop.
pub trait Progress: Watch + Sync {
    /// A step of `total` units starts.
    fn start(&self, step: &str, total: u64);
    /// The step is done.
    fn finish(&self);
}

/// The trials of a step, watched through its [`Progress`]. A `&dyn Progress` cannot be
/// passed as a `&dyn Watch` without trait upcasting, which is newer (Rust 1.86) than the
/// workspace's `rust-version`.
struct Trials<'a>(&'a dyn Progress);

impl Watch for Trials<'_> {
    fn done(&self, unit: &()) {
        self.0.done(unit);
    }
    fn stopped(&self) -> bool {
        self.0.stopped()
    }
}

/// No progress reports.
impl Progress for Unwatched {
    fn start(&self, _: &str, _: u64) {}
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
    pub training: BTreeMap<PolicyKind, Training>,
    /// Every policy over the same evaluation scenarios.
    pub policies: BTreeMap<PolicyKind, PolicyReport>,
    /// McNemar's exact p-value of rbf-success against each other policy on the paired trials.
    pub mcnemar_p: BTreeMap<PolicyKind, f64>,
    /// The policies in the order of the paper's table.
    pub order: Vec<PolicyKind>,
}

impl ReproduceReport {
    /// The JSON `reproduce --json` prints: `collection`, `policies` (each with the collection's
    /// keys plus `successes_300` and `rate_300`), `mcnemar_p`, the training details and, with
    /// `--oracle`, `oracle_3000`: the oracle's rate over every evaluation scenario.
    pub fn to_json(&self) -> serde_json::Value {
        let mut json = serde_json::json!({
            "seed": self.seed,
            "collection": self.collection,
            "policies": self.policies,
            "mcnemar_p": self.mcnemar_p,
            "training": self.training,
        });
        if let Some(oracle) = self.policies.get(&PolicyKind::Oracle) {
            json["oracle_3000"] = serde_json::to_value(oracle.rate).expect("a rate is JSON");
        }
        json
    }
}

/// The trained networks, returned with the report for figures.
pub struct Reproduction {
    /// The numbers.
    pub report: ReproduceReport,
    /// The paper's regression.
    pub rbf_paper: ShotModel,
    /// The success model.
    pub rbf_success: ShotModel,
    /// Each policy's evaluation trials.
    pub trials: BTreeMap<PolicyKind, Vec<TrialRecord>>,
}

/// Runs the experiment end to end, storing every experiment in `store`.
pub fn reproduce(
    store: &mut Store,
    config: &ExperimentConfig,
    options: &ReproduceOptions,
    progress: &dyn Progress,
) -> Result<Reproduction> {
    let arena = config.arena()?;
    let physics = arena.physics();
    let collection = collect_step(
        store,
        config,
        options.seed,
        options.collect_trials,
        progress,
    )?;
    let ((rbf_paper, paper_training), (rbf_success, success_training)) =
        step(progress, "training rbf-paper and rbf-success", 2, || {
            // Side by side: each fills the other's idle moments on the two cores.
            let (paper, success) = rayon::join(
                || {
                    let paper = fit_paper(&collection.trials, PaperVariant::Paper, options.seed);
                    progress.done(&());
                    paper
                },
                || {
                    let success = fit_success(&collection.trials, &physics, options.seed);
                    progress.done(&());
                    success
                },
            );
            Ok::<_, LabError>((paper?, success?))
        })?;
    let mut results = Results::default();
    let gap = GapPolicy::new(&arena);
    let policies: [&dyn ShotPolicy; 5] =
        [&RandomPolicy, &rbf_paper, &CenterPolicy, &gap, &rbf_success];
    let scoring = Scoring {
        config,
        arena: &arena,
        split: Split::Evaluation,
        seed: options.seed,
        trials: options.eval_trials,
    };
    for (policy, outcome) in policies
        .iter()
        .zip(scoring.run_all(store, &policies, progress)?)
    {
        results.push(policy.policy_kind(), outcome, options.first);
    }
    if options.oracle {
        run_oracle(store, config, &arena, options, progress, &mut results)?;
    }
    let mcnemar_p = results.mcnemar_against(PolicyKind::RbfSuccess);
    let training = BTreeMap::from([
        (PolicyKind::RbfPaper, paper_training),
        (PolicyKind::RbfSuccess, success_training),
    ]);
    Ok(Reproduction {
        report: ReproduceReport {
            seed: options.seed,
            collection: collection.rate(),
            collection_experiment: collection.id,
            training,
            policies: results.reports,
            mcnemar_p,
            order: results.order,
        },
        rbf_paper,
        rbf_success,
        trials: results.trials,
    })
}

/// `trials` random-angle collection trials under `seed`, stored, as a step of `progress`.
pub(crate) fn collect_step(
    store: &mut Store,
    config: &ExperimentConfig,
    seed: u64,
    trials: u64,
    progress: &dyn Progress,
) -> Result<Outcome> {
    step(progress, "collecting", trials, || {
        collect(store, config, seed, trials, &Trials(progress))
    })
}

/// Where policies are scored: `trials` scenarios of `split` under `seed`.
pub(crate) struct Scoring<'a> {
    pub config: &'a ExperimentConfig,
    pub arena: &'a ShootArena,
    pub split: Split,
    pub seed: u64,
    pub trials: u64,
}

impl Scoring<'_> {
    /// Scores `policy` and stores it as an `eval` experiment, a step named `name`.
    pub fn run(
        &self,
        store: &mut Store,
        policy: &dyn ShotPolicy,
        name: &str,
        progress: &dyn Progress,
    ) -> Result<Outcome> {
        step(progress, name, self.trials, || {
            run_experiment(store, &self.plan(policy), &Trials(progress))
        })
    }

    /// The `eval` experiment of `policy` on these scenarios.
    fn plan<'p>(&'p self, policy: &'p dyn ShotPolicy) -> ExperimentPlan<'p> {
        ExperimentPlan {
            config: self.config,
            arena: self.arena,
            kind: "eval",
            split: self.split,
            seed: self.seed,
            trials: self.trials,
            policy,
        }
    }

    /// Scores each of `policies` on the same scenarios, each set up once for all of them,
    /// and stores each as an `eval` experiment, in the order of `policies`: what
    /// [`Scoring::run`] of each in turn gives, as one step.
    pub fn run_all(
        &self,
        store: &mut Store,
        policies: &[&dyn ShotPolicy],
        progress: &dyn Progress,
    ) -> Result<Vec<Outcome>> {
        let names: Vec<String> = policies
            .iter()
            .map(|p| p.policy_kind().to_string())
            .collect();
        let name = format!("evaluating {}", names.join(", "));
        let total = self.trials * policies.len() as u64;
        let records = step(progress, &name, total, || {
            run_trials_each(
                self.arena,
                (self.seed, self.split),
                self.trials,
                policies,
                &Trials(progress),
            )
        })?;
        policies
            .iter()
            .zip(records)
            .map(|(&policy, trials)| store_outcome(store, &self.plan(policy), trials))
            .collect()
    }
}

/// Runs `work` as a step of `total` units reported to `progress`.
pub(crate) fn step<T>(
    progress: &dyn Progress,
    name: &str,
    total: u64,
    work: impl FnOnce() -> T,
) -> T {
    progress.start(name, total);
    let done = work();
    progress.finish();
    done
}

/// The oracle on every evaluation scenario, stored as an experiment of its own.
fn run_oracle(
    store: &mut Store,
    config: &ExperimentConfig,
    arena: &ShootArena,
    options: &ReproduceOptions,
    progress: &dyn Progress,
    results: &mut Results,
) -> Result<()> {
    let count = options.eval_trials;
    let trials = step(progress, "oracle", count, || {
        oracle(
            arena,
            options.seed,
            count,
            options.oracle_candidates,
            progress,
        )
    })?;
    let meta = config.meta(
        "oracle",
        PolicyKind::Oracle,
        options.seed,
        Split::Evaluation,
    );
    let id = store.insert_experiment(&meta, &trials)?;
    results.push(PolicyKind::Oracle, Outcome { id, trials }, options.first);
    Ok(())
}

/// Each policy's report and trials, gathered in the order they were played.
#[derive(Default)]
struct Results {
    reports: BTreeMap<PolicyKind, PolicyReport>,
    trials: BTreeMap<PolicyKind, Vec<TrialRecord>>,
    order: Vec<PolicyKind>,
}

impl Results {
    fn push(&mut self, policy: PolicyKind, outcome: Outcome, first: u64) {
        let report = policy_report(&outcome.trials, first, outcome.id);
        self.reports.insert(policy, report);
        self.order.push(policy);
        self.trials.insert(policy, outcome.trials);
    }

    /// McNemar's p of `best` against every other policy but the oracle, trial by trial.
    fn mcnemar_against(&self, best: PolicyKind) -> BTreeMap<PolicyKind, f64> {
        let best_trials = &self.trials[&best];
        (self.trials.iter())
            .filter(|(policy, _)| **policy != best && **policy != PolicyKind::Oracle)
            .map(|(policy, other)| (*policy, mcnemar_paired(outcome_pairs(best_trials, other))))
            .collect()
    }
}

pub(crate) fn policy_report(trials: &[TrialRecord], first: u64, experiment: i64) -> PolicyReport {
    let head = &trials[..(first as usize).min(trials.len())];
    let successes_300 = success_count(head);
    PolicyReport {
        rate: Rate::new(success_count(trials), trials.len() as u64),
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
            if progress.stopped() {
                return Err(LabError::Interrupted);
            }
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
            progress.done(&());
            Ok(last.expect("at least two candidates"))
        })
        .collect()
}
