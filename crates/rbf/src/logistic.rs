//! Classification: a logistic output on the hybrid hidden layer, giving probabilities.

use serde::{Deserialize, Serialize};

use crate::adam::Adam;
use crate::dataset::Dataset;
use crate::error::{RbfError, Result, invalid};
use crate::fit::{Fit, ParamGuard};
use crate::hybrid::{HybridParams, WidthRule};
use crate::least_squares::{Accumulation, StreamedLeastSquares};
use crate::network::{OutputKind, RbfNetwork, logistic};
use crate::output_layer::{Design, skeleton};
use crate::range::{Range, check_range};

/// How the logistic output weights are fitted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LogisticSolver {
    /// Iteratively reweighted least squares (Newton's method), streamed like the regression
    /// solve; step-halving keeps the penalised log-likelihood from falling.
    Irls {
        /// Cap on Newton steps (>= 1).
        max_iterations: usize,
        /// Stop when no weight changes by more than this (relative, > 0).
        tolerance: f64,
    },
    /// Full-batch gradient descent with Adam steps on the penalised mean log-loss.
    GradientDescent {
        /// Number of passes (>= 1).
        epochs: usize,
        /// Adam step size (> 0).
        learning_rate: f64,
    },
}

/// Parameters of a logistic RBF classifier: targets must be 0 or 1, one independent logistic
/// output per target column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogisticParams {
    /// The hidden layer (centres, widths) and the ridge penalty, as in hybrid training.
    /// `hidden.solver` is unused.
    pub hidden: HybridParams,
    /// Output-weight solver.
    pub solver: LogisticSolver,
}

impl Default for LogisticParams {
    fn default() -> Self {
        Self {
            hidden: HybridParams {
                ridge: 1e-3,
                ..HybridParams::default()
            },
            solver: LogisticSolver::Irls {
                max_iterations: 50,
                tolerance: 1e-8,
            },
        }
    }
}

impl LogisticParams {
    /// Default parameters on this hidden layer.
    pub fn new(hidden: HybridParams) -> Self {
        Self {
            hidden,
            ..Self::default()
        }
    }

    /// Sets the solver.
    pub fn solver(mut self, solver: LogisticSolver) -> Self {
        self.solver = solver;
        self
    }
}

impl ParamGuard for LogisticParams {
    type Checked = LogisticValidParams;

    /// Validates every parameter.
    fn check(&self) -> Result<LogisticValidParams> {
        self.hidden.check()?;
        if matches!(self.hidden.width_rule, WidthRule::Validated { .. }) {
            return Err(invalid(
                "hidden.width_rule",
                "validated widths are for regression; use a grid search",
            ));
        }
        match self.solver {
            LogisticSolver::Irls {
                max_iterations,
                tolerance,
            } => {
                let iterations = max_iterations as f64;
                check_range("solver.max_iterations", iterations, Range::AtLeast(1.0))?;
                check_range("solver.tolerance", tolerance, Range::Positive)?;
            }
            LogisticSolver::GradientDescent {
                epochs,
                learning_rate,
            } => {
                check_range("solver.epochs", epochs as f64, Range::AtLeast(1.0))?;
                check_range("solver.learning_rate", learning_rate, Range::Positive)?;
            }
        }
        Ok(LogisticValidParams(self.clone()))
    }
}

/// Checked [`LogisticParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct LogisticValidParams(LogisticParams);

/// Fails unless every target is 0 or 1 and the data is finite. The solvers pass over the
/// design rows `[h(x), 1]` many times, so they are computed once and kept: n (M + 1) values,
/// where the regression streams its rows in O(M^2).
impl Fit for LogisticValidParams {
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        self.check_data(data)?;
        // The hidden layer is the hybrid one, without its linear weights.
        let layer = self.0.hidden.check()?;
        let hidden = layer.hidden_layer(&layer.clusters(data), data.n_outputs())?;
        self.fit_output(&hidden, &Design::new(&hidden, data), data)
    }
}

impl LogisticValidParams {
    /// Fails unless `data` can be fitted: finite, enough rows for the centres, targets 0 or 1.
    pub(crate) fn check_data(&self, data: &Dataset) -> Result<()> {
        let p = &self.0;
        data.check_for_fit(
            p.hidden.centres,
            &format!("classification with {} centres", p.hidden.centres),
        )?;
        if let Some(k) = data.targets().iter().position(|t| *t != 0.0 && *t != 1.0) {
            return Err(RbfError::InvalidData(format!(
                "classification targets must be 0 or 1; row {} has {}",
                k / data.n_outputs(),
                data.targets()[k]
            )));
        }
        Ok(())
    }

    /// The logistic outputs on `hidden`, whose design rows on `data` are `design`.
    pub(crate) fn fit_output(
        &self,
        hidden: &RbfNetwork,
        design: &Design,
        data: &Dataset,
    ) -> Result<RbfNetwork> {
        let p = &self.0;
        let m = hidden.n_centres();
        let mut weights = vec![0.0; m * data.n_outputs()];
        let mut bias = vec![0.0; data.n_outputs()];
        for out in 0..data.n_outputs() {
            let w = match p.solver {
                LogisticSolver::Irls {
                    max_iterations,
                    tolerance,
                } => irls(design, data, out, p.hidden.ridge, max_iterations, tolerance)?,
                LogisticSolver::GradientDescent {
                    epochs,
                    learning_rate,
                } => gradient_descent(design, data, out, p.hidden.ridge, epochs, learning_rate),
            };
            for k in 0..m {
                weights[k * data.n_outputs() + out] = w[k];
            }
            bias[out] = w[m];
        }
        let net = skeleton(
            hidden.standardiser().clone(),
            (0..m).flat_map(|k| hidden.centre(k).to_vec()).collect(),
            hidden.widths().clone(),
            data.n_outputs(),
        )?;
        net.with_output(weights, bias, OutputKind::Logistic)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `dot(design.row(i), w)` for each row. Four rows at a time: each sum
/// still adds its products in `dot`'s order from `Sum`'s own zero, so every value is the
/// same bit for bit, but the four chains of additions overlap instead of waiting on each
/// other.
fn margins(design: &Design, w: &[f64]) -> Vec<f64> {
    let n = design.len();
    let zero: f64 = std::iter::empty::<f64>().sum();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i + 4 <= n {
        let rows = [
            design.row(i),
            design.row(i + 1),
            design.row(i + 2),
            design.row(i + 3),
        ];
        let mut sums = [zero; 4];
        for (k, wk) in w.iter().enumerate() {
            for (sum, row) in sums.iter_mut().zip(&rows) {
                *sum += row[k] * wk;
            }
        }
        out.extend(sums);
        i += 4;
    }
    out.extend((i..n).map(|i| dot(design.row(i), w)));
    out
}

/// Penalised negative log-likelihood of weights `w` (bias last, unpenalised), whose
/// margins on the rows are `margins`.
fn objective(margins: &[f64], data: &Dataset, out: usize, ridge: f64, w: &[f64]) -> f64 {
    let m = w.len() - 1;
    let mut nll = 0.0;
    for (i, &a) in margins.iter().enumerate() {
        let t = data.target(i)[out];
        // log(1 + e^a) - t a, computed without overflow.
        nll += a.max(0.0) + (-a.abs()).exp().ln_1p() - t * a;
    }
    nll + 0.5 * ridge * w[..m].iter().map(|v| v * v).sum::<f64>()
}

fn irls(
    design: &Design,
    data: &Dataset,
    out: usize,
    ridge: f64,
    max_iterations: usize,
    tolerance: f64,
) -> Result<Vec<f64>> {
    let m = design.width() - 1;
    let mut penalty = vec![ridge; m + 1];
    penalty[m] = 0.0;
    let mut w = vec![0.0; m + 1];
    // The margins of `w`, kept from the objective's evaluation for the next pass.
    let mut at_w = margins(design, &w);
    let mut current = objective(&at_w, data, out, ridge, &w);
    let mut ls = StreamedLeastSquares::new(m + 1, 1, Accumulation::NormalEquations);
    for _ in 0..max_iterations {
        ls.clear();
        for (i, &a) in at_w.iter().enumerate() {
            let h = design.row(i);
            let prob = logistic(a);
            // Curvature floor: saturated samples would otherwise give a singular system.
            let weight = (prob * (1.0 - prob)).max(1e-10);
            let working = a + (data.target(i)[out] - prob) / weight;
            ls.add_weighted_row(h, &[working], weight);
        }
        let proposal: Vec<f64> = ls.normal_coefficients(&penalty)?.iter().copied().collect();
        // Step-halving: Newton can overshoot on nearly separable data.
        let mut step = 1.0;
        let mut next = proposal.clone();
        let mut at_next = margins(design, &next);
        let mut value = objective(&at_next, data, out, ridge, &next);
        while value > current && step > 1e-4 {
            step *= 0.5;
            next = w
                .iter()
                .zip(&proposal)
                .map(|(a, b)| a + step * (b - a))
                .collect();
            at_next = margins(design, &next);
            value = objective(&at_next, data, out, ridge, &next);
        }
        if value > current {
            break;
        }
        let change = w
            .iter()
            .zip(&next)
            .fold(0.0f64, |c, (a, b)| c.max((a - b).abs()));
        let size = next.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        w = next;
        at_w = at_next;
        current = value;
        if change <= tolerance * size {
            break;
        }
    }
    Ok(w)
}

fn gradient_descent(
    design: &Design,
    data: &Dataset,
    out: usize,
    ridge: f64,
    epochs: usize,
    learning_rate: f64,
) -> Vec<f64> {
    let m = design.width() - 1;
    let n = data.len() as f64;
    let mut w = vec![0.0; m + 1];
    let mut adam = Adam::new(m + 1, learning_rate);
    let mut grad = vec![0.0; m + 1];
    for _ in 0..epochs {
        grad.iter_mut().for_each(|g| *g = 0.0);
        for i in 0..data.len() {
            let h = design.row(i);
            let e = logistic(dot(h, &w)) - data.target(i)[out];
            grad.iter_mut().zip(h).for_each(|(g, hk)| *g += e * hk / n);
        }
        for k in 0..m {
            grad[k] += ridge * w[k] / n;
        }
        adam.step(&mut w, &grad);
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_margins_four_rows_at_a_time_are_each_rows_dot_bit_for_bit() {
        // Rows of mixed signs and scales, zeros and negative zeros among them, 51 wide as a
        // network of 50 centres; 4k + 3 rows so that the tail runs too.
        let width = 51;
        let n = 103;
        let value = |k: usize| {
            let x = ((k * 2_654_435_761) % 1_000_003) as f64 / 1_000_003.0 - 0.5;
            match k % 17 {
                0 => 0.0,
                1 => -0.0,
                2 => x * 1e-9,
                _ => x * (1 + k % 5) as f64,
            }
        };
        let rows: Vec<f64> = (0..n * width).map(value).collect();
        let design = Design::from_rows(width, rows);
        for shift in [0, 7, 13] {
            let w: Vec<f64> = (0..width).map(|k| value(k * 31 + shift) * 3.0).collect();
            let batched = margins(&design, &w);
            assert_eq!(batched.len(), n);
            for (i, m) in batched.iter().enumerate() {
                assert_eq!(m.to_bits(), dot(design.row(i), &w).to_bits(), "row {i}");
            }
        }
    }
}
