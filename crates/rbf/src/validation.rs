//! Scores, k-fold cross-validation and a grid search over M, width scale and ridge lambda.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::error::{RbfError, Result, invalid};
use crate::hybrid::HybridParams;
use crate::logistic::LogisticParams;
use crate::network::{OutputKind, RbfNetwork};

/// Anything that turns a dataset into a network: the checked (and unchecked) parameters of
/// every trainer. Cross-validation and grid search work through it.
pub trait Fit {
    /// Fits a network to `data`.
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork>;
}

/// Root mean squared error over all cells of row-major `predicted` and `targets`.
pub fn rmse(predicted: &[f64], targets: &[f64]) -> f64 {
    let sse: f64 = predicted
        .iter()
        .zip(targets)
        .map(|(p, t)| (p - t) * (p - t))
        .sum();
    (sse / targets.len().max(1) as f64).sqrt()
}

/// Mean binary cross-entropy (natural log) of probabilities against 0/1 targets; each
/// probability is clipped to [1e-15, 1 - 1e-15] as scikit-learn does.
pub fn log_loss(probabilities: &[f64], targets: &[f64]) -> f64 {
    let total: f64 = probabilities
        .iter()
        .zip(targets)
        .map(|(p, t)| {
            let p = p.clamp(1e-15, 1.0 - 1e-15);
            -(t * p.ln() + (1.0 - t) * (1.0 - p).ln())
        })
        .sum();
    total / targets.len().max(1) as f64
}

/// Fraction of probabilities on the same side of 0.5 as their 0/1 target.
pub fn accuracy(probabilities: &[f64], targets: &[f64]) -> f64 {
    let right = probabilities
        .iter()
        .zip(targets)
        .filter(|(p, t)| (**p >= 0.5) == (**t >= 0.5))
        .count();
    right as f64 / targets.len().max(1) as f64
}

/// `0..n` in a seeded random order.
pub(crate) fn shuffled_indices(n: usize, seed: u64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    order
}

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
    if folds < 2 {
        return Err(invalid(
            "folds",
            format!("cross-validation needs at least 2 folds, got {folds}"),
        ));
    }
    if folds > data.len() {
        return Err(RbfError::InvalidData(format!(
            "{folds} folds need at least {folds} samples, got {}",
            data.len()
        )));
    }
    let order = shuffled_indices(data.len(), seed);
    let n = data.len();
    let mut report = CvReport {
        folds: Vec::with_capacity(folds),
    };
    for f in 0..folds {
        let (lo, hi) = (f * n / folds, (f + 1) * n / folds);
        let test: Vec<usize> = order[lo..hi].to_vec();
        let train: Vec<usize> = order[..lo].iter().chain(&order[hi..]).copied().collect();
        let net = trainer.fit(&data.subset(&train))?;
        report.folds.push(score(&net, &data.subset(&test), f)?);
    }
    Ok(report)
}

/// Which trainer a grid search varies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GridBase {
    /// Hybrid regression; the grid overrides `centres`, `width_scale` and `ridge`.
    Hybrid(HybridParams),
    /// Logistic classification; the grid overrides those fields of its hidden layer.
    Logistic(LogisticParams),
}

impl GridBase {
    fn with(&self, centres: usize, width_scale: f64, ridge: f64) -> GridBase {
        let set = |h: &HybridParams| HybridParams {
            centres,
            width_scale,
            ridge,
            ..h.clone()
        };
        match self {
            GridBase::Hybrid(h) => GridBase::Hybrid(set(h)),
            GridBase::Logistic(l) => GridBase::Logistic(LogisticParams {
                hidden: set(&l.hidden),
                ..l.clone()
            }),
        }
    }

    /// The hidden-layer parameters.
    pub fn hidden(&self) -> &HybridParams {
        match self {
            GridBase::Hybrid(h) => h,
            GridBase::Logistic(l) => &l.hidden,
        }
    }
}

impl Fit for GridBase {
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        match self {
            GridBase::Hybrid(h) => Fit::fit(h, data),
            GridBase::Logistic(l) => Fit::fit(l, data),
        }
    }
}

/// Parameters of a grid search: every combination of the three lists is cross-validated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridSearchParams {
    /// Candidate numbers of centres M (each >= 1).
    pub centres: Vec<usize>,
    /// Candidate width multipliers (each > 0).
    pub width_scales: Vec<f64>,
    /// Candidate ridge penalties (each >= 0).
    pub ridges: Vec<f64>,
    /// Number of folds k (>= 2).
    pub folds: usize,
    /// Seed of the fold split (the same split for every combination).
    pub seed: u64,
    /// The trainer whose settings are varied.
    pub base: GridBase,
}

impl Default for GridSearchParams {
    fn default() -> Self {
        Self {
            centres: vec![25, 50, 100, 200],
            width_scales: vec![1.0, 2.0, 4.0, 8.0],
            ridges: vec![1e-8, 1e-5, 1e-2],
            folds: 5,
            seed: 0,
            base: GridBase::Hybrid(HybridParams::default()),
        }
    }
}

impl GridSearchParams {
    /// Validates every list and the base trainer.
    pub fn check(&self) -> Result<GridSearchValidParams> {
        if self.centres.is_empty() || self.centres.contains(&0) {
            return Err(invalid(
                "centres",
                "needs at least one candidate, each >= 1",
            ));
        }
        if self.width_scales.is_empty()
            || self
                .width_scales
                .iter()
                .any(|s| !(s.is_finite() && *s > 0.0))
        {
            return Err(invalid(
                "width_scales",
                "needs at least one candidate, each > 0",
            ));
        }
        if self.ridges.is_empty() || self.ridges.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
            return Err(invalid("ridges", "needs at least one candidate, each >= 0"));
        }
        if self.folds < 2 {
            return Err(invalid(
                "folds",
                format!("needs at least 2 folds, got {}", self.folds),
            ));
        }
        for &m in &self.centres {
            let candidate = self.base.with(m, self.width_scales[0], self.ridges[0]);
            match &candidate {
                GridBase::Hybrid(h) => h.check().map(drop)?,
                GridBase::Logistic(l) => l.check().map(drop)?,
            }
        }
        Ok(GridSearchValidParams(self.clone()))
    }
}

/// One cross-validated combination.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridPoint {
    /// Number of centres.
    pub centres: usize,
    /// Width multiplier.
    pub width_scale: f64,
    /// Ridge penalty.
    pub ridge: f64,
    /// Its per-fold scores.
    pub cv: CvReport,
}

/// Every combination's scores and the best one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridSearchReport {
    /// Results, in the order tried (centres, then width scales, then ridges).
    pub points: Vec<GridPoint>,
    /// Index in `points` of the lowest mean RMSE (log-loss for classifiers); the first on ties.
    pub best: usize,
    /// The trainer with the best settings, ready to fit on all data.
    pub best_trainer: GridBase,
}

/// Checked [`GridSearchParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct GridSearchValidParams(GridSearchParams);

impl GridSearchValidParams {
    /// Number of combinations that will be tried on `data` (those with M larger than a
    /// training fold are skipped).
    pub fn combinations(&self, data: &Dataset) -> usize {
        let p = &self.0;
        let usable = p
            .centres
            .iter()
            .filter(|&&m| m <= train_size(data.len(), p.folds))
            .count();
        usable * p.width_scales.len() * p.ridges.len()
    }

    /// Runs the search; `progress(done, total)` is called after each combination.
    pub fn run(
        &self,
        data: &Dataset,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<GridSearchReport> {
        let p = &self.0;
        let total = self.combinations(data);
        if total == 0 {
            return Err(RbfError::InvalidData(format!(
                "every candidate M exceeds the {} samples of a training fold",
                train_size(data.len(), p.folds)
            )));
        }
        let mut points = Vec::with_capacity(total);
        let mut best: Option<(f64, usize, GridBase)> = None;
        for &m in p
            .centres
            .iter()
            .filter(|&&m| m <= train_size(data.len(), p.folds))
        {
            for &scale in &p.width_scales {
                for &ridge in &p.ridges {
                    let trainer = p.base.with(m, scale, ridge);
                    let cv = cross_validate(&trainer, data, p.folds, p.seed)?;
                    let objective = cv.objective();
                    if best.as_ref().is_none_or(|(b, _, _)| objective < *b) {
                        best = Some((objective, points.len(), trainer));
                    }
                    points.push(GridPoint {
                        centres: m,
                        width_scale: scale,
                        ridge,
                        cv,
                    });
                    progress(points.len(), total);
                }
            }
        }
        let (_, best, best_trainer) =
            best.ok_or_else(|| RbfError::InvalidData("no combination could be scored".into()))?;
        Ok(GridSearchReport {
            points,
            best,
            best_trainer,
        })
    }
}

/// Smallest training-fold size of a k-fold split of n samples.
fn train_size(n: usize, folds: usize) -> usize {
    n - n.div_ceil(folds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_partition_the_samples() {
        let order = shuffled_indices(10, 1);
        let mut sorted = order.clone();
        sorted.sort();
        assert_eq!(sorted, (0..10).collect::<Vec<_>>());
        assert_eq!(train_size(10, 3), 6);
    }

    #[test]
    fn log_loss_of_perfect_guesses_is_small() {
        assert!(log_loss(&[1.0, 0.0], &[1.0, 0.0]) < 1e-14);
        assert_eq!(accuracy(&[0.9, 0.2, 0.6], &[1.0, 0.0, 0.0]), 2.0 / 3.0);
    }
}
