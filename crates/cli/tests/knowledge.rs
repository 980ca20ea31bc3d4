//! What the team knows and is told: a learning series split in two at a saved knowledge
//! file (`--save-knowledge`, `--knowledge`) goes on as the whole series, a team frozen with
//! the knowledge shoots with its model, and a wrong ball-control claim or the config's own
//! rules change the team.

use crate::support;

use support::{hymas, text};

/// `hymas --config CONFIG match --minutes 5 ARGS --json`'s JSON, which must succeed.
fn played(config: &std::path::Path, args: &[&str]) -> serde_json::Value {
    support::match_json(config, "5", args)
}

/// Matches `range` of a series' list `field`.
fn matches_of(
    report: &serde_json::Value,
    field: &str,
    range: std::ops::Range<usize>,
) -> serde_json::Value {
    report[field].as_array().expect("a list")[range]
        .to_vec()
        .into()
}

/// The per-match results of a series: seeds, goals, shots.
fn per_match(report: &serde_json::Value) -> (serde_json::Value, serde_json::Value) {
    (
        report["by_match"].clone(),
        report["blue_shots_by_match"].clone(),
    )
}

#[test]
fn a_series_from_saved_knowledge_goes_on_as_the_whole_series_and_freezes_with_its_model() {
    let dir = std::env::temp_dir().join(format!("hymas-knowledge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("learn.toml");
    let learning = "[team.learning]\nfirst_model_after = 40\nretrain_every = 10\n";
    std::fs::write(&config, learning).unwrap();
    let knowledge = dir.join("knowledge.json");
    let _ = std::fs::remove_file(&knowledge);
    let path = knowledge.to_str().unwrap();

    let whole = played(&config, &["--series", "10", "--learn"]);
    let first = played(
        &config,
        &["--series", "8", "--learn", "--save-knowledge", path],
    );
    assert_eq!(first["by_match"], matches_of(&whole, "by_match", 0..8));
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&knowledge).unwrap()).unwrap();
    assert_eq!(saved["format"], "hymas-knowledge");
    assert_eq!(
        (saved["matches"].as_u64(), saved["next_seed"].as_u64()),
        (Some(8), Some(9))
    );
    assert!(saved["model"].is_object(), "eight matches train a model");
    let shots: u64 = first["blue_shots_by_match"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["shots"].as_u64().unwrap())
        .sum();
    assert_eq!(saved["experience"].as_array().unwrap().len() as u64, shots);

    // Matches 9 and 10 from the knowledge are the whole series' last two, and the same
    // team frozen at that knowledge plays beside them.
    let figure = dir.join("learning.svg");
    let rest = played(
        &config,
        &[
            "--series",
            "2",
            "--seed",
            "9",
            "--learn",
            "--knowledge",
            path,
            "--learning-figure",
            figure.to_str().unwrap(),
        ],
    );
    let last_two = (
        matches_of(&whole, "by_match", 8..10),
        matches_of(&whole, "blue_shots_by_match", 8..10),
    );
    assert_eq!(per_match(&rest), last_two);
    reports_what_it_learned(&rest, &saved, &figure);
    let arms: Vec<&str> = rest["comparison"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["arm"].as_str().unwrap())
        .collect();
    assert_eq!(arms, ["frozen geometric", "frozen knowledge"]);
    let gd = &rest["comparison"][1]["last"];
    let lines = rest["by_match"].as_array().unwrap();
    let learner: f64 = lines[1..]
        .iter()
        .map(|m| m["blue_goals"].as_f64().unwrap() - m["yellow_goals"].as_f64().unwrap())
        .sum();
    assert_eq!(gd["learner_goal_difference"].as_f64(), Some(learner));

    frozen_as_its_model(&config, &dir, path, &saved);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Frozen with the knowledge at `path` (`saved`), the team shoots with its model, as
/// --shot-model does, and not as the geometric rule; in matches of other kinematics the
/// knowledge is refused.
fn frozen_as_its_model(
    config: &std::path::Path,
    dir: &std::path::Path,
    path: &str,
    saved: &serde_json::Value,
) {
    let model = dir.join("model.json");
    std::fs::write(&model, saved["model"].to_string()).unwrap();
    let frozen = played(
        config,
        &["--series", "2", "--seed", "21", "--knowledge", path],
    );
    // Blue alone shoots with the knowledge's model; `--shot-model` gives it to every side.
    let models = |report: &serde_json::Value, side: &str| -> Vec<String> {
        report[side]["shot_records"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["model"].as_str().unwrap().to_owned())
            .collect()
    };
    let one = played(config, &["--seed", "21", "--knowledge", path]);
    let with_model = played(
        config,
        &["--seed", "21", "--shot-model", model.to_str().unwrap()],
    );
    for report in [&one, &with_model] {
        let blue = models(report, "blue");
        assert!(
            !blue.is_empty() && blue.iter().all(|m| m == "rbf-success"),
            "{blue:?}"
        );
    }
    let yellow = models(&one, "yellow");
    assert!(
        !yellow.is_empty() && yellow.iter().all(|m| m == "geometric"),
        "{yellow:?}"
    );
    assert!(
        models(&with_model, "yellow")
            .iter()
            .all(|m| m == "rbf-success")
    );
    let geometric = played(config, &["--series", "2", "--seed", "21"]);
    assert_ne!(
        frozen["blue_shots_by_match"], geometric["blue_shots_by_match"],
        "the model decides differently from the geometric rule"
    );
    let faster = dir.join("faster.toml");
    std::fs::write(&faster, "[team.learning]\nshot_speed = 1.5\n").unwrap();
    let faster = faster.to_str().unwrap();
    for learn in [&[][..], &["--series", "2", "--learn"]] {
        let mut args = vec!["--config", faster, "match", "--knowledge", path];
        args.extend(learn);
        let out = hymas(&args);
        let stderr = text(&out.stderr);
        assert!(
            !out.status.success() && stderr.contains("another field, ball"),
            "{stderr}"
        );
    }
}

#[test]
fn knowledge_flags_out_of_place_and_files_of_another_kind_are_refused_by_name() {
    let dir = std::env::temp_dir().join(format!("hymas-knowledge-refusals-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("model.json");
    std::fs::write(
        &model,
        "{\"format_version\": 3, \"policy\": \"rbf-success\"}",
    )
    .unwrap();
    let model_path = model.to_str().unwrap();
    let knowledge = dir.join("knowledge.json");
    let path = knowledge.to_str().unwrap();
    // Refusals, each naming what is wrong.
    let refusal = |args: &[&str]| {
        let out = hymas(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        text(&out.stderr)
    };
    assert!(
        refusal(&["match", "--knowledge", model_path]).contains("not a hymas knowledge file"),
        "a model is not knowledge"
    );
    assert!(
        refusal(&["match", "--knowledge", path, "--shot-model", model_path])
            .contains("leave out --shot-model")
    );
    assert!(
        refusal(&["match", "--series", "2", "--save-knowledge", path])
            .contains("add --series N --learn")
    );
    assert!(
        refusal(&[
            "match",
            "--series",
            "2",
            "--learn",
            "--save-knowledge",
            model_path
        ])
        .contains("exists and is a model (JSON), not a knowledge file")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Each match of `rest`, a series from the knowledge `saved`, says what it learned from:
/// the knowledge's shots, then those before it; the figure draws both panels.
fn reports_what_it_learned(
    rest: &serde_json::Value,
    saved: &serde_json::Value,
    figure: &std::path::Path,
) {
    let learned = rest["learning"]["by_match"].as_array().unwrap();
    let known = saved["experience"].as_array().unwrap().len() as u64;
    assert_eq!(learned[0]["experience"].as_u64(), Some(known));
    assert_eq!(
        learned[1]["experience"].as_u64(),
        Some(known + learned[0]["shots"].as_u64().unwrap())
    );
    assert_eq!(learned[1]["seed"].as_u64(), Some(10));
    let svg = std::fs::read_to_string(figure).unwrap();
    for label in [
        "goal difference",
        "frozen knowledge, mean of",
        "conversion (",
    ] {
        assert!(svg.contains(label), "no {label} in the figure");
    }
}

#[test]
fn a_wrong_ball_control_claim_changes_the_team_and_a_bad_claim_names_its_key() {
    let dir = std::env::temp_dir().join(format!("hymas-claims-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let swapped = dir.join("swapped.toml");
    std::fs::write(
        &swapped,
        "[team.claimed_ball_control]\nhandler = 0.4\nsprinter = 0.9\n",
    )
    .unwrap();
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, "").unwrap();
    let series = |config: &std::path::Path| played(config, &["--series", "3", "--seed", "4"]);
    // The master believes the sprinter handles the ball best, and gives it the ball.
    assert_ne!(series(&swapped)["by_match"], series(&plain)["by_match"]);
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[team.claimed_ball_control]\nstriker = 0.5\n").unwrap();
    let out = hymas(&["--config", bad.to_str().unwrap(), "match"]);
    let stderr = text(&out.stderr);
    assert!(
        !out.status.success()
            && stderr.contains("team.claimed_ball_control.striker: no founding robot is a striker"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rules_in_the_config_change_the_masters_strategy_and_bad_ones_name_their_key() {
    let dir = std::env::temp_dir().join(format!("hymas-rules-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rules = "min_strategy_interval = 2.0\ninitial_strategy = \"attack\"\n\n\
                 [[strategy]]\nname = \"attack\"\n\
                 tasks = [\"goalkeeper\", \"attacker\", \"wing\", \"defender\", \"sweeper\"]\n";
    let attacking = dir.join("attack.toml");
    std::fs::write(&attacking, format!("[team]\nrules = '''\n{rules}'''\n")).unwrap();
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, "").unwrap();
    let series = |config: &std::path::Path| played(config, &["--series", "3", "--seed", "4"]);
    assert_ne!(series(&attacking)["by_match"], series(&plain)["by_match"]);
    let bad = dir.join("bad.toml");
    let wrong = rules.replace("\"wing\"", "\"striker\"");
    std::fs::write(&bad, format!("[team]\nrules = '''\n{wrong}'''\n")).unwrap();
    let out = hymas(&["--config", bad.to_str().unwrap(), "match"]);
    let stderr = text(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("team.rules") && stderr.contains("striker"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn hymas_s_own_shooting_range_changes_its_play_and_a_bad_one_names_its_key() {
    let dir = std::env::temp_dir().join(format!("hymas-range-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let far = dir.join("far.toml");
    std::fs::write(&far, "[team]\nshooting_range = 1.5\n").unwrap();
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, "").unwrap();
    let series = |config: &std::path::Path| played(config, &["--series", "3", "--seed", "4"]);
    assert_ne!(series(&far)["by_match"], series(&plain)["by_match"]);
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[team]\nshooting_range = 0.0\n").unwrap();
    let out = hymas(&["--config", bad.to_str().unwrap(), "match"]);
    let stderr = text(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("team.shooting_range: must be 0.1 to 3 m"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
