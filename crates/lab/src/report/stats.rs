//! The statistics the experiment reports: Wilson intervals for success rates, and for two
//! policies on paired trials the exact McNemar test and the difference with its interval.

use serde::{Deserialize, Serialize};

/// A success rate with its 95% Wilson score interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rate {
    /// Successful trials.
    pub successes: u64,
    /// All trials.
    pub trials: u64,
    /// successes / trials.
    pub rate: f64,
    /// Lower end of the 95% interval.
    pub ci95_low: f64,
    /// Upper end of the 95% interval.
    pub ci95_high: f64,
}

impl Rate {
    /// The rate of `successes` in `trials`, with its Wilson interval.
    pub fn new(successes: u64, trials: u64) -> Self {
        if trials == 0 {
            return Self {
                successes,
                trials,
                rate: 0.0,
                ci95_low: 0.0,
                ci95_high: 1.0,
            };
        }
        const Z: f64 = 1.959_963_984_540_054;
        let n = trials as f64;
        let p = successes as f64 / n;
        let denominator = 1.0 + Z * Z / n;
        let centre = (p + Z * Z / (2.0 * n)) / denominator;
        let half = Z * (p * (1.0 - p) / n + Z * Z / (4.0 * n * n)).sqrt() / denominator;
        Self {
            successes,
            trials,
            rate: p,
            ci95_low: (centre - half).max(0.0),
            ci95_high: (centre + half).min(1.0),
        }
    }
}

/// The two-sided exact McNemar test: `only_first` pairs where only the first policy
/// succeeded, `only_second` where only the second did. Returns the p-value.
pub fn mcnemar_exact(only_first: u64, only_second: u64) -> f64 {
    let n = only_first + only_second;
    if n == 0 {
        return 1.0;
    }
    let k = only_first.min(only_second);
    // P(X <= k) for X ~ Binomial(n, 1/2), summed in log space so large n does not overflow.
    let ln_half_n = n as f64 * 0.5f64.ln();
    let mut ln_choose = 0.0; // ln C(n, 0)
    let mut tail = 0.0;
    for i in 0..=k {
        if i > 0 {
            ln_choose += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        tail += (ln_choose + ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

/// [`mcnemar_exact`] of two policies' outcomes on the same trials, one `(first succeeded,
/// second succeeded)` pair a trial.
pub fn mcnemar_paired(pairs: impl IntoIterator<Item = (bool, bool)>) -> f64 {
    let (mut only_first, mut only_second) = (0, 0);
    for pair in pairs {
        match pair {
            (true, false) => only_first += 1,
            (false, true) => only_second += 1,
            _ => {}
        }
    }
    mcnemar_exact(only_first, only_second)
}

/// The mean paired difference between two policies' success on the same trials, with its
/// 95% interval (normal approximation on the per-trial differences, each -1, 0 or 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairedDifference {
    /// First policy's rate minus the second's.
    pub difference: f64,
    /// Lower end of the 95% interval.
    pub ci95_low: f64,
    /// Upper end of the 95% interval.
    pub ci95_high: f64,
}

/// The [`PairedDifference`] of `(first succeeded, second succeeded)` pairs, one a trial.
pub fn paired_difference(pairs: impl IntoIterator<Item = (bool, bool)>) -> PairedDifference {
    let (mut n, mut sum, mut squares) = (0u64, 0i64, 0u64);
    for (first, second) in pairs {
        let d = i64::from(first) - i64::from(second);
        n += 1;
        sum += d;
        squares += d.unsigned_abs();
    }
    if n < 2 {
        return PairedDifference {
            difference: if n == 1 { sum as f64 } else { 0.0 },
            ci95_low: -1.0,
            ci95_high: 1.0,
        };
    }
    const Z: f64 = 1.959_963_984_540_054;
    let count = n as f64;
    let mean = sum as f64 / count;
    let variance = (squares as f64 - count * mean * mean) / (count - 1.0);
    let half = Z * (variance / count).sqrt();
    PairedDifference {
        difference: mean,
        ci95_low: (mean - half).max(-1.0),
        ci95_high: (mean + half).min(1.0),
    }
}

/// The median of `values` (the mean of the middle two for an even count); NaN for none.
pub fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mid = sorted.len() / 2;
    match sorted.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => sorted[mid],
        _ => (sorted[mid - 1] + sorted[mid]) / 2.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_a_worked_example() {
        // 597 of 1000: the interval quoted by standard calculators is 0.5664 to 0.6268.
        let rate = Rate::new(597, 1000);
        assert!((rate.ci95_low - 0.5664).abs() < 5e-4, "{rate:?}");
        assert!((rate.ci95_high - 0.6268).abs() < 5e-4, "{rate:?}");
        let none = Rate::new(0, 10);
        assert_eq!(none.ci95_low, 0.0);
        assert!(none.ci95_high > 0.25 && none.ci95_high < 0.35);
    }

    #[test]
    fn paired_difference_matches_a_hand_computation() {
        // 10 pairs: 4 only first, 1 only second, 5 ties. Mean 0.3; the sample variance of
        // the differences is (5 - 10 * 0.09) / 9 = 0.4556; half-width 1.96 * sqrt(0.04556).
        let pairs = [(true, false); 4]
            .into_iter()
            .chain([(false, true)])
            .chain([(true, true); 5]);
        let d = paired_difference(pairs);
        assert!((d.difference - 0.3).abs() < 1e-12, "{d:?}");
        let half = 1.959_963_984_540_054 * (4.1 / 9.0 / 10.0f64).sqrt();
        assert!((d.ci95_high - (0.3 + half)).abs() < 1e-12, "{d:?}");
        assert!((d.ci95_low - (0.3 - half)).abs() < 1e-12, "{d:?}");
        let same = paired_difference([(true, true), (false, false), (true, true)]);
        assert_eq!(
            (same.difference, same.ci95_low, same.ci95_high),
            (0.0, 0.0, 0.0)
        );
    }

    #[test]
    fn mcnemar_is_exact_for_small_counts() {
        // b = 1, c = 9: p = 2 * (1 + 10) / 1024.
        assert!((mcnemar_exact(1, 9) - 22.0 / 1024.0).abs() < 1e-12);
        assert_eq!(mcnemar_exact(5, 5), 1.0);
        assert_eq!(mcnemar_exact(0, 0), 1.0);
        assert!(mcnemar_exact(100, 200) < 1e-7);
    }
}
