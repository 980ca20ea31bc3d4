//! Ridge least squares streamed over samples: memory O(p^2) whatever the number of rows.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{RbfError, Result};
use crate::gram::add_gram;

/// Rows buffered before they are folded into the accumulator. Blocking turns per-row rank-1
/// updates into matrix products; the buffer's size is fixed, so memory still does not grow.
const BLOCK_ROWS: usize = 256;
/// Rows allocated for the buffer, a few more than it fills. The buffer is column-major and
/// filled a row at a time: with columns 256 doubles apart (2 KiB) every entry of a row falls
/// in the same few cache sets and evicts the others, so writing the rows cost as much as
/// the products; an odd number of cache lines apart they spread over all the sets.
const BLOCK_STRIDE: usize = BLOCK_ROWS + 8;

/// Above this estimated condition number of the normal matrix, `Solver::Auto` re-solves by
/// QR: the normal equations lose about log10(cond) of the 16 digits a double holds.
pub const AUTO_QR_CONDITION: f64 = 1e10;

/// How the output weights are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Solver {
    /// Normal equations by Cholesky; switch to QR when ill-conditioned (see
    /// [`AUTO_QR_CONDITION`]) or when Cholesky fails.
    #[default]
    Auto,
    /// Always the normal equations (fast; squares the condition number).
    NormalEquations,
    /// Always the streamed QR factorisation (about twice the work; keeps the condition number).
    Qr,
}

/// What a streamed accumulator keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accumulation {
    /// `A^T A` and `A^T Y`.
    NormalEquations,
    /// The triangular factor `R` of `A = QR` and `Q^T Y`, updated block by block.
    Qr,
}

/// Solution of a streamed least-squares problem.
#[derive(Debug, Clone)]
pub struct LeastSquaresSolution {
    /// Coefficients, `p x m` (one column per output).
    pub coefficients: DMatrix<f64>,
    /// Estimated 2-norm condition number of the normal matrix `A^T A + diag(ridge)` (the
    /// square of the design's), when the normal equations were used.
    pub condition_estimate: Option<f64>,
    /// Which factorisation produced the coefficients.
    pub path: Accumulation,
}

/// The penalised normal matrix, its Cholesky factor and the coefficients.
type NormalSolution = (
    DMatrix<f64>,
    nalgebra::Cholesky<f64, nalgebra::Dyn>,
    DMatrix<f64>,
);

/// Accumulates rows `(a, y)` of a least-squares problem `min ||A w - Y||^2 + sum ridge_j w_j^2`
/// without storing `A`: only `p x p` and `p x m` matrices and a fixed block buffer.
#[derive(Debug, Clone)]
pub struct StreamedLeastSquares {
    mode: Accumulation,
    block: DMatrix<f64>,
    block_targets: DMatrix<f64>,
    filled: usize,
    rows: usize,
    /// `A^T A` or `R`.
    square: DMatrix<f64>,
    /// `A^T Y` or `Q^T Y`.
    cross: DMatrix<f64>,
}

impl StreamedLeastSquares {
    /// An empty accumulator for `n_features` columns and `n_outputs` targets.
    pub fn new(n_features: usize, n_outputs: usize, mode: Accumulation) -> Self {
        Self {
            mode,
            block: DMatrix::zeros(BLOCK_STRIDE, n_features),
            block_targets: DMatrix::zeros(BLOCK_STRIDE, n_outputs),
            filled: 0,
            rows: 0,
            square: DMatrix::zeros(n_features, n_features),
            cross: DMatrix::zeros(n_features, n_outputs),
        }
    }

    /// Number of rows added so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of `f64` values held. It depends on the feature and output counts only, never
    /// on the number of rows added: this is what "streamed" promises.
    pub fn stored_values(&self) -> usize {
        self.block.len() + self.block_targets.len() + self.square.len() + self.cross.len()
    }

    /// Adds one row with weight 1.
    pub fn add_row(&mut self, features: &[f64], targets: &[f64]) {
        self.add_weighted_row(features, targets, 1.0);
    }

    /// Adds one row with weight `weight >= 0` (as in weighted least squares).
    pub fn add_weighted_row(&mut self, features: &[f64], targets: &[f64], weight: f64) {
        let s = weight.sqrt();
        for (j, a) in features.iter().enumerate() {
            self.block[(self.filled, j)] = a * s;
        }
        for (j, y) in targets.iter().enumerate() {
            self.block_targets[(self.filled, j)] = y * s;
        }
        self.filled += 1;
        self.rows += 1;
        if self.filled == BLOCK_ROWS {
            self.flush();
        }
    }

    fn flush(&mut self) {
        if self.filled == 0 {
            return;
        }
        let a = self.block.rows(0, self.filled);
        let y = self.block_targets.rows(0, self.filled);
        match self.mode {
            Accumulation::NormalEquations => {
                add_gram(&mut self.square, &self.block, self.filled);
                self.cross.gemm_tr(1.0, &a, &y, 1.0);
            }
            Accumulation::Qr => {
                let p = self.square.ncols();
                let mut stacked = DMatrix::zeros(p + self.filled, p);
                stacked.rows_mut(0, p).copy_from(&self.square);
                stacked.rows_mut(p, self.filled).copy_from(&a);
                let mut z = DMatrix::zeros(p + self.filled, self.cross.ncols());
                z.rows_mut(0, p).copy_from(&self.cross);
                z.rows_mut(p, self.filled).copy_from(&y);
                let qr = stacked.qr();
                qr.q_tr_mul(&mut z);
                self.square = qr.r();
                self.cross = z.rows(0, p).into_owned();
            }
        }
        self.filled = 0;
    }

    /// `A^T A` and `A^T Y` after flushing (normal-equations mode only; OLS works on them).
    pub(crate) fn normal_parts(&mut self) -> (&DMatrix<f64>, &DMatrix<f64>) {
        debug_assert_eq!(self.mode, Accumulation::NormalEquations);
        self.flush();
        (&self.square, &self.cross)
    }

    /// Solves with a diagonal ridge penalty (`ridge.len() == n_features`, entries >= 0).
    pub fn solve(&mut self, ridge: &[f64]) -> Result<LeastSquaresSolution> {
        self.flush();
        match self.mode {
            Accumulation::NormalEquations => self.solve_normal(ridge),
            Accumulation::Qr => self.solve_qr(ridge),
        }
    }

    fn solve_normal(&self, ridge: &[f64]) -> Result<LeastSquaresSolution> {
        let (a, chol, coefficients) = self.normal_solution(ridge)?;
        Ok(LeastSquaresSolution {
            coefficients,
            condition_estimate: Some(condition_estimate(&a, &chol)),
            path: Accumulation::NormalEquations,
        })
    }

    /// The normal equations' coefficients alone, for a solver that never looks at the
    /// condition (IRLS): the bits [`solve`](Self::solve) gives, without the estimate's 24
    /// products and triangular solves, which cost more than the factorisation.
    pub(crate) fn normal_coefficients(&mut self, ridge: &[f64]) -> Result<DMatrix<f64>> {
        debug_assert_eq!(self.mode, Accumulation::NormalEquations);
        self.flush();
        Ok(self.normal_solution(ridge)?.2)
    }

    /// The penalised normal matrix, its Cholesky factor and the coefficients.
    fn normal_solution(&self, ridge: &[f64]) -> Result<NormalSolution> {
        let mut a = self.square.clone();
        for (j, r) in ridge.iter().enumerate() {
            a[(j, j)] += r;
        }
        let chol = a
            .clone()
            .cholesky()
            .ok_or_else(|| RbfError::Singular("normal matrix is not positive definite".into()))?;
        let coefficients = chol.solve(&self.cross);
        if coefficients.iter().any(|v| !v.is_finite()) {
            return Err(RbfError::Singular(
                "normal equations gave non-finite weights".into(),
            ));
        }
        Ok((a, chol, coefficients))
    }

    /// Empties the accumulator for a new problem of the same shape, keeping its buffers:
    /// what IRLS does at every step, where allocating and zeroing the block cost more
    /// than the rows it holds.
    pub(crate) fn clear(&mut self) {
        self.square.fill(0.0);
        self.cross.fill(0.0);
        self.filled = 0;
        self.rows = 0;
    }

    fn solve_qr(&self, ridge: &[f64]) -> Result<LeastSquaresSolution> {
        let p = self.square.ncols();
        let (r, rhs) = if ridge.iter().any(|r| *r > 0.0) {
            // The ridge term is p extra rows sqrt(ridge_j) e_j with target 0.
            let mut stacked = DMatrix::zeros(2 * p, p);
            stacked.rows_mut(0, p).copy_from(&self.square);
            for (j, r) in ridge.iter().enumerate() {
                stacked[(p + j, j)] = r.sqrt();
            }
            let mut z = DMatrix::zeros(2 * p, self.cross.ncols());
            z.rows_mut(0, p).copy_from(&self.cross);
            let qr = stacked.qr();
            qr.q_tr_mul(&mut z);
            (qr.r(), z.rows(0, p).into_owned())
        } else {
            (self.square.clone(), self.cross.clone())
        };
        let largest = r.diagonal().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if largest == 0.0 || r.diagonal().iter().any(|v| v.abs() <= largest * 1e-15) {
            return Err(RbfError::Singular(
                "design matrix is rank deficient; add a ridge penalty".into(),
            ));
        }
        let coefficients = r
            .solve_upper_triangular(&rhs)
            .ok_or_else(|| RbfError::Singular("triangular solve failed".into()))?;
        Ok(LeastSquaresSolution {
            coefficients,
            condition_estimate: None,
            path: Accumulation::Qr,
        })
    }
}

/// Condition number of the SPD matrix `a` by power iteration on `a` and inverse iteration
/// through its Cholesky factor: O(p^2) per step, deterministic start.
fn condition_estimate(a: &DMatrix<f64>, chol: &nalgebra::Cholesky<f64, nalgebra::Dyn>) -> f64 {
    let p = a.nrows();
    let start = nalgebra::DVector::from_fn(p, |i, _| 1.0 + 0.1 * ((i * 7919) % 13) as f64);
    let (mut big, mut small) = (start.normalize(), start.normalize());
    let (mut lambda_max, mut inv_lambda_min) = (0.0, 0.0);
    for _ in 0..12 {
        let v = a * &big;
        lambda_max = v.norm();
        big = v / lambda_max.max(f64::MIN_POSITIVE);
        let u = chol.solve(&small);
        inv_lambda_min = u.norm();
        small = u / inv_lambda_min.max(f64::MIN_POSITIVE);
    }
    let c = lambda_max * inv_lambda_min;
    if c.is_finite() { c } else { f64::INFINITY }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_exact_linear_model_both_ways() {
        for mode in [Accumulation::NormalEquations, Accumulation::Qr] {
            let mut ls = StreamedLeastSquares::new(3, 1, mode);
            for i in 0..1000 {
                let x = i as f64 / 1000.0;
                let a = [1.0, x, x.sin()];
                ls.add_row(&a, &[2.0 - 3.0 * x + 0.5 * x.sin()]);
            }
            let w = ls.solve(&[0.0; 3]).unwrap().coefficients;
            assert!(
                (w[0] - 2.0).abs() < 1e-8 && (w[1] + 3.0).abs() < 1e-8 && (w[2] - 0.5).abs() < 1e-7,
                "{w}"
            );
        }
    }

    #[test]
    fn ridge_agrees_between_paths() {
        let mut ne = StreamedLeastSquares::new(2, 1, Accumulation::NormalEquations);
        let mut qr = StreamedLeastSquares::new(2, 1, Accumulation::Qr);
        for i in 0..300 {
            let x = (i as f64 * 0.37).cos();
            ne.add_row(&[x, 1.0], &[x * 4.0 + 1.0]);
            qr.add_row(&[x, 1.0], &[x * 4.0 + 1.0]);
        }
        let a = ne.solve(&[5.0, 0.0]).unwrap().coefficients;
        let b = qr.solve(&[5.0, 0.0]).unwrap().coefficients;
        assert!((a - b).norm() < 1e-10);
    }
}
