//! Training as linfa shapes it: parameters -> `check()` -> checked parameters -> `fit`.
//! Bad parameters fail before any work, bad data at the start of `fit`.

use crate::dataset::Dataset;
use crate::error::Result;
use crate::network::RbfNetwork;

/// Anything that turns a dataset into a network: the checked (and unchecked) parameters of
/// every trainer. Cross-validation and grid search work through it.
pub trait Fit {
    /// Fits a network to `data`.
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork>;
}

/// Parameters that are checked once, before any data is looked at, into a value that can
/// only hold accepted settings (linfa's `ParamGuard`).
pub trait ParamGuard {
    /// The checked parameters.
    type Checked;

    /// Validates every parameter.
    fn check(&self) -> Result<Self::Checked>;
}

/// Unchecked parameters fit by checking first, so `params.fit(&data)` and
/// `params.check()?.fit(&data)` are the same.
impl<P: ParamGuard> Fit for P
where
    P::Checked: Fit,
{
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        self.check()?.fit(data)
    }
}
