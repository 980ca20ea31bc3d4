//! Experiments as the command line runs them: collect, evaluate and re-run stored trials,
//! each experiment written to the store with its configuration.

use hymas_sim::SimConfig;
use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::policies::{PolicyKind, RandomPolicy, ShotPolicy};
use crate::protocol::{ShootArena, ShootConfig, Split, TrialRecord, run_trials, success_count};
use crate::report::Rate;
use crate::store::{ExperimentMeta, PROGRAM_VERSION, Store};
use hymas_watch::Watch;

/// Everything that determines a shooting trial, stored with every experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentConfig {
    /// The simulator.
    pub sim: SimConfig,
    /// The protocol.
    pub shoot: ShootConfig,
}

impl ExperimentConfig {
    /// The arena these settings describe.
    pub fn arena(&self) -> Result<ShootArena> {
        ShootArena::new(&self.sim, &self.shoot)
    }

    fn to_json(&self) -> String {
        serde_json::to_string(self).expect("configs are plain data")
    }

    /// What is stored about an experiment of `kind` played under these settings by
    /// `policy`, without a model.
    pub(crate) fn meta(
        &self,
        kind: &str,
        policy: PolicyKind,
        seed: u64,
        split: Split,
    ) -> ExperimentMeta {
        ExperimentMeta {
            kind: kind.to_owned(),
            policy,
            seed,
            split,
            config: self.to_json(),
            program_version: PROGRAM_VERSION.to_owned(),
            model: None,
        }
    }

    /// Reads the configuration stored with an experiment.
    pub fn from_json(json: &str) -> Result<Self> {
        serde_json::from_str(json).map_err(|error| {
            LabError::Protocol(format!("the stored configuration is unreadable: {error}"))
        })
    }
}

/// A finished experiment: its id in the store and its trials.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The experiment's id.
    pub id: i64,
    /// Its trials, in order.
    pub trials: Vec<TrialRecord>,
}

impl Outcome {
    /// The share of its trials that scored.
    pub fn rate(&self) -> Rate {
        Rate::new(success_count(&self.trials), self.trials.len() as u64)
    }
}

/// One experiment to play and store: which trials, under which policy.
#[derive(Clone, Copy)]
pub struct ExperimentPlan<'a> {
    /// The settings stored with it.
    pub config: &'a ExperimentConfig,
    /// The arena they describe, built once and shared by many plans.
    pub arena: &'a ShootArena,
    /// What the experiment is, as stored: `collect` or `eval`.
    pub kind: &'a str,
    /// The split its trials are drawn from.
    pub split: Split,
    /// The run seed.
    pub seed: u64,
    /// How many trials.
    pub trials: u64,
    /// The policy that picks the shot angles (its model, if any, is stored too).
    pub policy: &'a dyn ShotPolicy,
}

/// Plays the trials of `plan` and stores them as one experiment.
pub fn run_experiment(
    store: &mut Store,
    plan: &ExperimentPlan<'_>,
    progress: &(dyn Watch + Sync),
) -> Result<Outcome> {
    let records = run_trials(
        plan.arena,
        plan.seed,
        plan.split,
        plan.trials,
        plan.policy,
        progress,
    )?;
    store_outcome(store, plan, records)
}

/// Stores `records`, played as `plan` says, as one experiment.
pub(crate) fn store_outcome(
    store: &mut Store,
    plan: &ExperimentPlan<'_>,
    records: Vec<TrialRecord>,
) -> Result<Outcome> {
    let meta = ExperimentMeta {
        model: plan.policy.model_json()?,
        ..plan
            .config
            .meta(plan.kind, plan.policy.policy_kind(), plan.seed, plan.split)
    };
    let id = store.insert_experiment(&meta, &records)?;
    Ok(Outcome {
        id,
        trials: records,
    })
}

/// The paper's data collection: random shot angles on the collection split.
pub fn collect(
    store: &mut Store,
    config: &ExperimentConfig,
    seed: u64,
    trials: u64,
    progress: &(dyn Watch + Sync),
) -> Result<Outcome> {
    let arena = config.arena()?;
    let plan = ExperimentPlan {
        config,
        arena: &arena,
        kind: "collect",
        split: Split::Collection,
        seed,
        trials,
        policy: &RandomPolicy,
    };
    run_experiment(store, &plan, progress)
}

/// Re-simulates trial `index` of experiment `experiment` from its stored seed,
/// configuration and shot angle, with its trace. Returns the stored record and the re-run.
pub fn replay_trial(
    store: &Store,
    experiment: i64,
    index: u64,
) -> Result<(TrialRecord, TrialRecord)> {
    let stored_experiment = store.experiment(experiment)?;
    let stored = store.trial(experiment, index)?.ok_or_else(|| {
        LabError::NotFound(format!(
            "experiment {experiment} has no trial {index} (it has {})",
            stored_experiment.trials
        ))
    })?;
    let config = ExperimentConfig::from_json(&stored_experiment.meta.config)?;
    let arena = config.arena()?;
    let rerun = arena.run(
        stored_experiment.meta.seed,
        stored.split,
        index,
        |_| stored.theta_s,
        true,
    )?;
    Ok((stored, rerun))
}

/// Fails unless a re-run trial ended as its stored record says.
pub fn check_replay(stored: &TrialRecord, rerun: &TrialRecord) -> Result<()> {
    if (stored.success, stored.reason) != (rerun.success, rerun.reason) {
        return Err(LabError::Protocol(format!(
            "the re-run ended with {} but the database says {}: the trial does not reproduce",
            rerun.reason.name(),
            stored.reason.name()
        )));
    }
    Ok(())
}
