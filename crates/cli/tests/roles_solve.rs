//! `hymas roles solve` end to end: the documented example, and one clear sentence (no panic)
//! for each kind of malformed input.

use crate::support;

use std::path::PathBuf;
use std::process::{Command, Output};

use support::one_clear_error;

fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/roles/soccer5.json")
}

fn solve(input: &std::path::Path, json: bool) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_hymas"));
    command.args(["roles", "solve", "--input"]).arg(input);
    if json {
        command.arg("--json");
    }
    command.output().unwrap()
}

/// Runs on the example with `edit` applied and returns stderr, checking it failed cleanly.
fn error_for(name: &str, edit: impl Fn(String) -> String) -> String {
    let text = edit(std::fs::read_to_string(example()).unwrap());
    let path = std::env::temp_dir().join(format!("hymas-roles-{}-{name}.json", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let output = solve(&path, false);
    std::fs::remove_file(&path).ok();
    one_clear_error(&output)
}

#[test]
fn example_json_lists_pairs_by_name_and_total_benefit() {
    let output = solve(&example(), true);
    assert!(output.status.success());
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let pairs = report["assignment"].as_array().unwrap();
    let keeper = pairs.iter().find(|p| p["task"] == "goalkeeper").unwrap();
    assert_eq!(keeper["robot"], "r1");
    assert!(keeper["benefit"].is_number());
    assert!((report["total_benefit"].as_f64().unwrap() - 6.2).abs() < 1e-9);
    assert!(
        pairs.iter().all(|p| p["robot"] != "r5"),
        "r5's battery is too low for any task"
    );
}

#[test]
fn example_text_explains_failed_requirements() {
    let output = solve(&example(), false);
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(text.contains("r5 -> unassigned"), "{text}");
    assert!(
        text.contains("attacker: not qualified: stage 0 needs battery 0.4, has 0.15"),
        "{text}"
    );
}

#[test]
fn ragged_matrix_names_the_task_and_stage() {
    let stderr = error_for("ragged", |t| {
        t.replacen("[0.7, 0.0, 0.0, 0.0, 0.4, 0.4]", "[0.7, 0.0, 0.4]", 1)
    });
    assert!(
        stderr.contains("tasks[1] (\"attacker\").stages[0]: has 3 weights, expected 6"),
        "{stderr}"
    );
}

#[test]
fn negative_weight_names_the_robot_and_ability() {
    let stderr = error_for("negative", |t| {
        t.replacen("\"speed\": 0.7,", "\"speed\": -0.7,", 1)
    });
    assert!(
        stderr.contains("robots[3] (\"r4\").abilities, ability \"speed\""),
        "{stderr}"
    );
}

#[test]
fn nan_is_refused_with_its_position() {
    let stderr = error_for("nan", |t| {
        t.replacen("[3.0, 2.0, 1.5, 1.0]", "[NaN, 2.0, 1.5, 1.0]", 1)
    });
    assert!(stderr.contains("line"), "{stderr}");
}

#[test]
fn unknown_names_are_named() {
    let stderr = error_for("ability", |t| {
        t.replacen(
            "\"goalkeeping\": 0.8, \"sensing\"",
            "\"keeping\": 0.8, \"sensing\"",
            1,
        )
    });
    assert!(stderr.contains("unknown ability \"keeping\""), "{stderr}");
    let stderr = error_for("task", |t| {
        t.replacen("\"task\": \"defender\"", "\"task\": \"libero\"", 1)
    });
    assert!(
        stderr.contains("current[0]: unknown task \"libero\""),
        "{stderr}"
    );
}

#[test]
fn missing_file_is_one_sentence() {
    let output = solve(std::path::Path::new("/nonexistent/problem.json"), false);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        String::from_utf8(output.stderr)
            .unwrap()
            .contains("cannot read problem file")
    );
}
