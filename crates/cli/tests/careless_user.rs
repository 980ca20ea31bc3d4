//! hymas as a careless user drives it: outputs pointed at the database or at an input,
//! matches killed mid-recording, outputs that cannot be written, settings at the edges.
//! Nothing already stored is lost, and each mistake is one clear error before any work.

use crate::support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use support::{hymas, text};

/// A scratch folder for one test.
fn folder(name: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("hymas-careless-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&path);
    std::fs::create_dir_all(&path).unwrap();
    path
}

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The error of a run that must fail cleanly, before any work.
fn refused(args: &[&str]) -> String {
    let output = hymas(args);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// `hymas args` running, its output piped to this test or dropped.
fn start(args: &[&str], piped: bool) -> std::process::Child {
    let output = || if piped { Stdio::piped() } else { Stdio::null() };
    Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(args)
        .stdout(output())
        .stderr(output())
        .spawn()
        .unwrap()
}

/// A database with one small collection.
fn collected(dir: &Path) -> PathBuf {
    let db = dir.join("hymas.db");
    let output = hymas(&["shoot", "collect", "--trials", "20", "--db", arg(&db)]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    db
}

#[test]
fn an_output_over_the_database_or_an_input_is_refused_and_nothing_is_lost() {
    let dir = folder("clobber");
    let db = collected(&dir);
    let stored = std::fs::read(&db).unwrap();

    let error = refused(&[
        "shoot",
        "train",
        "--policy",
        "rbf-paper",
        "--out",
        arg(&db),
        "--db",
        arg(&db),
    ]);
    assert!(error.contains("is also the database (--db)"), "{error}");
    let error = refused(&["match", "--minutes", "0.05", "--record", arg(&db)]);
    assert!(
        error.contains("is a SQLite database, not a replay"),
        "{error}"
    );
    assert_eq!(
        std::fs::read(&db).unwrap(),
        stored,
        "the database is untouched"
    );

    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_rbf_output_over_its_data_or_another_kind_is_refused_unless_forced() {
    let dir = folder("rbf-clobber");
    let data = dir.join("data.csv");
    let rows: String = (0..30).map(|k| format!("{k},{}\n", k * 2)).collect();
    std::fs::write(&data, format!("x,y\n{rows}")).unwrap();
    let model = dir.join("model.json");
    let fit = hymas(&[
        "rbf",
        "fit",
        "--data",
        arg(&data),
        "--inputs",
        "x",
        "--outputs",
        "y",
        "--centres",
        "5",
        "--out",
        arg(&model),
    ]);
    assert!(fit.status.success(), "{}", text(&fit.stderr));
    let error = refused(&[
        "rbf",
        "predict",
        "--model",
        arg(&model),
        "--data",
        arg(&data),
        "--out",
        arg(&data),
    ]);
    assert!(error.contains("is also --data"), "{error}");
    assert!(
        std::fs::read_to_string(&data)
            .unwrap()
            .starts_with("x,y\n0,0\n")
    );
    let figure = dir.join("figure.svg");
    std::fs::write(&figure, "<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>").unwrap();
    let error = refused(&[
        "rbf",
        "fit",
        "--data",
        arg(&data),
        "--inputs",
        "x",
        "--outputs",
        "y",
        "--out",
        arg(&figure),
    ]);
    assert!(error.contains("is an SVG figure, not a model"), "{error}");

    // --force is the user saying so.
    let forced = hymas(&[
        "rbf",
        "predict",
        "--model",
        arg(&model),
        "--data",
        arg(&data),
        "--out",
        arg(&figure),
        "--force",
    ]);
    assert!(forced.status.success(), "{}", text(&forced.stderr));
    assert!(std::fs::read_to_string(&figure).unwrap().starts_with("y\n"));
    let again = hymas(&[
        "rbf",
        "predict",
        "--model",
        arg(&model),
        "--data",
        arg(&data),
        "--out",
        arg(&figure),
    ]);
    assert!(
        again.status.success(),
        "its own kind of file is replaced: {}",
        text(&again.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn commands_that_only_read_a_database_never_make_one() {
    let dir = folder("read-only");
    let missing = dir.join("missing.db");
    let error = refused(&[
        "shoot",
        "train",
        "--policy",
        "rbf-paper",
        "--out",
        arg(&dir.join("m.json")),
        "--db",
        arg(&missing),
    ]);
    assert!(error.contains("no such database"), "{error}");
    let error = refused(&[
        "shoot",
        "show",
        "--experiment",
        "1",
        "--trial",
        "0",
        "--db",
        arg(&missing),
    ]);
    assert!(error.contains("no such database"), "{error}");
    assert!(!missing.exists(), "no empty database left behind");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_output_is_refused_before_any_work() {
    let dir = folder("unwritable");
    let db = dir.join("hymas.db");
    let blocked = dir.join("a-file");
    std::fs::write(&blocked, "not a folder").unwrap();
    let started = Instant::now();
    let error = refused(&[
        "shoot",
        "reproduce",
        "--figures",
        arg(&blocked.join("figures")),
        "--db",
        arg(&db),
    ]);
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "refused before the work"
    );
    assert!(error.contains("--figures"), "{error}");
    assert!(!db.exists(), "no experiment was run or stored");
    let error = refused(&[
        "match",
        "--record",
        arg(&dir.join("no/such/folder/r.jsonl")),
    ]);
    assert!(
        error.contains("--record") && error.contains("cannot write in"),
        "{error}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_match_killed_while_recording_leaves_a_partial_replay_of_whole_frames() {
    let dir = folder("killed");
    let replay = dir.join("match.jsonl");
    let mut child = start(
        &["match", "--minutes", "5", "--record", arg(&replay)],
        false,
    );
    let partial = dir.join("match.jsonl.partial");
    // Flushed every second: whole frames are on disk while it plays.
    let started = Instant::now();
    while std::fs::metadata(&partial).map_or(0, |m| m.len()) < 100_000 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the recording grows"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !replay.exists(),
        "the replay is renamed into place only at the end"
    );
    let file = std::io::BufReader::new(std::fs::File::open(&partial).unwrap());
    let (read, _warning) = hymas_sim::Replay::read_with_warning(file).unwrap();
    assert!(read.frames.len() > 10, "{} frames", read.frames.len());
    for (k, frame) in read.frames.iter().enumerate() {
        assert_eq!(frame.state.step, k as u64 + 1);
    }

    let done = hymas(&["match", "--minutes", "0.02", "--record", arg(&replay)]);
    assert!(done.status.success(), "{}", text(&done.stderr));
    assert!(replay.exists() && !partial.exists(), "renamed at the end");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn settings_at_the_edges_are_taken_or_refused_naming_what_is_wrong() {
    let dir = folder("edges");
    let eight = hymas(&["match", "--team-size", "8", "--minutes", "0.01", "--json"]);
    assert!(
        eight.status.success(),
        "team size 8: {}",
        text(&eight.stderr)
    );

    let partial = dir.join("partial.toml");
    std::fs::write(&partial, "[sim.middle]\nteam_size = 4\n").unwrap();
    let four = hymas(&["--config", arg(&partial), "match", "--minutes", "0.01"]);
    assert!(
        four.status.success(),
        "a partial section: {}",
        text(&four.stderr)
    );
    let shown = text(&hymas(&["--config", arg(&partial), "config", "show"]).stdout);
    let middle = shown.split("[sim.middle]").nth(1).unwrap();
    assert!(middle.trim_start().starts_with("team_size = 4"), "{shown}");
    assert!(middle.contains("length = 2.2"), "the rest kept: {shown}");

    let bonus = dir.join("bonus.toml");
    std::fs::write(&bonus, "[team]\nswitching_bonus = 1e308\n").unwrap();
    let error = refused(&["--config", arg(&bonus), "match", "--minutes", "0.01"]);
    assert!(
        error.contains("bonus.toml") && error.contains("team.switching_bonus"),
        "{error}"
    );
    // `agent` is the `net` feature's; without it the same config fails at the command.
    #[cfg(feature = "net")]
    {
        let timeout = dir.join("timeout.toml");
        std::fs::write(&timeout, "[team]\nheartbeat_timeout = 0\n").unwrap();
        let error = refused(&[
            "--config",
            arg(&timeout),
            "agent",
            "master",
            "--insecure",
            "--color",
            "blue",
        ]);
        assert!(
            error.contains("timeout.toml") && error.contains("team.heartbeat_timeout"),
            "{error}"
        );
    }

    let error = refused(&["match", "--seed", "18446744073709551615"]);
    assert!(error.contains("largest seed"), "{error}");
    let error = refused(&[
        "match",
        "--seed",
        "9223372036854775807",
        "--series",
        "2",
        "--minutes",
        "0.01",
    ]);
    assert!(error.contains("--series 2"), "{error}");
    let error = refused(&["shoot", "collect", "--seed", "9223372036854775808"]);
    assert!(error.contains("largest seed"), "{error}");

    let error = refused(&["match", "--minutes", "0.1", "--fail", "blue:1@10m"]);
    assert!(
        error.contains("--fail") && error.contains("after the end"),
        "{error}"
    );
    let error = refused(&["match", "--minutes", "0.1", "--join", "yellow@7s"]);
    assert!(
        error.contains("--join") && error.contains("after the end"),
        "{error}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn output_into_a_closed_pipe_ends_quietly() {
    let dir = folder("pipe");
    let db = collected(&dir);
    let mut child = start(
        &[
            "shoot",
            "show",
            "--experiment",
            "1",
            "--trial",
            "0",
            "--db",
            arg(&db),
        ],
        true,
    );
    // The reader goes away at once, as `| head -0` would.
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = text(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Sends Ctrl-C's signal to `child`, waits for it (at most 60 s) and returns what it printed.
/// Its pipes are read meanwhile: a report larger than a pipe holds would otherwise block
/// the child on its write, and it would never end.
fn interrupted(mut child: std::process::Child) -> std::process::Output {
    let drain = |pipe: Option<Box<dyn std::io::Read + Send>>| {
        std::thread::spawn(move || {
            let mut out = Vec::new();
            if let Some(mut pipe) = pipe {
                std::io::Read::read_to_end(&mut pipe, &mut out).unwrap();
            }
            out
        })
    };
    let stdout = drain(child.stdout.take().map(|p| Box::new(p) as _));
    let stderr = drain(child.stderr.take().map(|p| Box::new(p) as _));
    let status = interrupt(&mut child);
    std::process::Output {
        status,
        stdout: stdout.join().unwrap(),
        stderr: stderr.join().unwrap(),
    }
}

/// Sends Ctrl-C's signal to `child` and waits for it, at most 60 s.
fn interrupt(child: &mut std::process::Child) -> std::process::ExitStatus {
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        assert!(started.elapsed() < Duration::from_secs(60), "it stops");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn ctrl_c_stops_after_the_trial_under_way_keeping_whole_experiments() {
    let dir = folder("ctrl-c");
    let db = dir.join("hymas.db");
    let child = start(
        &[
            "shoot",
            "reproduce",
            "--json",
            "--collect-trials",
            "60",
            "--eval-trials",
            "10000000",
            "--db",
            arg(&db),
            "--figures",
            arg(&dir.join("figures")),
        ],
        true,
    );
    // Once the collection is stored, a model trains from it.
    let model = dir.join("model.json");
    let train = || {
        let args = [
            "shoot",
            "train",
            "--policy",
            "rbf-paper",
            "--out",
            arg(&model),
        ];
        hymas(&[&args[..], &["--db", arg(&db)]].concat())
    };
    let started = Instant::now();
    while !train().status.success() {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the collection is stored"
        );
        std::thread::sleep(Duration::from_millis(300));
    }
    let output = interrupted(child);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("the one under way was not"), "{stderr}");
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["interrupted"], true);
    assert!(train().status.success(), "the finished collection is kept");

    // A collection stopped half way stores nothing.
    let half = dir.join("half.db");
    let mut child = start(
        &[
            "shoot",
            "collect",
            "--trials",
            "10000000",
            "--db",
            arg(&half),
        ],
        false,
    );
    std::thread::sleep(Duration::from_secs(2));
    assert_eq!(interrupt(&mut child).code(), Some(130));
    let error = refused(&[
        "shoot",
        "train",
        "--policy",
        "rbf-paper",
        "--out",
        arg(&model),
        "--force",
        "--db",
        arg(&half),
    ]);
    assert!(error.contains("holds no collection"), "{error}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ctrl_c_ends_a_series_with_the_matches_played() {
    let child = start(
        &["match", "--series", "10000", "--minutes", "0.05", "--json"],
        true,
    );
    std::thread::sleep(Duration::from_secs(3));
    let output = interrupted(child);
    assert_eq!(output.status.code(), Some(130), "{}", text(&output.stderr));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["interrupted"], true, "{report}");
    let played = report["matches"].as_u64().unwrap();
    assert!(played < 10000, "{played}");
}

#[test]
fn ctrl_c_stops_a_learning_series_and_the_frozen_arms_beside_it() {
    let dir = folder("ctrl-c-learn");
    let figure = dir.join("learning.svg");
    let child = start(
        &[
            "match",
            "--series",
            "10000",
            "--minutes",
            "0.05",
            "--learn",
            "--learning-figure",
            arg(&figure),
            "--json",
        ],
        true,
    );
    std::thread::sleep(Duration::from_secs(3));
    let output = interrupted(child);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("beside the learner"), "{stderr}");
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["interrupted"], true, "{report}");
    // An empty comparison is left out of the JSON.
    assert!(report.get("comparison").is_none(), "{report}");
    assert!(!figure.exists(), "no figure of a cut series");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_over_the_config_file_is_refused() {
    let dir = folder("config-clobber");
    let config = dir.join("hymas.toml");
    let settings = "[team]\nswitching_bonus = 0.5\n";
    std::fs::write(&config, settings).unwrap();
    let data = dir.join("data.csv");
    std::fs::write(&data, "x,y\n0,0\n1,2\n2,4\n3,6\n").unwrap();
    let record = ["match", "--minutes", "0.01", "--record", arg(&config)];
    let fit = [
        "rbf",
        "fit",
        "--data",
        arg(&data),
        "--inputs",
        "x",
        "--outputs",
        "y",
        "--centres",
        "2",
        "--out",
        arg(&config),
    ];
    for command in [&record[..], &fit[..]] {
        let error = refused(&[&["--config", arg(&config)], command].concat());
        assert!(error.contains("is also --config"), "{command:?}: {error}");
    }
    assert_eq!(std::fs::read_to_string(&config).unwrap(), settings);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ctrl_c_stops_fine_tuning_after_the_step_under_way_keeping_the_best_model() {
    let dir = folder("ctrl-c-tune");
    let data = dir.join("data.csv");
    let rows: String = (0..200)
        .map(|k| format!("{},{}\n", k as f64 * 0.015, (k as f64 * 0.015).sin()))
        .collect();
    std::fs::write(&data, format!("x,y\n{rows}")).unwrap();
    let model = dir.join("model.json");
    let child = start(
        &[
            "rbf",
            "fit",
            "--data",
            arg(&data),
            "--inputs",
            "x",
            "--outputs",
            "y",
            "--centres",
            "8",
            "--fine-tune",
            "1000000000",
            "--out",
            arg(&model),
        ],
        true,
    );
    std::thread::sleep(Duration::from_secs(3));
    let output = interrupted(child);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("fine-tuning stopped after") && stderr.contains("of 1000000001 steps"),
        "{stderr}"
    );
    let written = std::fs::read_to_string(&model).unwrap();
    let net = hymas_rbf::RbfNetwork::from_json(&written).unwrap();
    assert_eq!(net.n_centres(), 8);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ctrl_c_stops_a_calibration_between_trials() {
    let child = start(&["shoot", "calibrate", "--trials", "10000000"], true);
    std::thread::sleep(Duration::from_secs(3));
    let output = interrupted(child);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("the one under way was not"), "{stderr}");
    assert!(text(&output.stdout).contains("no step was measured"));
}
