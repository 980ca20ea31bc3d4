//! Experiments as the command line runs them: collect, evaluate and re-run stored trials,
//! each experiment written to the store with its configuration.

use hymas_sim::SimConfig;
use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::policy::{RandomPolicy, ShotPolicy};
use crate::run::run_trials;
use crate::scenario::ShootConfig;
use crate::store::{ExperimentMeta, Store};
use crate::streams::Split;
use crate::trial::{ShootArena, TrialRecord};

/// The program that runs the experiments, as stored with each one.
pub const PROGRAM_VERSION: &str = concat!("hymas ", env!("CARGO_PKG_VERSION"));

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

    pub(crate) fn to_json(&self) -> String {
        serde_json::to_string(self).expect("configs are plain data")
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

/// Plays `trials` of `split` with `policy` and stores them as an experiment of `kind`.
#[allow(clippy::too_many_arguments)]
pub fn run_experiment(
    store: &mut Store,
    config: &ExperimentConfig,
    arena: &ShootArena,
    kind: &str,
    split: Split,
    seed: u64,
    trials: u64,
    policy: &dyn ShotPolicy,
    model: Option<String>,
    progress: &(dyn Fn() + Sync),
) -> Result<Outcome> {
    let records = run_trials(arena, seed, split, trials, policy, progress)?;
    let meta = ExperimentMeta {
        kind: kind.to_owned(),
        policy: policy.name().to_owned(),
        seed,
        split,
        config: config.to_json(),
        program_version: PROGRAM_VERSION.to_owned(),
        model,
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
    progress: &(dyn Fn() + Sync),
) -> Result<Outcome> {
    let arena = config.arena()?;
    run_experiment(
        store,
        config,
        &arena,
        "collect",
        Split::Collection,
        seed,
        trials,
        &RandomPolicy,
        None,
        progress,
    )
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
