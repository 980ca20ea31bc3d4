//! The HTTP API answers bad requests with a clear error, never a crash, and serves the
//! embedded page.

mod support;

use std::net::SocketAddr;

use hymas_sim::SimConfig;
use hymas_viewer::Viewer;
use tokio::io::{AsyncReadExt, AsyncWriteExt};

/// One HTTP/1.1 request; returns the status and the body.
async fn request(address: SocketAddr, method: &str, path: &str, body: &str) -> (u16, String) {
    let mut stream = tokio::net::TcpStream::connect(address).await.unwrap();
    let text = format!(
        "{method} {path} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    stream.write_all(text.as_bytes()).await.unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).await.unwrap();
    let status = answer[9..12].parse().unwrap();
    let body = answer
        .split_once("\r\n\r\n")
        .map(|(_, b)| b.to_owned())
        .unwrap_or_default();
    (status, body)
}

#[tokio::test]
async fn bad_requests_get_clear_errors_and_the_server_keeps_serving() {
    let scratch = support::Scratch::new("api");
    let db = scratch.0.join("missing.db");
    let address = support::start_viewer(Viewer::new(SimConfig::default(), Some(db))).await;

    let (status, body) = request(address, "GET", "/", "").await;
    assert_eq!(status, 200);
    assert!(body.contains("<canvas id=\"field\""));
    let (status, body) = request(address, "GET", "/viewer.js", "").await;
    assert_eq!(status, 200);
    assert!(body.contains("window.hymasViewer"));

    let (status, body) = request(address, "GET", "/api/experiments", "").await;
    assert_eq!(status, 404);
    assert!(
        body.contains("missing.db") && body.contains("no such database file"),
        "{body}"
    );
    let (status, body) = request(address, "GET", "/api/trial/abc/1", "").await;
    assert_eq!(status, 400);
    assert!(body.contains("\"error\":\"bad address"), "{body}");
    let (status, body) = request(address, "GET", "/api/replay?path=/no/such/file.jsonl", "").await;
    assert_eq!(status, 404);
    assert!(body.contains("cannot open /no/such/file.jsonl"), "{body}");
    let (status, body) = request(address, "GET", "/api/replay", "").await;
    assert_eq!(status, 400);
    assert!(body.contains("path=FILE"), "{body}");
    let (status, body) = request(address, "POST", "/api/replay", "not json\n").await;
    assert_eq!(status, 400);
    assert!(body.contains("replay line 1:"), "{body}");
    let (status, body) = request(address, "POST", "/api/replay", "").await;
    assert_eq!(status, 400);
    assert!(body.contains("empty"), "{body}");
    let (status, body) = request(address, "GET", "/nowhere", "").await;
    assert_eq!(status, 404);
    assert!(
        body.contains("The viewer has no page at <code>/nowhere</code>"),
        "{body}"
    );

    let (status, _) = request(address, "GET", "/", "").await;
    assert_eq!(status, 200, "still serving");
}

#[tokio::test]
async fn without_a_database_the_experiments_say_how_to_give_one() {
    let address = support::start_viewer(Viewer::new(SimConfig::default(), None)).await;
    let (status, body) = request(address, "GET", "/api/experiments", "").await;
    assert_eq!(status, 404);
    assert!(body.contains("hymas serve --db FILE"), "{body}");
}

#[tokio::test]
async fn a_recorded_soccer_match_opens_as_a_replay_with_its_roles() {
    let scratch = support::Scratch::new("match-replay");
    let path = scratch.0.join("match.jsonl");
    let mut setup = hymas_team::MatchSetup::new(hymas_sim::League::Small, 3, 2);
    setup.minutes = 0.05;
    let mut game = hymas_team::Match::new(
        &SimConfig::default(),
        &hymas_team::TeamConfig::default(),
        &setup,
        std::sync::Arc::new(hymas_team::GeometricShot),
    )
    .unwrap();
    let file = std::fs::File::create(&path).unwrap();
    let mut writer = hymas_sim::ReplayWriter::new(file, &game.replay_header("test")).unwrap();
    let mut frames = 0;
    while !game.is_over() {
        if let Some(frame) = game.step(true).unwrap() {
            writer.frame(&frame).unwrap();
            frames += 1;
        }
    }
    writer.finish().unwrap();
    assert!(frames > 100);

    let address = support::start_viewer(Viewer::new(SimConfig::default(), None)).await;
    let (status, body) = request(
        address,
        "GET",
        &format!("/api/replay?path={}", path.display()),
        "",
    )
    .await;
    assert_eq!(status, 200, "{body}");
    let scene: serde_json::Value = serde_json::from_str(&body).unwrap();
    let shown = scene["frames"].as_array().expect("a scene has frames");
    assert_eq!(shown.len(), frames);
    assert!(
        body.contains("goalkeeper"),
        "the team's roles are in the replay"
    );
}
