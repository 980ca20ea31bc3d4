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
    OutputProblem::new(net).solve(data, ridge, solver)
}

/// The least-squares problem of a hidden layer's output weights, its design on the data
/// accumulated once (for each factorisation, when first needed) and solved for any ridge.
/// Every call is given the same data.
pub(crate) struct OutputProblem {
    net: RbfNetwork,
    normal: Option<StreamedLeastSquares>,
    qr: Option<StreamedLeastSquares>,
}

impl OutputProblem {
    /// The problem of `net`'s output weights; nothing is accumulated yet.
    pub(crate) fn new(net: RbfNetwork) -> Self {
        Self {
            net,
            normal: None,
            qr: None,
        }
    }

    /// The network with the weights and bias that minimise the squared error on `data`
    /// plus `ridge` times the weights' squares (the bias is not penalised), solved as
    /// `solver` says.
    pub(crate) fn solve(
        &mut self,
        data: &Dataset,
        ridge: f64,
        solver: Solver,
    ) -> Result<RbfNetwork> {
        let m = self.net.n_centres();
        let mut penalty = vec![ridge; m + 1];
        penalty[m] = 0.0;
        let solution = match solver {
            Solver::NormalEquations => self
                .accumulated(data, Accumulation::NormalEquations)
                .solve(&penalty)?,
            Solver::Qr => self.accumulated(data, Accumulation::Qr).solve(&penalty)?,
            Solver::Auto => match self
                .accumulated(data, Accumulation::NormalEquations)
                .solve(&penalty)
            {
                Ok(s) if s.condition_estimate.is_some_and(|c| c <= AUTO_QR_CONDITION) => s,
                _ => self.accumulated(data, Accumulation::Qr).solve(&penalty)?,
            },
        };
        let w = solution.coefficients;
        let n_out = data.n_outputs();
        let weights = (0..m)
            .flat_map(|k| (0..n_out).map(move |i| (k, i)))
            .map(|(k, i)| w[(k, i)])
            .collect();
        let bias = (0..n_out).map(|i| w[(m, i)]).collect();
        self.net
            .clone()
            .with_output(weights, bias, OutputKind::Linear)
    }

    /// The design on `data` streamed into an accumulator of `mode`, once.
    fn accumulated(&mut self, data: &Dataset, mode: Accumulation) -> &mut StreamedLeastSquares {
        let net = &self.net;
        let slot = match mode {
            Accumulation::NormalEquations => &mut self.normal,
            Accumulation::Qr => &mut self.qr,
        };
        slot.get_or_insert_with(|| accumulate(net, data, mode))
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

    /// Entries in a row: the centres and the bias.
    pub(crate) fn width(&self) -> usize {
        self.width
    }

    /// Row `i`.
    pub(crate) fn row(&self, i: usize) -> &[f64] {
        &self.rows[i * self.width..(i + 1) * self.width]
    }
}
