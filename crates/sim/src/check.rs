//! The crate's one way of checking a number: finite and within an inclusive range, with the
//! sentence that says it is not. Config validation collects the first failure with its key
//! ([`Checker`]); the world's calls fail at once ([`finite`], [`check_range`]).

use crate::error::{ConfigError, Result, SimError};

/// `Ok(value)` when `value` is finite and within `[min, max]`, else the sentence saying
/// it is outside the accepted range.
pub(crate) fn check_range(value: f64, min: f64, max: f64) -> std::result::Result<f64, String> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(format!(
            "{value} is outside the accepted range {min} to {max}"
        ))
    }
}

/// Checks that `value` is finite, naming it otherwise.
pub(crate) fn finite(what: &str, value: f64) -> Result<f64> {
    check_range(value, f64::MIN, f64::MAX).map_err(|_| SimError::NotFinite {
        what: what.to_owned(),
        value,
    })
}

/// [`finite`] with the value's name made only when it is not: every step checks each wheel
/// command, and formatting names there cost 3% of a trial.
pub(crate) fn finite_named(what: impl FnOnce() -> String, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SimError::NotFinite {
            what: what(),
            value,
        })
    }
}

/// Collects the first out-of-range value, so `check` reads as a list of limits.
#[derive(Default)]
pub(crate) struct Checker {
    first: Option<ConfigError>,
}

impl Checker {
    /// Records an error at `key` unless one is recorded already.
    pub(crate) fn fail(&mut self, key: &str, message: String) {
        if self.first.is_none() {
            self.first = Some(ConfigError {
                key: format!("sim.{key}"),
                message,
            });
        }
    }

    /// Requires `min <= value <= max` and a finite value.
    pub(crate) fn range(&mut self, key: &str, value: f64, min: f64, max: f64) {
        if let Err(message) = check_range(value, min, max) {
            self.fail(key, message);
        }
    }

    /// [`Checker::range`] for each `(field, value, min, max)` in order, at key
    /// `{prefix}{field}`.
    pub(crate) fn ranges(&mut self, prefix: &str, limits: &[(&str, f64, f64, f64)]) {
        for &(field, value, min, max) in limits {
            self.range(&format!("{prefix}{field}"), value, min, max);
        }
    }

    /// Requires `low < high`.
    pub(crate) fn less(&mut self, key: &str, low: f64, high: f64, what: &str) {
        if low >= high {
            self.fail(key, format!("{low} must be less than {what} ({high})"));
        }
    }

    /// The first error recorded, if any.
    pub(crate) fn finish(self) -> std::result::Result<(), ConfigError> {
        self.first.map_or(Ok(()), Err)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_range_is_inclusive_and_excludes_nan_and_infinities() {
        assert_eq!(check_range(1.0, 0.0, 1.0), Ok(1.0));
        assert_eq!(
            check_range(1.5, 0.0, 1.0).unwrap_err(),
            "1.5 is outside the accepted range 0 to 1"
        );
        assert!(check_range(f64::NAN, 0.0, 1.0).is_err());
        assert!(finite("x", f64::INFINITY).is_err());
        assert_eq!(finite("x", -1e300).unwrap(), -1e300);
    }
}
