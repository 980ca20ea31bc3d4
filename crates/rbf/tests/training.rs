//! What each trainer must achieve on problems whose answer is known.

use crate::common;

use common::{gaussian, peer_data, rng, uniform};
use hymas_rbf::{
    Accumulation, Dataset, FineTuneParams, Fit, HybridParams, LogisticParams, LogisticSolver,
    OlsParams, ParamGuard, RbfError, Solver, StreamedLeastSquares, WidthRule, Widths, accuracy,
    rmse,
};
use hymas_watch::Watch;
use nalgebra::{DMatrix, DVector};
use rand::RngExt;

#[test]
fn m_equal_to_n_interpolates_exactly() {
    let x = uniform(40, 2, 1);
    let y: Vec<f64> = x
        .chunks_exact(2)
        .map(|p| (3.0 * p[0]).sin() + p[1] * p[1])
        .collect();
    let data = Dataset::new(2, 1, x, y).unwrap();
    let net = HybridParams::new(40)
        .width_rule(WidthRule::Fixed(0.25))
        // M + 1 unknowns (the bias) for N = M equations: a tiny ridge picks one interpolant.
        .ridge(1e-12)
        .check()
        .unwrap()
        .fit(&data)
        .unwrap();
    let predicted = net.predict_dataset(&data).unwrap();
    let worst = predicted
        .iter()
        .zip(data.targets())
        .fold(0.0f64, |m, (p, t)| m.max((p - t).abs()));
    assert!(worst < 1e-6, "largest residual {worst}");
}

/// Three Gaussians far apart; samples cluster around each, targets are the exact mixture.
fn planted_mixture() -> (Dataset, [[f64; 2]; 3], [f64; 3], [f64; 3]) {
    let centres = [[-2.0, 0.0], [2.0, 0.5], [0.0, 2.5]];
    let sigmas = [0.5, 0.6, 0.4];
    let weights = [1.5, -1.0, 2.0];
    let mut r = rng(11);
    let mut x = Vec::new();
    for c in &centres {
        for _ in 0..200 {
            x.push(c[0] + r.random_range(-1.0..1.0));
            x.push(c[1] + r.random_range(-1.0..1.0));
        }
    }
    let y = x
        .chunks_exact(2)
        .map(|p| {
            (0..3)
                .map(|k| weights[k] * gaussian(p, &centres[k], sigmas[k]))
                .sum::<f64>()
                + 0.25
        })
        .collect();
    (Dataset::new(2, 1, x, y).unwrap(), centres, sigmas, weights)
}

#[test]
fn planted_gaussian_mixture_is_recovered() {
    let (data, centres, sigmas, weights) = planted_mixture();
    let start = HybridParams::new(3)
        .width_rule(WidthRule::NearestCentres { neighbours: 1 })
        .width_scale(0.15)
        .standardise(false)
        .ridge(0.0)
        .seed(5);
    // Hybrid training finds the centres (the cluster means); fine-tuning then pins widths
    // and weights down.
    let net = FineTuneParams::new(start)
        .epochs(3000)
        .learning_rate(0.01)
        .check()
        .unwrap()
        .fit(&data)
        .unwrap();
    let Widths::PerCentre(found_sigmas) = net.widths().clone() else {
        panic!("fine-tuning gives per-centre widths")
    };
    for (k, c) in centres.iter().enumerate() {
        let j = (0..3)
            .min_by(|&a, &b| {
                let da = common::gaussian(net.centre(a), c, 1.0);
                let db = common::gaussian(net.centre(b), c, 1.0);
                db.total_cmp(&da)
            })
            .unwrap();
        let found = net.centre(j);
        assert!(
            (found[0] - c[0]).abs() < 0.02 && (found[1] - c[1]).abs() < 0.02,
            "centre {k}: {found:?} vs {c:?}"
        );
        assert!(
            (found_sigmas[j] - sigmas[k]).abs() < 0.02 * sigmas[k],
            "width {k}: {} vs {}",
            found_sigmas[j],
            sigmas[k]
        );
        assert!(
            (net.weights(j)[0] - weights[k]).abs() < 0.02 * weights[k].abs(),
            "weight {k}: {:?}",
            net.weights(j)
        );
    }
    assert!((net.bias()[0] - 0.25).abs() < 0.01, "bias {:?}", net.bias());
}

#[test]
fn fitting_is_deterministic_for_a_seed() {
    let data = peer_data(500, 3);
    let params = HybridParams::new(30)
        .width_scale(3.0)
        .seed(42)
        .check()
        .unwrap();
    let a = params.fit(&data).unwrap().to_json().unwrap();
    let b = params.fit(&data).unwrap().to_json().unwrap();
    assert_eq!(a, b);
    let other = HybridParams::new(30)
        .width_scale(3.0)
        .seed(43)
        .check()
        .unwrap()
        .fit(&data)
        .unwrap();
    assert_ne!(a, other.to_json().unwrap(), "the seed must matter");
}

#[test]
fn ols_picks_the_true_centres_of_a_planted_problem() {
    let x = uniform(300, 2, 8);
    // The training points nearest four far-apart spots carry narrow bumps that do not overlap.
    let nearest = |spot: [f64; 2]| {
        (0..300)
            .min_by(|&a, &b| {
                gaussian(&x[b * 2..b * 2 + 2], &spot, 1.0).total_cmp(&gaussian(
                    &x[a * 2..a * 2 + 2],
                    &spot,
                    1.0,
                ))
            })
            .unwrap()
    };
    let mut planted: Vec<usize> = [[-0.55, -0.55], [0.55, -0.55], [-0.55, 0.55], [0.55, 0.55]]
        .map(nearest)
        .to_vec();
    planted.sort_unstable();
    let weights = [1.0, -2.0, 1.5, 0.8];
    let sigma = 0.15;
    let y: Vec<f64> = x
        .chunks_exact(2)
        .map(|p| {
            planted
                .iter()
                .zip(&weights)
                .map(|(&r, w)| w * gaussian(p, &x[r * 2..r * 2 + 2], sigma))
                .sum()
        })
        .collect();
    let data = Dataset::new(2, 1, x, y).unwrap();
    let params = OlsParams {
        max_centres: 20,
        tolerance: 1e-10,
        width: Some(sigma),
        standardise: false,
        ridge: 0.0,
        ..OlsParams::default()
    };
    let (net, steps) = params.check().unwrap().fit_with_steps(&data).unwrap();
    let mut chosen: Vec<usize> = steps.iter().map(|s| s.row).collect();
    chosen.sort_unstable();
    assert_eq!(chosen, planted, "steps {steps:?}");
    assert_eq!(net.n_centres(), 4);
    assert!(rmse(&net.predict_dataset(&data).unwrap(), data.targets()) < 1e-8);
}

/// `n x p` design with singular values from 1 down to `smallest`, and exact targets.
fn design_with_condition(
    n: usize,
    p: usize,
    smallest: f64,
) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
    let mut r = rng(99);
    let u = DMatrix::from_fn(n, p, |_, _| r.random_range(-1.0..1.0))
        .qr()
        .q();
    let v = DMatrix::from_fn(p, p, |_, _| r.random_range(-1.0..1.0))
        .qr()
        .q();
    let s = DMatrix::from_diagonal(&DVector::from_fn(p, |i, _| {
        smallest.powf(i as f64 / (p - 1) as f64)
    }));
    let a = u * s * v.transpose();
    let w = DVector::from_fn(p, |_, _| r.random_range(-1.0..1.0));
    let y = &a * &w;
    (a, w, y)
}

fn solve(a: &DMatrix<f64>, y: &DVector<f64>, mode: Accumulation) -> Result<DVector<f64>, RbfError> {
    let mut ls = StreamedLeastSquares::new(a.ncols(), 1, mode);
    for i in 0..a.nrows() {
        let row: Vec<f64> = a.row(i).iter().copied().collect();
        ls.add_row(&row, &[y[i]]);
    }
    Ok(ls
        .solve(&vec![0.0; a.ncols()])?
        .coefficients
        .column(0)
        .into_owned())
}

#[test]
fn qr_agrees_with_normal_equations_when_well_conditioned() {
    let (a, w, y) = design_with_condition(700, 10, 1e-2);
    let ne = solve(&a, &y, Accumulation::NormalEquations).unwrap();
    let qr = solve(&a, &y, Accumulation::Qr).unwrap();
    assert!(
        (&ne - &qr).norm() < 1e-10 * w.norm(),
        "{}",
        (&ne - &qr).norm()
    );
    assert!((&qr - &w).norm() < 1e-10 * w.norm());

    let data = peer_data(800, 4);
    let fit = |solver| {
        HybridParams::new(40)
            .width_scale(2.0)
            .solver(solver)
            .check()
            .unwrap()
            .fit(&data)
            .unwrap()
    };
    let (a, b) = (fit(Solver::NormalEquations), fit(Solver::Qr));
    let (pa, pb) = (
        a.predict_dataset(&data).unwrap(),
        b.predict_dataset(&data).unwrap(),
    );
    let gap = pa
        .iter()
        .zip(&pb)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(gap < 1e-8, "predictions differ by {gap}");
}

#[test]
fn qr_stays_accurate_where_normal_equations_fail() {
    // Design condition number 1e11: the normal matrix's is 1e22, beyond double precision.
    let (a, w, y) = design_with_condition(700, 10, 1e-11);
    let qr = solve(&a, &y, Accumulation::Qr).unwrap();
    let qr_error = (&qr - &w).norm() / w.norm();
    assert!(qr_error < 1e-3, "QR relative error {qr_error}");
    match solve(&a, &y, Accumulation::NormalEquations) {
        Err(_) => {}
        Ok(ne) => {
            let ne_error = (&ne - &w).norm() / w.norm();
            assert!(
                ne_error > 100.0 * qr_error,
                "normal equations unexpectedly fine: {ne_error} vs QR {qr_error}"
            );
        }
    }
}

#[test]
fn auto_solver_takes_the_qr_path_on_wide_widths() {
    // Very wide Gaussians make nearly collinear columns; Auto must match forced QR.
    let data = peer_data(600, 5);
    let fit = |solver| {
        HybridParams::new(30)
            .width_rule(WidthRule::Fixed(20.0))
            .ridge(0.0)
            .solver(solver)
            .check()
            .unwrap()
            .fit(&data)
    };
    let auto = fit(Solver::Auto).unwrap();
    let qr = fit(Solver::Qr).unwrap();
    assert_eq!(auto, qr);
}

#[test]
fn fine_tuning_lowers_training_error() {
    let data = peer_data(400, 6);
    let start = HybridParams::new(20).seed(1);
    let before = start.check().unwrap().fit(&data).unwrap();
    let after = FineTuneParams::new(start)
        .epochs(150)
        .learning_rate(0.01)
        .check()
        .unwrap()
        .fit(&data)
        .unwrap();
    let e0 = rmse(&before.predict_dataset(&data).unwrap(), data.targets());
    let e1 = rmse(&after.predict_dataset(&data).unwrap(), data.targets());
    assert!(e1 < 0.9 * e0, "before {e0}, after {e1}");
}

/// Stops fine-tuning once `limit` steps are done, keeping the objectives it was told.
struct StopAfter {
    limit: usize,
    told: std::cell::RefCell<Vec<f64>>,
}

impl Watch<f64> for StopAfter {
    fn done(&self, objective: &f64) {
        self.told.borrow_mut().push(*objective);
    }
    fn stopped(&self) -> bool {
        self.told.borrow().len() >= self.limit
    }
}

#[test]
fn stopped_fine_tuning_keeps_the_best_of_the_steps_taken() {
    let data = peer_data(300, 3);
    let tune = |epochs| {
        FineTuneParams::new(HybridParams::new(15).seed(2))
            .epochs(epochs)
            .learning_rate(0.01)
            .check()
            .unwrap()
    };
    let watch = StopAfter {
        limit: 21,
        told: std::cell::RefCell::new(Vec::new()),
    };
    let stopped = tune(1_000_000).fit_watched(&data, &watch).unwrap();
    assert!(stopped.interrupted);
    assert_eq!(stopped.steps, 21);
    let told = watch.told.into_inner();
    assert_eq!(told.len(), 21);
    assert!(
        told.windows(2).all(|w| w[1] <= w[0]),
        "the best never rises: {told:?}"
    );
    // Twenty epochs measure the objective 21 times: the same descent, bit for bit.
    let whole = tune(20).fit_watched(&data, &|_: &f64| {}).unwrap();
    assert!(!whole.interrupted);
    assert_eq!(whole.steps, 21);
    assert_eq!(stopped.network, whole.network);
    assert_eq!(whole.network, tune(20).fit(&data).unwrap());
}

#[test]
fn streamed_fitting_memory_does_not_grow_with_samples() {
    for mode in [Accumulation::NormalEquations, Accumulation::Qr] {
        let sizes: Vec<usize> = [100usize, 5_000, 50_000]
            .iter()
            .map(|&n| {
                let mut ls = StreamedLeastSquares::new(51, 2, mode);
                let row: Vec<f64> = (0..51).map(|j| (j as f64).cos()).collect();
                for i in 0..n {
                    ls.add_row(&row, &[i as f64, 1.0]);
                }
                assert_eq!(ls.rows(), n);
                ls.stored_values()
            })
            .collect();
        assert!(sizes.iter().all(|&s| s == sizes[0]), "{mode:?}: {sizes:?}");
        assert!(
            sizes[0] < 51 * 51 * 2 + 256 * 53 + 51 * 2 + 1,
            "{mode:?} holds more than its matrices and block"
        );
    }
}

/// Inside a circle is class 1, outside class 0: not linearly separable in the inputs.
fn two_classes(n: usize, seed: u64) -> Dataset {
    let x = uniform(n, 2, seed);
    let y = x
        .chunks_exact(2)
        .map(|p| {
            if p[0] * p[0] + p[1] * p[1] < 0.4 {
                1.0
            } else {
                0.0
            }
        })
        .collect();
    Dataset::new(2, 1, x, y).unwrap()
}

#[test]
fn classification_separates_a_planted_two_class_problem() {
    let (train, test) = (two_classes(600, 1), two_classes(2000, 2));
    for solver in [
        LogisticSolver::Irls {
            max_iterations: 50,
            tolerance: 1e-8,
        },
        LogisticSolver::GradientDescent {
            epochs: 1500,
            learning_rate: 0.05,
        },
    ] {
        let params =
            LogisticParams::new(HybridParams::new(30).width_scale(2.0).ridge(1e-3)).solver(solver);
        let net = params.check().unwrap().fit(&train).unwrap();
        let p = net.predict_dataset(&test).unwrap();
        assert!(p.iter().all(|v| (0.0..=1.0).contains(v)));
        let acc = accuracy(&p, test.targets());
        assert!(acc > 0.95, "{solver:?}: accuracy {acc}");
    }
}

#[test]
fn classification_refuses_targets_other_than_zero_and_one() {
    let data = Dataset::new(1, 1, vec![0.0, 1.0, 2.0], vec![0.0, 0.5, 1.0]).unwrap();
    let err = LogisticParams::new(HybridParams::new(2))
        .check()
        .unwrap()
        .fit(&data)
        .unwrap_err();
    assert!(matches!(err, RbfError::InvalidData(_)), "{err}");
}

#[test]
fn validated_widths_pick_the_scale_that_generalises() {
    let (train, test) = (peer_data(500, 7), peer_data(2000, 8));
    let test_rmse = |rule| {
        let net = HybridParams::new(40)
            .width_rule(rule)
            .check()
            .unwrap()
            .fit(&train)
            .unwrap();
        rmse(&net.predict_dataset(&test).unwrap(), test.targets())
    };
    let narrow = test_rmse(WidthRule::Haykin);
    let validated = test_rmse(WidthRule::Validated {
        scales: vec![1.0, 4.0],
        holdout_fraction: 0.25,
    });
    let wide = HybridParams::new(40)
        .width_scale(4.0)
        .check()
        .unwrap()
        .fit(&train)
        .unwrap();
    let wide = rmse(&wide.predict_dataset(&test).unwrap(), test.targets());
    assert!(
        validated < 0.8 * narrow,
        "validated {validated}, Haykin {narrow}"
    );
    assert_eq!(
        validated, wide,
        "the validated fit is the x4 fit on all data"
    );
}
