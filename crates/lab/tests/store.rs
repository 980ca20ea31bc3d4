//! The experiment database under bad conditions: corrupt, locked and read-only files each
//! give one clear error, and the experiments stored before survive.

use hymas_lab::LabError;
use hymas_lab::experiments::{ExperimentConfig, collect};
use hymas_lab::protocol::ShootConfig;
use hymas_lab::store::Store;
use hymas_sim::SimConfig;
use hymas_team::matches::TeamKind;
use hymas_watch::Unwatched;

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
    let first = collect(&mut store, &config(), 1, 20, &Unwatched).unwrap();
    let locker = rusqlite::Connection::open(&path).unwrap();
    locker.execute_batch("BEGIN EXCLUSIVE;").unwrap();
    let error = collect(&mut store, &config(), 2, 20, &Unwatched).expect_err("locked");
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
        collect(&mut store, &config(), 1, 10, &Unwatched).unwrap()
    };
    let mut permissions = std::fs::metadata(&path).unwrap().permissions();
    permissions.set_readonly(true);
    std::fs::set_permissions(&path, permissions.clone()).unwrap();
    let mut store = Store::open(&path).unwrap();
    assert_eq!(store.trials(first.id).unwrap(), first.trials);
    let text = message(collect(&mut store, &config(), 2, 10, &Unwatched).expect_err("read-only"));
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
    let outcome = collect(&mut store, &config(), 1, 5, &Unwatched).unwrap();
    let text = message(
        hymas_lab::experiments::replay_trial(&store, outcome.id + 7, 0)
            .err()
            .unwrap(),
    );
    assert!(text.contains("no experiment"), "{text}");
    let text = message(
        hymas_lab::experiments::replay_trial(&store, outcome.id, 99)
            .err()
            .unwrap(),
    );
    assert!(text.contains("has no trial 99"), "{text}");
    let (stored, rerun) = hymas_lab::experiments::replay_trial(&store, outcome.id, 3).unwrap();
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
    let outcome = collect(&mut store, &config(), 1, 5, &Unwatched).unwrap();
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

/// Turns a fresh database back into schema 1: the Step 1 columns gone, as an older hymas
/// wrote it.
fn downgrade_to_schema_1(path: &std::path::Path) {
    let connection = rusqlite::Connection::open(path).unwrap();
    connection
        .execute_batch(
            "BEGIN;
             ALTER TABLE trials DROP COLUMN seen_ball_x; ALTER TABLE trials DROP COLUMN seen_ball_y;
             ALTER TABLE trials DROP COLUMN seen_d1_x; ALTER TABLE trials DROP COLUMN seen_d1_y;
             ALTER TABLE trials DROP COLUMN seen_d1_theta; ALTER TABLE trials DROP COLUMN seen_d2_x;
             ALTER TABLE trials DROP COLUMN seen_d2_y; ALTER TABLE trials DROP COLUMN seen_d2_theta;
             DROP TABLE shots;
             PRAGMA user_version = 1;
             COMMIT;",
        )
        .unwrap();
}

#[test]
fn a_schema_1_file_keeps_its_trials_and_gains_the_step_1_view() {
    let path = temp_db("schema1.db");
    let old = {
        let mut store = Store::open(&path).unwrap();
        collect(&mut store, &config(), 1, 25, &Unwatched).unwrap()
    };
    assert!(old.trials.iter().all(|t| t.seen.is_some()));
    downgrade_to_schema_1(&path);
    let without_view: Vec<_> = old
        .trials
        .iter()
        .map(|t| hymas_lab::protocol::TrialRecord {
            seen: None,
            ..t.clone()
        })
        .collect();

    // Read-only, the file stays at schema 1 and its trials read without the view.
    let mut permissions = std::fs::metadata(&path).unwrap().permissions();
    permissions.set_readonly(true);
    std::fs::set_permissions(&path, permissions.clone()).unwrap();
    assert_eq!(
        Store::open(&path).unwrap().trials(old.id).unwrap(),
        without_view
    );
    #[allow(clippy::permissions_set_readonly_false)]
    permissions.set_readonly(false);
    std::fs::set_permissions(&path, permissions).unwrap();

    // Writable, it is upgraded: the old trials are as they were, new ones keep the view.
    let mut store = Store::open(&path).unwrap();
    assert_eq!(store.trials(old.id).unwrap(), without_view);
    let new = collect(&mut store, &config(), 2, 25, &Unwatched).unwrap();
    assert_eq!(store.trials(new.id).unwrap(), new.trials);
    assert!(new.trials.iter().all(|t| t.seen.is_some()));

    // rbf-success cannot learn from trials without the view, and says what to do.
    let request = hymas_lab::experiments::TrainRequest {
        model: hymas_team::shooting::ModelKind::RbfSuccess,
        experiment: Some(old.id),
        seed: 1,
        paper_variant: hymas_team::shooting::PaperVariant::Paper,
    };
    let Err(error) = hymas_lab::experiments::train(&store, &request) else {
        panic!("trials without a view trained a success model");
    };
    let text = message(error);
    assert!(
        text.contains("no Step 1 positions") && text.contains("hymas shoot collect"),
        "{text}"
    );
    // Nor can the rbf-paper variant that reads the seen headings.
    let headings = hymas_lab::experiments::TrainRequest {
        model: hymas_team::shooting::ModelKind::RbfPaper,
        paper_variant: hymas_team::shooting::PaperVariant::Headings,
        ..request
    };
    let Err(error) = hymas_lab::experiments::train(&store, &headings) else {
        panic!("trials without a view trained the headings variant");
    };
    assert!(message(error).contains("no Step 1 positions"));
}

fn shot(
    shooter: u8,
    time: f64,
    outcome: hymas_team::learning::ShotOutcome,
) -> hymas_team::learning::ShotRecord {
    hymas_team::learning::ShotRecord {
        shooter,
        time,
        ball: [0.4, -0.1],
        defenders: [
            hymas_sim::Pose::new(0.9, -0.2, 0.5),
            hymas_sim::Pose::new(1.0, 0.15, -2.0),
        ],
        features: hymas_team::shooting::ShotFeatures {
            d1: 0.51,
            theta_d1: -0.1,
            d2: 0.63,
            theta_d2: 0.4,
        },
        mouth: (-0.25, 0.25),
        theta_s: 0.125,
        model: "rbf-success".into(),
        model_version: 3,
        explored: false,
        outcome,
        ended: time + 0.75,
    }
}

#[test]
fn match_shots_are_stored_whole_and_a_schema_2_file_gains_the_table() {
    use hymas_team::learning::ShotOutcome;
    let path = temp_db("shots.db");
    let experiment = {
        let mut store = Store::open(&path).unwrap();
        let experiment = collect(&mut store, &config(), 1, 10, &Unwatched).unwrap();
        // Back to schema 2, as the hymas before the shots table wrote it.
        rusqlite::Connection::open(&path)
            .unwrap()
            .execute_batch("DROP TABLE shots; PRAGMA user_version = 2;")
            .unwrap();
        experiment
    };
    let mut store = Store::open(&path).unwrap();
    assert_eq!(store.trials(experiment.id).unwrap(), experiment.trials);
    assert!(store.shots().unwrap().is_empty());
    let blue = [
        shot(2, 10.5, ShotOutcome::Goal),
        shot(1, 40.25, ShotOutcome::Missed),
    ];
    let yellow = [shot(0, 12.0, ShotOutcome::Touched)];
    assert_eq!(
        store
            .insert_shots(7, hymas_sim::Team::Blue, TeamKind::Hymas, &blue)
            .unwrap(),
        2
    );
    assert_eq!(
        store
            .insert_shots(7, hymas_sim::Team::Yellow, TeamKind::Simple, &yellow)
            .unwrap(),
        1
    );
    let stored = store.shots().unwrap();
    let records: Vec<_> = stored.iter().map(|s| s.record.clone()).collect();
    assert_eq!(
        records,
        [blue[0].clone(), blue[1].clone(), yellow[0].clone()]
    );
    assert_eq!(
        (stored[2].match_seed, stored[2].side),
        (7, hymas_sim::Team::Yellow)
    );
    assert_eq!(stored[2].team, TeamKind::Simple);

    // A shot the table cannot take (a NaN angle) stores none of its match's shots.
    let mut bad = shot(3, 50.0, ShotOutcome::TimedOut);
    bad.theta_s = f64::NAN;
    let batch = [shot(4, 49.0, ShotOutcome::PlayedOn), bad];
    assert!(
        store
            .insert_shots(8, hymas_sim::Team::Blue, TeamKind::Hymas, &batch)
            .is_err()
    );
    assert_eq!(
        store.shots().unwrap().len(),
        3,
        "the match's transaction was undone"
    );
}

#[test]
fn a_schema_3_file_gains_explored_and_the_series_table_and_a_series_match_is_one_transaction() {
    use hymas_team::learning::ShotOutcome;
    use hymas_team::matches::{MatchReport, SideReport};
    let path = temp_db("series.db");
    {
        let mut store = Store::open(&path).unwrap();
        store
            .insert_shots(
                3,
                hymas_sim::Team::Blue,
                TeamKind::Hymas,
                &[shot(1, 5.0, ShotOutcome::Goal)],
            )
            .unwrap();
    }
    // Back to schema 3, as the hymas before exploration wrote it.
    rusqlite::Connection::open(&path)
        .unwrap()
        .execute_batch(
            "DROP TABLE series_matches; ALTER TABLE shots DROP COLUMN explored;
             PRAGMA user_version = 3;",
        )
        .unwrap();
    let read_only = Store::open_existing(&path).unwrap();
    assert_eq!(
        read_only.shots().unwrap()[0].record,
        shot(1, 5.0, ShotOutcome::Goal)
    );
    assert!(read_only.series_matches("s").unwrap().is_empty());
    drop(read_only);
    let mut store = Store::open(&path).unwrap();
    assert_eq!(store.shots().unwrap().len(), 1, "the old shot is kept");
    let mut explored = shot(2, 9.0, ShotOutcome::Missed);
    explored.explored = true;
    let report = |seed: u64, records: Vec<hymas_team::learning::ShotRecord>| MatchReport {
        seed,
        blue: SideReport {
            team: TeamKind::Hymas,
            goals: 1,
            shot_records: records,
            ..SideReport::default()
        },
        ..MatchReport::default()
    };
    let first = report(10, vec![explored.clone()]);
    store.insert_series_match("s", 0, &first).unwrap();
    assert_eq!(
        store.series_matches("s").unwrap(),
        std::slice::from_ref(&first)
    );
    assert!(store.series_matches("other").unwrap().is_empty());
    assert!(store.shots().unwrap()[1].record.explored);
    // Match 0 again is refused, and a match whose shot cannot be stored (a NaN angle)
    // leaves neither its row nor any of its shots.
    assert!(store.insert_series_match("s", 0, &first).is_err());
    let mut bad = shot(3, 2.0, ShotOutcome::Touched);
    bad.theta_s = f64::NAN;
    let second = report(11, vec![shot(4, 1.0, ShotOutcome::Goal), bad]);
    assert!(store.insert_series_match("s", 1, &second).is_err());
    assert_eq!(store.series_matches("s").unwrap().len(), 1);
    assert_eq!(store.shots().unwrap().len(), 2);
}
