//! Gradient fine-tuning of centres, widths and weights, started from hybrid training.

use hymas_watch::{Unwatched, Watch};
use serde::{Deserialize, Serialize};

use crate::adam::Adam;
use crate::dataset::Dataset;
use crate::error::{RbfError, Result};
use crate::fit::{Fit, ParamGuard};
use crate::gaussian::exp_nonpositive;
use crate::hybrid::HybridParams;
use crate::kmeans::dist2;
use crate::network::{OutputKind, RbfNetwork, Widths};
use crate::range::{Range, check_range};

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
}

impl ParamGuard for FineTuneParams {
    type Checked = FineTuneValidParams;

    /// Validates every parameter.
    fn check(&self) -> Result<FineTuneValidParams> {
        self.start.check()?;
        check_range("epochs", self.epochs as f64, Range::AtLeast(1.0))?;
        check_range("learning_rate", self.learning_rate, Range::Positive)?;
        Ok(FineTuneValidParams(self.clone()))
    }
}

/// Checked [`FineTuneParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct FineTuneValidParams(FineTuneParams);

/// The outcome of watched fine-tuning.
#[derive(Debug, Clone)]
pub struct Tuned {
    /// The best parameters seen, as a network.
    pub network: RbfNetwork,
    /// The steps taken: the asked number plus one, or fewer when stopped.
    pub steps: usize,
    /// Whether the watch stopped the work before the last step.
    pub interrupted: bool,
}

/// Fits the hybrid start, then tunes it.
impl Fit for FineTuneValidParams {
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        Ok(self.fit_watched(data, &Unwatched)?.network)
    }
}

impl FineTuneValidParams {
    /// The steps a whole tuning takes: the objective is measured `epochs + 1` times.
    pub fn steps(&self) -> usize {
        self.0.epochs + 1
    }

    /// Fits the hybrid start, then tunes it under `watch`.
    pub fn fit_watched(&self, data: &Dataset, watch: &dyn Watch<f64>) -> Result<Tuned> {
        let start = self.0.start.check()?.fit(data)?;
        self.tune_watched(start, data, watch)
    }

    /// Tunes an existing linear network on `data` (same input and output counts).
    pub fn tune(&self, start: RbfNetwork, data: &Dataset) -> Result<RbfNetwork> {
        Ok(self.tune_watched(start, data, &Unwatched)?.network)
    }

    /// Tunes an existing linear network under `watch`; stopped, it keeps the best seen.
    pub fn tune_watched(
        &self,
        start: RbfNetwork,
        data: &Dataset,
        watch: &dyn Watch<f64>,
    ) -> Result<Tuned> {
        check_tunable(&start, data)?;
        let layout = Layout::of(&start);
        let mut z_all = vec![0.0; data.inputs().len()];
        let d = layout.d;
        for (x, z) in data.inputs().chunks_exact(d).zip(z_all.chunks_exact_mut(d)) {
            start.standardiser().apply(x, z);
        }
        let (best, steps) = self.descend(&layout, layout.flatten(&start), &z_all, data, watch);
        Ok(Tuned {
            network: layout.rebuild(start, &best)?,
            steps,
            interrupted: steps < self.steps(),
        })
    }

    /// Full-batch Adam from `params`; returns the parameters of the lowest objective seen
    /// and the number of steps taken.
    fn descend(
        &self,
        layout: &Layout,
        mut params: Vec<f64>,
        z_all: &[f64],
        data: &Dataset,
        watch: &dyn Watch<f64>,
    ) -> (Vec<f64>, usize) {
        let ridge = self.0.start.ridge;
        let scale = 1.0 / (data.len() * layout.out) as f64;
        let weights = layout.weights();
        let mut grad = vec![0.0; params.len()];
        let mut scratch = Scratch {
            h: vec![0.0; layout.m],
            e: vec![0.0; layout.out],
        };
        let mut adam = Adam::new(params.len(), self.0.learning_rate);
        let mut best = (f64::INFINITY, params.clone());
        let mut steps = 0;
        while steps < self.steps() && !(steps > 0 && watch.stopped()) {
            let loss = layout.squared_error_gradient(&params, z_all, data, &mut grad, &mut scratch);
            let penalty: f64 = params[weights.clone()].iter().map(|w| w * w).sum();
            let objective = 0.5 * (loss + ridge * penalty) * scale;
            if objective < best.0 {
                best = (objective, params.clone());
            }
            for (g, w) in grad[weights.clone()]
                .iter_mut()
                .zip(&params[weights.clone()])
            {
                *g += ridge * w;
            }
            grad.iter_mut().for_each(|g| *g *= scale);
            adam.step(&mut params, &grad);
            steps += 1;
            watch.done(&best.0);
        }
        (best.1, steps)
    }
}

/// Fine-tuning needs a linear network whose input and output counts match the data's.
fn check_tunable(start: &RbfNetwork, data: &Dataset) -> Result<()> {
    data.check_for_fit(1, "fine-tuning")?;
    if start.n_inputs() != data.n_inputs()
        || start.n_outputs() != data.n_outputs()
        || start.output_kind() != OutputKind::Linear
    {
        return Err(RbfError::InvalidData(format!(
            "fine-tuning a {}-input {}-output linear network needs matching data, got {} inputs and {} outputs",
            start.n_inputs(),
            start.n_outputs(),
            data.n_inputs(),
            data.n_outputs()
        )));
    }
    Ok(())
}

/// Per-sample work space: the hidden activations and the output errors.
struct Scratch {
    h: Vec<f64>,
    e: Vec<f64>,
}

/// Where each kind of parameter sits in the flat vector Adam steps on: centres (m d), log
/// widths (m), weights (m out), bias (out).
struct Layout {
    d: usize,
    out: usize,
    m: usize,
}

impl Layout {
    fn of(net: &RbfNetwork) -> Self {
        Self {
            d: net.n_inputs(),
            out: net.n_outputs(),
            m: net.n_centres(),
        }
    }

    fn centres_at(&self) -> usize {
        0
    }

    fn widths_at(&self) -> usize {
        self.m * self.d
    }

    fn weights_at(&self) -> usize {
        self.m * self.d + self.m
    }

    fn bias_at(&self) -> usize {
        self.m * self.d + self.m + self.m * self.out
    }

    fn weights(&self) -> std::ops::Range<usize> {
        self.weights_at()..self.bias_at()
    }

    /// The network's tunable parameters in this layout.
    fn flatten(&self, net: &RbfNetwork) -> Vec<f64> {
        let m = self.m;
        let mut params: Vec<f64> = (0..m).flat_map(|k| net.centre(k).to_vec()).collect();
        params.extend((0..m).map(|k| net.widths().get(k).ln()));
        params.extend((0..m).flat_map(|k| net.weights(k).to_vec()));
        params.extend_from_slice(net.bias());
        params
    }

    /// `start` with the parameters `p`.
    fn rebuild(&self, start: RbfNetwork, p: &[f64]) -> Result<RbfNetwork> {
        let (s_at, w_at, b_at) = (self.widths_at(), self.weights_at(), self.bias_at());
        let widths = Widths::PerCentre(p[s_at..w_at].iter().map(|l| l.exp()).collect());
        start.with_all(
            p[self.centres_at()..s_at].to_vec(),
            widths,
            p[w_at..b_at].to_vec(),
            p[b_at..].to_vec(),
        )
    }

    /// The sum of squared errors over the standardised inputs `z_all`, with its gradient
    /// (unpenalised, unscaled) written into `grad`.
    fn squared_error_gradient(
        &self,
        params: &[f64],
        z_all: &[f64],
        data: &Dataset,
        grad: &mut [f64],
        scratch: &mut Scratch,
    ) -> f64 {
        let (d, out, m) = (self.d, self.out, self.m);
        let (c_at, s_at, w_at, b_at) = (
            self.centres_at(),
            self.widths_at(),
            self.weights_at(),
            self.bias_at(),
        );
        let Scratch { h, e } = scratch;
        grad.iter_mut().for_each(|g| *g = 0.0);
        let mut loss = 0.0;
        for (i, z) in z_all.chunks_exact(d).enumerate() {
            for k in 0..m {
                let c = &params[c_at + k * d..c_at + (k + 1) * d];
                let s2 = (2.0 * params[s_at + k]).exp();
                h[k] = exp_nonpositive(-0.5 * dist2(z, c) / s2);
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
        loss
    }
}
