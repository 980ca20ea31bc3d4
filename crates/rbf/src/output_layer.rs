//! The output layer on a fixed hidden layer: the design rows `[h(x), 1]` streamed into a
//! least-squares accumulator and the ridge solve of the weights, shared by every trainer.

use crate::dataset::Dataset;
use crate::error::Result;
use crate::least_squares::{AUTO_QR_CONDITION, Accumulation, Solver, StreamedLeastSquares};
use crate::network::{OutputKind, RbfNetwork, Standardiser, Widths};

/// A network with the given hidden layer and zero output weights.
pub(crate) fn skeleton(
    standardiser: Standardiser,
    centres: Vec<f64>,
    widths: Widths,
    n_outputs: usize,
) -> Result<RbfNetwork> {
    let m = centres.len() / standardiser.mean.len();
    RbfNetwork::from_parts(
        standardiser,
        centres,
        widths,
        vec![0.0; m * n_outputs],
        vec![0.0; n_outputs],
        OutputKind::Linear,
    )
}

/// Streams the design rows `[h(x), 1]` of `data` into an accumulator.
pub(crate) fn accumulate(
    net: &RbfNetwork,
    data: &Dataset,
    mode: Accumulation,
) -> StreamedLeastSquares {
    let m = net.n_centres();
    let mut ls = StreamedLeastSquares::new(m + 1, data.n_outputs(), mode);
    let mut z = vec![0.0; data.n_inputs()];
    let mut row = vec![0.0; m + 1];
    row[m] = 1.0;
    for i in 0..data.len() {
        net.hidden_raw(data.input(i), &mut z, &mut row[..m]);
        ls.add_row(&row, data.target(i));
    }
    ls
}

/// Solves the output weights and bias of `net` by ridge least squares on `data`.
pub(crate) fn fit_output_weights(
    net: RbfNetwork,
    data: &Dataset,
    ridge: f64,
    solver: Solver,
) -> Result<RbfNetwork> {
    OutputProblem::default().solve(&net, data, ridge, solver)
}

/// The least-squares problem of a hidden layer's output weights, its design on the data
/// accumulated once (for each factorisation, when first needed) and solved for any ridge.
/// Every call is given the same hidden layer and data.
#[derive(Default)]
pub(crate) struct OutputProblem {
    normal: Option<StreamedLeastSquares>,
    qr: Option<StreamedLeastSquares>,
}

impl OutputProblem {
    /// `net` with the weights and bias that minimise the squared error on `data` plus
    /// `ridge` times the weights' squares (the bias is not penalised), solved as `solver`
    /// says.
    pub(crate) fn solve(
        &mut self,
        net: &RbfNetwork,
        data: &Dataset,
        ridge: f64,
        solver: Solver,
    ) -> Result<RbfNetwork> {
        let m = net.n_centres();
        let mut penalty = vec![ridge; m + 1];
        penalty[m] = 0.0;
        let mut accumulated = |mode: Accumulation| {
            let slot = match mode {
                Accumulation::NormalEquations => &mut self.normal,
                Accumulation::Qr => &mut self.qr,
            };
            slot.get_or_insert_with(|| accumulate(net, data, mode))
                .solve(&penalty)
        };
        let solution = match solver {
            Solver::NormalEquations => accumulated(Accumulation::NormalEquations)?,
            Solver::Qr => accumulated(Accumulation::Qr)?,
            Solver::Auto => match accumulated(Accumulation::NormalEquations) {
                Ok(s) if s.condition_estimate.is_some_and(|c| c <= AUTO_QR_CONDITION) => s,
                _ => accumulated(Accumulation::Qr)?,
            },
        };
        let w = solution.coefficients;
        let n_out = data.n_outputs();
        let weights = (0..m)
            .flat_map(|k| (0..n_out).map(move |i| (k, i)))
            .map(|(k, i)| w[(k, i)])
            .collect();
        let bias = (0..n_out).map(|i| w[(m, i)]).collect();
        net.clone().with_output(weights, bias, OutputKind::Linear)
    }
}

/// The design rows `[h(x), 1]` of a hidden layer on a dataset, row-major, computed once for
/// solvers that pass over them many times.
pub(crate) struct Design {
    width: usize,
    rows: Vec<f64>,
}

impl Design {
    /// `net`'s design rows on `data`.
    pub(crate) fn new(net: &RbfNetwork, data: &Dataset) -> Self {
        let m = net.n_centres();
        let width = m + 1;
        let mut rows = vec![0.0; data.len() * width];
        let mut z = vec![0.0; data.n_inputs()];
        for (i, row) in rows.chunks_exact_mut(width).enumerate() {
            net.hidden_raw(data.input(i), &mut z, &mut row[..m]);
            row[m] = 1.0;
        }
        Self { width, rows }
    }

    /// Rows given as they are, `width` entries each.
    #[cfg(test)]
    pub(crate) fn from_rows(width: usize, rows: Vec<f64>) -> Self {
        assert_eq!(rows.len() % width, 0);
        Self { width, rows }
    }

    /// Rows: one a sample.
    pub(crate) fn len(&self) -> usize {
        self.rows.len() / self.width
    }

    /// Entries in a row: the centres and the bias.
    pub(crate) fn width(&self) -> usize {
        self.width
    }

    /// Row `i`.
    pub(crate) fn row(&self, i: usize) -> &[f64] {
        &self.rows[i * self.width..(i + 1) * self.width]
    }
}
