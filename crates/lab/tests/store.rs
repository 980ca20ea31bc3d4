//! The experiment database under bad conditions: corrupt, locked and read-only files each
//! give one clear error, and the experiments stored before survive.

use hymas_lab::{ExperimentConfig, LabError, ShootConfig, Store, collect};
use hymas_sim::SimConfig;

fn temp_db(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hymas-store-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
}

fn config() -> ExperimentConfig {
    ExperimentConfig {
        sim: SimConfig::default(),
        shoot: ShootConfig::default(),
    }
}

fn message(error: LabError) -> String {
    error.to_string()
}

#[test]
fn a_corrupt_file_is_one_clear_error_and_is_left_alone() {
    let path = temp_db("corrupt.db");
    let junk = b"this is not a database, just some bytes that happen to be here".repeat(100);
    std::fs::write(&path, &junk).unwrap();
    let error = Store::open(&path)
        .err()
        .expect("a corrupt file must not open");
    let text = message(error);
    assert!(
        text.contains("corrupt.db") && text.contains("not a hymas database"),
        "{text}"
    );
    assert_eq!(std::fs::read(&path).unwrap(), junk, "the file was changed");
}

#[test]
fn a_locked_database_is_one_clear_error_and_earlier_experiments_survive() {
    let path = temp_db("locked.db");
    let mut store = Store::open(&path).unwrap();
    let first = collect(&mut store, &config(), 1, 20, &|| {}).unwrap();
    let locker = rusqlite::Connection::open(&path).unwrap();
    locker.execute_batch("BEGIN EXCLUSIVE;").unwrap();
    let error = collect(&mut store, &config(), 2, 20, &|| {}).expect_err("locked");
    let text = message(error);
    assert!(text.contains("locked"), "{text}");
    locker.execute_batch("ROLLBACK;").unwrap();
    let experiments = store.experiments().unwrap();
    assert_eq!(experiments.len(), 1);
    assert_eq!(store.trials(first.id).unwrap(), first.trials);
}

#[test]
fn a_read_only_database_is_one_clear_error_and_still_reads() {
    let path = temp_db("readonly.db");
    let first = {
        let mut store = Store::open(&path).unwrap();
        collect(&mut store, &config(), 1, 10, &|| {}).unwrap()
    };
    let mut permissions = std::fs::metadata(&path).unwrap().permissions();
    permissions.set_readonly(true);
    std::fs::set_permissions(&path, permissions.clone()).unwrap();
    let mut store = Store::open(&path).unwrap();
    assert_eq!(store.trials(first.id).unwrap(), first.trials);
    let text = message(collect(&mut store, &config(), 2, 10, &|| {}).expect_err("read-only"));
    assert!(text.contains("read-only"), "{text}");
    #[allow(clippy::permissions_set_readonly_false)]
    permissions.set_readonly(false);
    std::fs::set_permissions(&path, permissions).unwrap();
    assert_eq!(Store::open(&path).unwrap().experiments().unwrap().len(), 1);
}

#[test]
fn an_unknown_experiment_or_trial_is_a_clear_error() {
    let path = temp_db("missing.db");
    let mut store = Store::open(&path).unwrap();
    let outcome = collect(&mut store, &config(), 1, 5, &|| {}).unwrap();
    let text = message(
        hymas_lab::replay_trial(&store, outcome.id + 7, 0)
            .err()
            .unwrap(),
    );
    assert!(text.contains("no experiment"), "{text}");
    let text = message(
        hymas_lab::replay_trial(&store, outcome.id, 99)
            .err()
            .unwrap(),
    );
    assert!(text.contains("has no trial 99"), "{text}");
    let (stored, rerun) = hymas_lab::replay_trial(&store, outcome.id, 3).unwrap();
    assert_eq!(
        (stored.success, stored.reason, stored.theta_s),
        (rerun.success, rerun.reason, rerun.theta_s)
    );
    assert_eq!(stored.step1, rerun.step1);
}

#[test]
fn a_stored_value_this_version_does_not_know_is_named_not_guessed() {
    let path = temp_db("unknown-reason.db");
    let mut store = Store::open(&path).unwrap();
    let outcome = collect(&mut store, &config(), 1, 5, &|| {}).unwrap();
    let editor = rusqlite::Connection::open(&path).unwrap();
    editor
        .execute(
            "UPDATE trials SET reason = 'teleported' WHERE trial_index = 2",
            [],
        )
        .unwrap();
    drop(editor);
    let text = message(store.trials(outcome.id).expect_err("an unknown reason"));
    assert!(
        text.contains("unknown-reason.db")
            && text.contains("trials.reason")
            && text.contains("teleported"),
        "{text}"
    );
    // The other experiments and the file itself are untouched.
    assert_eq!(store.experiments().unwrap().len(), 1);
}
