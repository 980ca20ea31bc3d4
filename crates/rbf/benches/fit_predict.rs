//! Fit and predict timings of the hybrid network on the scikit-learn peer's 4-input, 2-output
//! task, M = 50, fixed settings. Set `HYMAS_RBF_BENCH_DATA` to a folder holding `600/` and
//! `60000/` written by `benches/sklearn_rbf.py --write-csv` to time the peer's exact data;
//! otherwise the same function is sampled here.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hymas_rbf::{Dataset, Fit, HybridParams, HybridValidParams, ParamGuard, WidthRule, rmse};
use rand::{RngExt, SeedableRng};

/// A numeric CSV with a header; the last two columns are outputs.
fn read_csv(path: &Path) -> Option<Dataset> {
    let text = std::fs::read_to_string(path).ok()?;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for line in text.lines().skip(1).filter(|l| !l.is_empty()) {
        let v: Vec<f64> = line
            .split(',')
            .map(|c| c.trim().parse().ok())
            .collect::<Option<_>>()?;
        x.extend_from_slice(&v[..4]);
        y.extend_from_slice(&v[4..6]);
    }
    Dataset::new(4, 2, x, y).ok()
}

fn synthetic(n: usize, seed: u64) -> Dataset {
    use std::f64::consts::PI;
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let x: Vec<f64> = (0..n * 4).map(|_| r.random_range(-1.0..1.0)).collect();
    let y = x
        .chunks_exact(4)
        .flat_map(|p| {
            [
                (PI * p[0]).sin() * (0.5 * PI * p[1]).cos() + 0.5 * p[2] * p[2] - 0.3 * p[3],
                (2.0 * p[0] * p[2]).tanh() + 0.2 * p[1],
            ]
        })
        .collect();
    Dataset::new(4, 2, x, y).unwrap()
}

fn data(n: usize) -> (Dataset, Dataset, &'static str) {
    if let Ok(dir) = std::env::var("HYMAS_RBF_BENCH_DATA") {
        let dir = Path::new(&dir).join(n.to_string());
        if let (Some(train), Some(test)) = (
            read_csv(&dir.join("train.csv")),
            read_csv(&dir.join("test.csv")),
        ) {
            return (train, test, "peer CSV");
        }
    }
    (synthetic(n, 1), synthetic(10_000, 2), "synthetic")
}

/// The fixed settings timed: M = 50, Haykin width x 4, ridge 1e-6, at most 100 Lloyd steps.
fn params() -> HybridValidParams {
    HybridParams::new(50)
        .width_rule(WidthRule::Haykin)
        .width_scale(4.0)
        .ridge(1e-6)
        .max_kmeans_iterations(100)
        .check()
        .unwrap()
}

fn bench(c: &mut Criterion) {
    for n in [600usize, 60_000] {
        let (train, test, source) = data(n);
        let net = params().fit(&train).unwrap();
        let score = rmse(&net.predict_dataset(&test).unwrap(), test.targets());
        eprintln!("n = {n} ({source}): test RMSE {score:.5} with fixed settings");
        let mut group = c.benchmark_group(format!("hybrid_m50_n{n}"));
        if n > 10_000 {
            group.sample_size(10);
        }
        group.bench_function("fit", |b| {
            b.iter(|| params().fit(black_box(&train)).unwrap())
        });
        group.finish();
    }
    let (train, test, _) = data(600);
    let net = params().fit(&train).unwrap();
    let mut group = c.benchmark_group("predict_m50");
    group.throughput(Throughput::Elements(test.len() as u64));
    group.bench_function("batch_10000", |b| {
        b.iter(|| net.predict(black_box(test.inputs())).unwrap())
    });
    group.throughput(Throughput::Elements(1));
    let mut out = [0.0; 2];
    group.bench_function("single_row", |b| {
        b.iter(|| {
            net.predict_into(black_box(test.input(7)), &mut out)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
