//! k-fold cross-validation: every sample scored once by a network that did not see it.

use serde::{Deserialize, Serialize};

use crate::dataset::{Dataset, shuffled_indices};
use crate::error::{RbfError, Result};
use crate::fit::Fit;
use crate::metrics::{accuracy, log_loss, rmse};
use crate::network::{OutputKind, RbfNetwork};
use crate::range::{Range, check_range};

/// Scores of one held-out fold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FoldScore {
    /// Fold index, from 0.
    pub fold: usize,
    /// Number of held-out samples.
    pub samples: usize,
    /// RMSE on the held-out samples (for a classifier: of the probabilities).
    pub rmse: f64,
    /// Log-loss, for a logistic network.
    pub log_loss: Option<f64>,
    /// Accuracy at threshold 0.5, for a logistic network.
    pub accuracy: Option<f64>,
}

/// Per-fold scores of a k-fold cross-validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CvReport {
    /// One entry per fold.
    pub folds: Vec<FoldScore>,
}

impl CvReport {
    fn mean(&self, f: impl Fn(&FoldScore) -> Option<f64>) -> Option<f64> {
        let v: Option<Vec<f64>> = self.folds.iter().map(f).collect();
        v.map(|v| v.iter().sum::<f64>() / v.len().max(1) as f64)
    }

    /// Mean RMSE over folds.
    pub fn mean_rmse(&self) -> f64 {
        self.mean(|f| Some(f.rmse)).unwrap_or(f64::NAN)
    }

    /// Mean log-loss over folds, for classifiers.
    pub fn mean_log_loss(&self) -> Option<f64> {
        self.mean(|f| f.log_loss)
    }

    /// Mean accuracy over folds, for classifiers.
    pub fn mean_accuracy(&self) -> Option<f64> {
        self.mean(|f| f.accuracy)
    }

    /// The score a search minimises: log-loss for classifiers, RMSE otherwise.
    pub fn objective(&self) -> f64 {
        self.mean_log_loss().unwrap_or_else(|| self.mean_rmse())
    }
}

/// Scores of `net` on `data`.
pub fn score(net: &RbfNetwork, data: &Dataset, fold: usize) -> Result<FoldScore> {
    let predicted = net.predict_dataset(data)?;
    let logistic = net.output_kind() == OutputKind::Logistic;
    Ok(FoldScore {
        fold,
        samples: data.len(),
        rmse: rmse(&predicted, data.targets()),
        log_loss: logistic.then(|| log_loss(&predicted, data.targets())),
        accuracy: logistic.then(|| accuracy(&predicted, data.targets())),
    })
}

/// k-fold cross-validation: samples are shuffled with `seed`, split into `folds` nearly equal
/// parts, and each part is scored by a network fitted on the others.
pub fn cross_validate(
    trainer: &dyn Fit,
    data: &Dataset,
    folds: usize,
    seed: u64,
) -> Result<CvReport> {
    let mut report = CvReport {
        folds: Vec::with_capacity(folds),
    };
    for (f, (train, test)) in fold_split(data.len(), folds, seed)?.into_iter().enumerate() {
        let net = trainer.fit(&data.subset(&train))?;
        report.folds.push(score(&net, &data.subset(&test), f)?);
    }
    Ok(report)
}

/// The rows of each fold of a k-fold split of `n` samples shuffled with `seed`: its
/// training rows, then its held-out rows.
pub(crate) fn fold_split(
    n: usize,
    folds: usize,
    seed: u64,
) -> Result<Vec<(Vec<usize>, Vec<usize>)>> {
    check_range("folds", folds as f64, Range::AtLeast(2.0))?;
    if folds > n {
        return Err(RbfError::InvalidData(format!(
            "{folds} folds need at least {folds} samples, got {n}"
        )));
    }
    let order = shuffled_indices(n, seed);
    Ok((0..folds)
        .map(|f| {
            let (lo, hi) = (f * n / folds, (f + 1) * n / folds);
            let test: Vec<usize> = order[lo..hi].to_vec();
            let train: Vec<usize> = order[..lo].iter().chain(&order[hi..]).copied().collect();
            (train, test)
        })
        .collect())
}
