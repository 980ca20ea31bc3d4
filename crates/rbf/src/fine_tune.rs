//! Gradient fine-tuning of centres, widths and weights, started from hybrid training.

use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::error::{Result, invalid};
use crate::hybrid::HybridParams;
use crate::logistic::Adam;
use crate::network::{OutputKind, RbfNetwork, Widths};
use crate::validation::Fit;

/// Parameters of fine-tuning: a hybrid fit, then full-batch Adam on
/// `(sum of squared errors + ridge * sum w^2) / (2 N outputs)` over every centre, log-width,
/// weight and bias. The best parameters seen are kept, so training error never rises.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FineTuneParams {
    /// The starting point.
    pub start: HybridParams,
    /// Number of full-batch steps (>= 1).
    pub epochs: usize,
    /// Adam step size (> 0), in standardised input units for the centres.
    pub learning_rate: f64,
}

impl Default for FineTuneParams {
    fn default() -> Self {
        Self {
            start: HybridParams::default(),
            epochs: 200,
            learning_rate: 0.005,
        }
    }
}

impl FineTuneParams {
    /// Fine-tuning from this hybrid start with default steps.
    pub fn new(start: HybridParams) -> Self {
        Self {
            start,
            ..Self::default()
        }
    }

    /// Sets the number of steps.
    pub fn epochs(mut self, epochs: usize) -> Self {
        self.epochs = epochs;
        self
    }

    /// Sets the step size.
    pub fn learning_rate(mut self, rate: f64) -> Self {
        self.learning_rate = rate;
        self
    }

    /// Validates every parameter.
    pub fn check(&self) -> Result<FineTuneValidParams> {
        self.start.check()?;
        if self.epochs == 0 {
            return Err(invalid("epochs", "must be at least 1"));
        }
        if !(self.learning_rate.is_finite() && self.learning_rate > 0.0) {
            return Err(invalid(
                "learning_rate",
                format!("must be a positive number, got {}", self.learning_rate),
            ));
        }
        Ok(FineTuneValidParams(self.clone()))
    }
}

/// Checked [`FineTuneParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct FineTuneValidParams(FineTuneParams);

impl FineTuneValidParams {
    /// Fits the hybrid start, then tunes it.
    pub fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        let start = self.0.start.check()?.fit(data)?;
        self.tune(start, data)
    }

    /// Tunes an existing linear network on `data` (same input and output counts).
    pub fn tune(&self, start: RbfNetwork, data: &Dataset) -> Result<RbfNetwork> {
        data.check_for_fit(1, "fine-tuning")?;
        if start.n_inputs() != data.n_inputs()
            || start.n_outputs() != data.n_outputs()
            || start.output_kind() != OutputKind::Linear
        {
            return Err(crate::RbfError::InvalidData(format!(
                "fine-tuning a {}-input {}-output linear network needs matching data, got {} inputs and {} outputs",
                start.n_inputs(),
                start.n_outputs(),
                data.n_inputs(),
                data.n_outputs()
            )));
        }
        let (d, out, m) = (data.n_inputs(), data.n_outputs(), start.n_centres());
        let ridge = self.0.start.ridge;
        // Parameter layout: centres (m d), log widths (m), weights (m out), bias (out).
        let mut params: Vec<f64> = (0..m).flat_map(|k| start.centre(k).to_vec()).collect();
        params.extend((0..m).map(|k| start.widths().get(k).ln()));
        params.extend((0..m).flat_map(|k| start.weights(k).to_vec()));
        params.extend_from_slice(start.bias());
        let (c_at, s_at, w_at, b_at) = (0, m * d, m * d + m, m * d + m + m * out);

        let mut z_all = vec![0.0; data.inputs().len()];
        for (x, z) in data.inputs().chunks_exact(d).zip(z_all.chunks_exact_mut(d)) {
            start.standardiser().apply(x, z);
        }
        let scale = 1.0 / (data.len() * out) as f64;
        let mut grad = vec![0.0; params.len()];
        let mut h = vec![0.0; m];
        let mut e = vec![0.0; out];
        let mut adam = Adam::new(params.len(), self.0.learning_rate);
        let mut best = (f64::INFINITY, params.clone());
        for _ in 0..=self.0.epochs {
            grad.iter_mut().for_each(|g| *g = 0.0);
            let mut loss = 0.0;
            for (i, z) in z_all.chunks_exact(d).enumerate() {
                for k in 0..m {
                    let c = &params[c_at + k * d..c_at + (k + 1) * d];
                    let s2 = (2.0 * params[s_at + k]).exp();
                    h[k] = crate::gaussian::exp_nonpositive(-0.5 * crate::kmeans::dist2(z, c) / s2);
                }
                for o in 0..out {
                    let mut y = params[b_at + o];
                    for k in 0..m {
                        y += params[w_at + k * out + o] * h[k];
                    }
                    e[o] = y - data.target(i)[o];
                    loss += e[o] * e[o];
                    grad[b_at + o] += e[o];
                }
                for k in 0..m {
                    let mut back = 0.0;
                    for o in 0..out {
                        grad[w_at + k * out + o] += e[o] * h[k];
                        back += e[o] * params[w_at + k * out + o];
                    }
                    let s2 = (2.0 * params[s_at + k]).exp();
                    let common = back * h[k] / s2;
                    let mut d2 = 0.0;
                    for j in 0..d {
                        let diff = z[j] - params[c_at + k * d + j];
                        d2 += diff * diff;
                        grad[c_at + k * d + j] += common * diff;
                    }
                    grad[s_at + k] += common * d2;
                }
            }
            let penalty: f64 = params[w_at..b_at].iter().map(|w| w * w).sum();
            let objective = 0.5 * (loss + ridge * penalty) * scale;
            if objective < best.0 {
                best = (objective, params.clone());
            }
            for (g, w) in grad[w_at..b_at].iter_mut().zip(&params[w_at..b_at]) {
                *g += ridge * w;
            }
            grad.iter_mut().for_each(|g| *g *= scale);
            adam.step(&mut params, &grad);
        }
        let p = best.1;
        let widths = Widths::PerCentre(p[s_at..w_at].iter().map(|l| l.exp()).collect());
        start.with_all(
            p[c_at..s_at].to_vec(),
            widths,
            p[w_at..b_at].to_vec(),
            p[b_at..].to_vec(),
        )
    }
}

impl Fit for FineTuneValidParams {
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        FineTuneValidParams::fit(self, data)
    }
}

impl Fit for FineTuneParams {
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        self.check()?.fit(data)
    }
}
