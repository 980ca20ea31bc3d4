//! The experiment store (`crates/lab`): the SQLite file and the JSON its rows carry.

use std::path::PathBuf;

use hymas_lab::experiments::ExperimentConfig;
use hymas_lab::store::Store;
use hymas_team::shooting::ShotModel;

/// The database file a fuzzed store is written to: one per process, rewritten each run.
fn scratch() -> PathBuf {
    std::env::temp_dir().join(format!("hymas-fuzz-store-{}.sqlite", std::process::id()))
}

/// `--db FILE` of the `shoot` commands: arbitrary bytes as the database file, opened by
/// [`Store::open`], every experiment listed and its trials read, and the JSON columns of
/// each row decoded as [`lab_columns`] does. A damaged or foreign file is an error, never
/// a panic.
pub fn lab_store(data: &[u8]) {
    let path = scratch();
    let journal = path.with_extension("sqlite-journal");
    std::fs::remove_file(&journal).ok();
    if std::fs::write(&path, data).is_err() {
        return;
    }
    if let Ok(store) = Store::open(&path) {
        read_all(&store);
    }
    std::fs::remove_file(&path).ok();
    std::fs::remove_file(&journal).ok();
}

fn read_all(store: &Store) {
    let Ok(experiments) = store.experiments() else {
        return;
    };
    for experiment in experiments.iter().take(16) {
        let _ = store.experiment(experiment.id);
        if let Ok(trials) = store.trials(experiment.id) {
            assert_eq!(
                trials.len() as u64,
                experiment.trials,
                "trial counts differ"
            );
            if let Some(first) = trials.first() {
                let _ = store.trial(experiment.id, first.index);
            }
        }
        lab_columns(experiment.meta.config.as_bytes());
        if let Some(model) = &experiment.meta.model {
            lab_columns(model.as_bytes());
        }
        let _ = store.latest(&experiment.meta.kind);
    }
}

/// The JSON columns of a stored experiment: its configuration
/// ([`ExperimentConfig::from_json`]) and its model ([`ShotModel::from_json`], also what
/// `--model FILE` reads). What is accepted writes back as JSON that reads back equal.
pub fn lab_columns(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(config) = ExperimentConfig::from_json(text) {
        let json = serde_json::to_string(&config).expect("a config is JSON");
        let again = ExperimentConfig::from_json(&json)
            .unwrap_or_else(|e| panic!("the written config is refused: {e}\n{json}"));
        assert_eq!(config, again, "the config changed on the way back");
    }
    if let Ok(model) = ShotModel::from_json(text) {
        let json = model.to_json().expect("a model writes as JSON");
        let again = ShotModel::from_json(&json)
            .unwrap_or_else(|e| panic!("the written model is refused: {e}\n{json}"));
        assert_eq!(model, again, "the model changed on the way back");
    }
}
