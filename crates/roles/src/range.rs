//! The ranges a problem's numbers must lie in, checked by one helper so every refusal names
//! the place of the first number outside its range the same way.

use crate::error::{Error, Result};

/// Entries beyond this magnitude are refused: dual variables are sums and differences of
/// entries, and must not overflow.
pub const MAX_MAGNITUDE: f64 = 1e150;

/// What a number may be. NaN and infinities are in none of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Range {
    /// Any finite number (a cost, a reward, a matrix entry).
    Finite,
    /// A weight: t_ij, r_ij, c_j, the switching bonus; `>= 0`.
    Weight,
    /// A number the solver takes: at most [`MAX_MAGNITUDE`] in size, so its duals cannot
    /// overflow.
    Solvable,
}

impl Range {
    fn contains(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Range::Finite => true,
                Range::Weight => value >= 0.0,
                Range::Solvable => value.abs() <= MAX_MAGNITUDE,
            }
    }
}

/// Fails, naming `place(k)`, at the first `values[k]` outside `range`.
pub(crate) fn check_all(
    values: &[f64],
    range: Range,
    place: impl FnOnce(usize) -> String,
) -> Result<()> {
    let Some(k) = values.iter().position(|&value| !range.contains(value)) else {
        return Ok(());
    };
    let (place, value) = (place(k), values[k]);
    Err(if !value.is_finite() {
        Error::NotFinite { place, value }
    } else if range == Range::Solvable {
        Error::OutOfRange {
            place,
            value,
            limit: MAX_MAGNITUDE,
        }
    } else {
        Error::Negative { place, value }
    })
}

/// [`check_all`] for one number.
pub(crate) fn check(value: f64, range: Range, place: impl FnOnce() -> String) -> Result<()> {
    check_all(&[value], range, |_| place())
}
