//! Measures the viewer end to end in headless Chromium: a 5v5 match (the page's default
//! teams, hymas against simple) streamed to the page at 1x (frames per second drawn,
//! simulation-to-screen latency), at 10x (is the page still responsive?) and flat out. Run: `cargo bench -p hymas-viewer --bench viewer`.

#[path = "../tests/support/mod.rs"]
mod support;

use std::time::{Duration, Instant};

use hymas_sim::SimConfig;
use hymas_viewer::Viewer;
use serde_json::Value;

const SECONDS: f64 = 10.0;

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn numbers(value: &Value) -> Vec<f64> {
    let mut v: Vec<f64> = value
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default();
    v.sort_by(f64::total_cmp);
    v
}

async fn set_speed(browser: &support::Browser, value: &str) {
    browser
        .client
        .execute(
            &format!("const s = document.getElementById('speed'); s.value = '{value}'; s.dispatchEvent(new Event('change'));"),
            vec![],
        )
        .await
        .unwrap();
}

async fn measure(browser: &support::Browser, label: &str) {
    tokio::time::sleep(Duration::from_secs(2)).await;
    browser
        .eval("(hymasViewer.latencies = [], hymasViewer.rafGaps = [], hymasViewer.mark = {drawn: hymasViewer.framesDrawn, received: hymasViewer.framesReceived, step: hymasViewer.lastDrawn.step}, 1)")
        .await;
    let started = Instant::now();
    // Responsiveness while it runs: round trips of a script through the page's event loop.
    let mut round_trips = Vec::new();
    while started.elapsed().as_secs_f64() < SECONDS {
        let t = Instant::now();
        browser
            .eval("document.getElementById('frame-counter').textContent")
            .await;
        round_trips.push(t.elapsed().as_secs_f64() * 1000.0);
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    let wall = started.elapsed().as_secs_f64();
    let result = browser
        .eval("({drawn: hymasViewer.framesDrawn - hymasViewer.mark.drawn, received: hymasViewer.framesReceived - hymasViewer.mark.received, steps: hymasViewer.lastDrawn.step - hymasViewer.mark.step, latencies: hymasViewer.latencies, gaps: hymasViewer.rafGaps})")
        .await;
    let latencies = numbers(&result["latencies"]);
    let gaps = numbers(&result["gaps"]);
    round_trips.sort_by(f64::total_cmp);
    let steps = result["steps"].as_f64().unwrap_or(0.0);
    println!(
        "{label}: {:.1} frames/s received, {:.1} frames/s drawn, {:.1} sim steps/s ({:.1}x real time)",
        result["received"].as_f64().unwrap_or(0.0) / wall,
        result["drawn"].as_f64().unwrap_or(0.0) / wall,
        steps / wall,
        steps / wall / 60.0,
    );
    println!(
        "{label}: sim-to-screen latency ms p50 {:.1}, p95 {:.1}, p99 {:.1}, max {:.1} ({} frames)",
        percentile(&latencies, 0.5),
        percentile(&latencies, 0.95),
        percentile(&latencies, 0.99),
        latencies.last().copied().unwrap_or(f64::NAN),
        latencies.len(),
    );
    println!(
        "{label}: animation-frame gap ms p50 {:.1}, p99 {:.1}, max {:.1}; script round trip ms p50 {:.1}, max {:.1}",
        percentile(&gaps, 0.5),
        percentile(&gaps, 0.99),
        gaps.last().copied().unwrap_or(f64::NAN),
        percentile(&round_trips, 0.5),
        round_trips.last().copied().unwrap_or(f64::NAN),
    );
}

#[tokio::main(flavor = "multi_thread", worker_threads = 2)]
async fn main() {
    let Some(browser) = support::browser("bench").await else {
        return;
    };
    let address = support::start_viewer(Viewer::new(SimConfig::default(), None).unwrap()).await;
    browser.open_page(address).await;
    browser.type_into("#seed", "1").await;
    browser.click("#start").await;
    browser
        .wait_for(
            "hymasViewer.mode === 'live' && hymasViewer.framesDrawn > 10",
            10.0,
        )
        .await;
    println!(
        "5v5 hymas against simple, middle league, seed 1, control rate 60 Hz, {SECONDS} s per speed"
    );
    measure(&browser, "1x").await;
    set_speed(&browser, "10").await;
    measure(&browser, "10x").await;
    let t = Instant::now();
    browser.pause().await;
    println!(
        "10x: pause click to paused status {:.1} ms",
        t.elapsed().as_secs_f64() * 1000.0
    );
    browser.click("#resume").await;
    set_speed(&browser, "0").await;
    measure(&browser, "flat out").await;
    browser.close().await;
}
