//! A 1 GiB replay opens and plays with the server under 200 MB resident: the file is indexed,
//! not read into memory. Alone in its test binary, so the peak resident size measured is
//! this test's (the server runs in this process).

mod support;

use std::time::{Duration, Instant};

use hymas_sim::SimConfig;
use hymas_viewer::{ReplayLimits, Viewer};

const GIB: u64 = 1 << 30;
const MAX_RESIDENT_KB: u64 = 200 * 1000;

/// A line of /proc/self/status, in kB.
fn status_kb(field: &str) -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status
        .lines()
        .find(|line| line.starts_with(field))
        .unwrap_or_else(|| panic!("no {field} in /proc/self/status"));
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_one_gib_replay_opens_with_the_server_under_200_mb_resident() {
    let scratch = support::Scratch::new("large");
    let path = scratch.0.join("large.jsonl");
    let frames = support::write_replay(&path, 0, GIB, 5000);
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size >= GIB);
    let viewer = Viewer::new(SimConfig::default(), None)
        .unwrap()
        .with_replays(ReplayLimits {
            root: scratch.0.clone(),
            // This measures memory; the time limit is for hostile files, and a test
            // build on a busy machine reads more slowly than a release one.
            time_limit: Duration::from_secs(300),
            ..ReplayLimits::default()
        })
        .unwrap();
    let server = support::start(viewer).await;

    let started = Instant::now();
    let opened = server.json("GET", "/api/replay?path=large.jsonl", "").await;
    let took = started.elapsed();
    assert_eq!(opened["frame_count"].as_u64(), Some(frames as u64));
    assert_eq!(
        opened["events"].as_array().unwrap().len(),
        frames.div_ceil(5000)
    );
    let id = opened["id"].as_u64().unwrap();
    for from in [0, frames / 2, frames - 600] {
        let page = server
            .json(
                "GET",
                &format!("/api/replay/{id}/frames?from={from}&count=600"),
                "",
            )
            .await;
        let steps: Vec<u64> = page["frames"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["state"]["step"].as_u64().unwrap())
            .collect();
        let expected: Vec<u64> = (from as u64 + 1..=from as u64 + 600).collect();
        assert_eq!(steps, expected);
    }
    let peak = status_kb("VmHWM:");
    eprintln!(
        "{size} bytes, {frames} frames: opened in {:.1} s, peak resident {} MB",
        took.as_secs_f64(),
        peak / 1000
    );
    assert!(
        peak < MAX_RESIDENT_KB,
        "peak resident {peak} kB, more than {MAX_RESIDENT_KB} kB"
    );
}
