//! Learning while shooting: the run is the same for its seed whatever the thread count,
//! the curve has a window per retraining, exploration follows its schedule, and bad
//! settings are one clear error.

use hymas_lab::experiments::{ExperimentConfig, LearnOptions, learn};
use hymas_lab::protocol::ShootConfig;
use hymas_lab::store::Store;
use hymas_sim::SimConfig;
use hymas_team::learning::Exploration;
use hymas_watch::Unwatched;

fn config() -> ExperimentConfig {
    ExperimentConfig {
        sim: SimConfig::default(),
        shoot: ShootConfig::default(),
    }
}

fn temp_db(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hymas-learn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
}

fn small() -> LearnOptions {
    LearnOptions {
        seed: 6,
        trials: 130,
        retrain_every: 60,
        exploration: Exploration {
            start: 1.0,
            half_life: 40.0,
            floor: 0.2,
        },
        eval_trials: 40,
        offline_trials: 100,
    }
}

#[test]
fn a_learning_run_is_the_same_with_one_and_two_threads() {
    let mut runs = Vec::new();
    for threads in [1, 2] {
        let mut store = Store::open(&temp_db(&format!("learn-{threads}.db"))).unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let report = pool
            .install(|| learn(&mut store, &config(), &small(), &Unwatched))
            .unwrap();
        let stored: Vec<_> = report
            .experiments
            .iter()
            .map(|id| store.trials(*id).unwrap())
            .collect();
        runs.push((serde_json::to_string(&report).unwrap(), report, stored));
    }
    assert_eq!(runs[0].0, runs[1].0, "reports differ between thread counts");
    assert!(runs[0].2 == runs[1].2, "stored trials differ");
    let (_, report, stored) = &runs[0];
    // Windows of 60, 60 and 10 shots, played by the gap rule, then models 1 and 2.
    let windows: Vec<(u64, u32)> = report
        .curve
        .iter()
        .map(|p| (p.trials, p.model_version))
        .collect();
    assert_eq!(windows, [(60, 0), (120, 1), (130, 2)]);
    assert_eq!(report.model_versions, 3);
    let sizes: Vec<usize> = stored.iter().map(Vec::len).collect();
    assert_eq!(
        sizes,
        [130, 40, 100, 40],
        "learning, greedy, offline collection and eval"
    );
    // Exploring draws uniformly across the mouth: it explores most early on.
    assert!(
        report.curve[0].explored > report.curve[1].explored,
        "{report:?}"
    );
    let explored: f64 = report
        .curve
        .iter()
        .zip([60.0, 60.0, 10.0])
        .map(|(p, n)| p.explored * n)
        .sum();
    assert!((explored / 130.0 - report.exploration_rate).abs() < 1e-12);
    let pairs = stored[1].iter().zip(&stored[3]);
    let difference = pairs
        .map(|(a, b)| f64::from(u8::from(a.success)) - f64::from(u8::from(b.success)))
        .sum::<f64>()
        / 40.0;
    assert!((report.difference.difference - difference).abs() < 1e-12);
}

#[test]
fn the_schedule_halves_down_to_its_floor_and_bad_settings_are_refused() {
    let schedule = Exploration::default();
    assert_eq!(schedule.rate(0), 1.0);
    assert!((schedule.rate(500) - 0.5).abs() < 1e-12);
    assert_eq!(schedule.rate(100_000), 0.1);
    for exploration in [
        Exploration {
            floor: 1.5,
            ..Exploration::default()
        },
        Exploration {
            half_life: 0.0,
            ..Exploration::default()
        },
        Exploration {
            start: f64::NAN,
            ..Exploration::default()
        },
    ] {
        let path = temp_db("refused.db");
        let mut store = Store::open(&path).unwrap();
        let options = LearnOptions {
            exploration,
            ..small()
        };
        let error = learn(&mut store, &config(), &options, &Unwatched).unwrap_err();
        assert!(error.to_string().contains("exploration"), "{error}");
        assert!(store.experiments().unwrap().is_empty(), "nothing is stored");
    }
}
