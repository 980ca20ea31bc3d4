//! The solver and the tiered assignment against brute force on thousands of random
//! problems up to 8 x 8: rectangular both ways, ties, all-zero benefits, tiers.

use hymas_roles::{AbilitySet, Matrix, Problem, Robot, Solver, Task, linear_sum_assignment};
use proptest::prelude::*;

/// The least total cost over assignments of `min(rows, cols)` pairs, by dynamic programming
/// over subsets of the wider side.
fn brute_min(rows: &[Vec<f64>]) -> f64 {
    let (r, c) = (rows.len(), rows[0].len());
    let at = |i: usize, j: usize| if r <= c { rows[i][j] } else { rows[j][i] };
    let (short, long) = (r.min(c), r.max(c));
    let mut best = vec![f64::INFINITY; 1 << long];
    best[0] = 0.0;
    for mask in 0..1usize << long {
        let i = mask.count_ones() as usize;
        if i >= short || best[mask].is_infinite() {
            continue;
        }
        for j in 0..long {
            if mask & (1 << j) == 0 {
                let next = mask | (1 << j);
                best[next] = best[next].min(best[mask] + at(i, j));
            }
        }
    }
    (0..1usize << long)
        .filter(|m| m.count_ones() as usize == short)
        .map(|m| best[m])
        .fold(f64::INFINITY, f64::min)
}

/// The greatest total over matchings of any size (robots may stay free).
fn brute_max_matching(benefit: &[Vec<f64>], robots: &[usize], tasks: &[usize]) -> f64 {
    let mut best = vec![f64::NEG_INFINITY; 1 << tasks.len()];
    best[0] = 0.0;
    for &r in robots {
        let mut next = best.clone();
        for (mask, &value) in best.iter().enumerate() {
            if value.is_finite() {
                for (k, &t) in tasks.iter().enumerate() {
                    if mask & (1 << k) == 0 {
                        let m = mask | (1 << k);
                        next[m] = next[m].max(value + benefit[r][t]);
                    }
                }
            }
        }
        best = next;
    }
    best.into_iter().fold(0.0, f64::max)
}

/// Matrices up to 8 x 8 in three flavours: continuous, small integers (many ties), zeros.
fn matrix() -> impl Strategy<Value = Vec<Vec<f64>>> {
    (1usize..=8, 1usize..=8, 0u8..3).prop_flat_map(|(r, c, kind)| {
        let value = match kind {
            0 => (-100.0f64..100.0).boxed(),
            1 => (0u8..3).prop_map(f64::from).boxed(),
            _ => Just(0.0).boxed(),
        };
        prop::collection::vec(prop::collection::vec(value, c), r)
    })
}

fn check_pairs(pairs: &[(usize, usize)], r: usize, c: usize) {
    assert_eq!(pairs.len(), r.min(c));
    let mut rows: Vec<_> = pairs.iter().map(|p| p.0).collect();
    let mut cols: Vec<_> = pairs.iter().map(|p| p.1).collect();
    assert!(
        rows.windows(2).all(|w| w[0] < w[1]),
        "sorted by row, no row twice"
    );
    cols.sort_unstable();
    cols.dedup();
    rows.dedup();
    assert_eq!(cols.len(), pairs.len(), "no column twice");
    assert!(pairs.iter().all(|&(i, j)| i < r && j < c));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn minimum_matches_brute_force(rows in matrix()) {
        let m = Matrix::from_rows(&rows, "m").unwrap();
        let pairs = linear_sum_assignment(&m, false).unwrap();
        check_pairs(&pairs, m.rows(), m.cols());
        let total: f64 = pairs.iter().map(|&(i, j)| rows[i][j]).sum();
        let best = brute_min(&rows);
        prop_assert!((total - best).abs() <= 1e-9 * (1.0 + best.abs()), "{total} vs {best}");
    }

    #[test]
    fn maximum_matches_brute_force_and_is_deterministic(rows in matrix()) {
        let m = Matrix::from_rows(&rows, "m").unwrap();
        let mut solver = Solver::new();
        let pairs = solver.maximize(&m).unwrap();
        check_pairs(&pairs, m.rows(), m.cols());
        let total: f64 = pairs.iter().map(|&(i, j)| rows[i][j]).sum();
        let negated: Vec<Vec<f64>> = rows.iter().map(|r| r.iter().map(|x| -x).collect()).collect();
        let best = -brute_min(&negated);
        prop_assert!((total - best).abs() <= 1e-9 * (1.0 + best.abs()), "{total} vs {best}");
        // Same answer from a used solver and a fresh one.
        prop_assert_eq!(solver.maximize(&m).unwrap(), pairs.clone());
        prop_assert_eq!(linear_sum_assignment(&m, true).unwrap(), pairs);
    }
}

/// A problem whose benefits are `benefit` (reward = benefit, cost = 0, all qualified) with
/// task k in tier `tiers[k]`.
fn problem_from(benefit: &[Vec<f64>], tiers: &[u32]) -> Problem {
    let abilities = AbilitySet::new(["any"]).unwrap();
    let one = || Matrix::from_rows(&[[0.0]], "m").unwrap();
    let tasks = (tiers.iter().enumerate())
        .map(|(k, &t)| Task::new(format!("t{k}"), one()).with_tier(t))
        .collect();
    let robots = (0..benefit.len())
        .map(|r| Robot::new(format!("r{r}"), vec![one(); tiers.len()]))
        .collect();
    Problem::new(abilities, tasks, robots).unwrap()
}

fn benefits() -> impl Strategy<Value = (Vec<Vec<f64>>, Vec<u32>)> {
    (1usize..=8, 1usize..=8, 0u8..3, 1u32..=3).prop_flat_map(|(r, c, kind, tiers)| {
        let value = match kind {
            0 => (0.0f64..10.0).boxed(),
            1 => (0u8..3).prop_map(f64::from).boxed(),
            _ => Just(0.0).boxed(),
        };
        (
            prop::collection::vec(prop::collection::vec(value, c), r),
            prop::collection::vec(0..tiers, c),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn each_tier_is_optimal_given_the_robots_lower_tiers_left((benefit, tiers) in benefits()) {
        let problem = problem_from(&benefit, &tiers);
        let evaluation = problem.evaluate(&|r: usize, t: usize| benefit[r][t], &|_, _| 0.0).unwrap();
        let assignment = evaluation.assign(&problem).unwrap();
        prop_assert!(assignment.pairs().iter().all(|p| p.benefit > 0.0), "b = 0 counts as unassigned");
        let mut free: Vec<usize> = (0..benefit.len()).collect();
        let mut sorted = tiers.clone();
        sorted.sort_unstable();
        sorted.dedup();
        let mut sum = 0.0;
        for tier in sorted {
            let tasks: Vec<usize> = (0..tiers.len()).filter(|&t| tiers[t] == tier).collect();
            let ours: f64 = assignment.pairs().iter().filter(|p| tasks.contains(&p.task)).map(|p| p.benefit).sum();
            let best = brute_max_matching(&benefit, &free, &tasks);
            prop_assert!((ours - best).abs() <= 1e-9 * (1.0 + best), "tier {tier}: {ours} vs {best}");
            free.retain(|&r| assignment.task_of(r).is_none_or(|t| !tasks.contains(&t)));
            sum += ours;
        }
        prop_assert!((assignment.total_benefit() - sum).abs() <= 1e-9 * (1.0 + sum));
    }

    #[test]
    fn one_tier_gives_the_best_total_benefit((benefit, tiers) in benefits()) {
        let problem = problem_from(&benefit, &vec![0; tiers.len()]);
        let evaluation = problem.evaluate(&|r: usize, t: usize| benefit[r][t], &|_, _| 0.0).unwrap();
        let assignment = evaluation.assign(&problem).unwrap();
        let all_robots: Vec<usize> = (0..benefit.len()).collect();
        let all_tasks: Vec<usize> = (0..tiers.len()).collect();
        let best = brute_max_matching(&benefit, &all_robots, &all_tasks);
        prop_assert!((assignment.total_benefit() - best).abs() <= 1e-9 * (1.0 + best));
    }
}

#[test]
fn all_zero_benefits_assign_nobody() {
    let benefit = vec![vec![0.0; 4]; 3];
    let problem = problem_from(&benefit, &[0, 0, 1, 1]);
    let evaluation = problem.evaluate(&|_, _| 0.0, &|_, _| 0.0).unwrap();
    let assignment = evaluation.assign(&problem).unwrap();
    assert!(assignment.pairs().is_empty());
    assert_eq!(assignment.total_benefit(), 0.0);
}

#[test]
fn ties_resolve_the_same_way_every_time() {
    let m = Matrix::filled(6, 6, 1.0).unwrap();
    let first = linear_sum_assignment(&m, true).unwrap();
    for _ in 0..10 {
        assert_eq!(linear_sum_assignment(&m, true).unwrap(), first);
    }
}

#[test]
fn a_higher_tier_is_filled_first_even_at_a_loss_to_the_total() {
    // Robot 0 is the only good keeper and also the best striker; the keeper tier wins it.
    let benefit = vec![vec![1.0, 5.0], vec![0.0, 4.0]];
    let problem = problem_from(&benefit, &[0, 1]);
    let evaluation = problem
        .evaluate(&|r: usize, t: usize| benefit[r][t], &|_, _| 0.0)
        .unwrap();
    let assignment = evaluation.assign(&problem).unwrap();
    assert_eq!(assignment.task_of(0), Some(0));
    assert_eq!(assignment.task_of(1), Some(1));
}

/// Larger square problems: the Jonker-Volgenant initialisation (square only) must reach the
/// same optimum as the plain augmenting path, which a padded column forces.
fn square_and_padded_agree(n: usize, seed: u64) {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = || {
        // xorshift64*: a few lines of deterministic noise, good enough for test data.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    let square: Vec<Vec<f64>> = (0..n)
        .map(|_| (0..n).map(|_| (next() * 8.0).floor()).collect())
        .collect();
    let padded: Vec<Vec<f64>> = square
        .iter()
        .map(|r| r.iter().copied().chain([1e6]).collect())
        .collect();
    let total = |rows: &[Vec<f64>]| -> f64 {
        let pairs = linear_sum_assignment(&Matrix::from_rows(rows, "m").unwrap(), false).unwrap();
        pairs.iter().map(|&(i, j)| rows[i][j]).sum()
    };
    assert_eq!(total(&square), total(&padded), "n = {n}, seed = {seed}");
}

#[test]
fn square_initialisation_agrees_with_plain_augmentation_up_to_150() {
    for seed in 0..200 {
        square_and_padded_agree(9 + (seed as usize % 50), seed);
    }
    for seed in 0..5 {
        square_and_padded_agree(150, seed);
    }
}
