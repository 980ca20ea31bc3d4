//! The ranges training parameters must lie in, checked by one helper so every `check()`
//! refuses a value with the same kind of sentence.

use std::fmt;

use crate::error::{Result, invalid};

/// The values a numeric parameter accepts. NaN and infinities are in none of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Range {
    /// At least this much (a count of at least one: `AtLeast(1.0)`).
    AtLeast(f64),
    /// Above 0.
    Positive,
    /// From the first bound, included, to the second, excluded.
    HalfOpen(f64, f64),
    /// Strictly between the bounds.
    Open(f64, f64),
}

impl Range {
    fn contains(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Range::AtLeast(low) => value >= low,
                Range::Positive => value > 0.0,
                Range::HalfOpen(low, high) => value >= low && value < high,
                Range::Open(low, high) => value > low && value < high,
            }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Range::AtLeast(low) => write!(f, "at least {low}"),
            Range::Positive => write!(f, "a positive number"),
            Range::HalfOpen(low, high) => write!(f, "in [{low}, {high})"),
            Range::Open(low, high) => write!(f, "in ({low}, {high})"),
        }
    }
}

/// Fails with [`crate::RbfError::InvalidParameter`] naming `name` unless `value` is in `range`.
pub(crate) fn check_range(name: &'static str, value: f64, range: Range) -> Result<()> {
    if range.contains(value) {
        return Ok(());
    }
    Err(invalid(name, format!("must be {range}, got {value}")))
}

/// Like [`check_range`] for a list of candidates, which must also not be empty.
pub(crate) fn check_each(
    name: &'static str,
    values: impl IntoIterator<Item = f64>,
    range: Range,
) -> Result<()> {
    let mut values = values.into_iter().peekable();
    if values.peek().is_none() {
        return Err(invalid(name, "needs at least one candidate"));
    }
    values.try_for_each(|value| check_range(name, value, range))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_included_or_not_as_written() {
        assert!(Range::AtLeast(0.0).contains(0.0));
        assert!(!Range::AtLeast(0.0).contains(f64::INFINITY));
        assert!(!Range::Positive.contains(0.0));
        assert!(
            Range::HalfOpen(0.0, 1.0).contains(0.0) && !Range::HalfOpen(0.0, 1.0).contains(1.0)
        );
        assert!(!Range::Open(0.0, 1.0).contains(0.0) && !Range::Open(0.0, 1.0).contains(f64::NAN));
    }

    #[test]
    fn an_empty_list_of_candidates_is_refused() {
        assert!(check_each("ridges", [], Range::AtLeast(0.0)).is_err());
        assert!(check_each("ridges", [0.0, 1.0], Range::AtLeast(0.0)).is_ok());
    }
}
