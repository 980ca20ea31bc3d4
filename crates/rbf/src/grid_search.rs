//! A grid search over M, width scale and ridge lambda, each combination cross-validated.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::error::{RbfError, Result};
use crate::fit::ParamGuard;
use crate::fold_fits::Fold;
use crate::grid_base::GridBase;
use crate::hybrid::{HybridParams, WidthRule};
use crate::range::{Range, check_each, check_range};
use crate::validation::{CvReport, cross_validate};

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

impl ParamGuard for GridSearchParams {
    type Checked = GridSearchValidParams;

    /// Validates every list and the base trainer.
    fn check(&self) -> Result<GridSearchValidParams> {
        let centres = self.centres.iter().map(|&m| m as f64);
        check_each("centres", centres, Range::AtLeast(1.0))?;
        check_each(
            "width_scales",
            self.width_scales.iter().copied(),
            Range::Positive,
        )?;
        check_each("ridges", self.ridges.iter().copied(), Range::AtLeast(0.0))?;
        check_range("folds", self.folds as f64, Range::AtLeast(2.0))?;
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
        // Every combination is scored on the same folds; outside the validated width rule
        // (which fits networks of its own) their fits share each fold's work.
        let validated = matches!(p.base.hidden().width_rule, WidthRule::Validated { .. });
        let mut folds = if validated {
            None
        } else {
            Some(Fold::split(data, p.folds, p.seed)?)
        };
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
                    let cv = match &mut folds {
                        // The folds are independent: scored side by side, then the first
                        // error in fold order, as one after another would give.
                        Some(folds) => CvReport {
                            folds: folds
                                .par_iter_mut()
                                .map(|fold| fold.score(&trainer))
                                .collect::<Vec<_>>()
                                .into_iter()
                                .collect::<Result<_>>()?,
                        },
                        None => cross_validate(&trainer, data, p.folds, p.seed)?,
                    };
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
    use crate::dataset::shuffled_indices;

    #[test]
    fn folds_partition_the_samples() {
        let order = shuffled_indices(10, 1);
        let mut sorted = order.clone();
        sorted.sort();
        assert_eq!(sorted, (0..10).collect::<Vec<_>>());
        assert_eq!(train_size(10, 3), 6);
    }
}
