//! Training the models: the paper's regression on successful shots, the success model
//! factored or joint, each network's settings chosen by a cross-validated grid search.

use hymas_rbf::{
    Dataset, Fit, GridBase, GridSearchParams, HybridParams, LogisticParams, ParamGuard,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::inputs::{SuccessParts, factored_probability};
use super::{ModelKind, Networks, Result, ShotModel, ShotModelError};
use crate::shooting::{PaperVariant, ShotEnd, ShotPhysics, ShotSample};

/// The settings a search chose for the success model, to refit it with
/// ([`ShotModel::refit_success`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SuccessSettings {
    /// The network's trainer, with the chosen centres, width and ridge.
    pub trainer: GridBase,
    /// The cross-validated log-loss the search measured for them.
    pub cv_score: f64,
}

/// How the model was chosen, for the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Training {
    /// Shots used (before mirroring).
    pub trials: usize,
    /// Centres of the chosen network.
    pub centres: usize,
    /// Mean cross-validated objective of the chosen settings.
    pub cv_score: f64,
}

impl ShotModel {
    /// Trains the paper's regression as `variant` says on the successful shots of
    /// `shots`.
    pub fn train_paper_variant(
        shots: &[ShotSample],
        variant: PaperVariant,
        seed: u64,
    ) -> Result<(Self, Training)> {
        let successes: Vec<&ShotSample> = shots.iter().filter(|t| t.success()).collect();
        let mut rows = Vec::new();
        let mut targets = Vec::new();
        for (k, trial) in successes.iter().enumerate() {
            let step3 = match (variant, trial.step3) {
                (PaperVariant::Step3, None) => {
                    return Err(ShotModelError::NoStep3 { variant, shot: k });
                }
                (PaperVariant::Step3, step3) => step3,
                _ => None,
            };
            let view = trial.situation;
            let images: &[bool] = if variant.mirrors() {
                &[false, true]
            } else {
                &[false]
            };
            for &mirrored in images {
                let (inputs, sign) = variant.network_inputs(&view, step3, mirrored);
                rows.push(inputs);
                targets.push(vec![sign * trial.theta_s]);
            }
        }
        let data = dataset(&rows, &targets)?;
        let grid = GridSearchParams {
            centres: vec![10, 25, 50, 100],
            width_scales: vec![1.0, 2.0, 4.0, 8.0],
            ridges: vec![1e-6, 1e-3, 1e-1],
            folds: 5,
            seed,
            base: GridBase::Hybrid(HybridParams::new(10).seed(seed)),
        };
        let (mut model, training, _) =
            Self::search(ModelKind::RbfPaper, &grid, &data, successes.len())?;
        model.variant = variant;
        Ok((model, training))
    }

    /// Trains the success model on every shot of `shots`, played with `physics`: factored
    /// when every intercepted shot says which defender touched the ball and each network
    /// has [`ShotModel::MIN_FACTOR_ROWS`] rows to learn from in each fold, the joint network
    /// ([`ShotModel::search_success`]) otherwise.
    pub fn train_success(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        seed: u64,
    ) -> Result<(Self, Training)> {
        if !factorable(shots) {
            return Self::search_success(shots, physics, seed)
                .map(|(model, training, _)| (model, training));
        }
        Self::train_factored(shots, physics, seed)
    }

    /// The factored success model: each network's settings chosen by its own grid search;
    /// the reported score is the product's log-loss on held-out shots, five folds.
    fn train_factored(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        seed: u64,
    ) -> Result<(Self, Training)> {
        let name = ModelKind::RbfSuccess.name();
        check_trials(ModelKind::RbfSuccess, shots.len())?;
        let parts: Vec<SuccessParts> = shots
            .iter()
            .map(|shot| SuccessParts::of(physics, &shot.situation, shot.theta_s))
            .collect();
        let all: Vec<usize> = (0..shots.len()).collect();
        let (defender_data, miss_data) = factor_data(shots, &parts, &all)?;
        // Each network is refit on every fold's training shots below, for the score: no
        // setting may ask for more centres than the smallest of them has rows. (With 1000
        // shots that is several hundred, above every setting; with a hundred or two, the
        // largest settings would fail there.)
        let fold_rows = (0..FACTOR_FOLDS)
            .map(|fold| {
                let train: Vec<usize> = all
                    .iter()
                    .copied()
                    .filter(|k| k % FACTOR_FOLDS != fold)
                    .collect();
                let (defender, miss) = factor_data(shots, &parts, &train)?;
                Ok((defender.len(), miss.len()))
            })
            .collect::<Result<Vec<_>>>()?;
        let within = |rows: usize| {
            let mut grid = factor_grid(seed);
            grid.centres.retain(|&m| m <= rows);
            grid
        };
        let defender_grid = within(fold_rows.iter().map(|r| r.0).min().unwrap_or(0));
        let miss_grid = within(fold_rows.iter().map(|r| r.1).min().unwrap_or(0));
        // The two searches, and the folds below, are independent: each core takes one.
        let (defender_trainer, miss_trainer) = rayon::join(
            || best_trainer(&defender_grid, &defender_data, "its defender network"),
            || best_trainer(&miss_grid, &miss_data, "its miss network"),
        );
        let (defender_trainer, miss_trainer) = (defender_trainer?, miss_trainer?);
        let fit = |trainer: &GridBase, data: &Dataset| {
            trainer.fit(data).map_err(|error| ShotModelError::Fit {
                network: name.to_owned(),
                error,
            })
        };
        let folds = (0..FACTOR_FOLDS)
            .into_par_iter()
            .map(|fold| {
                let (train, test): (Vec<usize>, Vec<usize>) =
                    all.iter().partition(|&&k| k % FACTOR_FOLDS != fold);
                let (defender_rows, miss_rows) = factor_data(shots, &parts, &train)?;
                let defender = fit(&defender_trainer, &defender_rows)?;
                let miss = fit(&miss_trainer, &miss_rows)?;
                Ok(test
                    .into_iter()
                    .map(|k| {
                        let p = factored_probability(&defender, &miss, &parts[k]);
                        (p, f64::from(u8::from(shots[k].success())))
                    })
                    .collect::<Vec<_>>())
            })
            .collect::<Result<Vec<_>>>()?;
        let (held_out, targets): (Vec<f64>, Vec<f64>) = folds.into_iter().flatten().unzip();
        let cv_score = hymas_rbf::log_loss(&held_out, &targets);
        let (defender, miss) = rayon::join(
            || fit(&defender_trainer, &defender_data),
            || fit(&miss_trainer, &miss_data),
        );
        let defender = defender?;
        let training = Training {
            trials: shots.len(),
            centres: defender.n_centres(),
            cv_score,
        };
        let model = Self {
            kind: ModelKind::RbfSuccess,
            networks: Networks::Factored {
                defender,
                miss: Box::new(miss?),
            },
            physics: Some(physics.clone()),
            variant: PaperVariant::Paper,
            cv_score,
        };
        Ok((model, training))
    }

    /// The joint success model, one network of all five inputs, and the settings its search
    /// chose, for [`ShotModel::refit_success`].
    pub fn search_success(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        seed: u64,
    ) -> Result<(Self, Training, SuccessSettings)> {
        let data = success_data(shots, physics)?;
        let grid = GridSearchParams {
            centres: vec![25, 50, 100],
            width_scales: vec![1.0, 2.0, 4.0],
            ridges: vec![1e-3, 1e-2, 1e-1],
            folds: 5,
            seed,
            base: GridBase::Logistic(LogisticParams::new(HybridParams::new(25).seed(seed))),
        };
        let (mut model, training, trainer) =
            Self::search(ModelKind::RbfSuccess, &grid, &data, shots.len())?;
        model.physics = Some(physics.clone());
        let settings = SuccessSettings {
            trainer,
            cv_score: training.cv_score,
        };
        Ok((model, training, settings))
    }

    /// The success model fitted on `shots` with `settings` from an earlier
    /// [`ShotModel::search_success`], without searching again: how a team retraining
    /// during play keeps each retrain short.
    pub fn refit_success(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        settings: &SuccessSettings,
    ) -> Result<Self> {
        let data = success_data(shots, physics)?;
        let network = settings
            .trainer
            .fit(&data)
            .map_err(|error| ShotModelError::Fit {
                network: ModelKind::RbfSuccess.name().to_owned(),
                error,
            })?;
        Ok(Self {
            kind: ModelKind::RbfSuccess,
            networks: Networks::One(network),
            physics: Some(physics.clone()),
            variant: PaperVariant::Paper,
            cv_score: settings.cv_score,
        })
    }

    fn search(
        kind: ModelKind,
        grid: &GridSearchParams,
        data: &Dataset,
        trials: usize,
    ) -> Result<(Self, Training, GridBase)> {
        let model_error = |error: hymas_rbf::RbfError| ShotModelError::Fit {
            network: kind.name().to_owned(),
            error,
        };
        check_trials(kind, trials)?;
        let report = grid
            .check()
            .map_err(model_error)?
            .run(data, &mut |_, _| {})
            .map_err(model_error)?;
        let cv_score = report.points[report.best].cv.objective();
        let network = report.best_trainer.fit(data).map_err(model_error)?;
        let training = Training {
            trials,
            centres: network.n_centres(),
            cv_score,
        };
        Ok((
            Self {
                kind,
                networks: Networks::One(network),
                physics: None,
                variant: PaperVariant::Paper,
                cv_score,
            },
            training,
            report.best_trainer,
        ))
    }
}

/// Folds of the factored model's held-out score.
const FACTOR_FOLDS: usize = 5;

/// The factored model's rows from the shots `which`. Defender network: each defender of
/// each shot the other defender did not intercept, 1 when it did. Miss network: each shot
/// both defenders let through that scored or missed, 1 when it missed.
pub(super) fn factor_data(
    shots: &[ShotSample],
    parts: &[SuccessParts],
    which: &[usize],
) -> Result<(Dataset, Dataset)> {
    let (mut defender_rows, mut defender_targets) = (Vec::new(), Vec::new());
    let (mut miss_rows, mut miss_targets) = (Vec::new(), Vec::new());
    for &k in which {
        let end = shots[k].end;
        for (index, inputs) in parts[k].defenders.iter().enumerate() {
            let other = ShotEnd::Intercepted(Some(1 - index));
            if end != other {
                defender_rows.push(inputs.inputs().to_vec());
                let intercepted = end == ShotEnd::Intercepted(Some(index));
                defender_targets.push(vec![f64::from(u8::from(intercepted))]);
            }
        }
        if matches!(end, ShotEnd::Goal | ShotEnd::Missed) {
            miss_rows.push(vec![parts[k].post_margin]);
            miss_targets.push(vec![f64::from(u8::from(end == ShotEnd::Missed))]);
        }
    }
    Ok((
        dataset(&defender_rows, &defender_targets)?,
        dataset(&miss_rows, &miss_targets)?,
    ))
}

/// Whether the factored model can learn from `shots`: each says which defender, if any,
/// touched the ball, and in every fold's training shots both networks have
/// [`ShotModel::MIN_FACTOR_ROWS`] rows (a defender row needs a shot the other defender did
/// not stop, a miss row a shot that scored or missed).
pub(super) fn factorable(shots: &[ShotSample]) -> bool {
    if shots.iter().any(|s| s.end == ShotEnd::Intercepted(None)) {
        return false;
    }
    (0..FACTOR_FOLDS).all(|fold| {
        let train = shots
            .iter()
            .enumerate()
            .filter(|(k, _)| k % FACTOR_FOLDS != fold)
            .map(|(_, s)| s.end);
        let (mut defender, mut miss) = (0, 0);
        for end in train {
            defender += match end {
                ShotEnd::Intercepted(_) => 1,
                _ => 2,
            };
            miss += usize::from(matches!(end, ShotEnd::Goal | ShotEnd::Missed));
        }
        defender >= ShotModel::MIN_FACTOR_ROWS && miss >= ShotModel::MIN_FACTOR_ROWS
    })
}

/// The grid each factor's settings are chosen on.
fn factor_grid(seed: u64) -> GridSearchParams {
    GridSearchParams {
        centres: vec![10, 25, 50, 100],
        width_scales: vec![1.0, 2.0, 4.0],
        ridges: vec![1e-3, 1e-2, 1e-1],
        folds: FACTOR_FOLDS,
        seed,
        base: GridBase::Logistic(LogisticParams::new(HybridParams::new(25).seed(seed))),
    }
}

/// The settings `grid` finds best on `data`, for rbf-success's network `which`.
fn best_trainer(grid: &GridSearchParams, data: &Dataset, which: &str) -> Result<GridBase> {
    let error = |error: hymas_rbf::RbfError| ShotModelError::Fit {
        network: format!("rbf-success, {which}"),
        error,
    };
    let report = grid
        .check()
        .map_err(error)?
        .run(data, &mut |_, _| {})
        .map_err(error)?;
    Ok(report.best_trainer)
}

fn check_trials(kind: ModelKind, trials: usize) -> Result<()> {
    if trials < 20 {
        return Err(ShotModelError::TooFewTrials {
            policy: kind,
            trials,
        });
    }
    Ok(())
}

/// The joint model's rows: its inputs for each shot, and 1 for a goal.
fn success_data(shots: &[ShotSample], physics: &ShotPhysics) -> Result<Dataset> {
    let mut rows = Vec::new();
    let mut targets = Vec::new();
    for shot in shots {
        let parts = SuccessParts::of(physics, &shot.situation, shot.theta_s);
        rows.push(parts.joint_inputs().to_vec());
        targets.push(vec![f64::from(u8::from(shot.success()))]);
    }
    dataset(&rows, &targets)
}

fn dataset(rows: &[Vec<f64>], targets: &[Vec<f64>]) -> Result<Dataset> {
    Dataset::from_rows(rows, targets).map_err(ShotModelError::Data)
}
