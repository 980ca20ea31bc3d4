//! The HTTP API answers bad requests with a clear error, never a crash, and serves the
//! embedded page; replays open by path or upload and stream their frames by range.

use crate::support;

use hymas_sim::{ReplayFrame, SimConfig};
use hymas_viewer::{ReplayLimits, Viewer};
use serde_json::Value;

fn viewer_over(folder: &std::path::Path, db: Option<std::path::PathBuf>) -> Viewer {
    Viewer::new(SimConfig::default(), db)
        .unwrap()
        .with_replays(ReplayLimits {
            root: folder.to_owned(),
            ..ReplayLimits::default()
        })
        .unwrap()
}

#[tokio::test]
async fn bad_requests_get_clear_errors_and_the_server_keeps_serving() {
    let scratch = support::Scratch::new("api");
    let db = scratch.0.join("missing.db");
    let server = support::start(viewer_over(&scratch.0, Some(db))).await;

    let page = server.request("GET", "/", "").await;
    assert_eq!(page.status, 200);
    assert!(page.body.contains("<canvas id=\"field\""));
    assert!(
        page.body.contains(&server.token),
        "the page carries the token"
    );
    let script = server.request("GET", "/viewer.js", "").await;
    assert_eq!(script.status, 200);
    assert!(script.body.contains("window.hymasViewer"));

    let cases = [
        ("GET", "/api/experiments", "", 404, "no such database file"),
        (
            "GET",
            "/api/trial/abc/1",
            "",
            400,
            "\"error\":\"bad address",
        ),
        (
            "GET",
            "/api/replay?path=/no/such/file.jsonl",
            "",
            404,
            "no replay file /no/such/file.jsonl under the replays folder",
        ),
        ("GET", "/api/replay", "", 400, "path=FILE"),
        (
            "POST",
            "/api/replay",
            "not json\n",
            400,
            "line 1 is not a hymas replay header: it is not JSON from column 2",
        ),
        ("POST", "/api/replay", "", 400, "the file is empty"),
        (
            "GET",
            "/api/replay/99/frames",
            "",
            404,
            "replay 99 is not open",
        ),
        (
            "GET",
            "/nowhere",
            "",
            404,
            "The viewer has no page at <code>/nowhere</code>",
        ),
    ];
    for (method, path, body, status, says) in cases {
        let answer = server.request(method, path, body).await;
        assert_eq!(answer.status, status, "{method} {path}: {}", answer.body);
        assert!(
            answer.body.contains(says),
            "{method} {path}: {}",
            answer.body
        );
    }
    assert_eq!(
        server.request("GET", "/", "").await.status,
        200,
        "still serving"
    );
}

#[tokio::test]
async fn without_a_database_the_experiments_say_how_to_give_one() {
    let server = support::start(Viewer::new(SimConfig::default(), None).unwrap()).await;
    let answer = server.request("GET", "/api/experiments", "").await;
    assert_eq!(answer.status, 404);
    assert!(
        answer.body.contains("hymas serve --db FILE"),
        "{}",
        answer.body
    );
}

/// Records a short match of the soccer teams; returns the file's bytes and its frames.
fn record_match(path: &std::path::Path) -> Vec<ReplayFrame> {
    let mut setup = hymas_team::matches::MatchSetup::new(hymas_sim::League::Small, 3, 2);
    setup.minutes = 0.2;
    let mut game = hymas_team::matches::Match::new(
        &SimConfig::default(),
        &hymas_team::matches::ValidTeamConfig::default(),
        &setup,
        std::sync::Arc::new(hymas_team::shooting::GeometricShot),
    )
    .unwrap();
    let file = std::fs::File::create(path).unwrap();
    let mut writer = hymas_sim::ReplayWriter::new(file, &game.replay_header("test")).unwrap();
    let mut frames = Vec::new();
    while !game.is_over() {
        if let Some(frame) = game.step(true).unwrap() {
            writer.frame(&frame).unwrap();
            frames.push(frame);
        }
    }
    writer.finish().unwrap();
    frames
}

fn frames_of(page: &Value) -> Vec<ReplayFrame> {
    serde_json::from_value(page["frames"].clone()).expect("a page of frames")
}

#[tokio::test]
async fn a_recorded_match_opens_by_path_and_by_upload_and_streams_its_frames() {
    let scratch = support::Scratch::new("match-replay");
    let path = scratch.0.join("match.jsonl");
    let frames = record_match(&path);
    assert!(frames.len() > 600, "more than one page of frames");
    let server = support::start(viewer_over(&scratch.0, None)).await;

    let by_path = server.json("GET", "/api/replay?path=match.jsonl", "").await;
    assert_eq!(by_path["frame_count"].as_u64(), Some(frames.len() as u64));
    assert!(by_path.get("warning").is_none(), "{by_path}");
    let id = by_path["id"].as_u64().unwrap();

    // Every frame, read page by page, is the frame recorded.
    let mut read = Vec::new();
    while read.len() < frames.len() {
        let page = server
            .json(
                "GET",
                &format!("/api/replay/{id}/frames?from={}&count=600", read.len()),
                "",
            )
            .await;
        assert_eq!(page["from"].as_u64(), Some(read.len() as u64));
        read.extend(frames_of(&page));
    }
    assert_eq!(read, frames);
    let page = server
        .request(
            "GET",
            &format!("/api/replay/{id}/frames?from=5&count=2"),
            "",
        )
        .await;
    assert!(
        page.body.contains("goalkeeper"),
        "the team's roles are there"
    );
    let too_many = server
        .request("GET", &format!("/api/replay/{id}/frames?count=601"), "")
        .await;
    assert_eq!(too_many.status, 400);
    assert!(
        too_many.body.contains("count must be 1 to 600"),
        "{}",
        too_many.body
    );
    let past = server
        .request(
            "GET",
            &format!("/api/replay/{id}/frames?from={}", frames.len()),
            "",
        )
        .await;
    assert_eq!(past.status, 400);
    assert!(past.body.contains("past the end"), "{}", past.body);

    // The same file uploaded opens the same way, under a new id.
    let bytes = std::fs::read_to_string(&path).unwrap();
    let uploaded = server.json("POST", "/api/replay", &bytes).await;
    assert_eq!(uploaded["frame_count"], by_path["frame_count"]);
    assert_eq!(uploaded["events"], by_path["events"]);
    let upload_id = uploaded["id"].as_u64().unwrap();
    assert_ne!(upload_id, id);
    let page = server
        .json(
            "GET",
            &format!("/api/replay/{upload_id}/frames?from=100&count=3"),
            "",
        )
        .await;
    assert_eq!(frames_of(&page), frames[100..103]);
}
