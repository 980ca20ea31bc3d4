//! Training a shooting model on a stored collection, as `hymas shoot train` does.

use crate::error::{LabError, Result};
use crate::experiments::ExperimentConfig;
use hymas_team::shooting::{ModelKind, PaperVariant, ShotModel, Training};

use crate::policies::{fit_paper, fit_success};
use crate::store::Store;

/// What to train on what.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrainRequest {
    /// The model.
    pub model: ModelKind,
    /// The collection experiment to learn from; `None` for the newest.
    pub experiment: Option<i64>,
    /// Seed of k-means and the cross-validation folds.
    pub seed: u64,
    /// How rbf-paper learns ([`PaperVariant::Paper`], the only one rbf-success takes).
    pub paper_variant: PaperVariant,
}

/// A model trained on a stored experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Trained {
    /// The model.
    pub model: ShotModel,
    /// How it was chosen.
    pub training: Training,
    /// The experiment it learned from.
    pub experiment: i64,
}

/// Trains `request.model` on the trials of the experiment it names.
pub fn train(store: &Store, request: &TrainRequest) -> Result<Trained> {
    let variant = request.paper_variant;
    if request.model == ModelKind::RbfSuccess && variant != PaperVariant::Paper {
        return Err(LabError::NoVariant(variant));
    }
    let source = match request.experiment {
        Some(id) => store.experiment(id)?,
        None => store.latest("collect")?.ok_or_else(|| {
            LabError::NotFound(format!(
                "{} holds no collection: run `hymas shoot collect` first",
                store.path().display()
            ))
        })?,
    };
    let trials = store.trials(source.id)?;
    let arena = ExperimentConfig::from_json(&source.meta.config)?.arena()?;
    let physics = arena.physics();
    let (model, training) = match request.model {
        ModelKind::RbfPaper => fit_paper(&trials, variant, request.seed)?,
        ModelKind::RbfSuccess => fit_success(&trials, &physics, request.seed)?,
    };
    Ok(Trained {
        model,
        training,
        experiment: source.id,
    })
}
