//! Learning while shooting (`hymas shoot learn`): an attacker that starts from no data,
//! shoots by the geometric rule and explores, retrains rbf-success on its own experience
//! every few hundred shots, and is finally scored greedily beside rbf-success trained
//! offline on the paper's 1000 random-angle trials.
//!
//! Trials are played in batches of [`LearnOptions::retrain_every`], each batch with the
//! model trained on every trial before it, in parallel; a trial explores or not by a draw
//! from its own policy stream against the schedule of [`Exploration`], so the run is the
//! same for its seed whatever the thread count.

use hymas_team::shooting::{ShotModel, ShotPhysics, Training};
use rand::RngExt;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::experiments::{ExperimentConfig, Progress, Scoring, collect_step, step};
use crate::policies::{GapPolicy, PolicyKind, RandomPolicy, ShotPolicy, fit_success};
use crate::protocol::{
    Purpose, ShootArena, Split, TrialRecord, outcome_pairs, stream, success_count,
};
use crate::report::{PairedDifference, Rate, mcnemar_paired, paired_difference};
use crate::store::{ExperimentMeta, Store};
use hymas_team::learning::Exploration;
use hymas_team::matches::IndexRange;

/// What `learn` runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LearnOptions {
    /// The run seed.
    pub seed: u64,
    /// Collection scenarios the learner plays, in order.
    pub trials: u64,
    /// Shots between retrainings; also the window of the learning curve.
    pub retrain_every: u64,
    /// The exploration schedule.
    pub exploration: Exploration,
    /// Evaluation scenarios the greedy learner and the offline model are scored on.
    pub eval_trials: u64,
    /// Random-angle collection trials the offline model learns from (the paper's 1000).
    pub offline_trials: u64,
}

impl Default for LearnOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            trials: 3000,
            retrain_every: 300,
            exploration: Exploration::default(),
            eval_trials: 3000,
            offline_trials: 1000,
        }
    }
}

/// One window of the learning curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// Shots played by the end of the window.
    pub trials: u64,
    /// The share of the window's shots that scored.
    pub rate: f64,
    /// The share that explored.
    pub explored: f64,
    /// The model that played them: 0 for the geometric rule, then 1, 2, ...
    pub model_version: u32,
}

/// Everything `learn` measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnReport {
    /// The run seed.
    pub seed: u64,
    /// The learner's success rate in each window of its shots.
    pub curve: Vec<CurvePoint>,
    /// All its shots while learning.
    pub learning: Rate,
    /// The share of them that explored.
    pub exploration_rate: f64,
    /// Models trained, the last included.
    pub model_versions: u32,
    /// How the last model was chosen.
    pub training: Training,
    /// The last model, greedy, on the evaluation scenarios.
    pub final_rate: Rate,
    /// rbf-success trained offline on `offline_trials` random-angle trials, on the same
    /// scenarios.
    pub offline_rate: Rate,
    /// `final_rate` minus `offline_rate`, trial by trial.
    pub difference: PairedDifference,
    /// McNemar's exact p of the two on the paired trials.
    pub mcnemar_p: f64,
    /// Store ids: the learning shots, the greedy evaluation, the offline collection and the
    /// offline evaluation.
    pub experiments: [i64; 4],
}

/// Learns on `options.trials` collection scenarios, then scores the result and the offline
/// model, storing every experiment in `store`.
pub fn learn(
    store: &mut Store,
    config: &ExperimentConfig,
    options: &LearnOptions,
    progress: &dyn Progress,
) -> Result<LearnReport> {
    options.exploration.check()?;
    if options.retrain_every == 0 {
        return Err(LabError::Protocol(
            "learn: retrain every 0 shots: give at least 1".into(),
        ));
    }
    let arena = config.arena()?;
    let physics = arena.physics();
    let Learned {
        shots,
        curve,
        explored,
        model,
        training,
        versions,
    } = learn_shots(&arena, &physics, options, progress)?;
    let meta = learning_meta(config, options.seed, &model)?;
    let learn_id = store.insert_experiment(&meta, &shots)?;
    let scoring = Scoring {
        config,
        arena: &arena,
        split: Split::Evaluation,
        seed: options.seed,
        trials: options.eval_trials,
    };
    let greedy = scoring.run(store, &model, "evaluating the learner", progress)?;
    let collection = collect_step(
        store,
        config,
        options.seed,
        options.offline_trials,
        progress,
    )?;
    let (offline, _) = fit_success(&collection.trials, &physics, options.seed)?;
    let offline_eval = scoring.run(store, &offline, "evaluating offline rbf-success", progress)?;
    let pairs = || outcome_pairs(&greedy.trials, &offline_eval.trials);
    Ok(LearnReport {
        seed: options.seed,
        curve,
        learning: Rate::new(success_count(&shots), shots.len() as u64),
        exploration_rate: explored as f64 / shots.len() as f64,
        model_versions: versions,
        training,
        final_rate: greedy.rate(),
        offline_rate: offline_eval.rate(),
        difference: paired_difference(pairs()),
        mcnemar_p: mcnemar_paired(pairs()),
        experiments: [learn_id, greedy.id, collection.id, offline_eval.id],
    })
}

/// What the learner played and became.
struct Learned {
    shots: Vec<TrialRecord>,
    curve: Vec<CurvePoint>,
    explored: usize,
    model: ShotModel,
    training: Training,
    versions: u32,
}

/// Plays the learning shots batch by batch, retraining after each.
fn learn_shots(
    arena: &ShootArena,
    physics: &ShotPhysics,
    options: &LearnOptions,
    progress: &dyn Progress,
) -> Result<Learned> {
    let gap = GapPolicy::new(arena);
    let mut shots: Vec<TrialRecord> = Vec::new();
    let mut curve = Vec::new();
    let mut explored_total = 0;
    let mut model: Option<(ShotModel, Training)> = None;
    let mut version = 0;
    while (shots.len() as u64) < options.trials {
        let start = shots.len() as u64;
        let end = (start + options.retrain_every).min(options.trials);
        let exploit: &dyn ShotPolicy = match &model {
            Some((model, _)) => model,
            None => &gap,
        };
        let shots_played = IndexRange::counted_from_one(start, end);
        let name = format!("shots {shots_played} (model {version})");
        let batch = step(progress, &name, end - start, || {
            play_batch(arena, options, start..end, exploit, progress)
        })?;
        let explored = batch.iter().filter(|(_, explored)| *explored).count();
        explored_total += explored;
        let scored = batch.iter().filter(|(trial, _)| trial.success).count();
        let n = (end - start) as f64;
        curve.push(CurvePoint {
            trials: end,
            rate: scored as f64 / n,
            explored: explored as f64 / n,
            model_version: version,
        });
        shots.extend(batch.into_iter().map(|(trial, _)| trial));
        version += 1;
        let name = format!("training model {version} on {end} shots");
        let trained = step(progress, &name, 1, || {
            fit_success(&shots, physics, options.seed)
        });
        model = Some(trained.map_err(|error| match error {
            LabError::ShotModel(source) => LabError::Retrain {
                source,
                version,
                shots: end,
            },
            other => other,
        })?);
    }
    let (model, training) = model.ok_or_else(|| {
        LabError::Protocol("learn: no shots to learn from: give at least 1 trial".into())
    })?;
    Ok(Learned {
        shots,
        curve,
        explored: explored_total,
        model,
        training,
        versions: version,
    })
}

/// Plays collection trials `range`, each exploring (a uniform angle) with the schedule's
/// probability, else shooting as `exploit` says; returns each with whether it explored.
fn play_batch(
    arena: &ShootArena,
    options: &LearnOptions,
    range: std::ops::Range<u64>,
    exploit: &dyn ShotPolicy,
    progress: &dyn Progress,
) -> Result<Vec<(TrialRecord, bool)>> {
    range
        .into_par_iter()
        .map(|index| {
            if progress.stopped() {
                return Err(LabError::Interrupted);
            }
            let mut rng = stream(options.seed, Split::Collection, index, Purpose::Policy);
            let explore = rng.random::<f64>() < options.exploration.rate(index);
            let record = arena.run(
                options.seed,
                Split::Collection,
                index,
                |view| {
                    if explore {
                        RandomPolicy.choose(view, &mut rng)
                    } else {
                        exploit.choose(view, &mut rng)
                    }
                },
                false,
            )?;
            progress.done(&());
            Ok((record, explore))
        })
        .collect()
}

/// The learner's shots: kind `learn`, policy rbf-success, with its last model.
fn learning_meta(
    config: &ExperimentConfig,
    seed: u64,
    model: &ShotModel,
) -> Result<ExperimentMeta> {
    Ok(ExperimentMeta {
        model: Some(model.to_json()?),
        ..config.meta("learn", PolicyKind::RbfSuccess, seed, Split::Collection)
    })
}
