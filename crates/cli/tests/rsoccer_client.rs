//! rSoccer's own FIRASim client (`Fira`, from its PyPI package) against `hymas sim serve`:
//! a replacement resets the scene, both teams drive, frames come back, and the ball pushed
//! into the goal is counted. rSoccer needs CPython 3.10: the test runs where
//! `HYMAS_RSOCCER_PYTHON` names a Python with `benches/rsoccer/requirements.txt` installed
//! (`.ci/run` makes one from a 3.10 it finds, or fails). Elsewhere it says it skipped;
//! under `CI=true` a missing Python fails it.

mod support;

use std::path::Path;
use std::process::{Child, Command, Stdio};

use support::text;

#[test]
fn rsoccers_fira_class_resets_drives_and_scores_against_the_server() {
    let Ok(python) = std::env::var("HYMAS_RSOCCER_PYTHON") else {
        let why = "HYMAS_RSOCCER_PYTHON is not set (see benches/rsoccer/run)";
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("CI=true and {why}");
        }
        eprintln!("skipped: {why}");
        return;
    };
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benches/rsoccer/fira_check.py");
    let (vision, commands) = (31_502, 31_511);
    let server = Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(["sim", "serve", "--mode", "lockstep"])
        .args(["--referee", "off", "--json"])
        .args(["--vision", &format!("224.0.0.1:{vision}")])
        .args(["--commands", &format!("127.0.0.1:{commands}")])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut server = KillOnDrop(Some(server));
    std::thread::sleep(std::time::Duration::from_millis(500));
    let client = Command::new(&python)
        .arg(&script)
        .args([vision.to_string(), commands.to_string()])
        .output()
        .unwrap_or_else(|e| panic!("{python}: {e}"));
    // SIGINT: the server finishes its step and prints its report.
    let server = server.0.take().unwrap();
    let stopped = Command::new("kill")
        .args(["-INT", &server.id().to_string()])
        .status()
        .unwrap();
    assert!(stopped.success());
    let served = server.wait_with_output().unwrap();
    assert!(client.status.success(), "{}", text(&client.stderr));
    let seen: serde_json::Value = serde_json::from_slice(&client.stdout).unwrap();
    let report: serde_json::Value = serde_json::from_slice(&served.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", text(&served.stderr)));

    assert_eq!(seen["goals_blue"], 1, "{seen}");
    // rSoccer's modules read every frame's ball with its height, the first (the ball at rest
    // on the centre spot) too.
    assert!(seen["frames"].as_u64().unwrap() > 10, "{seen}");
    assert!(
        (seen["min_ball_z"].as_f64().unwrap() - 0.02135).abs() < 1e-12,
        "{seen}"
    );
    assert_eq!(report["goals_blue"], 1, "{report}");
    assert_eq!(report["goals_yellow"], 0, "{report}");
    // Every datagram the client sent was taken: the reset, then one step per command.
    let dropped = report["dropped"].as_object().unwrap();
    assert!(dropped.values().all(|n| n == 0), "{report}");
    let steps_to_goal = seen["steps_to_goal"].as_u64().unwrap();
    assert_eq!(
        report["steps"].as_u64().unwrap(),
        steps_to_goal + 1,
        "{report}"
    );
}

/// A server that a failed test leaves behind would take the next run's datagrams.
struct KillOnDrop(Option<Child>);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        if let Some(child) = &mut self.0 {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}
