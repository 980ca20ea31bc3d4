//! A dense row-major matrix of finite `f64`, the one shape used for requirement matrices,
//! ability matrices and the solver's cost or benefit tables.

use crate::error::{Error, Result};
use crate::range::{Range, check_all};

/// A `rows x cols` matrix of finite numbers, stored row by row. Finite by construction, so
/// code that receives one never checks again.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Matrix {
    /// A matrix from a flat row-major buffer; `place` names it in errors.
    pub fn new(rows: usize, cols: usize, data: Vec<f64>, place: &str) -> Result<Self> {
        if rows.checked_mul(cols) != Some(data.len()) {
            return Err(Error::MatrixSize {
                place: place.to_owned(),
                rows,
                cols,
                found: data.len(),
            });
        }
        check_all(&data, Range::Finite, |k| {
            format!(
                "{place}, row {}, column {}",
                k / cols.max(1),
                k % cols.max(1)
            )
        })?;
        Ok(Self { rows, cols, data })
    }

    /// A matrix from its rows, which must all have the same length; `place` names it in
    /// errors. No rows gives a `0 x 0` matrix.
    pub fn from_rows<R: AsRef<[f64]>>(rows: &[R], place: &str) -> Result<Self> {
        let cols = rows.first().map_or(0, |row| row.as_ref().len());
        let mut data = Vec::with_capacity(rows.len() * cols);
        for (index, row) in rows.iter().enumerate() {
            let row = row.as_ref();
            if row.len() != cols {
                return Err(Error::RaggedMatrix {
                    place: place.to_owned(),
                    row: index,
                    found: row.len(),
                    expected: cols,
                });
            }
            data.extend_from_slice(row);
        }
        Self::new(rows.len(), cols, data, place)
    }

    /// A matrix with every entry `value` (which must be finite).
    pub fn filled(rows: usize, cols: usize, value: f64) -> Result<Self> {
        Self::new(rows, cols, vec![value; rows * cols], "filled matrix")
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Entry `(row, col)`; panics when out of range, like slice indexing.
    pub fn get(&self, row: usize, col: usize) -> f64 {
        assert!(col < self.cols, "column {col} out of range");
        self.data[row * self.cols + col]
    }

    /// One row.
    pub fn row(&self, row: usize) -> &[f64] {
        &self.data[row * self.cols..(row + 1) * self.cols]
    }

    /// The row-major buffer.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// The row-major buffer, giving the matrix up.
    pub fn into_data(self) -> Vec<f64> {
        self.data
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ragged_rows_are_rejected_naming_the_row() {
        let error = Matrix::from_rows(&[vec![1.0, 2.0], vec![3.0]], "m").unwrap_err();
        assert!(matches!(
            error,
            Error::RaggedMatrix {
                row: 1,
                found: 1,
                expected: 2,
                ..
            }
        ));
    }

    #[test]
    fn nan_is_rejected_naming_row_and_column() {
        let error = Matrix::from_rows(&[vec![1.0, 2.0], vec![3.0, f64::NAN]], "m").unwrap_err();
        assert!(error.to_string().contains("row 1, column 1"), "{error}");
    }

    #[test]
    fn wrong_buffer_length_is_rejected() {
        assert!(Matrix::new(2, 3, vec![0.0; 5], "m").is_err());
    }
}
