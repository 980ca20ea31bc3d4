//! The variants of the paper's regression: each trains, keeps its variant in its file, is
//! scored on the same scenarios as hymas's choices, and the report pairs them.

use hymas_lab::experiments::{ExperimentConfig, VariantsOptions, paper_variants};
use hymas_lab::policies::{RandomPolicy, fit_paper};
use hymas_lab::protocol::{ShootArena, Split, run_trials};
use hymas_lab::store::Store;
use hymas_sim::SimConfig;
use hymas_team::shooting::{PaperVariant, ShotModel};
use hymas_watch::Unwatched;

fn config() -> ExperimentConfig {
    ExperimentConfig {
        sim: SimConfig::default(),
        shoot: hymas_lab::protocol::ShootConfig::default(),
    }
}

#[test]
fn every_variant_keeps_its_variant_in_its_file() {
    let arena = ShootArena::new(
        &SimConfig::default(),
        &hymas_lab::protocol::ShootConfig::default(),
    )
    .unwrap();
    let trials = run_trials(&arena, 3, Split::Collection, 120, &RandomPolicy, &Unwatched).unwrap();
    let view = trials[0].view().unwrap();
    let mut angles = Vec::new();
    for variant in PaperVariant::ALL {
        let (model, training) = fit_paper(&trials, variant, 3).unwrap();
        assert_eq!(model.variant(), variant);
        let json = model.to_json().unwrap();
        assert_eq!(
            json.contains("paper_variant"),
            variant != PaperVariant::Paper,
            "hymas's choices keep the file as it was: {variant}"
        );
        let again = ShotModel::from_json(&json).unwrap();
        assert_eq!(again, model, "{variant}");
        let angle = again.angle_for(&view);
        assert!(angle.is_finite(), "{variant}: {angle}");
        if variant.clamps() {
            assert!((view.mouth.0..=view.mouth.1).contains(&angle), "{variant}");
        }
        assert!(training.trials > 20, "{variant}: {training:?}");
        angles.push(angle);
    }
    // A network of the wrong width for its variant is refused.
    let (paper, _) = fit_paper(&trials, PaperVariant::Paper, 3).unwrap();
    let mut file: serde_json::Value = serde_json::from_str(&paper.to_json().unwrap()).unwrap();
    file["paper_variant"] = "headings".into();
    let error = ShotModel::from_json(&file.to_string()).unwrap_err();
    assert!(error.to_string().contains("8 inputs"), "{error}");
    file["paper_variant"] = "mirrored".into();
    let error = ShotModel::from_json(&file.to_string()).unwrap_err();
    assert!(
        error.to_string().contains("not a hymas shooting model"),
        "{error}"
    );
    // Trained on other inputs, the variants do not all aim alike.
    angles.dedup();
    assert!(angles.len() > 2, "{angles:?}");
}

#[test]
fn the_report_pairs_each_variant_with_the_paper_choices() {
    let dir = std::env::temp_dir().join(format!("hymas-variants-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("variants.db");
    let _ = std::fs::remove_file(&path);
    let mut store = Store::open(&path).unwrap();
    let options = VariantsOptions {
        seed: 2,
        collect_trials: 150,
        eval_trials: 40,
        scenarios: Split::Evaluation,
        first: 10,
        variants: vec![PaperVariant::Unclamped, PaperVariant::NoMirror],
    };
    let report = paper_variants(&mut store, &config(), &options, &Unwatched).unwrap();
    let names: Vec<PaperVariant> = report.variants.iter().map(|v| v.variant).collect();
    assert_eq!(
        names,
        [
            PaperVariant::Paper,
            PaperVariant::Unclamped,
            PaperVariant::NoMirror
        ]
    );
    let paper = &report.variants[0];
    assert_eq!(paper.against_paper.difference, 0.0);
    assert_eq!(paper.mcnemar_p, 1.0);
    for variant in &report.variants {
        let difference = variant.policy.rate.rate - report.variants[0].policy.rate.rate;
        assert!((variant.against_paper.difference - difference).abs() < 1e-12);
        let lift = variant.policy.rate.rate - report.random.rate.rate;
        assert!((variant.over_random.difference - lift).abs() < 1e-12);
        assert!(variant.over_random.ci95_low <= lift && lift <= variant.over_random.ci95_high);
    }
    // The collection, random angles and three variants, each stored with its model.
    let experiments = store.experiments().unwrap();
    assert_eq!(experiments.len(), 5);
    let stored = store
        .experiment(report.variants[1].policy.experiment)
        .unwrap();
    let model = ShotModel::from_json(stored.meta.model.as_deref().unwrap()).unwrap();
    assert_eq!(model.variant(), PaperVariant::Unclamped);
    assert_eq!(store.trials(stored.id).unwrap().len(), 40);
}

#[test]
fn on_the_collection_scenarios_random_angles_replay_the_collection() {
    let dir = std::env::temp_dir().join(format!("hymas-variants-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("on-collection.db");
    let _ = std::fs::remove_file(&path);
    let mut store = Store::open(&path).unwrap();
    let options = VariantsOptions {
        seed: 4,
        collect_trials: 120,
        eval_trials: 120,
        scenarios: Split::Collection,
        first: 30,
        variants: vec![PaperVariant::Paper],
    };
    let report = paper_variants(&mut store, &config(), &options, &Unwatched).unwrap();
    assert_eq!(report.scenarios, Split::Collection);
    assert_eq!(report.random.rate, report.collection);
    let collection = store.trials(report.collection_experiment).unwrap();
    let random = store.trials(report.random.experiment).unwrap();
    assert_eq!(random, collection, "the same scenarios, turns and angles");
    assert_eq!(report.variants.len(), 1);
}
