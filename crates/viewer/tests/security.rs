//! The viewer as a hostile web page or user would try it: another host name (DNS rebinding),
//! another origin, no token, files outside the replays folder, a FIFO, `/dev/zero`, files
//! that would leak their content into an error, files too large, and many slow requests at
//! once. Each answer is checked for its status and for what it must not say.

use crate::support;

use std::path::Path;
use std::time::{Duration, Instant};

use futures_util::{SinkExt, StreamExt};
use hymas_sim::SimConfig;
use hymas_viewer::{ReplayLimits, Viewer};
use support::{Http, Scratch};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio_tungstenite::tungstenite;

const SECRET: &str = "SECRET-PASSWORD-123";

fn viewer_over(root: &Path, limits: impl FnOnce(&mut ReplayLimits)) -> Viewer {
    let mut replays = ReplayLimits {
        root: root.to_owned(),
        ..ReplayLimits::default()
    };
    limits(&mut replays);
    Viewer::new(SimConfig::default(), None)
        .unwrap()
        .with_replays(replays)
        .unwrap()
}

/// A replays folder with one good replay, and beside it (outside) a secret file.
struct Folders {
    scratch: Scratch,
    root: std::path::PathBuf,
    secret: std::path::PathBuf,
}

fn folders(name: &str) -> Folders {
    let scratch = Scratch::new(name);
    let root = scratch.0.join("replays");
    let outside = scratch.0.join("private");
    std::fs::create_dir_all(&root).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    support::write_replay(&root.join("good.jsonl"), 30, 0, 10);
    let secret = outside.join("passwords.txt");
    std::fs::write(&secret, format!("{SECRET}\n")).unwrap();
    Folders {
        scratch,
        root,
        secret,
    }
}

/// A FIFO at `path`: opening it for reading waits for a writer.
fn mkfifo(path: &Path) {
    let made = std::process::Command::new("mkfifo").arg(path).status();
    assert!(made.unwrap().success(), "mkfifo {}", path.display());
}

fn encode(path: &str) -> String {
    path.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'/' => {
                (b as char).to_string()
            }
            _ => format!("%{b:02X}"),
        })
        .collect()
}

async fn open(server: &Http, path: &str) -> support::Answer {
    server
        .request("GET", &format!("/api/replay?path={}", encode(path)), "")
        .await
}

#[tokio::test]
async fn a_request_naming_another_host_is_refused_with_421() {
    let folders = folders("host");
    let viewer = viewer_over(&folders.root, |_| {})
        .allow_host("tunnel.example")
        .unwrap()
        .allow_host("localhost:9000")
        .unwrap();
    let server = support::start(viewer).await;
    let port = server.address.port();
    let secret = folders.secret.display().to_string();
    let token = format!("X-Hymas-Token: {}\r\n", server.token);
    let paths = ["/", "/api/experiments", "/ws", "/nowhere"];
    for host in [
        "attacker.example".to_owned(),
        format!("attacker.example:{port}"),
        "127.0.0.1".to_owned(),
        format!("localhost:{}", port + 1),
        "localhost:9001".to_owned(),
    ] {
        for path in paths
            .iter()
            .map(|p| p.to_string())
            .chain([format!("/api/replay?path={}", encode(&secret))])
        {
            let answer = server
                .send("GET", &path, &format!("Host: {host}\r\n{token}"), b"")
                .await;
            assert_eq!(answer.status, 421, "Host {host}, {path}: {}", answer.body);
            assert!(
                answer.body.contains("this viewer answers to"),
                "{}",
                answer.body
            );
            assert!(!answer.body.contains(SECRET), "{}", answer.body);
        }
    }
    let no_host = server.send("GET", "/", "", b"").await;
    assert_eq!(no_host.status, 421, "no Host header: {}", no_host.body);

    for host in [
        format!("127.0.0.1:{port}"),
        format!("localhost:{port}"),
        format!("[::1]:{port}"),
        "tunnel.example".to_owned(),
        format!("TUNNEL.example:{port}"),
        "localhost:9000".to_owned(),
    ] {
        let answer = server
            .send("GET", "/", &format!("Host: {host}\r\n"), b"")
            .await;
        assert_eq!(answer.status, 200, "Host {host}");
    }
}

/// A WebSocket upgrade with `origin`; returns the status line's code.
async fn upgrade_status(server: &Http, origin: Option<&str>) -> u16 {
    let mut stream = tokio::net::TcpStream::connect(server.address)
        .await
        .unwrap();
    let origin = origin.map_or(String::new(), |o| format!("Origin: {o}\r\n"));
    let request = format!(
        "GET /ws HTTP/1.1\r\nHost: {}\r\n{origin}Connection: Upgrade\r\nUpgrade: websocket\r\n\
         Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n",
        server.host()
    );
    stream.write_all(request.as_bytes()).await.unwrap();
    let mut head = [0u8; 12];
    stream.read_exact(&mut head).await.unwrap();
    std::str::from_utf8(&head[9..12]).unwrap().parse().unwrap()
}

/// The live connection as the page opens it, `Origin` its own.
async fn live_socket(server: &Http) -> tokio_tungstenite::WebSocketStream<tokio::net::TcpStream> {
    use tungstenite::client::IntoClientRequest;
    let mut request = format!("ws://{}/ws", server.host())
        .into_client_request()
        .unwrap();
    let origin = format!("http://{}", server.host()).parse().unwrap();
    request.headers_mut().insert("Origin", origin);
    let stream = tokio::net::TcpStream::connect(server.address)
        .await
        .unwrap();
    tokio_tungstenite::client_async(request, stream)
        .await
        .expect("the page's own origin connects")
        .0
}

/// The next text message, within five seconds.
async fn next_text(
    socket: &mut tokio_tungstenite::WebSocketStream<tokio::net::TcpStream>,
) -> serde_json::Value {
    loop {
        let message = tokio::time::timeout(Duration::from_secs(5), socket.next())
            .await
            .expect("an answer within 5 s")
            .expect("the socket stays open")
            .unwrap();
        if let tungstenite::Message::Text(text) = message {
            return serde_json::from_str(&text).unwrap();
        }
    }
}

#[tokio::test]
async fn only_the_pages_own_origin_with_the_token_drives_a_live_match() {
    let folders = folders("origin");
    let server = support::start(viewer_over(&folders.root, |_| {})).await;
    assert_eq!(
        upgrade_status(&server, Some("http://evil.example")).await,
        403
    );
    let port = server.address.port();
    let other_port = format!("http://localhost:{}", port + 1);
    assert_eq!(upgrade_status(&server, Some(&other_port)).await, 403);
    let own = format!("http://{}", server.host());
    assert_eq!(upgrade_status(&server, Some(&own)).await, 101);

    let mut socket = live_socket(&server).await;
    let start = r#"{"cmd":"start","settings":{"league":"small","team_size":3,"seed":1,"failures":"","teams":"chase"}"#;
    for command in [
        format!("{start}}}"),
        format!("{start},\"token\":\"00000000000000000000000000000000\"}}"),
    ] {
        socket
            .send(tungstenite::Message::text(command))
            .await
            .unwrap();
        let answer = next_text(&mut socket).await;
        assert_eq!(answer["type"], "error", "{answer}");
        assert!(
            answer["message"]
                .as_str()
                .unwrap()
                .contains("needs the viewer's token"),
            "{answer}"
        );
    }
    let with_token = format!("{start},\"token\":\"{}\"}}", server.token);
    socket
        .send(tungstenite::Message::text(with_token))
        .await
        .unwrap();
    assert_eq!(next_text(&mut socket).await["type"], "header");
}

#[tokio::test]
async fn posts_and_replay_opens_without_the_token_are_refused_with_403() {
    let folders = folders("token");
    let server = support::start(viewer_over(&folders.root, |_| {})).await;
    let host = format!("Host: {}\r\n", server.host());
    let good = std::fs::read(folders.root.join("good.jsonl")).unwrap();
    let wrong = "X-Hymas-Token: 0123456789abcdef0123456789abcdef\r\n";
    let right = format!("X-Hymas-Token: {}\r\n", server.token);
    let form = "Content-Type: application/x-www-form-urlencoded\r\n";
    let evil = "Origin: http://evil.example\r\n";
    let refused = [
        ("POST", "/api/replay", host.clone(), good.clone()),
        (
            "POST",
            "/api/replay",
            format!("{host}{wrong}"),
            good.clone(),
        ),
        // A cross-origin form: no custom header possible, Origin another site.
        (
            "POST",
            "/api/replay",
            format!("{host}{form}{evil}"),
            b"a=1".to_vec(),
        ),
        // The token leaked to another origin still does not work from there.
        (
            "POST",
            "/api/replay",
            format!("{host}{right}{evil}"),
            good.clone(),
        ),
        (
            "GET",
            "/api/replay?path=good.jsonl",
            host.clone(),
            Vec::new(),
        ),
        (
            "GET",
            "/api/replay?path=good.jsonl",
            format!("{host}{wrong}"),
            Vec::new(),
        ),
    ];
    for (method, path, headers, body) in refused {
        let answer = server.send(method, path, &headers, &body).await;
        assert_eq!(
            answer.status, 403,
            "{method} {path} {headers:?}: {}",
            answer.body
        );
        assert!(answer.body.contains("error"), "{}", answer.body);
    }
    let answer = server
        .send("POST", "/api/replay", &format!("{host}{right}"), &good)
        .await;
    assert_eq!(answer.status, 200, "{}", answer.body);
    assert_eq!(open(&server, "good.jsonl").await.status, 200);
}

/// The error for a missing file, with `path` in place of the missing one.
async fn missing_error(server: &Http, root: &Path, path: &str) -> String {
    let missing = root.join("no-such.jsonl").display().to_string();
    let answer = open(server, &missing).await;
    assert_eq!(answer.status, 404);
    answer.body.replace(&missing, path)
}

#[tokio::test]
async fn files_outside_the_folder_and_missing_ones_get_the_same_error() {
    let folders = folders("outside");
    let server = support::start(viewer_over(&folders.root, |_| {})).await;
    let root = &folders.root;
    let link = root.join("link.jsonl");
    std::os::unix::fs::symlink(&folders.secret, &link).unwrap();
    std::os::unix::fs::symlink(folders.scratch.0.join("private"), root.join("dir-link")).unwrap();
    let fifo = folders.scratch.0.join("private/outside.fifo");
    mkfifo(&fifo);
    let outside = [
        folders.secret.display().to_string(),
        "../private/passwords.txt".to_owned(),
        "link.jsonl".to_owned(),
        "dir-link/passwords.txt".to_owned(),
        "/dev/zero".to_owned(),
        "/etc/passwd".to_owned(),
        fifo.display().to_string(),
    ];
    for path in outside {
        let started = Instant::now();
        let answer = open(&server, &path).await;
        assert!(
            started.elapsed() < Duration::from_secs(2),
            "{path} answered at once"
        );
        assert_eq!(answer.status, 404, "{path}: {}", answer.body);
        assert_eq!(
            answer.body,
            missing_error(&server, root, &path).await,
            "{path}"
        );
        assert!(!answer.body.contains(SECRET), "{}", answer.body);
    }
}

#[tokio::test]
async fn a_fifo_a_folder_and_a_large_file_in_the_folder_are_refused_at_once() {
    let folders = folders("kinds");
    let root = &folders.root;
    let fifo = root.join("pipe.jsonl");
    mkfifo(&fifo);
    std::fs::create_dir(root.join("folder.jsonl")).unwrap();
    support::write_replay(&root.join("large.jsonl"), 100, 0, 10);
    let limit = std::fs::metadata(root.join("good.jsonl")).unwrap().len();
    let server = support::start(viewer_over(root, |limits| limits.max_bytes = limit)).await;

    // Many at once, as a page could send them: none hangs a thread.
    let requests = (0..20).map(|k| {
        let name = if k % 2 == 0 {
            "pipe.jsonl"
        } else {
            "folder.jsonl"
        };
        open(&server, name)
    });
    let started = Instant::now();
    for answer in futures_util::future::join_all(requests).await {
        assert_eq!(answer.status, 400, "{}", answer.body);
        assert!(
            answer.body.contains("is not a regular file"),
            "{}",
            answer.body
        );
    }
    assert!(started.elapsed() < Duration::from_secs(3));

    let large = open(&server, "large.jsonl").await;
    assert_eq!(large.status, 413, "{}", large.body);
    assert!(
        large
            .body
            .contains(&format!("larger than the {limit} bytes")),
        "{}",
        large.body
    );
    let bytes = std::fs::read_to_string(root.join("large.jsonl")).unwrap();
    let upload = server.request("POST", "/api/replay", &bytes).await;
    assert_eq!(upload.status, 413, "{}", upload.body);
    assert!(
        upload.body.contains("the upload is larger"),
        "{}",
        upload.body
    );
    assert_eq!(
        open(&server, "good.jsonl").await.status,
        200,
        "still serving"
    );
}

#[tokio::test]
async fn errors_name_the_line_and_never_what_the_file_says() {
    let folders = folders("content");
    let root = &folders.root;
    let good = std::fs::read_to_string(root.join("good.jsonl")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let files = [
        (
            "header.jsonl",
            format!("{{\"format_version\":\"{SECRET}\"}}\n"),
            "line 1 is not a hymas replay header",
        ),
        (
            "text.jsonl",
            format!("{SECRET}\n"),
            "line 1 is not a hymas replay header",
        ),
        (
            "event.jsonl",
            format!(
                "{}\n{}\n{{\"state\":{{}},\"events\":[{{\"event\":\"SECRET-TOKEN-xyz\"}}]}}\n",
                lines[0], lines[1]
            ),
            "line 3 is not a replay frame",
        ),
    ];
    let server = support::start(viewer_over(root, |_| {})).await;
    for (name, text, says) in files {
        std::fs::write(root.join(name), &text).unwrap();
        for answer in [
            open(&server, name).await,
            server.request("POST", "/api/replay", &text).await,
        ] {
            assert_eq!(answer.status, 400, "{name}: {}", answer.body);
            assert!(answer.body.contains(says), "{name}: {}", answer.body);
            assert!(!answer.body.contains("SECRET"), "{name}: {}", answer.body);
        }
    }
}

#[tokio::test]
async fn a_replay_that_takes_longer_than_the_time_limit_is_given_up() {
    let folders = folders("slow");
    support::write_replay(&folders.root.join("long.jsonl"), 2000, 0, 10);
    let server = support::start(viewer_over(&folders.root, |limits| {
        limits.time_limit = Duration::ZERO;
    }))
    .await;
    let answer = open(&server, "long.jsonl").await;
    assert_eq!(answer.status, 503, "{}", answer.body);
    assert!(
        answer.body.contains("took longer than the 0 s limit"),
        "{}",
        answer.body
    );
}

/// Opens a connection and sends `head` without finishing the request.
async fn hold(server: &Http, head: String) -> tokio::net::TcpStream {
    let mut stream = tokio::net::TcpStream::connect(server.address)
        .await
        .unwrap();
    stream.write_all(head.as_bytes()).await.unwrap();
    stream
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fifty_slow_requests_leave_the_api_answering_within_a_second() {
    let folders = folders("slowloris");
    let root = &folders.root;
    let fifo = root.join("pipe.jsonl");
    mkfifo(&fifo);
    let db = folders.scratch.0.join("hymas.db");
    hymas_lab::store::Store::open(&db).unwrap();
    let viewer = Viewer::new(SimConfig::default(), Some(db))
        .unwrap()
        .with_replays(ReplayLimits {
            root: root.clone(),
            ..ReplayLimits::default()
        })
        .unwrap();
    let server = support::start(viewer).await;
    let host = server.host();

    let mut held = Vec::new();
    // Requests whose headers never end.
    for _ in 0..20 {
        held.push(
            hold(
                &server,
                format!("GET /api/experiments HTTP/1.1\r\nHost: {host}\r\nX-"),
            )
            .await,
        );
    }
    // Uploads that send a little, then nothing.
    for _ in 0..15 {
        let head = format!(
            "POST /api/replay HTTP/1.1\r\nHost: {host}\r\nX-Hymas-Token: {}\r\n\
             Content-Length: 1000000\r\n\r\n{{\"format_version\":1,",
            server.token
        );
        held.push(hold(&server, head).await);
    }
    // Opens of a FIFO, which would wait for a writer forever.
    let fifos: Vec<_> = (0..15)
        .map(|_| {
            let server = server.clone();
            tokio::spawn(async move { open(&server, "pipe.jsonl").await })
        })
        .collect();
    let fifos = futures_util::future::join_all(fifos);

    tokio::time::sleep(Duration::from_millis(300)).await;
    for _ in 0..5 {
        let started = Instant::now();
        let answer = server.request("GET", "/api/experiments", "").await;
        let took = started.elapsed();
        assert_eq!(answer.status, 200, "{}", answer.body);
        assert_eq!(answer.body, "[]");
        assert!(
            took < Duration::from_secs(1),
            "/api/experiments took {took:?}"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let fifos = tokio::time::timeout(Duration::from_secs(5), fifos)
        .await
        .expect("every FIFO request answered");
    for answer in fifos {
        let answer = answer.unwrap();
        assert_eq!(answer.status, 400, "{}", answer.body);
    }
    drop(held);
}
