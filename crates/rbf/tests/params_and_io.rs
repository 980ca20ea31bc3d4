//! Parameter errors come from `check()`, data errors from `fit()`; models survive a save.

use crate::common;

use common::{peer_data, uniform};
use hymas_rbf::{
    Dataset, Fit, GridBase, GridSearchParams, HybridParams, LogisticParams, OlsParams, ParamGuard,
    RbfError, RbfNetwork, WidthRule, cross_validate,
};

#[test]
fn zero_centres_and_negative_ridge_fail_in_check() {
    let err = HybridParams::new(0).check().unwrap_err();
    assert!(
        matches!(
            err,
            RbfError::InvalidParameter {
                name: "centres",
                ..
            }
        ),
        "{err}"
    );
    let err = HybridParams::new(5).ridge(-1.0).check().unwrap_err();
    assert!(
        matches!(err, RbfError::InvalidParameter { name: "ridge", .. }),
        "{err}"
    );
    let err = OlsParams {
        ridge: -0.5,
        ..OlsParams::default()
    }
    .check()
    .unwrap_err();
    assert!(
        matches!(err, RbfError::InvalidParameter { name: "ridge", .. }),
        "{err}"
    );
    let err = HybridParams::new(5).width_scale(0.0).check().unwrap_err();
    assert!(
        matches!(
            err,
            RbfError::InvalidParameter {
                name: "width_scale",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn more_centres_than_samples_and_nan_fail_in_fit() {
    let data = peer_data(10, 1);
    let params = HybridParams::new(11)
        .check()
        .expect("M = 11 is a valid parameter on its own");
    assert!(matches!(params.fit(&data), Err(RbfError::InvalidData(_))));

    let mut x = uniform(20, 2, 2);
    x[7] = f64::NAN;
    let data = Dataset::new(2, 1, x, vec![0.0; 20]).unwrap();
    let err = HybridParams::new(5)
        .check()
        .unwrap()
        .fit(&data)
        .unwrap_err();
    assert!(
        matches!(
            err,
            RbfError::NonFinite {
                what: "input",
                row: 3,
                column: 1,
                ..
            }
        ),
        "{err}"
    );
    let err = OlsParams::new(5).check().unwrap().fit(&data).unwrap_err();
    assert!(matches!(err, RbfError::NonFinite { .. }), "{err}");
}

#[test]
fn save_and_load_predict_identically() {
    let data = peer_data(300, 3);
    let net = HybridParams::new(25)
        .width_rule(WidthRule::NearestCentres { neighbours: 3 })
        .check()
        .unwrap()
        .fit(&data)
        .unwrap()
        .with_names(
            vec!["a".into(), "b".into(), "c".into(), "d".into()],
            vec!["y0".into(), "y1".into()],
        )
        .unwrap();
    let path = std::env::temp_dir().join(format!("hymas-rbf-save-{}.json", std::process::id()));
    net.save(&path).unwrap();
    let loaded = RbfNetwork::load(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(loaded, net);
    let probe = uniform(1000, 4, 9);
    let (a, b) = (
        net.predict(&probe).unwrap(),
        loaded.predict(&probe).unwrap(),
    );
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_eq!(loaded.input_names()[2], "c");
}

#[test]
fn predicting_with_the_wrong_dimension_is_an_error() {
    let net = HybridParams::new(5)
        .check()
        .unwrap()
        .fit(&peer_data(50, 1))
        .unwrap();
    let err = net.predict_one(&[0.0; 3]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "input has 3 components but the network expects 4"
    );
    assert!(net.predict(&[0.0; 9]).is_err());
}

#[test]
fn cross_validation_reports_every_fold() {
    let data = peer_data(203, 4);
    let report = cross_validate(&HybridParams::new(20).width_scale(3.0), &data, 5, 1).unwrap();
    assert_eq!(report.folds.len(), 5);
    assert_eq!(report.folds.iter().map(|f| f.samples).sum::<usize>(), 203);
    assert!(
        report
            .folds
            .iter()
            .all(|f| f.rmse.is_finite() && f.log_loss.is_none())
    );
    assert!(matches!(
        cross_validate(&HybridParams::new(5), &data, 1, 0),
        Err(RbfError::InvalidParameter { .. })
    ));
}

#[test]
fn grid_search_prefers_settings_that_generalise() {
    let data = peer_data(400, 5);
    let grid = GridSearchParams {
        centres: vec![5, 40],
        width_scales: vec![0.25, 3.0],
        ridges: vec![1e-6],
        folds: 3,
        seed: 2,
        base: GridBase::Hybrid(HybridParams::default()),
    };
    let mut calls = 0;
    let report = grid
        .check()
        .unwrap()
        .run(&data, &mut |_, _| calls += 1)
        .unwrap();
    assert_eq!(report.points.len(), 4);
    assert_eq!(calls, 4);
    let best = &report.points[report.best];
    assert_eq!((best.centres, best.width_scale), (40, 3.0), "{report:#?}");
    assert!(
        report
            .points
            .iter()
            .all(|p| p.cv.mean_rmse() >= best.cv.mean_rmse())
    );
    let net = report.best_trainer.fit(&data).unwrap();
    assert_eq!(net.n_centres(), 40);
}

#[test]
fn a_grid_scores_each_setting_as_its_own_cross_validation_does_bit_for_bit() {
    // The search shares each fold's clusters and designs across widths and ridges, and
    // scores the folds side by side; none of that may change a score.
    let regression = peer_data(300, 7);
    let inputs = uniform(300, 2, 9);
    let labels = inputs
        .chunks_exact(2)
        .map(|p| f64::from(u8::from(p[0] * p[1] > 0.1)))
        .collect();
    let classes = Dataset::new(2, 1, inputs, labels).unwrap();
    let bases = [
        (GridBase::Hybrid(HybridParams::new(5).seed(4)), &regression),
        (
            GridBase::Logistic(LogisticParams::new(HybridParams::new(5).seed(4))),
            &classes,
        ),
    ];
    for (base, data) in bases {
        let grid = GridSearchParams {
            centres: vec![4, 12, 30],
            width_scales: vec![0.5, 2.0],
            ridges: vec![1e-6, 1e-2, 1.0],
            folds: 4,
            seed: 3,
            base: base.clone(),
        };
        let report = grid.check().unwrap().run(data, &mut |_, _| {}).unwrap();
        assert_eq!(report.points.len(), 18);
        let bits = |cv: &hymas_rbf::CvReport| -> Vec<[u64; 2]> {
            cv.folds
                .iter()
                .map(|f| [f.rmse.to_bits(), f.log_loss.unwrap_or(-1.0).to_bits()])
                .collect()
        };
        for point in &report.points {
            let trainer = match &base {
                GridBase::Hybrid(h) => GridBase::Hybrid(HybridParams {
                    centres: point.centres,
                    width_scale: point.width_scale,
                    ridge: point.ridge,
                    ..h.clone()
                }),
                GridBase::Logistic(l) => GridBase::Logistic(LogisticParams {
                    hidden: HybridParams {
                        centres: point.centres,
                        width_scale: point.width_scale,
                        ridge: point.ridge,
                        ..l.hidden.clone()
                    },
                    ..l.clone()
                }),
            };
            let alone = cross_validate(&trainer, data, 4, 3).unwrap();
            assert_eq!(bits(&point.cv), bits(&alone), "{point:?}");
        }
    }
}

#[test]
fn validated_widths_on_too_little_data_fail_cleanly() {
    let rule = WidthRule::Validated {
        scales: vec![1.0, 2.0],
        holdout_fraction: 0.5,
    };
    let params = HybridParams::new(1)
        .width_rule(rule.clone())
        .check()
        .unwrap();
    assert!(matches!(
        params.fit(&peer_data(1, 1)),
        Err(RbfError::InvalidData(_))
    ));
    let params = HybridParams::new(8).width_rule(rule).check().unwrap();
    assert!(matches!(
        params.fit(&peer_data(10, 1)),
        Err(RbfError::InvalidData(_))
    ));
}
