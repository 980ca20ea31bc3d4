//! The `sim`, `config` and `bench` commands end to end, through the real binary.

use crate::support;

use std::path::PathBuf;
use std::process::Output;

use support::hymas;

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).unwrap()
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hymas-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn sim_run_json_reports_the_final_state_and_is_reproducible() {
    let args = [
        "sim",
        "run",
        "--seed",
        "4",
        "--seconds",
        "3",
        "--league",
        "small",
        "--json",
    ];
    let first = hymas(&args);
    assert!(first.status.success(), "{}", stderr(&first));
    let report: serde_json::Value = serde_json::from_str(&stdout(&first)).unwrap();
    assert_eq!(report["final_state"]["robots"].as_array().unwrap().len(), 6);
    assert_eq!(report["final_state"]["step"], 180);
    assert!(report["events"].is_array());
    assert_eq!(
        stdout(&first),
        stdout(&hymas(&args)),
        "same seed, same output"
    );
    let other = hymas(&[
        "sim",
        "run",
        "--seed",
        "5",
        "--seconds",
        "3",
        "--league",
        "small",
        "--json",
    ]);
    assert_ne!(stdout(&first), stdout(&other));
}

#[test]
fn team_size_flag_sets_the_robots_per_side() {
    let output = hymas(&[
        "sim",
        "run",
        "--seconds",
        "0.5",
        "--team-size",
        "2",
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let report: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(report["final_state"]["robots"].as_array().unwrap().len(), 4);
    let too_many = hymas(&["sim", "run", "--team-size", "12"]);
    assert!(!too_many.status.success());
    assert!(
        stderr(&too_many).contains("--team-size"),
        "{}",
        stderr(&too_many)
    );
}

#[test]
fn config_show_prints_every_default_and_reads_back_unchanged() {
    let shown = hymas(&["config", "show"]);
    assert!(shown.status.success());
    let text = stdout(&shown);
    for key in [
        "[sim.middle.field]",
        "[sim.small.field]",
        "[sim.physics]",
        "rolling_deceleration",
        "[sim.robot_types.standard]",
        "drop_probability",
    ] {
        assert!(text.contains(key), "`{key}` missing from:\n{text}");
    }
    let path = temp_file("defaults.toml", &text);
    let again = hymas(&["--config", path.to_str().unwrap(), "config", "show"]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(stdout(&again), text);
}

#[test]
fn a_config_override_changes_only_what_it_names() {
    let text = "[sim.physics]\nsubsteps = 4\n\n[sim.robot_types.fast]\nmax_wheel_speed = 2.0\n";
    let path = temp_file("override.toml", text);
    let output = hymas(&["--config", path.to_str().unwrap(), "config", "show"]);
    let shown = stdout(&output);
    assert!(shown.contains("substeps = 4"), "{shown}");
    assert!(shown.contains("[sim.robot_types.fast]"), "{shown}");
    assert!(shown.contains("[sim.robot_types.standard]"), "{shown}");
    assert!(shown.contains("max_wheel_speed = 2.0"), "{shown}");
}

#[test]
fn a_bad_config_is_one_clear_error_naming_the_key() {
    for (text, key) in [
        ("[sim.ball]\nradius = \"big\"\n", "sim.ball.radius"),
        ("[sim.ball]\nradius = -0.1\n", "sim.ball.radius"),
        ("[sim.ball]\nspin = 1.0\n", "spin"),
        (
            "[sim.vision]\ndrop_probability = 1.5\n",
            "sim.vision.drop_probability",
        ),
        (
            "[sim.robot_types.fast]\nmass = -1.0\n",
            "sim.robot_types.fast.mass",
        ),
        ("[sim.physics\n", "TOML"),
    ] {
        let path = temp_file("bad.toml", text);
        let output = hymas(&[
            "--config",
            path.to_str().unwrap(),
            "sim",
            "run",
            "--seconds",
            "1",
        ]);
        assert_eq!(output.status.code(), Some(2), "{text}");
        let message = stderr(&output);
        assert!(
            message.contains(key),
            "`{key}` not named for {text:?}: {message}"
        );
        assert!(!message.contains("panicked"), "{message}");
        assert_eq!(
            message
                .trim_end()
                .lines()
                .filter(|l| l.starts_with("error"))
                .count(),
            1
        );
    }
    let missing = hymas(&["--config", "/no/such/file.toml", "config", "show"]);
    assert!(stderr(&missing).contains("/no/such/file.toml"));
}

#[test]
fn bench_sim_json_has_the_documented_keys() {
    let output = hymas(&["bench", "sim", "--json", "--rounds", "1", "--seconds", "1"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let report: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    for key in [
        "realtime_factor_3v3",
        "realtime_factor_5v5",
        "rapier_only_3v3",
    ] {
        assert!(report[key].as_f64().unwrap() > 0.0, "{key}: {report}");
    }
}
