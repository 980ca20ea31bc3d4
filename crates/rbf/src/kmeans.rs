//! Seeded k-means++ with a capped number of Lloyd iterations, for choosing centres.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Squared Euclidean distance.
pub(crate) fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// k-means++ seeding followed by at most `max_iterations` Lloyd steps, on row-major `points`
/// of dimension `d`. Stops early when no centre moves more than `tolerance` (squared,
/// relative to the data's spread). Returns `k` centres, row-major. Single-threaded, so the
/// result depends on the seed only.
pub(crate) fn kmeans(
    points: &[f64],
    d: usize,
    k: usize,
    max_iterations: usize,
    tolerance: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    let (mut centres, nearest) = seed_centres(points, d, k, rng);
    let threshold = tolerance * spread(points, d).max(f64::MIN_POSITIVE);
    let mut lloyd = Lloyd {
        points,
        d,
        nearest,
        assignment: vec![0; points.len() / d],
        sums: vec![0.0; k * d],
        counts: vec![0; k],
    };
    for _ in 0..max_iterations {
        lloyd.assign(&centres);
        if lloyd.update(&mut centres) <= threshold {
            break;
        }
    }
    centres
}

/// k-means++ seeding: each next centre drawn with probability proportional to D(x)^2.
/// Returns the centres and each point's squared distance to its nearest one.
fn seed_centres(points: &[f64], d: usize, k: usize, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let n = points.len() / d;
    let point = |i: usize| &points[i * d..(i + 1) * d];
    let mut centres = Vec::with_capacity(k * d);
    let first = rng.random_range(0..n);
    centres.extend_from_slice(point(first));
    let mut nearest: Vec<f64> = (0..n).map(|i| dist2(point(i), point(first))).collect();
    for _ in 1..k {
        let total: f64 = nearest.iter().sum();
        let next = if total > 0.0 {
            let mut target = rng.random::<f64>() * total;
            let mut chosen = n - 1;
            for (i, w) in nearest.iter().enumerate() {
                target -= w;
                if target < 0.0 {
                    chosen = i;
                    break;
                }
            }
            chosen
        } else {
            rng.random_range(0..n)
        };
        let c = point(next).to_vec();
        for (i, best) in nearest.iter_mut().enumerate() {
            *best = best.min(dist2(point(i), &c));
        }
        centres.extend_from_slice(&c);
    }
    (centres, nearest)
}

/// Mean squared distance of the points from their mean.
fn spread(points: &[f64], d: usize) -> f64 {
    let n = points.len() / d;
    let point = |i: usize| &points[i * d..(i + 1) * d];
    let mut mean = vec![0.0; d];
    for i in 0..n {
        mean.iter_mut()
            .zip(point(i))
            .for_each(|(m, x)| *m += x / n as f64);
    }
    (0..n).map(|i| dist2(point(i), &mean)).sum::<f64>() / n as f64
}

/// Lloyd's iteration and its work space.
struct Lloyd<'a> {
    points: &'a [f64],
    d: usize,
    /// Each point's squared distance to its centre.
    nearest: Vec<f64>,
    assignment: Vec<usize>,
    sums: Vec<f64>,
    counts: Vec<usize>,
}

impl Lloyd<'_> {
    fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.d..(i + 1) * self.d]
    }

    /// Assigns every point to its nearest centre.
    fn assign(&mut self, centres: &[f64]) {
        for i in 0..self.assignment.len() {
            let x = &self.points[i * self.d..(i + 1) * self.d];
            let (mut best, mut best_d) = (0, f64::INFINITY);
            for (j, c) in centres.chunks_exact(self.d).enumerate() {
                let dd = dist2(x, c);
                if dd < best_d {
                    best_d = dd;
                    best = j;
                }
            }
            self.assignment[i] = best;
            self.nearest[i] = best_d;
        }
    }

    /// Moves every centre to the mean of its points; returns the largest squared move.
    fn update(&mut self, centres: &mut [f64]) -> f64 {
        let d = self.d;
        self.sums.iter_mut().for_each(|s| *s = 0.0);
        self.counts.iter_mut().for_each(|c| *c = 0);
        for (i, &a) in self.assignment.iter().enumerate() {
            self.counts[a] += 1;
            self.sums[a * d..(a + 1) * d]
                .iter_mut()
                .zip(&self.points[i * d..(i + 1) * d])
                .for_each(|(s, x)| *s += x);
        }
        let mut moved = 0.0f64;
        for j in 0..self.counts.len() {
            let new: Vec<f64> = if self.counts[j] > 0 {
                self.sums[j * d..(j + 1) * d]
                    .iter()
                    .map(|s| s / self.counts[j] as f64)
                    .collect()
            } else {
                // An empty cluster takes the point farthest from its centre, which is then
                // no longer far from anything.
                let nearest = &self.nearest;
                let far = nearest
                    .iter()
                    .enumerate()
                    .fold(0, |b, (i, v)| if *v > nearest[b] { i } else { b });
                self.nearest[far] = 0.0;
                self.point(far).to_vec()
            };
            moved = moved.max(dist2(&new, &centres[j * d..(j + 1) * d]));
            centres[j * d..(j + 1) * d].copy_from_slice(&new);
        }
        moved
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn finds_two_obvious_clusters() {
        let mut pts = Vec::new();
        for i in 0..50 {
            let t = i as f64 * 0.001;
            pts.extend_from_slice(&[t, t]);
            pts.extend_from_slice(&[10.0 + t, 10.0 - t]);
        }
        let c = kmeans(&pts, 2, 2, 50, 1e-12, &mut ChaCha8Rng::seed_from_u64(3));
        let mut xs = [c[0], c[2]];
        xs.sort_by(f64::total_cmp);
        assert!(
            (xs[0] - 0.0245).abs() < 1e-9 && (xs[1] - 10.0245).abs() < 1e-9,
            "{c:?}"
        );
    }
}
