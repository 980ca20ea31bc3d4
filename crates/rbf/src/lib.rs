//! Gaussian radial basis function networks (Section 4.2 of the paper, eq. (6)): the model,
//! its training and validation, and saving and loading. It knows nothing of soccer: any
//! number of inputs and outputs.
//!
//! [`RbfNetwork`] is the model: standardised inputs, M Gaussian units with a shared or
//! per-centre width, a bias unit, and linear or logistic outputs. Trainers follow linfa's
//! pattern, parameters -> [`ParamGuard::check`] -> checked parameters -> [`Fit::fit`], so bad
//! parameters fail before any work and bad data fails at the start of `fit`:
//! [`HybridParams`] (k-means++ centres, a width rule, ridge weights streamed in O(M^2)
//! memory with a QR fallback), [`OlsParams`] (orthogonal least squares selection),
//! [`FineTuneParams`] (gradient descent from a hybrid fit) and [`LogisticParams`]
//! (probabilities by IRLS or gradient descent). [`cross_validate`] and
//! [`GridSearchParams`] choose M, width and ridge by k-fold cross-validation, scored by
//! [`rmse`], [`log_loss`] and [`accuracy`].
//!
//! ```
//! use hymas_rbf::{Dataset, Fit, HybridParams, ParamGuard, RbfNetwork, WidthRule};
//!
//! // y = sin(x) on [0, 3], 200 samples.
//! let xs: Vec<f64> = (0..200).map(|i| i as f64 * 0.015).collect();
//! let ys: Vec<f64> = xs.iter().map(|x| x.sin()).collect();
//! let data = Dataset::new(1, 1, xs, ys)?;
//!
//! let net = HybridParams::new(10).width_rule(WidthRule::Haykin).width_scale(2.0).seed(7).check()?.fit(&data)?;
//! let y = net.predict_one(&[1.0])?;
//! assert!((y[0] - 1.0f64.sin()).abs() < 1e-3);
//!
//! // A saved model predicts exactly as the original.
//! let loaded = RbfNetwork::from_json(&net.to_json()?)?;
//! assert_eq!(loaded.predict_one(&[1.0])?, y);
//! # Ok::<(), hymas_rbf::RbfError>(())
//! ```
#![deny(missing_docs)]

mod adam;
mod dataset;
mod error;
mod fine_tune;
mod fit;
mod fold_fits;
mod gaussian;
mod gram;
mod grid_base;
mod grid_search;
mod hybrid;
mod kmeans;
mod least_squares;
mod logistic;
mod metrics;
mod network;
mod ols;
mod output_layer;
mod range;
mod validation;

pub use dataset::Dataset;
pub use error::{RbfError, Result};
pub use fine_tune::{FineTuneParams, FineTuneValidParams, Tuned};
pub use fit::{Fit, ParamGuard};
pub use grid_base::GridBase;
pub use grid_search::{GridPoint, GridSearchParams, GridSearchReport, GridSearchValidParams};
pub use hybrid::{HybridParams, HybridValidParams, WidthRule};
pub use least_squares::{
    AUTO_QR_CONDITION, Accumulation, LeastSquaresSolution, Solver, StreamedLeastSquares,
};
pub use logistic::{LogisticParams, LogisticSolver, LogisticValidParams};
pub use metrics::{accuracy, log_loss, rmse};
pub use network::{FORMAT_VERSION, NetworkFile, OutputKind, RbfNetwork, Standardiser, Widths};
pub use ols::{OlsParams, OlsStep, OlsValidParams};
pub use validation::{CvReport, FoldScore, cross_validate, score};

// The README's examples run as doctests, so that they cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
