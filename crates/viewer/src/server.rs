//! The HTTP server: the embedded page, the JSON API over replays and the experiment store,
//! and the live WebSocket, behind the checks of [`crate::access`].

use std::net::{Ipv4Addr, SocketAddr};
use std::path::{Path as FsPath, PathBuf};
use std::sync::Arc;

use axum::Router;
use axum::body::Body;
use axum::extract::rejection::{PathRejection, QueryRejection};
use axum::extract::ws::{self, WebSocket, WebSocketUpgrade};
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::get;
use hymas_lab::report::Rate;
use hymas_lab::store::Store;
use hymas_sim::{IndexError, SimConfig};
use serde::{Deserialize, Serialize};
use tokio::net::TcpListener;
use tokio::time::Instant;

use crate::access::{self, HostCheck};
use crate::error::{Result, ViewerError};
use crate::live::{LiveFactory, MatchFactory};
use crate::replays::{FramePage, MAX_FRAMES_PER_REQUEST, OpenedReplay, ReplayLimits, Replays};
use crate::scene::{Scene, trial_scene};
use crate::session::{Command, Message, Session};

const INDEX_HTML: &str = include_str!("../assets/index.html");
const VIEWER_JS: &str = include_str!("../assets/viewer.js");
const VIEWER_CSS: &str = include_str!("../assets/viewer.css");

/// Where the page's token goes in `index.html`.
const TOKEN_PLACEHOLDER: &str = "HYMAS-TOKEN";

/// The viewer server: what it serves, where live matches and replays come from, and who
/// may reach it.
#[derive(Clone)]
pub struct Viewer {
    db: Option<PathBuf>,
    factory: Arc<dyn LiveFactory>,
    replays: Arc<Replays>,
    token: Arc<str>,
    hosts: Vec<String>,
}

impl Viewer {
    /// A viewer over the experiment store at `db` (if any), whose live matches are the
    /// soccer teams with default settings on `config`'s fields ([`MatchFactory`]) and whose
    /// replays are opened from the current directory ([`ReplayLimits::default`]).
    pub fn new(config: SimConfig, db: Option<PathBuf>) -> Result<Self> {
        Ok(Self {
            db,
            factory: Arc::new(MatchFactory {
                sim: config,
                team: hymas_team::matches::ValidTeamConfig::default(),
            }),
            replays: Arc::new(Replays::new(ReplayLimits::default())?),
            token: access::new_token()?.into(),
            hosts: Vec::new(),
        })
    }

    /// The same viewer with live matches from `factory`.
    pub fn with_factory(mut self, factory: Arc<dyn LiveFactory>) -> Self {
        self.factory = factory;
        self
    }

    /// The same viewer with replays opened under `limits` (its root must be a folder).
    pub fn with_replays(mut self, limits: ReplayLimits) -> Result<Self> {
        self.replays = Arc::new(Replays::new(limits)?);
        Ok(self)
    }

    /// Also answers to the host `name` (`NAME` or `NAME:PORT`), as a browser names the
    /// server behind an SSH tunnel or a proxy.
    pub fn allow_host(mut self, name: &str) -> Result<Self> {
        self.hosts.push(access::check_host_name(name)?);
        Ok(self)
    }

    /// The token the page sends with whatever opens a file or starts work.
    pub fn token(&self) -> &str {
        &self.token
    }

    /// The replays folder and limits.
    pub fn replay_limits(&self) -> &ReplayLimits {
        self.replays.limits()
    }

    /// The routes, for a server listening on `port`: `/` (the page), `/api/...` (JSON),
    /// `/ws` (live).
    pub fn router(self, port: u16) -> Router {
        let hosts = HostCheck {
            port,
            extra: self.hosts.clone(),
        };
        Router::new()
            .route("/", get(index))
            .route(
                "/viewer.js",
                get(|| async { asset("text/javascript", VIEWER_JS) }),
            )
            .route(
                "/viewer.css",
                get(|| async { asset("text/css", VIEWER_CSS) }),
            )
            .route("/api/experiments", get(experiments))
            .route("/api/experiments/{id}/trials", get(trials))
            .route("/api/trial/{experiment}/{index}", get(trial))
            .route("/api/replay", get(replay_by_path).post(replay_upload))
            .route("/api/replay/{id}/frames", get(replay_frames))
            .route("/ws", get(live))
            .fallback(not_found)
            .with_state(self)
            .layer(axum::middleware::from_fn_with_state(
                hosts,
                access::check_host,
            ))
    }

    /// Serves on `listener` until the process ends.
    pub async fn serve(self, listener: TcpListener) -> Result<()> {
        let port = listener.local_addr().map_err(ViewerError::Server)?.port();
        axum::serve(listener, self.router(port))
            .await
            .map_err(ViewerError::Server)
    }
}

/// A listener on 127.0.0.1:`port` (0 picks a free port): the viewer is for this machine
/// only, since it opens files by path.
pub async fn bind(port: u16) -> Result<TcpListener> {
    TcpListener::bind(SocketAddr::from((Ipv4Addr::LOCALHOST, port)))
        .await
        .map_err(ViewerError::Server)
}

#[derive(Serialize)]
struct ErrorBody {
    error: String,
}

fn json_error(status: StatusCode, message: String) -> Response {
    (status, axum::Json(ErrorBody { error: message })).into_response()
}

impl IntoResponse for ViewerError {
    fn into_response(self) -> Response {
        json_error(status_of(&self), self.to_string())
    }
}

fn status_of(error: &ViewerError) -> StatusCode {
    match error {
        ViewerError::BadRequest(_) | ViewerError::Sim(_) | ViewerError::NotAFile { .. } => {
            StatusCode::BAD_REQUEST
        }
        ViewerError::Replay(IndexError::Io(_)) => StatusCode::INTERNAL_SERVER_ERROR,
        ViewerError::Replay(IndexError::TimedOut)
        | ViewerError::Busy(_)
        | ViewerError::TimedOut { .. } => StatusCode::SERVICE_UNAVAILABLE,
        ViewerError::Replay(_) => StatusCode::BAD_REQUEST,
        ViewerError::WrongHost { .. } => StatusCode::MISDIRECTED_REQUEST,
        ViewerError::WrongOrigin | ViewerError::MissingToken => StatusCode::FORBIDDEN,
        ViewerError::TooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
        ViewerError::Lab(hymas_lab::LabError::NotFound(_))
        | ViewerError::NoSuchReplay { .. }
        | ViewerError::NotOpen { .. }
        | ViewerError::NoDatabase
        | ViewerError::Io { .. } => StatusCode::NOT_FOUND,
        ViewerError::ReplayFolder { .. } => StatusCode::INTERNAL_SERVER_ERROR,
        ViewerError::Lab(_) | ViewerError::Server(_) => StatusCode::INTERNAL_SERVER_ERROR,
    }
}

fn asset(content_type: &'static str, body: &'static str) -> Response {
    ([(header::CONTENT_TYPE, content_type)], body).into_response()
}

/// The page, carrying this server's token: only a page of this origin can read it.
async fn index(State(viewer): State<Viewer>) -> Response {
    let page = INDEX_HTML.replace(TOKEN_PLACEHOLDER, &viewer.token);
    ([(header::CACHE_CONTROL, "no-store")], Html(page)).into_response()
}

async fn not_found(uri: axum::http::Uri) -> Response {
    let path = html_escape(uri.path());
    let body = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>hymas viewer: not found\
         </title></head><body><h1>Not found</h1><p>The viewer has no page at <code>{path}\
         </code>.</p><p><a href=\"/\">Back to the viewer</a></p></body></html>"
    );
    (StatusCode::NOT_FOUND, Html(body)).into_response()
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Runs store work off the async threads.
async fn with_store<T: Send + 'static>(
    viewer: &Viewer,
    work: impl FnOnce(&Store) -> Result<T> + Send + 'static,
) -> Result<T> {
    let db = viewer.db.clone().ok_or(ViewerError::NoDatabase)?;
    tokio::task::spawn_blocking(move || {
        let store = open_store(&db)?;
        work(&store)
    })
    .await
    .map_err(|e| ViewerError::Server(std::io::Error::other(e)))?
}

fn open_store(db: &FsPath) -> Result<Store> {
    if !db.is_file() {
        return Err(ViewerError::Io {
            path: db.display().to_string(),
            reason: std::io::Error::new(std::io::ErrorKind::NotFound, "no such database file"),
        });
    }
    Ok(Store::open(db)?)
}

#[derive(Serialize)]
struct ExperimentRow {
    id: i64,
    kind: String,
    policy: hymas_lab::policies::PolicyKind,
    seed: u64,
    split: hymas_lab::protocol::Split,
    program_version: String,
    model: Option<String>,
    rate: Rate,
}

async fn experiments(State(viewer): State<Viewer>) -> Result<axum::Json<Vec<ExperimentRow>>> {
    let rows = with_store(&viewer, |store| {
        Ok(store
            .experiments()?
            .into_iter()
            .map(|e| ExperimentRow {
                id: e.id,
                kind: e.meta.kind,
                policy: e.meta.policy,
                seed: e.meta.seed,
                split: e.meta.split,
                program_version: e.meta.program_version,
                model: e.meta.model,
                rate: Rate::new(e.successes, e.trials),
            })
            .collect())
    })
    .await?;
    Ok(axum::Json(rows))
}

#[derive(Serialize)]
struct TrialRow {
    index: u64,
    theta_s: f64,
    success: bool,
    reason: hymas_lab::protocol::Reason,
    duration: f64,
}

fn path_error(rejection: PathRejection) -> ViewerError {
    ViewerError::BadRequest(format!("bad address: {}", rejection.body_text()))
}

async fn trials(
    State(viewer): State<Viewer>,
    id: std::result::Result<Path<i64>, PathRejection>,
) -> Result<axum::Json<Vec<TrialRow>>> {
    let Path(id) = id.map_err(path_error)?;
    let rows = with_store(&viewer, move |store| {
        store.experiment(id)?;
        Ok(store
            .trials(id)?
            .into_iter()
            .map(|t| TrialRow {
                index: t.index,
                theta_s: t.theta_s,
                success: t.success,
                reason: t.reason,
                duration: t.duration,
            })
            .collect())
    })
    .await?;
    Ok(axum::Json(rows))
}

async fn trial(
    State(viewer): State<Viewer>,
    ids: std::result::Result<Path<(i64, u64)>, PathRejection>,
) -> Result<axum::Json<Scene>> {
    let Path((experiment, index)) = ids.map_err(path_error)?;
    let scene = with_store(&viewer, move |store| trial_scene(store, experiment, index)).await?;
    Ok(axum::Json(scene))
}

#[derive(Deserialize)]
struct ReplayQuery {
    path: String,
}

async fn replay_by_path(
    State(viewer): State<Viewer>,
    headers: HeaderMap,
    query: std::result::Result<Query<ReplayQuery>, QueryRejection>,
) -> Result<axum::Json<OpenedReplay>> {
    access::require_token(&headers, &viewer.token)?;
    let Query(query) = query.map_err(|_| {
        ViewerError::BadRequest("name the replay file: /api/replay?path=FILE".into())
    })?;
    Ok(axum::Json(viewer.replays.open_path(query.path).await?))
}

async fn replay_upload(
    State(viewer): State<Viewer>,
    headers: HeaderMap,
    body: Body,
) -> Result<axum::Json<OpenedReplay>> {
    access::require_token(&headers, &viewer.token)?;
    let declared = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse().ok());
    Ok(axum::Json(
        viewer.replays.open_upload(declared, body).await?,
    ))
}

#[derive(Deserialize)]
struct FramesQuery {
    #[serde(default)]
    from: usize,
    #[serde(default = "default_count")]
    count: usize,
}

fn default_count() -> usize {
    MAX_FRAMES_PER_REQUEST
}

async fn replay_frames(
    State(viewer): State<Viewer>,
    id: std::result::Result<Path<u64>, PathRejection>,
    query: std::result::Result<Query<FramesQuery>, QueryRejection>,
) -> Result<axum::Json<FramePage>> {
    let Path(id) = id.map_err(path_error)?;
    let Query(query) = query.map_err(|_| {
        ViewerError::BadRequest(format!(
            "frames are asked for as ?from=FIRST&count=N, N at most {MAX_FRAMES_PER_REQUEST}"
        ))
    })?;
    let page = viewer.replays.frames(id, query.from, query.count).await?;
    Ok(axum::Json(page))
}

/// The live connection, for pages of this server only.
async fn live(
    State(viewer): State<Viewer>,
    headers: HeaderMap,
    upgrade: WebSocketUpgrade,
) -> Response {
    if let Err(refused) = access::same_origin(&headers) {
        return refused.into_response();
    }
    upgrade.on_upgrade(move |socket| run_live(socket, viewer.factory, viewer.token))
}

/// A live command as the page sends it over the WebSocket: the command's fields and
/// `token`, which must be this server's. Anything else is a [`ViewerError`], never a panic.
pub fn parse_command(text: &str, token: &str) -> std::result::Result<Command, ViewerError> {
    let mut value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| ViewerError::BadRequest(format!("bad command: {e}")))?;
    let given = value
        .as_object_mut()
        .and_then(|fields| fields.remove("token"));
    access::check_token(given.as_ref().and_then(serde_json::Value::as_str), token)?;
    serde_json::from_value(value).map_err(|e| ViewerError::BadRequest(format!("bad command: {e}")))
}

async fn send(socket: &mut WebSocket, messages: Vec<Message>) -> bool {
    for message in messages {
        let Ok(text) = serde_json::to_string(&message) else {
            return false;
        };
        if socket.send(ws::Message::Text(text.into())).await.is_err() {
            return false;
        }
    }
    true
}

/// One page's live loop: commands in, frames out on a fixed display tick.
async fn run_live(mut socket: WebSocket, factory: Arc<dyn LiveFactory>, token: Arc<str>) {
    let mut session = Session::default();
    let mut next = Instant::now();
    loop {
        let running = session.running();
        let out = tokio::select! {
            incoming = socket.recv() => match incoming {
                Some(Ok(ws::Message::Text(text))) => {
                    let was_running = session.running();
                    let out = match parse_command(&text, &token) {
                        Ok(command) => session.command(factory.as_ref(), command),
                        Err(e) => vec![Message::Error { message: e.to_string() }],
                    };
                    if session.running() && !was_running {
                        next = Instant::now();
                    }
                    out
                }
                Some(Ok(ws::Message::Close(_))) | None | Some(Err(_)) => break,
                Some(Ok(_)) => Vec::new(),
            },
            _ = tokio::time::sleep_until(next), if running => {
                let out = session.tick();
                let period = session.tick_period();
                next += period;
                let now = Instant::now();
                if next < now {
                    next = now;
                }
                out
            }
        };
        if !send(&mut socket, out).await {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_map_to_statuses_a_page_can_show() {
        let missing = ViewerError::Lab(hymas_lab::LabError::NotFound("no trial 9".into()));
        assert_eq!(missing.into_response().status(), StatusCode::NOT_FOUND);
        let bad = ViewerError::BadRequest("x".into());
        assert_eq!(bad.into_response().status(), StatusCode::BAD_REQUEST);
        assert_eq!(html_escape("<a&\">"), "&lt;a&amp;&quot;&gt;");
        let host = ViewerError::WrongHost {
            allowed: "x".into(),
        };
        assert_eq!(
            host.into_response().status(),
            StatusCode::MISDIRECTED_REQUEST
        );
        let token = ViewerError::MissingToken;
        assert_eq!(token.into_response().status(), StatusCode::FORBIDDEN);
    }

    #[test]
    fn a_live_command_without_the_token_is_refused() {
        let token = "0123";
        let pause = parse_command(r#"{"cmd":"pause","token":"0123"}"#, token).unwrap();
        assert_eq!(pause, Command::Pause);
        for text in [
            r#"{"cmd":"pause"}"#,
            r#"{"cmd":"pause","token":"0124"}"#,
            r#"{"cmd":"pause","token":123}"#,
        ] {
            let error = parse_command(text, token).unwrap_err();
            assert!(matches!(error, ViewerError::MissingToken), "{text}");
        }
        let error = parse_command("{", token).unwrap_err().to_string();
        assert!(error.starts_with("bad command:"), "{error}");
    }
}
