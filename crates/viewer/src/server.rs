//! The HTTP server: the embedded page, the JSON API over replays and the experiment store,
//! and the live WebSocket.

use std::net::{Ipv4Addr, SocketAddr};
use std::path::{Path as FsPath, PathBuf};
use std::sync::Arc;

use axum::Router;
use axum::body::Bytes;
use axum::extract::rejection::{PathRejection, QueryRejection};
use axum::extract::ws::{self, WebSocket, WebSocketUpgrade};
use axum::extract::{DefaultBodyLimit, Path, Query, State};
use axum::http::{StatusCode, header};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::get;
use hymas_lab::{Rate, Store};
use hymas_sim::{Replay, SimConfig};
use serde::{Deserialize, Serialize};
use tokio::net::TcpListener;
use tokio::time::Instant;

use crate::error::{Result, ViewerError};
use crate::live::{LiveFactory, MatchFactory};
use crate::scene::{Scene, trial_scene};
use crate::session::{Command, Message, Session};

const INDEX_HTML: &str = include_str!("../assets/index.html");
const VIEWER_JS: &str = include_str!("../assets/viewer.js");
const VIEWER_CSS: &str = include_str!("../assets/viewer.css");

/// The largest replay the page may upload (bytes): about an hour of 5v5 at 60 Hz.
pub const MAX_UPLOAD: usize = 512 * 1024 * 1024;

/// The viewer server: what it serves and where live matches come from.
#[derive(Clone)]
pub struct Viewer {
    db: Option<PathBuf>,
    factory: Arc<dyn LiveFactory>,
}

impl Viewer {
    /// A viewer over the experiment store at `db` (if any), whose live matches are the
    /// soccer teams with default settings on `config`'s fields ([`MatchFactory`]).
    pub fn new(config: SimConfig, db: Option<PathBuf>) -> Self {
        Self {
            db,
            factory: Arc::new(MatchFactory {
                sim: config,
                team: hymas_team::TeamConfig::default(),
            }),
        }
    }

    /// The same viewer with live matches from `factory`.
    pub fn with_factory(mut self, factory: Arc<dyn LiveFactory>) -> Self {
        self.factory = factory;
        self
    }

    /// The routes: `/` (the page), `/api/...` (JSON), `/ws` (live).
    pub fn router(self) -> Router {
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
            .route("/ws", get(live))
            .fallback(not_found)
            .layer(DefaultBodyLimit::max(MAX_UPLOAD))
            .with_state(self)
    }

    /// Serves on `listener` until the process ends.
    pub async fn serve(self, listener: TcpListener) -> Result<()> {
        axum::serve(listener, self.router())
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
        let status = match &self {
            ViewerError::BadRequest(_) | ViewerError::Replay(_) | ViewerError::Sim(_) => {
                StatusCode::BAD_REQUEST
            }
            ViewerError::Lab(hymas_lab::LabError::NotFound(_))
            | ViewerError::NoDatabase
            | ViewerError::Io { .. } => StatusCode::NOT_FOUND,
            ViewerError::Lab(_) | ViewerError::Server(_) => StatusCode::INTERNAL_SERVER_ERROR,
        };
        json_error(status, self.to_string())
    }
}

fn asset(content_type: &'static str, body: &'static str) -> Response {
    ([(header::CONTENT_TYPE, content_type)], body).into_response()
}

async fn index() -> Html<&'static str> {
    Html(INDEX_HTML)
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
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such database file"),
        });
    }
    Ok(Store::open(db)?)
}

#[derive(Serialize)]
struct ExperimentRow {
    id: i64,
    kind: String,
    policy: String,
    seed: u64,
    split: hymas_lab::Split,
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
    reason: hymas_lab::Reason,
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
    query: std::result::Result<Query<ReplayQuery>, QueryRejection>,
) -> Result<axum::Json<Scene>> {
    let Query(query) = query.map_err(|_| {
        ViewerError::BadRequest("name the replay file: /api/replay?path=FILE".into())
    })?;
    let path = query.path;
    let scene = tokio::task::spawn_blocking(move || -> Result<Scene> {
        let file = std::fs::File::open(&path).map_err(|source| ViewerError::Io {
            path: path.clone(),
            source,
        })?;
        Ok(Replay::read(std::io::BufReader::new(file))?.into())
    })
    .await
    .map_err(|e| ViewerError::Server(std::io::Error::other(e)))??;
    Ok(axum::Json(scene))
}

async fn replay_upload(body: Bytes) -> Result<axum::Json<Scene>> {
    let scene = tokio::task::spawn_blocking(move || -> Result<Scene> {
        Ok(Replay::read(body.as_ref())?.into())
    })
    .await
    .map_err(|e| ViewerError::Server(std::io::Error::other(e)))??;
    Ok(axum::Json(scene))
}

async fn live(State(viewer): State<Viewer>, upgrade: WebSocketUpgrade) -> Response {
    upgrade.on_upgrade(move |socket| run_live(socket, viewer.factory))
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
async fn run_live(mut socket: WebSocket, factory: Arc<dyn LiveFactory>) {
    let mut session = Session::default();
    let mut next = Instant::now();
    loop {
        let running = session.running();
        let out = tokio::select! {
            incoming = socket.recv() => match incoming {
                Some(Ok(ws::Message::Text(text))) => {
                    let was_running = session.running();
                    let out = match serde_json::from_str::<Command>(&text) {
                        Ok(command) => session.command(factory.as_ref(), command),
                        Err(e) => vec![Message::Error { message: format!("bad command: {e}") }],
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
    }
}
