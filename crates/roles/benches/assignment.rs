//! The solver on random uniform[0,1) n x n f64 costs (n = 5, 11, 100, 1000), and one
//! reassignment of an 11-robot team with tiers and hysteresis (evaluation included).
//! `cargo bench -p hymas-roles --bench assignment`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use hymas_roles::{AbilitySet, Matrix, Problem, Robot, RoleAssigner, Task, linear_sum_assignment};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_matrices(n: usize, count: usize, rng: &mut ChaCha8Rng) -> Vec<Matrix> {
    (0..count)
        .map(|_| {
            Matrix::new(
                n,
                n,
                (0..n * n).map(|_| rng.random::<f64>()).collect(),
                "random",
            )
            .unwrap()
        })
        .collect()
}

fn solver(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut group = c.benchmark_group("linear_sum_assignment");
    for (n, count) in [(5, 200), (11, 200), (100, 50), (1000, 3)] {
        let matrices = random_matrices(n, count, &mut rng);
        if n == 1000 {
            group
                .sample_size(10)
                .measurement_time(Duration::from_secs(10));
        }
        let mut k = 0;
        group.bench_function(format!("{n}x{n}"), |b| {
            b.iter(|| {
                k = (k + 1) % matrices.len();
                linear_sum_assignment(black_box(&matrices[k]), false).unwrap()
            })
        });
    }
    group.finish();
}

/// 11 robots, 6 abilities, 11 three-stage tasks in three tiers (a keeper, four defenders,
/// six others); costs drift a little between frames like noisy distance estimates.
fn reassignment(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let abilities = AbilitySet::new([
        "speed",
        "ball_control",
        "shooting",
        "goalkeeping",
        "sensing",
        "battery",
    ])
    .unwrap();
    let mut random_rows = |stages: usize, low: f64, high: f64| {
        let data = (0..stages * 6)
            .map(|_| low + (high - low) * rng.random::<f64>())
            .collect();
        Matrix::new(stages, 6, data, "random").unwrap()
    };
    let tasks: Vec<Task> = (0..11)
        .map(|t| {
            Task::new(format!("task{t}"), random_rows(3, 0.0, 0.5)).with_tier(match t {
                0 => 0,
                1..=4 => 1,
                _ => 2,
            })
        })
        .collect();
    let robots: Vec<Robot> = (0..11)
        .map(|r| {
            Robot::new(
                format!("robot{r}"),
                (0..11).map(|_| random_rows(3, 0.3, 1.0)).collect(),
            )
        })
        .collect();
    let problem = Problem::new(abilities, tasks, robots).unwrap();
    let base: Vec<f64> = (0..121).map(|_| rng.random::<f64>()).collect();
    let frames: Vec<Vec<f64>> = (0..64)
        .map(|_| {
            base.iter()
                .map(|x| x + 0.05 * rng.random::<f64>())
                .collect()
        })
        .collect();
    let mut assigner = RoleAssigner::new(0.1).unwrap();
    let first = problem
        .evaluate(&|_, _| 1.5, &|r: usize, t: usize| frames[0][r * 11 + t])
        .unwrap();
    let filled = assigner.reassign(&problem, &first).unwrap().pairs().len();
    assert!(
        filled >= 6,
        "the benchmark team should fill most tasks, filled {filled}"
    );
    let mut frame = 0;
    c.bench_function("reassign_11_robots_tiers_hysteresis", |b| {
        b.iter(|| {
            frame = (frame + 1) % frames.len();
            let cost = &frames[frame];
            let evaluation = problem
                .evaluate(
                    &|_, t: usize| 1.5 - 0.05 * t as f64,
                    &|r: usize, t: usize| cost[r * 11 + t],
                )
                .unwrap();
            assigner.reassign(black_box(&problem), &evaluation).unwrap()
        })
    });
}

criterion_group!(benches, solver, reassignment);
criterion_main!(benches);
