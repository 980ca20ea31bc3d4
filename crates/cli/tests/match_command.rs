//! `hymas match` end to end: a short match prints JSON with the score, a recorded replay
//! reads back, and each malformed flag is one clear sentence naming it, never a panic.

use crate::support;

use support::{fresh_dir, hymas, one_clear_error, text, train_success_model};

fn error_for(args: &[&str]) -> String {
    one_clear_error(&hymas(args))
}

/// `hymas match` of six seconds in the small league, with `args`.
fn short_match(args: &[&str]) -> std::process::Output {
    let mut all = vec!["match", "--league", "small", "--minutes", "0.1"];
    all.extend_from_slice(args);
    hymas(&all)
}

#[test]
fn a_short_match_reports_score_and_writes_a_replay() {
    let path = std::env::temp_dir().join(format!("hymas-match-{}.jsonl", std::process::id()));
    let output = short_match(&[
        "--seed",
        "3",
        "--fail",
        "blue:1@2s",
        "--join",
        "yellow@1s",
        "--yellow",
        "hymas",
        "--json",
        "--record",
        path.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["seconds"].as_f64(), Some(6.0));
    assert!(report["blue"]["goals"].is_u64());
    assert_eq!(report["yellow"]["joined"].as_array().unwrap().len(), 1);
    let replay =
        hymas_sim::Replay::read(std::io::BufReader::new(std::fs::File::open(&path).unwrap()))
            .unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(replay.frames.len(), 360);
}

/// A series of short small-league matches with `extra` flags, as JSON.
fn small_series(minutes: &str, matches: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "match",
        "--league",
        "small",
        "--minutes",
        minutes,
        "--series",
        matches,
        "--json",
    ];
    args.extend_from_slice(extra);
    let output = hymas(&args);
    assert!(output.status.success(), "{output:?}");
    serde_json::from_slice(&output.stdout).unwrap()
}

#[test]
fn a_series_reports_intervals() {
    let report = small_series("0.05", "3", &[]);
    assert_eq!(report["matches"].as_u64(), Some(3));
    let gd = &report["goal_difference"];
    assert!(gd["low"].as_f64().unwrap() <= gd["mean"].as_f64().unwrap());
    assert!(report["blue_reassignment_latency"].is_null());
    assert_eq!(report["blue_breakdowns"].as_u64(), Some(0));
}

#[test]
fn a_series_with_a_breakdown_reports_how_fast_its_role_was_refilled() {
    let report = small_series("0.1", "2", &["--fail", "blue:0@1s"]);
    assert_eq!(report["blue_breakdowns"].as_u64(), Some(2));
    assert_eq!(report["blue_roles_refilled"].as_u64(), Some(2));
    // The keeper: the 0.5 s heartbeat timeout, then at most a few cycles.
    let latency = report["blue_reassignment_latency"]["mean"]
        .as_f64()
        .unwrap();
    assert!((0.5..0.6).contains(&latency), "{latency}");
}

#[test]
fn malformed_flags_name_the_flag() {
    assert!(error_for(&["match", "--fail", "blue2@30s"]).contains("--fail"));
    assert!(error_for(&["match", "--fail", "blue:9@30s"]).contains("--fail"));
    assert!(error_for(&["match", "--join", "red@30s"]).contains("--join"));
    let mut seven_joins = vec!["match"];
    seven_joins.extend(["--join", "blue@1s"].repeat(7));
    let error = error_for(&seven_joins);
    assert!(
        error.contains("--join: blue would have 12 robots; at most 11 play"),
        "{error}"
    );
    assert!(error_for(&["match", "--blue", "robots"]).contains("--blue"));
    assert!(error_for(&["match", "--minutes", "NaN"]).contains("--minutes"));
    assert!(error_for(&["match", "--noise=-1"]).contains("--noise"));
    assert!(error_for(&["match", "--latency", "fast"]).contains("--latency"));
    assert!(error_for(&["match", "--loss", "1.5"]).contains("--loss"));
    assert!(error_for(&["match", "--learn"]).contains("--series"));
    assert!(error_for(&["match", "--learning-figure", "l.svg"]).contains("--learn"));
    let simple = ["match", "--series", "2", "--learn", "--blue", "simple"];
    assert!(error_for(&simple).contains("--blue hymas"));
    let png = [
        "match",
        "--series",
        "2",
        "--learn",
        "--learning-figure",
        "l.png",
    ];
    assert!(error_for(&png).contains(".svg"));
}

#[test]
fn a_trained_shooting_model_drives_the_attackers_decision() {
    let dir = fresh_dir("shot-model");
    let db = dir.join("shots.db");
    let db = db.to_str().unwrap();
    assert!(
        hymas(&["shoot", "collect", "--trials", "80", "--db", db])
            .status
            .success()
    );
    let model = train_success_model(&dir, db);
    let model = model.to_str().unwrap();
    let output = short_match(&["--seed", "4", "--shot-model", model, "--json"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert!(report["blue"]["goals"].is_number(), "{report}");
    let bad = error_for(&["match", "--minutes", "0.1", "--shot-model", db]);
    assert!(bad.contains("--shot-model"), "{bad}");
    // `bench match` times the model's matches beside the geometric rule's.
    let bench = hymas(&[
        "bench",
        "match",
        "--rounds",
        "1",
        "--shot-model",
        model,
        "--json",
    ]);
    assert!(
        bench.status.success(),
        "{}",
        String::from_utf8_lossy(&bench.stderr)
    );
    let bench: serde_json::Value = serde_json::from_slice(&bench.stdout).unwrap();
    let timed = &bench["shot_model"];
    assert_eq!(timed["model"], model, "{bench}");
    let ratio = timed["ratio"].as_f64().unwrap_or_else(|| panic!("{bench}"));
    let expected = timed["median_wall_seconds"].as_f64().unwrap()
        / bench["median_wall_seconds"].as_f64().unwrap();
    assert!(ratio > 0.0 && (ratio - expected).abs() < 1e-12, "{bench}");
    // One round: its own ratio is the median of the paired ones.
    let paired = timed["paired_ratio"]
        .as_f64()
        .unwrap_or_else(|| panic!("{bench}"));
    assert!((paired - ratio).abs() < 1e-12, "{bench}");
}

#[test]
fn the_standard_lineup_example_makes_every_robot_standard() {
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/team/standard-lineup.toml"
    );
    let output = hymas(&["config", "show", "--config", example]);
    assert!(output.status.success(), "{output:?}");
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(text.contains("lineup = [\"standard\"]"), "{text}");
    let default = String::from_utf8(hymas(&["config", "show"]).stdout).unwrap();
    assert!(!default.contains("lineup = [\"standard\"]"), "{default}");
}

#[test]
fn a_series_draws_its_goal_differences_as_an_svg() {
    let path = std::env::temp_dir().join(format!("hymas-series-{}.svg", std::process::id()));
    let path_text = path.display().to_string();
    let report = small_series("0.05", "3", &["--figure", &path_text]);
    let svg = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
    assert!(svg.contains("3 matches, seeds 1..3"), "no title");
    let mean = report["goal_difference"]["mean"].as_f64().unwrap();
    assert!(svg.contains(&format!("mean {mean:.2}")), "no mean");
    assert!(error_for(&["match", "--figure", &path_text]).contains("--series"));
    let png = ["match", "--series", "2", "--figure", "out.png"];
    assert!(error_for(&png).contains(".svg"));
}

#[test]
fn a_series_stores_every_committed_shot_and_tallies_blue_s_by_match() {
    let dir = std::env::temp_dir().join(format!("hymas-match-shots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("shots.db");
    let _ = std::fs::remove_file(&db);
    let report = small_series("0.5", "2", &["--db", db.to_str().unwrap()]);
    let tallies = report["blue_shots_by_match"].as_array().unwrap();
    assert_eq!(tallies.len(), 2, "{report}");
    let store = hymas_lab::store::Store::open(&db).unwrap();
    let shots = store.shots().unwrap();
    for (k, tally) in tallies.iter().enumerate() {
        let seed = 1 + k as u64;
        let blue: Vec<_> = shots
            .iter()
            .filter(|s| s.match_seed == seed && s.side == hymas_sim::Team::Blue)
            .collect();
        assert_eq!(tally["shots"].as_u64(), Some(blue.len() as u64), "{tally}");
        let goals = blue
            .iter()
            .filter(|s| s.record.outcome == hymas_team::learning::ShotOutcome::Goal)
            .count();
        assert_eq!(tally["goals_from_shots"].as_u64(), Some(goals as u64));
        assert!(
            blue.iter()
                .all(|s| s.team == hymas_team::matches::TeamKind::Hymas)
        );
    }
    assert!(
        !shots.is_empty(),
        "two half-minute matches without a committed shot"
    );
    assert!(
        error_for(&["match", "--minutes", "0.05", "--db", dir.to_str().unwrap()])
            .contains("database"),
        "a folder is not a database"
    );
}

/// The learning series' JSON without what depends on the run rather than the seeds: the
/// cycles that waited for a retrain, and how many matches came from the store.
fn learning_results(stdout: &[u8]) -> serde_json::Value {
    let mut json: serde_json::Value = serde_json::from_slice(stdout).expect("JSON");
    json.as_object_mut().unwrap().remove("resumed");
    json["learning"].as_object_mut().unwrap().remove("waits");
    json
}

/// A five-match learning series of five-minute matches with `config`, stored in `db`.
fn learning_series(config: &std::path::Path, db: Option<&std::path::Path>) -> Vec<String> {
    let mut args: Vec<String> = ["--config", &config.display().to_string(), "match"]
        .into_iter()
        .chain(["--minutes", "5", "--series", "5", "--learn", "--json"])
        .map(str::to_owned)
        .collect();
    if let Some(db) = db {
        args.extend(["--db".into(), db.display().to_string()]);
    }
    args
}

fn run_owned(args: &[String]) -> std::process::Output {
    hymas(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// Learning-series matches in `db`.
fn stored_matches(db: &std::path::Path) -> usize {
    hymas_lab::store::Store::open_existing(db)
        .ok()
        .map_or(0, |store| store.series_match_count().unwrap_or(0))
}

/// Runs `args` and kills it (SIGKILL, no chance to tidy up) once `db` holds two matches;
/// returns how many it held then.
fn kill_after_two_matches(args: &[String], db: &std::path::Path) -> usize {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    let stored = loop {
        let count = stored_matches(db);
        if count >= 2 || started.elapsed() > std::time::Duration::from_secs(120) {
            break count;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    child.kill().unwrap();
    child.wait().unwrap();
    stored
}

#[test]
fn a_learning_series_killed_and_resumed_ends_as_one_played_straight_through() {
    let dir = std::env::temp_dir().join(format!("hymas-learn-resume-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("learn.toml");
    let learning = "[team.learning]\nfirst_model_after = 40\nretrain_every = 10\n";
    std::fs::write(&config, learning).unwrap();
    let db = dir.join("learn.db");
    let _ = std::fs::remove_file(&db);
    let straight = run_owned(&learning_series(&config, None));
    assert!(straight.status.success(), "{}", text(&straight.stderr));
    let straight = learning_results(&straight.stdout);
    let models = straight["learning"]["model_versions"].as_u64();
    assert!(models > Some(0), "{}", straight["learning"]);
    let args = learning_series(&config, Some(&db));
    let stored = kill_after_two_matches(&args, &db);
    assert!(
        (2..5).contains(&stored),
        "{stored} matches stored before the kill"
    );
    let shots = |db| {
        hymas_lab::store::Store::open_existing(db)
            .unwrap()
            .shots()
            .unwrap()
            .len()
    };
    let shots_before = shots(&db);
    let resumed = run_owned(&args);
    let stderr = text(&resumed.stderr);
    assert!(
        resumed.status.success() && stderr.contains("resuming"),
        "{stderr}"
    );
    assert_eq!(learning_results(&resumed.stdout), straight);
    assert_eq!(stored_matches(&db), 5);
    assert!(
        shots(&db) > shots_before,
        "the resumed matches' shots were stored"
    );
    // Run again, the series is all in the store: nothing is played, the same report.
    let again = run_owned(&args);
    assert!(
        text(&again.stderr).contains("5 of 5"),
        "{}",
        text(&again.stderr)
    );
    assert_eq!(learning_results(&again.stdout), straight);
}

#[test]
fn a_learning_series_compares_with_the_frozen_geometric_rule_and_draws_it() {
    let dir = std::env::temp_dir().join(format!("hymas-learn-figure-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let figure = dir.join("learning.svg");
    let report = small_series(
        "0.5",
        "4",
        &["--learn", "--learning-figure", figure.to_str().unwrap()],
    );
    let comparison = report["comparison"].as_array().unwrap();
    assert_eq!(comparison.len(), 1, "{report}");
    assert_eq!(comparison[0]["arm"], "frozen geometric");
    for end in ["first", "last"] {
        let e = &comparison[0][end];
        assert_eq!(e["matches"], 2, "{e}");
        let d = &e["paired_difference"];
        assert!(d["low"].as_f64() <= d["mean"].as_f64(), "{d}");
    }
    // The learner's first two matches, pooled: their goals over their shots.
    let tallies = report["blue_shots_by_match"].as_array().unwrap();
    let count = |k: usize, field: &str| tallies[k][field].as_u64().unwrap() as f64;
    let shots = count(0, "shots") + count(1, "shots");
    let goals = count(0, "goals_from_shots") + count(1, "goals_from_shots");
    let pooled = if shots == 0.0 { 0.0 } else { goals / shots };
    let first = comparison[0]["first"]["learner"].as_f64().unwrap();
    assert!((first - pooled).abs() < 1e-12, "{first} against {pooled}");
    let all: u64 = tallies.iter().map(|t| t["shots"].as_u64().unwrap()).sum();
    assert_eq!(report["learning"]["experience"].as_u64(), Some(all));
    let svg = std::fs::read_to_string(&figure).unwrap();
    assert!(svg.starts_with("<svg"), "not an SVG");
    for label in ["learner, mean of", "frozen geometric, mean of"] {
        assert!(svg.contains(label), "no {label}");
    }
}
