//! `hymas sweep slurm` on a real Slurm cluster of two nodes on this machine (`.ci/run`
//! starts it with `tools/slurm-cluster` and exports `SLURM_CONF`): a series split into a job
//! array prints the bytes one machine prints, with parts on both nodes, and a part
//! cancelled while it runs is submitted again.

use crate::support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use support::{hymas, one_clear_error, succeeded, text};

fn folder(name: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("hymas-slurm-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&path);
    std::fs::create_dir_all(&path).unwrap();
    path
}

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Whether a cluster is there to test on: under CI it must be.
fn cluster() -> bool {
    let there = std::env::var_os("SLURM_CONF").is_some_and(|conf| Path::new(&conf).exists());
    if !there {
        assert!(
            std::env::var("CI").map_or(true, |ci| ci != "true"),
            "CI=true but no Slurm cluster (SLURM_CONF): .ci/run starts one with tools/slurm-cluster"
        );
        eprintln!("skipped: no Slurm cluster (tools/slurm-cluster start DIR, export SLURM_CONF)");
    }
    there
}

/// The nodes the parts of a run in `dir` say they ran on.
fn nodes(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir.join("logs")).unwrap() {
        let log = std::fs::read_to_string(entry.unwrap().path()).unwrap();
        for line in log.lines() {
            if let Some(node) = line.split(" on node ").nth(1) {
                found.push(node.trim().to_owned());
            }
        }
    }
    found.sort();
    found.dedup();
    found
}

/// The first array task of a sweep the queue shows running, as `JOB_TASK`.
fn a_running_part() -> String {
    let started = Instant::now();
    loop {
        let queue = Command::new("squeue")
            .args(["-h", "-r", "-o", "%i %T %j"])
            .output()
            .unwrap();
        let queue = text(&queue.stdout);
        let found = queue
            .lines()
            .find(|l| l.contains(" RUNNING hymas-sweep"))
            .map(|l| l.split(' ').next().unwrap().to_owned());
        if let Some(task) = found {
            return task;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no part ran: {queue}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_series_on_the_cluster_is_the_one_machine_series_even_with_a_part_cancelled() {
    if !cluster() {
        return;
    }
    let dir = folder("series");
    let run = dir.join("run");
    let output = hymas(&[
        "sweep",
        "slurm",
        "--parts",
        "4",
        "--poll",
        "0.2",
        "--folder",
        arg(&run),
        "--",
        "match",
        "--series",
        "40",
        "--seed",
        "7",
        "--json",
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let one = succeeded(&["match", "--series", "40", "--seed", "7", "--json"]);
    assert_eq!(text(&output.stdout), text(&one));
    assert_eq!(nodes(&run), ["n1", "n2"], "parts ran on both nodes");

    // A part cancelled while it runs is submitted again, and the merge does not change.
    let run = dir.join("cancelled");
    let sweep = Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args([
            "sweep",
            "slurm",
            "--parts",
            "4",
            "--poll",
            "0.2",
            "--folder",
            arg(&run),
            "--",
            "match",
            "--series",
            "8",
            "--seed",
            "7",
            "--json",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let running = a_running_part();
    let cancelled = Command::new("scancel").arg(&running).status().unwrap();
    assert!(cancelled.success());
    let output = sweep.wait_with_output().unwrap();
    let stderr = text(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(
        stderr.contains("left the queue without its file"),
        "{running}: {stderr}"
    );
    let one = hymas(&["match", "--series", "8", "--seed", "7", "--json"]);
    assert_eq!(text(&output.stdout), text(&one.stdout));
    // The merge of the run's folder afterwards prints the same.
    let merged = hymas(&["merge", arg(&run.join("parts")), "--json"]);
    assert_eq!(text(&merged.stdout), text(&one.stdout));

    the_experiment_over_seeds_on_the_cluster(&dir);
    a_grid_of_learning_series_on_the_cluster(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The shooting experiment over seeds on the cluster: the one machine's report and figures.
fn the_experiment_over_seeds_on_the_cluster(dir: &Path) {
    // The shooting experiment over seeds: the one machine's report, store and figures.
    let run = dir.join("seeds");
    let experiment = [
        "shoot",
        "reproduce",
        "--seeds",
        "1-3,5",
        "--collect-trials",
        "200",
        "--eval-trials",
        "40",
        "--json",
    ];
    let (ours, theirs) = (dir.join("ours.db"), dir.join("theirs.db"));
    let (drawn, one_drawn) = (dir.join("ours"), dir.join("theirs"));
    let mut args = vec![
        "sweep",
        "slurm",
        "--parts",
        "4",
        "--poll",
        "0.2",
        "--folder",
        arg(&run),
    ];
    args.push("--");
    args.extend(experiment);
    args.extend(["--db", arg(&ours), "--figures", arg(&drawn)]);
    let output = hymas(&args);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let mut args = experiment.to_vec();
    args.extend(["--db", arg(&theirs), "--figures", arg(&one_drawn)]);
    let one = hymas(&args);
    assert!(one.status.success(), "{}", text(&one.stderr));
    assert_eq!(text(&output.stdout), text(&one.stdout));
    assert_eq!(
        std::fs::read(drawn.join("seed-3/policies.svg")).unwrap(),
        std::fs::read(one_drawn.join("seed-3/policies.svg")).unwrap()
    );
}

/// A grid of learning series on the cluster, a part a cell: the one machine's rows.
fn a_grid_of_learning_series_on_the_cluster(dir: &Path) {
    let grid = dir.join("learn.toml");
    std::fs::write(
        &grid,
        "matches = 3\nminutes = 0.3\nlearn = true\n[settings]\n\
         \"team.learning.retrain_every\" = [10, 50]\n",
    )
    .unwrap();
    let run = dir.join("grid");
    let output = hymas(&[
        "sweep",
        "slurm",
        "--parts",
        "2",
        "--poll",
        "0.2",
        "--folder",
        arg(&run),
        "--",
        "sweep",
        "run",
        "--grid",
        arg(&grid),
        "--json",
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let one = hymas(&["sweep", "run", "--grid", arg(&grid), "--json"]);
    assert!(one.status.success(), "{}", text(&one.stderr));
    assert_eq!(text(&output.stdout), text(&one.stdout));
    assert!(text(&one.stdout).contains("\"learning\""));
}

#[test]
fn a_dry_run_writes_the_script_and_what_cannot_be_split_is_refused() {
    let dir = folder("dry");
    let run = dir.join("run");
    let output = hymas(&[
        "sweep",
        "slurm",
        "--dry-run",
        "--parts",
        "3",
        "--partition",
        "long",
        "--time",
        "30:00",
        "--folder",
        arg(&run),
        "--",
        "match",
        "--series",
        "9",
        "--figure",
        "f.svg",
        "--json",
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let script = text(&output.stdout);
    assert_eq!(
        std::fs::read_to_string(run.join("job.sbatch")).unwrap(),
        script
    );
    for line in [
        "#SBATCH --array=1-3",
        "#SBATCH --partition=long",
        "#SBATCH --time=30:00",
        "--part \"$SLURM_ARRAY_TASK_ID/3\"",
    ] {
        assert!(script.contains(line), "{line}: {script}");
    }
    // The merge's outputs are not the parts'.
    assert!(
        !script.contains("--figure") && !script.contains("--json"),
        "{script}"
    );
    let refusals: [(&[&str], &str); 4] = [
        (
            &["match", "--series", "4", "--learn"],
            "a learning series cannot be split",
        ),
        (&["match"], "add --series N"),
        (&["match", "--series", "2"], "split into at most 2 parts"),
        (
            &["match", "--series", "4", "--no-such-flag"],
            "the command after --",
        ),
    ];
    for (command, says) in refusals {
        let mut args = vec![
            "sweep",
            "slurm",
            "--dry-run",
            "--folder",
            arg(&run),
            "--parts",
            "3",
        ];
        args.push("--");
        args.extend(command);
        let error = one_clear_error(&hymas(&args));
        assert!(error.contains(says), "{command:?}: {error}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
