//! Shared by the CLI tests: run the real `hymas` binary and check its failures.

#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs `hymas` with `args`.
pub fn hymas(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(args)
        .output()
        .expect("the hymas binary runs")
}

/// What `hymas args` printed, which must succeed.
pub fn succeeded(args: &[&str]) -> Vec<u8> {
    let output = hymas(args);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        text(&output.stderr)
    );
    output.stdout
}

/// An empty folder of the system's temporary one, `hymas-{name}-{pid}`, emptied first if
/// an earlier run left it.
pub fn fresh_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hymas-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Bytes of an output stream as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The stderr of a run that must have failed cleanly: exit code 2, one line, no panic.
pub fn one_clear_error(output: &Output) -> String {
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    stderr
}

/// `shoot train` of rbf-success on the newest collection of `db`; the model's path.
pub fn train_success_model(dir: &std::path::Path, db: &str) -> std::path::PathBuf {
    let model = dir.join("success.json");
    let train = hymas(&[
        "shoot",
        "train",
        "--policy",
        "rbf-success",
        "--out",
        model.to_str().unwrap(),
        "--db",
        db,
    ]);
    assert!(train.status.success(), "{}", text(&train.stderr));
    model
}

/// `hymas --config CONFIG match --minutes MINUTES ARGS --json`'s JSON, which must succeed.
pub fn match_json(config: &std::path::Path, minutes: &str, args: &[&str]) -> serde_json::Value {
    let config = config.display().to_string();
    let mut all = vec!["--config", &config, "match", "--minutes", minutes];
    all.extend(args);
    all.push("--json");
    let out = hymas(&all);
    assert!(out.status.success(), "{all:?}: {}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON")
}
