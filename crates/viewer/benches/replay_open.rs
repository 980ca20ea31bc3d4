//! Opening a large replay: the server's way (indexed, frames streamed by range) against
//! reading the whole replay into memory and sending it as one scene (what the viewer did
//! before). Each run is its own process, so each peak resident size is that run's alone.
//! Run: `cargo bench -p hymas-viewer --bench replay_open`.

#[path = "../tests/support/mod.rs"]
mod support;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use hymas_sim::{Replay, SimConfig};
use hymas_viewer::{ReplayLimits, Scene, Viewer};

const MIB: u64 = 1 << 20;
const RUNS: usize = 5;

fn peak_resident_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmHWM:"))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|kb| kb.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1000.0)
}

/// One run in this process: prints `open_s page_s peak_mb`.
fn child(way: &str, path: &Path) {
    let (open, page) = match way {
        "indexed" => indexed(path),
        "direct" => {
            // The index alone, no server: what the page's request costs beyond HTTP.
            let started = Instant::now();
            let index = hymas_sim::ReplayIndex::build(
                std::fs::File::open(path).unwrap(),
                &Default::default(),
            )
            .unwrap();
            let open = started.elapsed();
            let started = Instant::now();
            let mut file = std::fs::File::open(path).unwrap();
            let frames = index.read_frames(&mut file, 0, 600, u64::MAX).unwrap();
            let parsed = started.elapsed();
            let body = serde_json::to_vec(&frames).unwrap();
            eprintln!(
                "parse {:?} serialize {:?}",
                parsed,
                started.elapsed() - parsed
            );
            assert!(!body.is_empty());
            (open, started.elapsed())
        }
        "whole" => {
            let started = Instant::now();
            let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
            let scene: Scene = Replay::read(file).unwrap().into();
            let body = serde_json::to_vec(&scene).unwrap();
            assert!(!body.is_empty());
            (started.elapsed(), Duration::ZERO)
        }
        other => panic!("no way {other}"),
    };
    println!(
        "{} {} {}",
        open.as_secs_f64(),
        page.as_secs_f64(),
        peak_resident_mb()
    );
}

/// Through the server over HTTP, from a plain blocking client as curl would: the open,
/// then the first page of 600 frames.
fn indexed(path: &Path) -> (Duration, Duration) {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    let viewer = Viewer::new(SimConfig::default(), None)
        .unwrap()
        .with_replays(ReplayLimits {
            root: path.parent().unwrap().to_owned(),
            time_limit: Duration::from_secs(600),
            ..ReplayLimits::default()
        })
        .unwrap();
    let token = viewer.token().to_owned();
    let listener = runtime.block_on(hymas_viewer::bind(0)).unwrap();
    let port = listener.local_addr().unwrap().port();
    runtime.spawn(viewer.serve(listener));
    let get = |path: &str| -> String {
        use std::io::{Read, Write};
        let mut stream = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
        write!(
            stream,
            "GET {path} HTTP/1.1\r\nHost: localhost:{port}\r\nX-Hymas-Token: {token}\r\n\
             Connection: close\r\n\r\n"
        )
        .unwrap();
        let mut answer = Vec::new();
        stream.read_to_end(&mut answer).unwrap();
        let answer = String::from_utf8(answer).unwrap();
        assert!(
            answer.starts_with("HTTP/1.1 200"),
            "{}",
            &answer[..200.min(answer.len())]
        );
        answer
    };
    let name = path.file_name().unwrap().to_str().unwrap();
    let started = Instant::now();
    let opened = get(&format!("/api/replay?path={name}"));
    let open = started.elapsed();
    let id: u64 = opened
        .split("\"id\":")
        .nth(1)
        .and_then(|rest| rest.split(',').next())
        .and_then(|id| id.parse().ok())
        .unwrap();
    let started = Instant::now();
    get(&format!("/api/replay/{id}/frames?from=0&count=600"));
    (open, started.elapsed())
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    let mut args = std::env::args().skip(1).filter(|a| a != "--bench");
    if let (Some(way), Some(path)) = (args.next(), args.next())
        && ["indexed", "direct", "whole"].contains(&way.as_str())
    {
        child(&way, Path::new(&path));
        return;
    }
    let folder = support::Scratch::new("bench-replay-open");
    println!(
        "5v5 chase frames; {RUNS} runs each, every run its own process; medians\n\
         whole: read into memory and serialised as one scene (the viewer before the index)\n\
         indexed: through the server over HTTP (open, then the first 600 frames)\n\
         direct: the index alone, no server (build, then read and serialise 600 frames)"
    );
    println!("way      size      open s   page ms   peak resident MB");
    for (size_mib, ways) in [
        (100, &["whole", "indexed"][..]),
        (1024, &["indexed", "direct"][..]),
    ] {
        let path = folder.0.join(format!("replay-{size_mib}MiB.jsonl"));
        support::write_replay(&path, 0, size_mib * MIB, 5000);
        // Read once so every run finds it in the page cache.
        std::fs::read(&path).map(drop).unwrap();
        for way in ways {
            let mut runs = Vec::new();
            for _ in 0..RUNS {
                let output = Command::new(std::env::current_exe().unwrap())
                    .args([way, path.to_str().unwrap()])
                    .output()
                    .unwrap();
                assert!(
                    output.status.success(),
                    "{}",
                    String::from_utf8_lossy(&output.stderr)
                );
                let text = String::from_utf8(output.stdout).unwrap();
                let values: Vec<f64> = text
                    .split_whitespace()
                    .map(|v| v.parse().unwrap())
                    .collect();
                runs.push(values);
            }
            let column = |k: usize| median(runs.iter().map(|r| r[k]).collect());
            let page = if *way == "whole" {
                "-".to_owned()
            } else {
                format!("{:.1}", column(1) * 1000.0)
            };
            println!(
                "{way:<8} {:>5} MiB {:>8.2} {page:>9} {:>18.0}",
                size_mib,
                column(0),
                column(2)
            );
        }
        std::fs::remove_file(&path).unwrap();
    }
}
