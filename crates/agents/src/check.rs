//! The crate's one way of checking a number: finite and within an inclusive range.
//! Parameters fail with [`Error::Parameter`] naming the field and what it accepts
//! ([`check_range`]); other checks ask [`in_range`] and say what is wrong in their own
//! error.

use crate::error::{Error, Result};

/// Whether `value` is finite and within `[min, max]`.
pub(crate) fn in_range(value: f64, min: f64, max: f64) -> bool {
    value.is_finite() && value >= min && value <= max
}

/// `Ok(value)` when `value` is finite and within `[min, max]`; otherwise a parameter error
/// naming `field` and what is `expected`.
pub(crate) fn check_range(
    field: &'static str,
    value: f64,
    min: f64,
    max: f64,
    expected: &'static str,
) -> Result<f64> {
    if in_range(value, min, max) {
        Ok(value)
    } else {
        Err(Error::Parameter {
            field,
            value,
            expected,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_range_is_inclusive_and_excludes_nan_and_infinities() {
        assert!(in_range(1.0, 0.0, 1.0) && in_range(0.0, 0.0, 1.0));
        assert!(!in_range(f64::NAN, 0.0, 1.0));
        assert!(!in_range(f64::INFINITY, 0.0, f64::INFINITY));
        let error = check_range("loss", 1.5, 0.0, 1.0, "a probability").unwrap_err();
        assert_eq!(
            error.to_string(),
            "loss: 1.5 is not accepted; expected a probability"
        );
    }
}
