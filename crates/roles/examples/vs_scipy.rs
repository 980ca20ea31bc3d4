//! Per-call time of `linear_sum_assignment` on random uniform[0,1) n x n f64 costs, with the
//! protocol and output format of `benches/scipy_lsa.py`, to run alternately with it
//! (`benches/vs_scipy.sh` does).
//!
//! `cargo run --release -p hymas-roles --example vs_scipy [-- --dump DIR]`; `--dump` also
//! writes the first 1000 x 1000 matrix and its optimal cost for a cross-check with scipy.

use std::time::Instant;

use hymas_roles::{Matrix, linear_sum_assignment};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    // Seeded like the Python script (42), so every round times the same matrices.
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let dump = std::env::args().skip_while(|a| a != "--dump").nth(1);
    println!("hymas-roles {}", env!("CARGO_PKG_VERSION"));
    println!("n,reps,median_us,min_us,p90_us");
    for (n, reps) in [(5usize, 20000usize), (11, 20000), (100, 500), (1000, 10)] {
        let matrices: Vec<Matrix> = (0..reps.min(200))
            .map(|_| {
                let data = (0..n * n).map(|_| rng.random::<f64>()).collect();
                Matrix::new(n, n, data, "random").unwrap()
            })
            .collect();
        for m in matrices.iter().take(3) {
            std::hint::black_box(linear_sum_assignment(m, false).unwrap());
        }
        if let (Some(dir), 1000) = (&dump, n) {
            let m = &matrices[0];
            let bytes: Vec<u8> = m.as_slice().iter().flat_map(|x| x.to_le_bytes()).collect();
            std::fs::write(format!("{dir}/m1000.f64"), bytes).unwrap();
            let pairs = linear_sum_assignment(m, false).unwrap();
            let total: f64 = pairs.iter().map(|&(i, j)| m.get(i, j)).sum();
            std::fs::write(format!("{dir}/m1000.total"), format!("{total:.12}\n")).unwrap();
        }
        let mut times = Vec::with_capacity(reps);
        for r in 0..reps {
            let m = &matrices[r % matrices.len()];
            let start = Instant::now();
            std::hint::black_box(linear_sum_assignment(std::hint::black_box(m), false).unwrap());
            times.push(start.elapsed().as_nanos() as f64 / 1e3);
        }
        times.sort_by(f64::total_cmp);
        let median = if reps % 2 == 0 {
            (times[reps / 2 - 1] + times[reps / 2]) / 2.0
        } else {
            times[reps / 2]
        };
        let p90 = times[reps * 9 / 10];
        println!("{n},{reps},{median:.2},{:.2},{p90:.2}", times[0]);
    }
}
