//! Shared helpers for the integration tests.
#![allow(dead_code)]

use hymas_rbf::Dataset;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Uniform points in [-1, 1]^d, row-major.
pub fn uniform(n: usize, d: usize, seed: u64) -> Vec<f64> {
    let mut r = rng(seed);
    (0..n * d).map(|_| r.random_range(-1.0..1.0)).collect()
}

/// The scikit-learn peer's 4-input, 2-output function, without noise.
pub fn peer_function(x: &[f64]) -> [f64; 2] {
    use std::f64::consts::PI;
    [
        (PI * x[0]).sin() * (0.5 * PI * x[1]).cos() + 0.5 * x[2] * x[2] - 0.3 * x[3],
        (2.0 * x[0] * x[2]).tanh() + 0.2 * x[1],
    ]
}

pub fn peer_data(n: usize, seed: u64) -> Dataset {
    let x = uniform(n, 4, seed);
    let y = x.chunks_exact(4).flat_map(peer_function).collect();
    Dataset::new(4, 2, x, y).unwrap()
}

pub fn gaussian(x: &[f64], c: &[f64], sigma: f64) -> f64 {
    let d2: f64 = x.iter().zip(c).map(|(a, b)| (a - b) * (a - b)).sum();
    (-d2 / (2.0 * sigma * sigma)).exp()
}
