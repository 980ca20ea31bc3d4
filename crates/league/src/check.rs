//! The crate's one way of checking a number: finite and within a range, inclusive or not as
//! the range is written. Each caller names the setting in its own error.

use std::ops::RangeBounds;

/// Whether `value` is finite and within `range`.
pub(crate) fn in_range(value: f64, range: impl RangeBounds<f64>) -> bool {
    value.is_finite() && range.contains(&value)
}
