//! hymas's errors as Python exceptions.

use hymas_gym::GymError;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _hymas,
    HymasError,
    PyException,
    "The base of every error hymas raises."
);

/// A hymas error as the Python exception it stands for.
pub(crate) fn to_python(error: GymError) -> PyErr {
    match error {
        GymError::NotAnAction { .. } | GymError::Invalid(_) => {
            PyValueError::new_err(error.to_string())
        }
        _ => HymasError::new_err(error.to_string()),
    }
}
