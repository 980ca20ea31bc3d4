//! Gaussian radial basis function networks (Section 4.2 of the paper, eq. (6)): the model,
//! its training and validation, and saving and loading. It knows nothing of soccer.
//!
//! Filled by issue 4.
