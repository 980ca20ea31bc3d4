//! Scores of predictions against targets, for regression and for probabilities.

/// Root mean squared error over all cells of row-major `predicted` and `targets`.
pub fn rmse(predicted: &[f64], targets: &[f64]) -> f64 {
    let sse: f64 = predicted
        .iter()
        .zip(targets)
        .map(|(p, t)| (p - t) * (p - t))
        .sum();
    (sse / targets.len().max(1) as f64).sqrt()
}

/// Mean binary cross-entropy (natural log) of probabilities against 0/1 targets; each
/// probability is clipped to [1e-15, 1 - 1e-15] as scikit-learn does.
pub fn log_loss(probabilities: &[f64], targets: &[f64]) -> f64 {
    let total: f64 = probabilities
        .iter()
        .zip(targets)
        .map(|(p, t)| {
            let p = p.clamp(1e-15, 1.0 - 1e-15);
            -(t * p.ln() + (1.0 - t) * (1.0 - p).ln())
        })
        .sum();
    total / targets.len().max(1) as f64
}

/// Fraction of probabilities on the same side of 0.5 as their 0/1 target.
pub fn accuracy(probabilities: &[f64], targets: &[f64]) -> f64 {
    let right = probabilities
        .iter()
        .zip(targets)
        .filter(|(p, t)| (**p >= 0.5) == (**t >= 0.5))
        .count();
    right as f64 / targets.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_loss_of_perfect_guesses_is_small() {
        assert!(log_loss(&[1.0, 0.0], &[1.0, 0.0]) < 1e-14);
        assert_eq!(accuracy(&[0.9, 0.2, 0.6], &[1.0, 0.0, 0.0]), 2.0 / 3.0);
    }
}
