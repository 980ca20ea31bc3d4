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
    let m = net.n_centres();
    let mut penalty = vec![ridge; m + 1];
    penalty[m] = 0.0;
    let solution = match solver {
        Solver::NormalEquations => {
            accumulate(&net, data, Accumulation::NormalEquations).solve(&penalty)?
        }
        Solver::Qr => accumulate(&net, data, Accumulation::Qr).solve(&penalty)?,
        Solver::Auto => match accumulate(&net, data, Accumulation::NormalEquations).solve(&penalty)
        {
            Ok(s) if s.condition_estimate.is_some_and(|c| c <= AUTO_QR_CONDITION) => s,
            _ => accumulate(&net, data, Accumulation::Qr).solve(&penalty)?,
        },
    };
    let w = solution.coefficients;
    let n_out = data.n_outputs();
    let weights = (0..m)
        .flat_map(|k| (0..n_out).map(move |i| (k, i)))
        .map(|(k, i)| w[(k, i)])
        .collect();
    let bias = (0..n_out).map(|i| w[(m, i)]).collect();
    net.with_output(weights, bias, OutputKind::Linear)
}
