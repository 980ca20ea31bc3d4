//! Orthogonal least squares forward selection of centres (Chen, Cowan & Grant 1991).

use rand::SeedableRng;
use rand::seq::index::sample;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::error::{RbfError, Result};
use crate::fit::{Fit, ParamGuard};
use crate::hybrid::{WidthRule, rule_widths};
use crate::least_squares::{Accumulation, Solver, StreamedLeastSquares};
use crate::network::{RbfNetwork, Standardiser, Widths};
use crate::output_layer::{accumulate, fit_output_weights, skeleton};
use crate::range::{Range, check_range};

/// Parameters of OLS selection: candidate centres are training points (all, or a seeded
/// sample of `max_candidates`); each step adds the candidate with the largest error
/// reduction ratio, until `1 - sum(err) < tolerance` or `max_centres` are chosen.
///
/// The orthogonalisation runs on the candidates' Gram matrix, streamed like the hybrid
/// solve: memory is O(candidates^2), not O(samples x candidates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OlsParams {
    /// Largest number of centres (>= 1, at most the number of samples).
    pub max_centres: usize,
    /// Stop when the unexplained fraction of the (bias-removed) target energy is below this
    /// (in [0, 1); 0 means "always take max_centres").
    pub tolerance: f64,
    /// Shared width in standardised units; `None` uses Haykin's rule on the candidates
    /// with M = `max_centres`.
    pub width: Option<f64>,
    /// Multiplier of the width (> 0).
    pub width_scale: f64,
    /// Ridge penalty of the final weight solve (>= 0).
    pub ridge: f64,
    /// Cap on candidate centres (>= 1); larger training sets are sampled with `seed`.
    pub max_candidates: usize,
    /// Standardise inputs inside the model.
    pub standardise: bool,
    /// Linear solver of the final weight solve.
    pub solver: Solver,
    /// Seed of the candidate sample.
    pub seed: u64,
}

impl Default for OlsParams {
    fn default() -> Self {
        Self {
            max_centres: 50,
            tolerance: 1e-3,
            width: None,
            width_scale: 1.0,
            ridge: 1e-6,
            max_candidates: 600,
            standardise: true,
            solver: Solver::Auto,
            seed: 0,
        }
    }
}

/// One selection step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OlsStep {
    /// Row of the training data chosen as a centre.
    pub row: usize,
    /// Its error reduction ratio (fraction of target energy it explained).
    pub error_reduction: f64,
}

impl OlsParams {
    /// Default parameters with at most `max_centres` centres.
    pub fn new(max_centres: usize) -> Self {
        Self {
            max_centres,
            ..Self::default()
        }
    }
}

impl ParamGuard for OlsParams {
    type Checked = OlsValidParams;

    /// Validates every parameter.
    fn check(&self) -> Result<OlsValidParams> {
        check_range("max_centres", self.max_centres as f64, Range::AtLeast(1.0))?;
        check_range("tolerance", self.tolerance, Range::HalfOpen(0.0, 1.0))?;
        if let Some(width) = self.width {
            check_range("width", width, Range::Positive)?;
        }
        check_range("width_scale", self.width_scale, Range::Positive)?;
        check_range("ridge", self.ridge, Range::AtLeast(0.0))?;
        let candidates = self.max_candidates as f64;
        check_range("max_candidates", candidates, Range::AtLeast(1.0))?;
        Ok(OlsValidParams(self.clone()))
    }
}

/// Checked [`OlsParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct OlsValidParams(OlsParams);

/// Selects centres and fits their weights.
impl Fit for OlsValidParams {
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        Ok(self.fit_with_steps(data)?.0)
    }
}

impl OlsValidParams {
    /// Like [`fit`](Fit::fit), also returning the selection steps in order.
    pub fn fit_with_steps(&self, data: &Dataset) -> Result<(RbfNetwork, Vec<OlsStep>)> {
        let p = &self.0;
        data.check_for_fit(
            p.max_centres,
            &format!("OLS with up to {} centres", p.max_centres),
        )?;
        let d = data.n_inputs();
        let standardiser = if p.standardise {
            Standardiser::fit(data)
        } else {
            Standardiser::identity(d)
        };
        let rows: Vec<usize> = if data.len() <= p.max_candidates {
            (0..data.len()).collect()
        } else {
            let mut r = sample(
                &mut ChaCha8Rng::seed_from_u64(p.seed),
                data.len(),
                p.max_candidates,
            )
            .into_vec();
            r.sort_unstable();
            r
        };
        let mut candidates = vec![0.0; rows.len() * d];
        for (&r, c) in rows.iter().zip(candidates.chunks_exact_mut(d)) {
            standardiser.apply(data.input(r), c);
        }
        let width = match p.width {
            Some(w) => w * p.width_scale,
            None => {
                let haykin = rule_widths(&candidates, d, &WidthRule::Haykin, p.width_scale).get(0);
                // Haykin's rule uses M = number of centres; rule_widths used M = candidates.
                haykin * (rows.len() as f64 / p.max_centres as f64).sqrt()
            }
        };
        let all = skeleton(
            standardiser.clone(),
            candidates.clone(),
            Widths::Shared(width),
            data.n_outputs(),
        )?;
        let mut gram = accumulate(&all, data, Accumulation::NormalEquations);
        let steps = select(&mut gram, data, rows.len(), p.max_centres, p.tolerance)?;
        let chosen: Vec<f64> = steps
            .iter()
            .flat_map(|s| candidates[s.row * d..(s.row + 1) * d].to_vec())
            .collect();
        let steps: Vec<OlsStep> = steps
            .into_iter()
            .map(|s| OlsStep {
                row: rows[s.row],
                ..s
            })
            .collect();
        let net = skeleton(
            standardiser,
            chosen,
            Widths::Shared(width),
            data.n_outputs(),
        )?;
        Ok((fit_output_weights(net, data, p.ridge, p.solver)?, steps))
    }
}

/// Forward selection on the Gram matrix of `[candidates..., 1]`. The bias column is taken
/// first so that errors are measured on the centred targets. Returned rows index candidates.
fn select(
    gram: &mut StreamedLeastSquares,
    data: &Dataset,
    c: usize,
    max: usize,
    tolerance: f64,
) -> Result<Vec<OlsStep>> {
    let (a, b) = gram.normal_parts();
    let out = data.n_outputs();
    let total: f64 = data.targets().iter().map(|y| y * y).sum();
    // Inner products of the orthonormal basis built so far with every column and with Y,
    // kept as running residual norms and projections.
    let mut norm2: Vec<f64> = (0..=c).map(|j| a[(j, j)]).collect();
    let mut proj: Vec<Vec<f64>> = (0..=c)
        .map(|j| (0..out).map(|o| b[(j, o)]).collect())
        .collect();
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut chosen = vec![false; c + 1];
    let take = |k: usize,
                norm2: &mut [f64],
                proj: &mut [Vec<f64>],
                basis: &mut Vec<Vec<f64>>,
                chosen: &mut [bool]|
     -> f64 {
        let norm = norm2[k].sqrt();
        let u: Vec<f64> = (0..=c)
            .map(|j| (a[(k, j)] - basis.iter().map(|v| v[k] * v[j]).sum::<f64>()) / norm)
            .collect();
        let uy: Vec<f64> = proj[k].iter().map(|p| p / norm).collect();
        let gain: f64 = uy.iter().map(|v| v * v).sum();
        for j in 0..=c {
            norm2[j] -= u[j] * u[j];
            for o in 0..out {
                proj[j][o] -= u[j] * uy[o];
            }
        }
        chosen[k] = true;
        basis.push(u);
        gain
    };
    let bias_gain = take(c, &mut norm2, &mut proj, &mut basis, &mut chosen);
    let energy = (total - bias_gain).max(0.0);
    let mut remaining = energy;
    let mut steps = Vec::new();
    while steps.len() < max
        && energy > 0.0
        && remaining / energy >= tolerance.max(f64::MIN_POSITIVE)
    {
        let mut best: Option<(f64, usize)> = None;
        for j in 0..c {
            // Columns (numerically) inside the span already chosen carry no new direction.
            if chosen[j] || norm2[j] <= 1e-10 * a[(j, j)] {
                continue;
            }
            let gain = proj[j].iter().map(|v| v * v).sum::<f64>() / norm2[j];
            if best.is_none_or(|(g, _)| gain > g) {
                best = Some((gain, j));
            }
        }
        let Some((_, k)) = best else { break };
        let gain = take(k, &mut norm2, &mut proj, &mut basis, &mut chosen);
        remaining -= gain;
        steps.push(OlsStep {
            row: k,
            error_reduction: gain / energy,
        });
    }
    if steps.is_empty() {
        return Err(RbfError::InvalidData(
            "OLS found no candidate centre that reduces the error".into(),
        ));
    }
    Ok(steps)
}
