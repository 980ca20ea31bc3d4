//! Hybrid training (Moody & Darken): k-means++ centres, a width rule, ridge output weights.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::dataset::{Dataset, shuffled_indices};
use crate::error::{RbfError, Result};
use crate::fit::{Fit, ParamGuard};
use crate::kmeans::{dist2, kmeans};
use crate::least_squares::Solver;
use crate::metrics::rmse;
use crate::network::{RbfNetwork, Standardiser, Widths};
use crate::output_layer::{fit_output_weights, skeleton};
use crate::range::{Range, check_each, check_range};

/// How the Gaussian widths are set once the centres are known (standardised units; the
/// result is then multiplied by [`HybridParams::width_scale`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WidthRule {
    /// Haykin's rule: one sigma = d_max / sqrt(2M), d_max the largest distance between
    /// centres. Often too narrow in several dimensions; scale it or validate it.
    Haykin,
    /// Per centre: the mean distance to its `neighbours` nearest other centres.
    NearestCentres {
        /// How many nearest centres to average over (>= 1, < M).
        neighbours: usize,
    },
    /// One given sigma.
    Fixed(f64),
    /// Haykin's sigma times the best of `scales`, judged by RMSE on a seeded hold-out split
    /// of `holdout_fraction` of the data; the final network is then fitted on all of it.
    Validated {
        /// Multipliers of Haykin's sigma to try (each > 0).
        scales: Vec<f64>,
        /// Fraction of samples held out, in (0, 1).
        holdout_fraction: f64,
    },
}

/// Parameters of hybrid training. Check them with [`check`](ParamGuard::check), then call
/// [`fit`](Fit::fit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HybridParams {
    /// Number of Gaussian centres M (>= 1, at most the number of samples).
    pub centres: usize,
    /// How widths are chosen.
    pub width_rule: WidthRule,
    /// Multiplier applied to the rule's widths (> 0).
    pub width_scale: f64,
    /// Ridge penalty lambda on the output weights (>= 0; the bias is not penalised). It is
    /// absolute, as in scikit-learn's `Ridge(alpha)`: it does not scale with the sample count.
    pub ridge: f64,
    /// Cap on Lloyd iterations after k-means++ seeding (>= 1).
    pub max_kmeans_iterations: usize,
    /// Lloyd stops when no centre moves more than this (squared, relative to the data's variance).
    pub kmeans_tolerance: f64,
    /// Linear solver for the output weights.
    pub solver: Solver,
    /// Standardise inputs to zero mean and unit variance inside the model.
    pub standardise: bool,
    /// Seed of the k-means++ draws (and of the hold-out split for [`WidthRule::Validated`]).
    pub seed: u64,
}

impl Default for HybridParams {
    fn default() -> Self {
        Self {
            centres: 50,
            width_rule: WidthRule::Haykin,
            width_scale: 1.0,
            ridge: 1e-6,
            max_kmeans_iterations: 100,
            kmeans_tolerance: 1e-6,
            solver: Solver::Auto,
            standardise: true,
            seed: 0,
        }
    }
}

impl HybridParams {
    /// Default parameters with `centres` centres.
    pub fn new(centres: usize) -> Self {
        Self {
            centres,
            ..Self::default()
        }
    }

    /// Sets the width rule.
    pub fn width_rule(mut self, rule: WidthRule) -> Self {
        self.width_rule = rule;
        self
    }

    /// Sets the width multiplier.
    pub fn width_scale(mut self, scale: f64) -> Self {
        self.width_scale = scale;
        self
    }

    /// Sets the ridge penalty.
    pub fn ridge(mut self, lambda: f64) -> Self {
        self.ridge = lambda;
        self
    }

    /// Sets the linear solver.
    pub fn solver(mut self, solver: Solver) -> Self {
        self.solver = solver;
        self
    }

    /// Turns input standardisation on or off.
    pub fn standardise(mut self, on: bool) -> Self {
        self.standardise = on;
        self
    }

    /// Sets the seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the Lloyd iteration cap.
    pub fn max_kmeans_iterations(mut self, n: usize) -> Self {
        self.max_kmeans_iterations = n;
        self
    }
}

impl ParamGuard for HybridParams {
    type Checked = HybridValidParams;

    /// Validates every parameter; no data is looked at.
    fn check(&self) -> Result<HybridValidParams> {
        check_range("centres", self.centres as f64, Range::AtLeast(1.0))?;
        check_range("width_scale", self.width_scale, Range::Positive)?;
        check_range("ridge", self.ridge, Range::AtLeast(0.0))?;
        let iterations = self.max_kmeans_iterations as f64;
        check_range("max_kmeans_iterations", iterations, Range::AtLeast(1.0))?;
        check_range(
            "kmeans_tolerance",
            self.kmeans_tolerance,
            Range::AtLeast(0.0),
        )?;
        self.width_rule.check(self.centres)?;
        Ok(HybridValidParams(self.clone()))
    }
}

impl WidthRule {
    /// Validates the rule's own numbers for a layer of `centres` centres.
    fn check(&self, centres: usize) -> Result<()> {
        match self {
            WidthRule::Haykin => Ok(()),
            WidthRule::NearestCentres { neighbours } => check_range(
                "width_rule.neighbours",
                *neighbours as f64,
                Range::HalfOpen(1.0, centres as f64),
            ),
            WidthRule::Fixed(sigma) => check_range("width_rule", *sigma, Range::Positive),
            WidthRule::Validated {
                scales,
                holdout_fraction,
            } => {
                check_each("width_rule.scales", scales.iter().copied(), Range::Positive)?;
                check_range(
                    "width_rule.holdout_fraction",
                    *holdout_fraction,
                    Range::Open(0.0, 1.0),
                )
            }
        }
    }
}

/// Checked [`HybridParams`], ready to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridValidParams(HybridParams);

impl HybridValidParams {
    /// The checked parameters.
    pub fn params(&self) -> &HybridParams {
        &self.0
    }
}

/// Fails on non-finite values or fewer samples than centres.
impl Fit for HybridValidParams {
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        let p = &self.0;
        data.check_for_fit(
            p.centres,
            &format!("hybrid training with {} centres", p.centres),
        )?;
        if let WidthRule::Validated {
            scales,
            holdout_fraction,
        } = &p.width_rule
        {
            return self.fit_validated(data, scales, *holdout_fraction);
        }
        let hidden = self.hidden_layer(&self.clusters(data), data.n_outputs())?;
        fit_output_weights(hidden, data, p.ridge, p.solver)
    }
}

/// The standardiser and k-means++ centres of a dataset: what a hidden layer takes from the
/// data whatever its width and ridge, so that a grid search clusters each fold once for
/// every width and ridge it tries.
#[derive(Debug, Clone)]
pub(crate) struct Clusters {
    standardiser: Standardiser,
    centres: Vec<f64>,
}

impl HybridValidParams {
    /// Standardises `data` and places the centres (any width rule but
    /// [`WidthRule::Validated`], which fits networks of its own). `data` has passed
    /// `check_for_fit`.
    pub(crate) fn clusters(&self, data: &Dataset) -> Clusters {
        let p = &self.0;
        let standardiser = if p.standardise {
            Standardiser::fit(data)
        } else {
            Standardiser::identity(data.n_inputs())
        };
        let d = data.n_inputs();
        let mut z = vec![0.0; data.inputs().len()];
        for (x, zi) in data.inputs().chunks_exact(d).zip(z.chunks_exact_mut(d)) {
            standardiser.apply(x, zi);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        let centres = kmeans(
            &z,
            d,
            p.centres,
            p.max_kmeans_iterations,
            p.kmeans_tolerance,
            &mut rng,
        );
        Clusters {
            standardiser,
            centres,
        }
    }

    /// The hidden layer on `clusters` with this rule's widths, its output weights zero.
    pub(crate) fn hidden_layer(&self, clusters: &Clusters, n_outputs: usize) -> Result<RbfNetwork> {
        let p = &self.0;
        let d = clusters.standardiser.mean.len();
        let widths = rule_widths(&clusters.centres, d, &p.width_rule, p.width_scale);
        skeleton(
            clusters.standardiser.clone(),
            clusters.centres.clone(),
            widths,
            n_outputs,
        )
    }

    fn fit_validated(
        &self,
        data: &Dataset,
        scales: &[f64],
        holdout_fraction: f64,
    ) -> Result<RbfNetwork> {
        let p = &self.0;
        if data.len() < 2 {
            return Err(RbfError::InvalidData(
                "validated widths need at least 2 samples to hold some out".into(),
            ));
        }
        // A stream of its own, so the hold-out split is not correlated with the k-means draws.
        const HOLDOUT_STREAM: u64 = 0x5eed_0f60_1d00_0001;
        let order = shuffled_indices(data.len(), p.seed ^ HOLDOUT_STREAM);
        let n_hold =
            ((data.len() as f64 * holdout_fraction).round() as usize).clamp(1, data.len() - 1);
        let (hold, train) = order.split_at(n_hold);
        let (train, hold) = (data.subset(train), data.subset(hold));
        let mut best: Option<(f64, f64)> = None;
        for &scale in scales {
            let trial = HybridParams {
                width_rule: WidthRule::Haykin,
                width_scale: p.width_scale * scale,
                ..p.clone()
            };
            // A scale that cannot be fitted on the smaller split is just not chosen.
            let Ok(net) = HybridValidParams(trial).fit(&train) else {
                continue;
            };
            let score = rmse(&net.predict_dataset(&hold)?, hold.targets());
            if best.is_none_or(|(b, _)| score < b) {
                best = Some((score, scale));
            }
        }
        let Some((_, scale)) = best else {
            return Err(RbfError::InvalidData(format!(
                "no width scale could be fitted on the {} training samples left after the hold-out split",
                train.len()
            )));
        };
        let chosen = HybridParams {
            width_rule: WidthRule::Haykin,
            width_scale: p.width_scale * scale,
            ..p.clone()
        };
        HybridValidParams(chosen).fit(data)
    }
}

/// Widths from a rule, times `scale`, for row-major `centres` of dimension `d`.
pub(crate) fn rule_widths(centres: &[f64], d: usize, rule: &WidthRule, scale: f64) -> Widths {
    let m = centres.len() / d;
    let c = |k: usize| &centres[k * d..(k + 1) * d];
    // A width must stay positive even when centres coincide (e.g. M = 1).
    let floor = |s: f64| if s > 1e-9 { s } else { 1.0 };
    match rule {
        WidthRule::Haykin | WidthRule::Validated { .. } => {
            let mut d_max = 0.0f64;
            for a in 0..m {
                for b in a + 1..m {
                    d_max = d_max.max(dist2(c(a), c(b)));
                }
            }
            Widths::Shared(floor(d_max.sqrt() / (2.0 * m as f64).sqrt()) * scale)
        }
        WidthRule::NearestCentres { neighbours } => {
            let widths = (0..m)
                .map(|a| {
                    let mut ds: Vec<f64> = (0..m)
                        .filter(|&b| b != a)
                        .map(|b| dist2(c(a), c(b)).sqrt())
                        .collect();
                    ds.sort_by(f64::total_cmp);
                    let k = (*neighbours).min(ds.len()).max(1);
                    floor(ds.iter().take(k).sum::<f64>() / k as f64) * scale
                })
                .collect();
            Widths::PerCentre(widths)
        }
        WidthRule::Fixed(s) => Widths::Shared(s * scale),
    }
}
