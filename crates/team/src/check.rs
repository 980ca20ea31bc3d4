//! The crate's one way of checking a number: finite and within a range, inclusive or not as
//! the range is written (`0.0..1.0`, `0.05..=60.0`, `(Excluded(0.0), Unbounded)`). Each
//! caller names the setting in its own error.

use std::ops::RangeBounds;

/// Whether `value` is finite and within `range`.
pub(crate) fn in_range(value: f64, range: impl RangeBounds<f64>) -> bool {
    value.is_finite() && range.contains(&value)
}

#[cfg(test)]
mod tests {
    use std::ops::Bound::{Excluded, Unbounded};

    use super::*;

    #[test]
    fn a_range_keeps_its_ends_and_refuses_nan_and_infinities() {
        assert!(in_range(0.0, 0.0..1.0) && !in_range(1.0, 0.0..1.0));
        assert!(in_range(60.0, 0.05..=60.0) && !in_range(0.0, 0.05..=60.0));
        assert!(!in_range(0.0, (Excluded(0.0), Unbounded)));
        assert!(!in_range(f64::NAN, ..) && !in_range(f64::INFINITY, 0.0..));
    }
}
