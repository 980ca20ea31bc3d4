//! rSoccer's own FIRASim client (`Fira`, from its PyPI package) against `hymas sim serve`:
//! a replacement resets the scene, both teams drive, frames come back, and the ball pushed
//! into the goal is counted; and every frame of a 2-minute match, decoded with rSoccer's
//! generated modules, has a ball with its height. rSoccer needs CPython 3.10: the tests run
//! where `HYMAS_RSOCCER_PYTHON` names a Python with `benches/rsoccer/requirements.txt` installed
//! (`.ci/run` makes one from a 3.10 it finds, or fails). Elsewhere it says it skipped;
//! under `CI=true` a missing Python fails it.

use crate::support;

use std::path::Path;
use std::process::{Child, Command, Stdio};

use support::text;

#[test]
fn rsoccers_fira_class_resets_drives_and_scores_against_the_server() {
    let Some(python) = rsoccer_python() else {
        return;
    };
    let (mut server, client) =
        serve_and_run(&python, "fira_check.py", 31_500, &["--referee", "off"]);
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
    // rSoccer's modules read the ball's height (every frame's: the test below).
    assert!(
        (seen["ball_z"].as_f64().unwrap() - 0.02135).abs() < 1e-12,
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

/// Starts `hymas sim serve --mode lockstep --json` with `flags` on ports `base + 2`
/// (vision), `+ 11` (commands), `+ 12` and `+ 13` (referee, placements), then runs
/// `benches/rsoccer/SCRIPT VISION COMMANDS` with `python` to its end.
fn serve_and_run(
    python: &str,
    script: &str,
    base: u16,
    flags: &[&str],
) -> (KillOnDrop, std::process::Output) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../benches/rsoccer")
        .join(script);
    let (vision, commands) = (base + 2, base + 11);
    let server = Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(["sim", "serve", "--mode", "lockstep", "--json"])
        .args(flags)
        .args(["--vision", &format!("224.0.0.1:{vision}")])
        .args(["--commands", &format!("127.0.0.1:{commands}")])
        .args(["--referee-addr", &format!("224.5.23.2:{}", base + 12)])
        .args(["--placements-addr", &format!("224.5.23.2:{}", base + 13)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let server = KillOnDrop(Some(server));
    std::thread::sleep(std::time::Duration::from_millis(500));
    let client = Command::new(python)
        .arg(&script)
        .args([vision.to_string(), commands.to_string()])
        .output()
        .unwrap_or_else(|e| panic!("{python}: {e}"));
    (server, client)
}

/// The Python with rSoccer, or `None` after saying the test is skipped (never under
/// `CI=true`, where a missing Python fails the test).
fn rsoccer_python() -> Option<String> {
    let Ok(python) = std::env::var("HYMAS_RSOCCER_PYTHON") else {
        let why = "HYMAS_RSOCCER_PYTHON is not set (see benches/rsoccer/run)";
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("CI=true and {why}");
        }
        eprintln!("skipped: {why}");
        return None;
    };
    Some(python)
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

#[test]
fn every_frame_of_a_two_minute_lockstep_match_has_a_ball_with_its_height_in_rsoccers_modules() {
    let Some(python) = rsoccer_python() else {
        return;
    };
    let (mut server, client) = serve_and_run(&python, "fira_match.py", 31_600, &["--minutes", "2"]);
    let served = server.0.take().unwrap().wait_with_output().unwrap();
    assert!(client.status.success(), "{}", text(&client.stderr));
    let seen: serde_json::Value = serde_json::from_slice(&client.stdout).unwrap();
    let report: serde_json::Value = serde_json::from_slice(&served.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", text(&served.stderr)));
    assert_eq!(report["steps"], 7200, "{report}");
    assert_eq!(seen["last_step"], 120_000, "{seen}");
    assert!(seen["frames"].as_u64().unwrap() >= 7200, "{seen}");
    assert!(
        (seen["min_ball_z"].as_f64().unwrap() - 0.02135).abs() < 1e-12,
        "{seen}"
    );
}
