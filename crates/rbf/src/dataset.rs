//! Training data: inputs and targets, row-major.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::error::{RbfError, Result};

/// A set of samples: `n_inputs` inputs and `n_outputs` targets per row, stored row-major.
///
/// Construction only checks shapes; finiteness is checked by `fit()` so that the error names
/// the row and column that failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    n_inputs: usize,
    n_outputs: usize,
    inputs: Vec<f64>,
    targets: Vec<f64>,
}

impl Dataset {
    /// Builds a dataset from row-major input and target buffers.
    pub fn new(
        n_inputs: usize,
        n_outputs: usize,
        inputs: Vec<f64>,
        targets: Vec<f64>,
    ) -> Result<Self> {
        if n_inputs == 0 || n_outputs == 0 {
            return Err(RbfError::InvalidData(
                "a dataset needs at least one input and one output column".into(),
            ));
        }
        if inputs.len() % n_inputs != 0 || targets.len() % n_outputs != 0 {
            return Err(RbfError::InvalidData(format!(
                "buffer lengths {} and {} are not multiples of {n_inputs} inputs and {n_outputs} outputs",
                inputs.len(),
                targets.len()
            )));
        }
        if inputs.len() / n_inputs != targets.len() / n_outputs {
            return Err(RbfError::InvalidData(format!(
                "{} input rows but {} target rows",
                inputs.len() / n_inputs,
                targets.len() / n_outputs
            )));
        }
        Ok(Self {
            n_inputs,
            n_outputs,
            inputs,
            targets,
        })
    }

    /// Builds a dataset from one slice per row.
    pub fn from_rows<X: AsRef<[f64]>, Y: AsRef<[f64]>>(
        inputs: &[X],
        targets: &[Y],
    ) -> Result<Self> {
        let n_inputs = inputs.first().map_or(0, |r| r.as_ref().len());
        let n_outputs = targets.first().map_or(0, |r| r.as_ref().len());
        if let Some(i) = inputs.iter().position(|r| r.as_ref().len() != n_inputs) {
            return Err(RbfError::InvalidData(format!(
                "input row {i} has a different length from row 0"
            )));
        }
        if let Some(i) = targets.iter().position(|r| r.as_ref().len() != n_outputs) {
            return Err(RbfError::InvalidData(format!(
                "target row {i} has a different length from row 0"
            )));
        }
        let flat_x = inputs
            .iter()
            .flat_map(|r| r.as_ref().iter().copied())
            .collect();
        let flat_y = targets
            .iter()
            .flat_map(|r| r.as_ref().iter().copied())
            .collect();
        Self::new(n_inputs, n_outputs, flat_x, flat_y)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.inputs.len() / self.n_inputs
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }

    /// Number of input columns.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Number of target columns.
    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// The inputs of row `i`.
    pub fn input(&self, i: usize) -> &[f64] {
        &self.inputs[i * self.n_inputs..(i + 1) * self.n_inputs]
    }

    /// The targets of row `i`.
    pub fn target(&self, i: usize) -> &[f64] {
        &self.targets[i * self.n_outputs..(i + 1) * self.n_outputs]
    }

    /// All inputs, row-major.
    pub fn inputs(&self) -> &[f64] {
        &self.inputs
    }

    /// All targets, row-major.
    pub fn targets(&self) -> &[f64] {
        &self.targets
    }

    /// A new dataset holding the given rows, in that order.
    pub fn subset(&self, rows: &[usize]) -> Dataset {
        let mut inputs = Vec::with_capacity(rows.len() * self.n_inputs);
        let mut targets = Vec::with_capacity(rows.len() * self.n_outputs);
        for &i in rows {
            inputs.extend_from_slice(self.input(i));
            targets.extend_from_slice(self.target(i));
        }
        Dataset {
            n_inputs: self.n_inputs,
            n_outputs: self.n_outputs,
            inputs,
            targets,
        }
    }

    /// Checks every value is finite; the error names the first bad cell.
    pub(crate) fn check_finite(&self) -> Result<()> {
        for (what, values, width) in [
            ("input", &self.inputs, self.n_inputs),
            ("target", &self.targets, self.n_outputs),
        ] {
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                return Err(RbfError::NonFinite {
                    what,
                    row: k / width,
                    column: k % width,
                    value: values[k],
                });
            }
        }
        Ok(())
    }

    /// The checks every trainer runs first: finite values and at least `min_rows` rows.
    pub(crate) fn check_for_fit(&self, min_rows: usize, what: &str) -> Result<()> {
        if self.len() < min_rows {
            return Err(RbfError::InvalidData(format!(
                "{what} needs at least {min_rows} samples, got {}",
                self.len()
            )));
        }
        self.check_finite()
    }
}

/// `0..n` in a seeded random order: how hold-out splits and folds pick their rows.
pub(crate) fn shuffled_indices(n: usize, seed: u64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mismatched_row_counts_are_refused() {
        assert!(Dataset::new(2, 1, vec![0.0; 4], vec![0.0; 3]).is_err());
    }

    #[test]
    fn non_finite_cell_is_located() {
        let d = Dataset::from_rows(&[[0.0, 1.0], [2.0, f64::NAN]], &[[0.0], [1.0]]).unwrap();
        match d.check_finite() {
            Err(RbfError::NonFinite {
                row: 1,
                column: 1,
                what: "input",
                ..
            }) => {}
            other => panic!("unexpected {other:?}"),
        }
    }
}
