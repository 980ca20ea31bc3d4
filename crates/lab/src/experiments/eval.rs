//! Scoring one policy on fresh evaluation scenarios, as `hymas shoot eval` does.

use crate::error::{LabError, Result};
use crate::experiments::{ExperimentConfig, ExperimentPlan, Outcome, run_experiment};
use hymas_team::shooting::ShotModel;

use crate::policies::{CenterPolicy, GapPolicy, PolicyKind, RandomPolicy, ShotPolicy};
use crate::protocol::{ShootArena, Split};
use crate::store::Store;
use hymas_watch::Watch;

/// What an evaluation plays.
#[derive(Debug, Clone)]
pub struct EvalRequest {
    /// The policy scored.
    pub policy: PolicyKind,
    /// Its trained model, for `rbf-paper` and `rbf-success`.
    pub model: Option<ShotModel>,
    /// The run seed.
    pub seed: u64,
    /// Evaluation trials to play.
    pub trials: u64,
}

/// Plays `request` on the evaluation split and stores it as an `eval` experiment.
pub fn evaluate(
    store: &mut Store,
    config: &ExperimentConfig,
    request: EvalRequest,
    progress: &(dyn Watch + Sync),
) -> Result<Outcome> {
    let arena = config.arena()?;
    let policy = policy_for(request.policy, &arena, request.model)?;
    let plan = ExperimentPlan {
        config,
        arena: &arena,
        kind: "eval",
        split: Split::Evaluation,
        seed: request.seed,
        trials: request.trials,
        policy: policy.as_ref(),
    };
    run_experiment(store, &plan, progress)
}

/// The policy `kind` for the trials of `arena`; a learned one follows `model`, which must
/// be of its kind.
pub fn policy_for(
    kind: PolicyKind,
    arena: &ShootArena,
    model: Option<ShotModel>,
) -> Result<Box<dyn ShotPolicy>> {
    Ok(match kind {
        PolicyKind::Random => Box::new(RandomPolicy),
        PolicyKind::Center => Box::new(CenterPolicy),
        PolicyKind::Gap => Box::new(GapPolicy::new(arena)),
        PolicyKind::RbfPaper | PolicyKind::RbfSuccess => {
            let model = model.ok_or(LabError::MissingModel { policy: kind })?;
            if kind.model() != Some(model.kind()) {
                return Err(LabError::WrongModel {
                    found: model.kind().into(),
                    wanted: kind,
                });
            }
            Box::new(model)
        }
        PolicyKind::Oracle => {
            return Err(LabError::Protocol(
                "the oracle tries several angles a scenario; it runs within the reproduction"
                    .into(),
            ));
        }
    })
}
