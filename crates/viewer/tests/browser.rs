//! End to end in a real headless Chromium: the page draws what the server sends, live and
//! from replays, trials and the experiment store. Screenshots go to
//! `target/viewer-screenshots/`.

use crate::support;

use hymas_lab::experiments::ExperimentConfig;
use hymas_lab::protocol::ShootConfig;
use hymas_lab::store::Store;
use hymas_sim::{League, ReplayWriter, SimConfig};
use hymas_viewer::{ChaseMatch, LiveMatch, MatchSettings, ReplayLimits, Viewer};
use serde_json::Value;
use support::{Scratch, browser, start_viewer};

/// The replay's length: more than two of the page's chunks of 600 frames.
const FRAMES: usize = 1300;

fn settings(seed: u64) -> MatchSettings {
    MatchSettings {
        league: League::Middle,
        team_size: 5,
        seed,
        failures: "blue:3 off @0.5".into(),
        teams: "chase".into(),
    }
}

/// Checks the page's last drawn positions against a frame computed here.
fn assert_drawn_equals(drawn: &Value, frame: &hymas_sim::ReplayFrame) {
    assert_eq!(drawn["step"].as_u64(), Some(frame.state.step));
    let ball = &drawn["ball"];
    assert_eq!(
        ball[0].as_f64(),
        Some(frame.state.ball.position[0]),
        "ball x"
    );
    assert_eq!(
        ball[1].as_f64(),
        Some(frame.state.ball.position[1]),
        "ball y"
    );
    let robots = drawn["robots"].as_array().unwrap();
    assert_eq!(robots.len(), frame.state.robots.len());
    for (seen, robot) in robots.iter().zip(&frame.state.robots) {
        assert_eq!(
            seen["team"].as_str(),
            Some(robot.id.team.to_string().as_str())
        );
        assert_eq!(seen["number"].as_u64(), Some(u64::from(robot.id.number)));
        assert_eq!(seen["x"].as_f64(), Some(robot.pose.x), "{} x", robot.id);
        assert_eq!(seen["y"].as_f64(), Some(robot.pose.y), "{} y", robot.id);
        assert_eq!(
            seen["theta"].as_f64(),
            Some(robot.pose.theta),
            "{} theta",
            robot.id
        );
    }
}

/// The frame of `settings`'s chase at `step`, simulated here independently of the server.
fn chase_frame(settings: &MatchSettings, step: u64) -> hymas_sim::ReplayFrame {
    let mut game = ChaseMatch::new(&SimConfig::default(), settings).unwrap();
    loop {
        let frame = game.step().unwrap();
        if frame.state.step == step {
            return frame;
        }
    }
}

/// At 10x each drawn frame stands for 10 steps, and reset starts again.
async fn faster_then_reset_starts_a_new_match(browser: &support::Browser) {
    browser.click("#resume").await;
    browser.client.execute("const s = document.getElementById('speed'); s.value = '10'; s.dispatchEvent(new Event('change'));", vec![]).await.unwrap();
    browser
        .wait_for(
            "hymasViewer.lastReceived && hymasViewer.lastReceived.steps === 10",
            5.0,
        )
        .await;
    let started = browser
        .eval("hymasViewer.matchesStarted")
        .await
        .as_u64()
        .unwrap();
    browser.click("#reset").await;
    // The first frame of the new match is its first 10 steps (9 when the tick's budget
    // rounds down), and the page draws the new match.
    let first = browser
        .wait_for(
            &format!(
                "hymasViewer.matchesStarted === {} && hymasViewer.firstReceived \
                 && hymasViewer.lastDrawn.seq <= hymasViewer.framesReceived \
                 && hymasViewer.firstReceived",
                started + 1
            ),
            5.0,
        )
        .await;
    assert_eq!(first["seq"], 1, "{first}");
    assert!(first["step"].as_u64().unwrap() <= 10, "{first}");
}

/// Paused, one step advances exactly one frame, and its notes reach the list.
async fn paused_step_advances_one_frame(browser: &support::Browser) {
    browser.pause().await;
    tokio::time::sleep(std::time::Duration::from_millis(200)).await;
    let paused = browser
        .eval("hymasViewer.lastDrawn.step")
        .await
        .as_u64()
        .unwrap();
    browser.click("#step").await;
    browser
        .wait_for(
            &format!("hymasViewer.lastDrawn.step === {}", paused + 1),
            5.0,
        )
        .await;
    let drawn = browser.eval("hymasViewer.lastDrawn").await;
    assert_drawn_equals(&drawn, &chase_frame(&settings(4), paused + 1));
    // Lines reach the list in batches, within a quarter of a second.
    browser
        .wait_for(
            "document.getElementById('notes').textContent.includes('blue:3: fault injected')",
            5.0,
        )
        .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_live_match_draws_the_frames_the_server_sends() {
    let Some(browser) = browser("live").await else {
        return;
    };
    let address = start_viewer(Viewer::new(SimConfig::default(), None).unwrap()).await;
    browser.open_page(address).await;

    browser.type_into("#seed", "4").await;
    browser
        .eval("document.getElementById('teams').value = 'chase'")
        .await;
    browser.type_into("#failures", "blue:3 off @0.5").await;
    browser.click("#start").await;
    browser
        .wait_for(
            "hymasViewer.mode === 'live' && hymasViewer.framesDrawn > 20",
            15.0,
        )
        .await;
    let first: u64 = browser
        .eval("document.getElementById('frame-counter').textContent")
        .await
        .as_str()
        .unwrap()
        .parse()
        .unwrap();
    browser
        .wait_for(
            &format!(
                "Number(document.getElementById('frame-counter').textContent) > {}",
                first + 30
            ),
            10.0,
        )
        .await;

    // Running: whatever the page drew last is the frame the simulator made at that step.
    let drawn = browser.eval("hymasViewer.lastDrawn").await;
    let step = drawn["step"].as_u64().unwrap();
    assert_drawn_equals(&drawn, &chase_frame(&settings(4), step));
    let roles = drawn["robots"][0]["role"].as_str().unwrap().to_owned();
    assert_eq!(roles, "chaser");

    paused_step_advances_one_frame(&browser).await;

    faster_then_reset_starts_a_new_match(&browser).await;
    let path = browser.screenshot("live").await;
    assert!(std::fs::metadata(&path).unwrap().len() > 1000);

    // A bad setting comes back as an error on the page.
    browser
        .eval("document.getElementById('teams').value = 'chase'")
        .await;
    browser.type_into("#failures", "blue:9 off").await;
    browser.click("#start").await;
    let error = browser
        .wait_for("document.getElementById('error').textContent", 5.0)
        .await;
    assert!(
        error.as_str().unwrap().contains("no robot blue:9"),
        "{error}"
    );
    browser.close().await;
}

/// A chase of [`FRAMES`] frames recorded in `folder`: the file and the frames.
fn record_chase(folder: &std::path::Path) -> (std::path::PathBuf, Vec<hymas_sim::ReplayFrame>) {
    let mut game = ChaseMatch::new(&SimConfig::default(), &settings(2)).unwrap();
    let file = folder.join("match.jsonl");
    let mut writer =
        ReplayWriter::new(std::fs::File::create(&file).unwrap(), &game.header()).unwrap();
    let mut frames = Vec::new();
    for _ in 0..FRAMES {
        let frame = game.step().unwrap();
        writer.frame(&frame).unwrap();
        frames.push(frame);
    }
    writer.finish().unwrap();
    (file, frames)
}

/// A replay cut by a crash opens with its whole frames and says what was left out; a
/// malformed one is an error on the page, and the page still works.
async fn damaged_replays_open_with_a_warning_or_an_error(
    browser: &support::Browser,
    cut: &std::path::Path,
    bad: &std::path::Path,
) {
    browser
        .type_into("#replay-path", &cut.display().to_string())
        .await;
    browser.click("#open-path").await;
    let warning = browser
        .wait_for("document.getElementById('warning').textContent", 10.0)
        .await;
    assert_eq!(
        warning.as_str().unwrap(),
        format!(
            "replay ends mid-line at line {}: the last frame is incomplete and was left out",
            FRAMES + 1
        )
    );
    let count = browser.eval("hymasViewer.source.count").await;
    assert_eq!(count.as_u64(), Some(FRAMES as u64 - 1));

    browser
        .type_into("#replay-path", &bad.display().to_string())
        .await;
    browser.click("#open-path").await;
    let error = browser
        .wait_for("document.getElementById('error').textContent", 5.0)
        .await;
    assert!(
        error
            .as_str()
            .unwrap()
            .starts_with("line 1 is not a hymas replay header:"),
        "{error}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_replay_opens_scrubs_and_lists_the_referees_events() {
    let Some(browser) = browser("replay").await else {
        return;
    };
    let scratch = Scratch::new("replay-test");
    let (file, frames) = record_chase(&scratch.0);
    let events: usize = frames.iter().map(|f| f.events.len()).sum();
    assert!(events > 0, "a chase touches the ball");
    let bad = scratch.0.join("bad.jsonl");
    std::fs::write(&bad, "{\"format_version\":1}\n").unwrap();
    // As a crash leaves it: the last frame cut mid-line.
    let cut = scratch.0.join("cut.jsonl");
    let whole = std::fs::read(&file).unwrap();
    std::fs::write(&cut, &whole[..whole.len() - 40]).unwrap();

    let viewer = Viewer::new(SimConfig::default(), None)
        .unwrap()
        .with_replays(ReplayLimits {
            root: scratch.0.clone(),
            ..ReplayLimits::default()
        })
        .unwrap();
    let address = start_viewer(viewer).await;
    browser.open_page(address).await;
    browser
        .type_into("#replay-path", &file.display().to_string())
        .await;
    browser.click("#open-path").await;
    browser.wait_for("hymasViewer.mode === 'replay' && hymasViewer.lastDrawn && hymasViewer.lastDrawn.step === 1", 10.0).await;
    assert_drawn_equals(&browser.eval("hymasViewer.lastDrawn").await, &frames[0]);

    // Scrub with the timeline as a user would drag it: the page fetches the frames there.
    for index in [150usize, 37, FRAMES - 1, 700] {
        browser.client.execute(
            &format!("const t = document.getElementById('timeline'); t.value = '{index}'; t.dispatchEvent(new Event('input'));"),
            vec![],
        ).await.unwrap();
        browser
            .wait_for(
                &format!(
                    "hymasViewer.lastDrawn.step === {}",
                    frames[index].state.step
                ),
                5.0,
            )
            .await;
        assert_drawn_equals(&browser.eval("hymasViewer.lastDrawn").await, &frames[index]);
    }
    let held = browser.eval("hymasViewer.source.chunksHeld()").await;
    assert!(held.as_u64().unwrap() >= 2, "frames came in chunks: {held}");
    let listed = browser
        .eval("document.querySelectorAll('#events li').length")
        .await;
    assert_eq!(listed.as_u64(), Some(events.min(500) as u64));
    browser.click("#events li").await;
    let jumped = browser.eval("hymasViewer.lastDrawn.step").await;
    assert!(jumped.as_u64().unwrap() <= FRAMES as u64);
    browser.screenshot("replay").await;

    // Play runs to the end.
    browser.client.execute("const t = document.getElementById('timeline'); t.value = '1250'; t.dispatchEvent(new Event('input'));", vec![]).await.unwrap();
    browser.click("#replay-play").await;
    browser
        .wait_for(&format!("hymasViewer.lastDrawn.step === {FRAMES}"), 10.0)
        .await;

    damaged_replays_open_with_a_warning_or_an_error(&browser, &cut, &bad).await;
    browser.close().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn stored_trials_re_run_on_the_page_and_experiments_list_their_rates() {
    let Some(browser) = browser("trial").await else {
        return;
    };
    let scratch = Scratch::new("trial-test");
    let db = scratch.0.join("hymas.db");
    let config = ExperimentConfig {
        sim: SimConfig::default(),
        shoot: ShootConfig::default(),
    };
    let outcome = {
        let mut store = Store::open(&db).unwrap();
        hymas_lab::experiments::collect(&mut store, &config, 1, 4, &|_: &()| {}).unwrap()
    };
    let successes = outcome.trials.iter().filter(|t| t.success).count();

    let address = start_viewer(Viewer::new(SimConfig::default(), Some(db.clone())).unwrap()).await;
    browser.open_page(address).await;
    browser.click("#refresh-experiments").await;
    browser
        .wait_for(
            "document.querySelectorAll('#experiments tbody tr').length === 1",
            10.0,
        )
        .await;
    let row = browser
        .eval("document.querySelector('#experiments tbody tr').textContent")
        .await;
    assert!(
        row.as_str().unwrap().contains(&format!("{successes} (")),
        "{row}"
    );
    let bars = browser.eval("window.hymasViewer.experimentBars").await;
    assert_eq!(
        bars,
        serde_json::json!(1),
        "the chart draws one bar per experiment"
    );
    browser.click("#experiments tbody button").await;
    browser
        .wait_for(
            "document.querySelectorAll('#trial-list button').length === 4",
            10.0,
        )
        .await;
    browser.click("#trial-list button").await;
    browser
        .wait_for(
            "hymasViewer.mode === 'replay' && hymasViewer.scene && hymasViewer.scene.trial",
            30.0,
        )
        .await;
    let verdict = browser
        .eval("document.getElementById('verdict').textContent")
        .await;
    assert!(
        verdict
            .as_str()
            .unwrap()
            .starts_with("The re-run reached the stored outcome"),
        "{verdict}"
    );
    let drawn = browser.wait_for("hymasViewer.lastDrawn", 5.0).await;
    assert_eq!(drawn["robots"][0]["role"].as_str(), Some("attacker"));
    assert_eq!(drawn["robots"].as_array().unwrap().len(), 3);
    browser.screenshot("trial").await;

    browser
        .type_into("#trial-experiment", &outcome.id.to_string())
        .await;
    browser.type_into("#trial-index", "99").await;
    browser.click("#open-trial").await;
    let error = browser
        .wait_for("document.getElementById('error').textContent", 10.0)
        .await;
    assert!(
        error.as_str().unwrap().contains("has no trial 99"),
        "{error}"
    );
    browser.close().await;
}
