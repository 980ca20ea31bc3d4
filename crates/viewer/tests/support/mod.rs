//! Shared by the browser tests and the viewer bench: a viewer on a free port, and Debian's
//! headless Chromium driven through chromedriver with fantoccini.

#![allow(dead_code)]

use std::net::{SocketAddr, TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use fantoccini::{Client, ClientBuilder, Locator};
use hyper_util::client::legacy::connect::HttpConnector;
use serde_json::{Value, json};

pub const CHROMIUM: &str = "/usr/bin/chromium";
pub const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// Starts `viewer` on 127.0.0.1 on a free port in the current runtime; returns its address.
pub async fn start_viewer(viewer: hymas_viewer::Viewer) -> SocketAddr {
    start(viewer).await.address
}

/// Starts `viewer` as [`start_viewer`] does; returns a client that speaks to it as its own
/// page would (its host name, its token).
pub async fn start(viewer: hymas_viewer::Viewer) -> Http {
    let token = viewer.token().to_owned();
    let listener = hymas_viewer::bind(0).await.expect("bind a free port");
    let address = listener.local_addr().unwrap();
    tokio::spawn(viewer.serve(listener));
    Http { address, token }
}

/// An answer: the status and the body.
#[derive(Debug)]
pub struct Answer {
    pub status: u16,
    pub body: String,
}

/// Plain HTTP/1.1 over a socket, so a test can send any header a hostile page could.
#[derive(Clone)]
pub struct Http {
    pub address: SocketAddr,
    pub token: String,
}

impl Http {
    /// The server's own host name, as a browser on this machine sends it.
    pub fn host(&self) -> String {
        format!("localhost:{}", self.address.port())
    }

    /// A request as the page sends it: its host and its token.
    pub async fn request(&self, method: &str, path: &str, body: &str) -> Answer {
        let headers = format!("Host: {}\r\nX-Hymas-Token: {}\r\n", self.host(), self.token);
        self.send(method, path, &headers, body.as_bytes()).await
    }

    /// A request with exactly `headers` (each line ending in CRLF) besides the length.
    pub async fn send(&self, method: &str, path: &str, headers: &str, body: &[u8]) -> Answer {
        use tokio::io::{AsyncReadExt, AsyncWriteExt};
        let mut stream = tokio::net::TcpStream::connect(self.address).await.unwrap();
        let head = format!(
            "{method} {path} HTTP/1.1\r\n{headers}Connection: close\r\nContent-Length: {}\r\n\r\n",
            body.len()
        );
        stream.write_all(head.as_bytes()).await.unwrap();
        stream.write_all(body).await.unwrap();
        let mut answer = Vec::new();
        stream.read_to_end(&mut answer).await.unwrap();
        let answer = String::from_utf8_lossy(&answer).into_owned();
        let status = answer[9..12].parse().unwrap();
        let body = answer
            .split_once("\r\n\r\n")
            .map(|(_, b)| b.to_owned())
            .unwrap_or_default();
        Answer { status, body }
    }

    /// The JSON of a 200 answer to the page's request.
    pub async fn json(&self, method: &str, path: &str, body: &str) -> Value {
        let answer = self.request(method, path, body).await;
        assert_eq!(answer.status, 200, "{method} {path}: {}", answer.body);
        serde_json::from_str(&answer.body).expect("JSON")
    }
}

/// A scratch folder under the system's temp dir, removed on drop.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Self {
        let path = std::env::temp_dir().join(format!("hymas-viewer-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).unwrap();
        Self(path)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Headless Chromium under chromedriver; both end when this is dropped.
pub struct Browser {
    pub client: Client,
    driver: Child,
    _profile: Scratch,
}

/// Under CI (`CI=true`) a missing browser fails the test; elsewhere it is skipped with a
/// printed reason.
pub async fn browser(name: &str) -> Option<Browser> {
    let missing: Vec<&str> = [CHROMIUM, CHROMEDRIVER]
        .into_iter()
        .filter(|p| !Path::new(p).exists())
        .collect();
    if !missing.is_empty() {
        let reason = format!(
            "{} not installed (apt-get install chromium chromium-driver)",
            missing.join(" and ")
        );
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("CI=true and {reason}");
        }
        eprintln!("skipping browser test: {reason}");
        return None;
    }
    // Chromium starts slowly on a loaded machine and chromedriver now and then drops the first
    // session request, so the tests start one browser at a time and retry on a fresh port.
    static STARTING: tokio::sync::Mutex<()> = tokio::sync::Mutex::const_new(());
    let _one_at_a_time = STARTING.lock().await;
    let profile = Scratch::new(&format!("chromium-{name}"));
    let mut failures = Vec::new();
    for attempt in 1..=3 {
        match start_session(&profile.0, attempt).await {
            Ok((client, driver)) => {
                return Some(Browser {
                    client,
                    driver,
                    _profile: profile,
                });
            }
            Err(failure) => failures.push(format!("attempt {attempt}: {failure}")),
        }
    }
    panic!(
        "chromedriver could not start chromium:\n{}",
        failures.join("\n")
    );
}

/// One chromedriver on a free port with one Chromium session; on failure the driver is
/// stopped and the error carries the end of its log.
async fn start_session(profile: &Path, attempt: u32) -> Result<(Client, Child), String> {
    let port = {
        let probe = TcpListener::bind("127.0.0.1:0").unwrap();
        probe.local_addr().unwrap().port()
    };
    let log = profile.join(format!("chromedriver-{attempt}.log"));
    let mut driver = Command::new(CHROMEDRIVER)
        .arg(format!("--port={port}"))
        .arg(format!("--log-path={}", log.display()))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| format!("cannot run {CHROMEDRIVER}: {e}"))?;
    let stop = |driver: &mut Child, error: String| {
        let _ = driver.kill();
        let _ = driver.wait();
        let text = std::fs::read_to_string(&log).unwrap_or_default();
        let tail: Vec<&str> = text.lines().rev().take(8).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        format!("{error}\n  chromedriver log:\n    {}", tail.join("\n    "))
    };
    let started = Instant::now();
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        if started.elapsed() > Duration::from_secs(20) {
            return Err(stop(
                &mut driver,
                format!("did not listen on port {port} within 20 s"),
            ));
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let mut caps = serde_json::Map::new();
    caps.insert(
        "goog:chromeOptions".into(),
        json!({
            "binary": CHROMIUM,
            "args": [
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-dev-shm-usage", "--window-size=1500,1000",
                format!("--user-data-dir={}", profile.join(format!("chromium-{attempt}")).display()),
            ],
        }),
    );
    match ClientBuilder::new(HttpConnector::new())
        .capabilities(caps)
        .connect(&format!("http://127.0.0.1:{port}"))
        .await
    {
        Ok(client) => Ok((client, driver)),
        Err(error) => Err(stop(&mut driver, error.to_string())),
    }
}

impl Browser {
    /// Opens the viewer's page at `address` and waits until its script is ready.
    pub async fn open_page(&self, address: SocketAddr) {
        self.client
            .goto(&format!("http://{address}/"))
            .await
            .unwrap();
        self.wait_for(
            "window.hymasViewer && document.readyState === 'complete'",
            10.0,
        )
        .await;
    }

    /// Evaluates a JavaScript expression.
    pub async fn eval(&self, expression: &str) -> Value {
        self.client
            .execute(&format!("return ({expression});"), vec![])
            .await
            .expect(expression)
    }

    /// Polls `expression` until it is truthy; fails after `seconds`.
    pub async fn wait_for(&self, expression: &str, seconds: f64) -> Value {
        let started = Instant::now();
        loop {
            let value = self.eval(expression).await;
            let truthy = match &value {
                Value::Null => false,
                Value::Bool(b) => *b,
                Value::Number(n) => n.as_f64() != Some(0.0),
                Value::String(s) => !s.is_empty(),
                _ => true,
            };
            if truthy {
                return value;
            }
            if started.elapsed().as_secs_f64() > seconds {
                let errors = self
                    .eval("window.hymasViewer && window.hymasViewer.errors")
                    .await;
                panic!("`{expression}` not true within {seconds} s (page errors: {errors})");
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// Clicks the page's pause button and waits until the server reports it paused.
    pub async fn pause(&self) {
        self.click("#pause").await;
        self.wait_for(
            "hymasViewer.status && hymasViewer.status.running === false",
            5.0,
        )
        .await;
    }

    pub async fn click(&self, css: &str) {
        self.client
            .find(Locator::Css(css))
            .await
            .expect(css)
            .click()
            .await
            .expect(css);
    }

    pub async fn type_into(&self, css: &str, text: &str) {
        let element = self.client.find(Locator::Css(css)).await.expect(css);
        element.clear().await.expect(css);
        element.send_keys(text).await.expect(css);
    }

    /// Saves a screenshot as `target/viewer-screenshots/NAME.png`; returns the path.
    pub async fn screenshot(&self, name: &str) -> PathBuf {
        let png = self.client.screenshot().await.expect("screenshot");
        let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("../viewer-screenshots");
        std::fs::create_dir_all(&folder).unwrap();
        let path = folder.join(format!("{name}.png"));
        std::fs::write(&path, png).unwrap();
        path
    }

    pub async fn close(mut self) {
        let _ = self.client.clone().close().await;
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

/// The step number in [`write_replay`]'s frame template, replaced line by line.
const STEP_MARK: &str = "987654321";

/// Writes a 5v5 replay of `frames` frames (a real frame of the chase, renumbered), at least
/// `min_bytes` long if that is more; a timeout event in every `event_every`th frame.
/// Returns the frames written.
pub fn write_replay(path: &Path, frames: usize, min_bytes: u64, event_every: usize) -> usize {
    use hymas_viewer::LiveMatch;
    use std::io::Write;
    let settings = hymas_viewer::MatchSettings {
        league: hymas_sim::League::Middle,
        team_size: 5,
        seed: 1,
        failures: String::new(),
        teams: "chase".into(),
    };
    let mut game =
        hymas_viewer::ChaseMatch::new(&hymas_sim::SimConfig::default(), &settings).unwrap();
    let mut frame = game.step().unwrap();
    frame.state.step = STEP_MARK.parse().unwrap();
    let plain = serde_json::to_string(&frame).unwrap();
    frame.events = vec![hymas_sim::RefereeEvent::Timeout { time: 1.0 }];
    let with_event = serde_json::to_string(&frame).unwrap();
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    serde_json::to_writer(&mut out, &game.header()).unwrap();
    out.write_all(b"\n").unwrap();
    let mut written = 0u64;
    let mut count = 0;
    while count < frames || written < min_bytes {
        let template = if count % event_every == 0 {
            &with_event
        } else {
            &plain
        };
        let line = template.replacen(STEP_MARK, &(count + 1).to_string(), 1);
        out.write_all(line.as_bytes()).unwrap();
        out.write_all(b"\n").unwrap();
        written += line.len() as u64 + 1;
        count += 1;
    }
    out.flush().unwrap();
    count
}
