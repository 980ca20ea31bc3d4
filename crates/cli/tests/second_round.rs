//! The second hostile round's findings, each as it was reproduced: `--events` over other
//! files, a series stored match by match on a full disk and rerun, `hymas launch` reading
//! an earlier run or missing a death, faults it cannot carry out, and a closed or full
//! standard error or output.

use crate::support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
#[cfg(feature = "net")]
use std::time::{Duration, Instant};

#[cfg(feature = "net")]
use support::one_clear_error;
use support::{hymas, text};

/// A scratch folder for one test.
fn folder(name: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("hymas-round2-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&path);
    std::fs::create_dir_all(&path).unwrap();
    path
}

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

// `agent` and `launch` are the `net` feature's.
#[cfg(feature = "net")]
#[test]
fn events_never_go_into_the_config_a_replay_or_another_kind_of_file() {
    let dir = folder("events");
    let config = dir.join("cfg.toml");
    let shown = hymas(&["config", "show"]);
    std::fs::write(&config, &shown.stdout).unwrap();
    let replay = dir.join("match.jsonl");
    let recorded = hymas(&[
        "match",
        "--seed",
        "1",
        "--minutes",
        "0.02",
        "--record",
        arg(&replay),
    ]);
    assert!(recorded.status.success(), "{}", text(&recorded.stderr));
    let notes = dir.join("notes.txt");
    std::fs::write(&notes, "my notes\n").unwrap();
    for (target, what) in [
        (&config, "is also --config"),
        (&replay, "is a replay"),
        (&notes, "a file of another kind"),
    ] {
        let before = std::fs::read(target).unwrap();
        let robot = [
            "--config",
            arg(&config),
            "agent",
            "robot",
            "--insecure",
            "--color",
            "blue",
            "--id",
            "0",
            "--seconds",
            "1",
            "--events",
            arg(target),
        ];
        let error = one_clear_error(&hymas(&robot));
        assert!(
            error.contains("--events") && error.contains(what),
            "{error}"
        );
        assert_eq!(
            std::fs::read(target).unwrap(),
            before,
            "{}",
            target.display()
        );
    }
}

/// The matches stored in `db`: (distinct seeds, rows of `matches`, rows of `shots`).
fn stored(db: &Path) -> (i64, i64, i64) {
    let connection = rusqlite::Connection::open(db).unwrap();
    let count = |sql: &str| connection.query_row(sql, [], |row| row.get(0)).unwrap();
    (
        count("SELECT COUNT(DISTINCT match_seed) FROM matches"),
        count("SELECT COUNT(*) FROM matches"),
        count("SELECT COUNT(*) FROM shots"),
    )
}

fn series_into(db: &Path, n: &str) -> std::process::Output {
    hymas(&[
        "match",
        "--series",
        n,
        "--seed",
        "1",
        "--minutes",
        "0.5",
        "--db",
        arg(db),
    ])
}

#[test]
fn a_rerun_into_the_same_database_stores_no_match_twice_and_says_so() {
    let dir = folder("rerun");
    let db = dir.join("x.db");
    let first = series_into(&db, "2");
    assert!(first.status.success(), "{}", text(&first.stderr));
    let once = stored(&db);
    assert_eq!((once.0, once.1), (2, 2));
    let again = series_into(&db, "3");
    assert!(again.status.success(), "{}", text(&again.stderr));
    let said = text(&again.stderr);
    assert!(
        said.contains("2 of 3 matches were in the store already"),
        "{said}"
    );
    let after = stored(&db);
    assert_eq!((after.0, after.1), (3, 3), "one row a match");
    assert!(after.2 > once.2, "the third match's shots were added");
    let third = series_into(&db, "3");
    assert!(third.status.success());
    assert_eq!(stored(&db), after, "a second rerun adds nothing");
}

/// A tmpfs of `kib` KiB at `dir`, unmounted when dropped.
struct SmallDisk(PathBuf);

impl SmallDisk {
    fn mount(dir: &Path, kib: u64) -> Self {
        std::fs::create_dir_all(dir).unwrap();
        let status = Command::new("mount")
            .args([
                "-t",
                "tmpfs",
                "-o",
                &format!("size={kib}k"),
                "tmpfs",
                arg(dir),
            ])
            .status()
            .expect("mount runs");
        assert!(
            status.success(),
            "this test mounts a small tmpfs and needs root"
        );
        SmallDisk(dir.to_owned())
    }

    fn grow(&self, kib: u64) {
        let status = Command::new("mount")
            .args(["-o", &format!("remount,size={kib}k"), arg(&self.0)])
            .status()
            .unwrap();
        assert!(status.success());
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn on_a_full_disk_each_match_is_stored_whole_or_not_and_a_rerun_with_space_completes_it() {
    let dir = folder("full");
    let roomy = dir.join("roomy.db");
    assert!(series_into(&roomy, "6").status.success());
    let whole = stored(&roomy);
    let size = std::fs::metadata(&roomy).unwrap().len() / 1024;
    let disk = SmallDisk::mount(&dir.join("disk"), (size / 2).max(96));
    let db = dir.join("disk").join("x.db");
    let full = series_into(&db, "6");
    let error = text(&full.stderr);
    assert_eq!(full.status.code(), Some(2), "{error}");
    assert!(error.contains("full disk"), "{error}");
    assert!(!error.contains("nothing was written"), "{error}");
    let (seeds, rows, _) = stored(&db);
    assert!(rows < 6, "the disk was meant to fill: {error}");
    assert_eq!(seeds, rows);
    if rows > 0 {
        assert!(
            error.contains(&format!("matches 1..{rows} of 6 stored")),
            "{error}"
        );
        let connection = rusqlite::Connection::open(&db).unwrap();
        let sides: i64 = connection
            .query_row(
                "SELECT COUNT(DISTINCT side) FROM shots WHERE match_seed = 1",
                [],
                |row| row.get(0),
            )
            .unwrap();
        assert_eq!(sides, 2, "a stored match has both sides' shots");
    } else {
        assert!(
            error.contains("none of the 6 matches was stored"),
            "{error}"
        );
    }
    disk.grow(size * 4);
    let rerun = series_into(&db, "6");
    assert!(rerun.status.success(), "{}", text(&rerun.stderr));
    assert_eq!(
        stored(&db),
        whole,
        "every match stored once, as on a roomy disk"
    );
}

// `agent` and `launch` are the `net` feature's.
#[cfg(feature = "net")]
#[test]
fn launch_refuses_an_earlier_runs_folder_and_faults_it_cannot_carry_out() {
    let dir = folder("launch");
    std::fs::write(dir.join("blue-r1.jsonl"), "{}\n").unwrap();
    let error = one_clear_error(&hymas(&["launch", "--seconds", "6", "--keep", arg(&dir)]));
    assert!(
        error.contains("--keep") && error.contains("blue-r1.jsonl"),
        "{error}"
    );
    let kill =
        |fault: &str| one_clear_error(&hymas(&["launch", "--seconds", "6", "--kill", fault]));
    let error = kill("yellow:1@2s");
    assert!(
        error.contains("--kill yellow:1@2s") && error.contains("simple"),
        "{error}"
    );
    let error = kill("blue:0@30s");
    assert!(
        error.contains("after the end of the launch, at 6 s"),
        "{error}"
    );
    let error = kill("blue:7@1s");
    assert!(error.contains("robots 0 to 2"), "{error}");
}

// `agent` and `launch` are the `net` feature's.
#[cfg(feature = "net")]
#[test]
fn launch_ends_at_once_naming_a_process_killed_by_a_signal_it_did_not_send() {
    let dir = folder("world").join("run");
    let launch = Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(["launch", "--seconds", "60", "--keep", arg(&dir)])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let world = loop {
        let list = std::fs::read_to_string(dir.join("processes.txt")).unwrap_or_default();
        if let Some(line) = list.lines().find(|l| l.ends_with(" world")) {
            break line.split(' ').next().unwrap().parse::<i32>().unwrap();
        }
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "no world started"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    std::thread::sleep(Duration::from_secs(2));
    let killed = Instant::now();
    nix::sys::signal::kill(nix::unistd::Pid::from_raw(world), nix::sys::signal::SIGKILL).unwrap();
    let output = launch.wait_with_output().unwrap();
    let error = text(&output.stderr);
    assert!(
        killed.elapsed() < Duration::from_secs(15),
        "the launch played on: {error}"
    );
    assert_eq!(output.status.code(), Some(2), "{error}");
    assert!(
        error.contains("world") && error.contains("SIGKILL"),
        "{error}"
    );
}

/// Runs `hymas args` with standard error (or output) sent to /dev/full.
fn into_full(args: &[&str], stdout: bool) -> std::process::Output {
    let full = || Stdio::from(std::fs::File::create("/dev/full").unwrap());
    let mut command = Command::new(env!("CARGO_BIN_EXE_hymas"));
    command.args(args);
    if stdout {
        command.stdout(full()).stderr(Stdio::piped());
    } else {
        command.stdout(Stdio::piped()).stderr(full());
    }
    command.output().unwrap()
}

#[test]
fn a_full_standard_error_or_output_is_an_exit_code_never_a_panic() {
    let dir = folder("devfull");
    let replay = dir.join("x.jsonl");
    let quick = [
        "match",
        "--seed",
        "1",
        "--minutes",
        "0.05",
        "--record",
        arg(&replay),
    ];
    for (args, stdout, code) in [
        (&quick[..], false, 0),
        (
            &[
                "match",
                "--seed",
                "1",
                "--minutes",
                "0.05",
                "--blue",
                "robots",
            ][..],
            false,
            2,
        ),
        (&["config", "show"][..], true, 2),
        (
            &["match", "--seed", "1", "--minutes", "0.02", "--json"][..],
            true,
            2,
        ),
    ] {
        let _ = std::fs::remove_file(&replay);
        let output = into_full(args, stdout);
        assert_eq!(
            output.status.code(),
            Some(code),
            "{args:?}: {}",
            text(&output.stderr)
        );
    }
}

#[test]
fn sim_serve_blames_the_unicast_address_it_cannot_send_to() {
    let output = hymas(&[
        "sim",
        "serve",
        "--minutes",
        "0.01",
        "--vision",
        "224.0.0.1:29510",
        "--commands",
        "127.0.0.1:29511",
        "--referee-addr",
        "224.5.23.2:29512",
        "--placements-addr",
        "224.5.23.2:29513",
        "--vision-unicast",
        "255.255.255.255:9999",
    ]);
    let error = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{error}");
    assert!(
        error.contains("--vision-unicast") && error.contains("255.255.255.255"),
        "{error}"
    );
    assert!(!error.contains("ip link set lo multicast on"), "{error}");
}

// `agent` and `launch` are the `net` feature's.
#[cfg(feature = "net")]
#[test]
fn an_endpoint_that_is_no_address_is_refused_before_the_process_runs() {
    for endpoint in ["tcp/256.1.1.1:7447", "tcp/a b:7447"] {
        let error = one_clear_error(&hymas(&[
            "agent",
            "robot",
            "--insecure",
            "--color",
            "blue",
            "--id",
            "0",
            "--seconds",
            "1",
            "--connect",
            endpoint,
        ]));
        assert!(error.contains(endpoint), "{error}");
    }
}

#[test]
fn sim_serve_on_a_full_disk_serves_to_the_end_then_names_the_partial_replay() {
    let dir = folder("serve-full");
    let disk = SmallDisk::mount(&dir.join("disk"), 128);
    let replay = dir.join("disk").join("league.jsonl");
    let output = hymas(&[
        "sim",
        "serve",
        "--minutes",
        "0.5",
        "--speed",
        "200",
        "--vision",
        "224.0.0.1:29520",
        "--commands",
        "127.0.0.1:29521",
        "--referee-addr",
        "224.5.23.2:29522",
        "--placements-addr",
        "224.5.23.2:29523",
        "--record",
        arg(&replay),
    ]);
    let error = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{error}");
    assert!(
        error.contains("league.jsonl.partial") && error.contains("served to its end"),
        "{error}"
    );
    let said = text(&output.stdout);
    assert!(
        said.contains(" steps (30.0 s simulated"),
        "served to the end: {said}"
    );
    let partial = std::fs::read_to_string(dir.join("disk").join("league.jsonl.partial")).unwrap();
    assert!(
        partial.lines().count() > 10,
        "the frames before the disk filled are kept"
    );
    assert!(!replay.exists());
    drop(disk);
}
