//! Long work from Python, interruptible: a series of matches and the shooting experiment.
//! The work runs on a thread of its own while the caller's thread, the GIL released, wakes
//! every few milliseconds to let Python's own Ctrl-C handler speak (`check_signals`); an
//! interrupt stops the work between units (a match, a trial), as the CLI's Ctrl-C does,
//! and is raised as `KeyboardInterrupt`.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::Duration;

use hymas_lab::config::Config;
use hymas_lab::experiments::{Progress, ReproduceOptions, reproduce};
use hymas_lab::grid::{GridCells, GridRow, grid_json};
use hymas_lab::store::Store;
use hymas_team::matches::{MatchReport, MatchSetup, SeriesReport, TeamKind, play_series_watched};
use hymas_team::shooting::{GeometricShot, ShotDecision};
use hymas_watch::Watch;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

use crate::errors::HymasError;

/// How often the caller's thread looks for Ctrl-C while the work runs.
const SIGNAL_PERIOD: Duration = Duration::from_millis(20);

/// Stops the work once set.
#[derive(Clone, Default)]
struct Stop(Arc<AtomicBool>);

impl<D: ?Sized> Watch<D> for Stop {
    fn done(&self, _: &D) {}
    fn stopped(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl Progress for Stop {
    fn start(&self, _: &str, _: u64) {}
    fn finish(&self) {}
}

/// Runs `work` on a thread of its own, watched by a [`Stop`] that Ctrl-C sets; returns its
/// result, or the `KeyboardInterrupt` once the work has stopped.
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce(Stop) -> T + Send + 'static,
) -> PyResult<T> {
    let stop = Stop::default();
    let handle = {
        let stop = stop.clone();
        // A pool of the work's own, not rayon's global one: threads do not survive a fork,
        // and a pool made before one (in a parent that ran a series) would wait forever
        // in the child. Its threads end with the work.
        let pool = rayon::ThreadPoolBuilder::new()
            .thread_name(|k| format!("hymas-work-{k}"))
            .build()
            .map_err(|error| HymasError::new_err(format!("cannot start threads: {error}")))?;
        thread::Builder::new()
            .name("hymas-work".into())
            .spawn(move || pool.install(|| work(stop)))
            .map_err(|error| HymasError::new_err(format!("cannot start a thread: {error}")))?
    };
    let mut interrupted = None;
    while !handle.is_finished() {
        py.detach(|| thread::sleep(SIGNAL_PERIOD));
        if interrupted.is_none()
            && let Err(error) = py.check_signals()
        {
            stop.0.store(true, Ordering::Relaxed);
            interrupted = Some(error);
        }
    }
    let done = handle
        .join()
        .map_err(|_| HymasError::new_err("the work panicked; this is a bug in hymas"))?;
    match interrupted {
        Some(error) => Err(error),
        None => Ok(done),
    }
}

fn kind(name: &str, text: &str) -> PyResult<TeamKind> {
    match text.parse::<TeamKind>() {
        Ok(TeamKind::External) | Err(_) => Err(PyValueError::new_err(format!(
            "{name}={text:?}: a series side is \"hymas\", \"simple\" or an object with a \
             play(view) method"
        ))),
        Ok(kind) => Ok(kind),
    }
}

/// Plays `matches` matches, seeds `seed..`, and returns the series report as `hymas match
/// --series N --json` prints it.
#[pyfunction(name = "series_json")]
#[pyo3(signature = (matches, blue = "hymas", yellow = "simple", seed = 1, minutes = 5.0, league = "middle"))]
pub(crate) fn series_json(
    py: Python<'_>,
    matches: u64,
    blue: &str,
    yellow: &str,
    seed: u64,
    minutes: f64,
    league: &str,
) -> PyResult<String> {
    let (setup, reports) = play(py, matches, (blue, yellow), seed, minutes, league)?;
    let series = SeriesReport::of(&setup, &reports);
    Ok(series.to_json(false).to_string())
}

/// Plays `matches` matches, seeds `seed..`, and returns each one's report as `hymas match
/// --json` prints it: a part of a series, which `series_of_json` reports whole.
#[pyfunction(name = "series_reports_json")]
#[pyo3(signature = (matches, blue = "hymas", yellow = "simple", seed = 1, minutes = 5.0, league = "middle"))]
pub(crate) fn series_reports_json(
    py: Python<'_>,
    matches: u64,
    blue: &str,
    yellow: &str,
    seed: u64,
    minutes: f64,
    league: &str,
) -> PyResult<Vec<String>> {
    let (_, reports) = play(py, matches, (blue, yellow), seed, minutes, league)?;
    Ok(reports
        .iter()
        .map(|report| serde_json::to_string(report).expect("a report is JSON"))
        .collect())
}

/// The series' setup and its matches' reports, played on every core, interruptibly.
fn play(
    py: Python<'_>,
    matches: u64,
    (blue, yellow): (&str, &str),
    seed: u64,
    minutes: f64,
    league: &str,
) -> PyResult<(MatchSetup, Vec<MatchReport>)> {
    if !(1..=10_000).contains(&matches) {
        return Err(PyValueError::new_err(format!(
            "matches={matches}: a series is 1 to 10000 matches"
        )));
    }
    let (config, mut setup) = crate::team::match_setup(league, seed, minutes)?;
    setup.blue = kind("blue", blue)?;
    setup.yellow = kind("yellow", yellow)?;
    let shot: Arc<dyn ShotDecision> = Arc::new(GeometricShot);
    let played = {
        let setup = setup.clone();
        interruptible(py, move |stop| {
            play_series_watched(&config.sim, &config.team, &setup, &shot, matches, &stop)
        })?
    };
    let reports: Vec<MatchReport> = played.map_err(crate::team::team_error)?;
    Ok((setup, reports))
}

/// How many cells the grid `grid` (a grid file's TOML) makes over the configuration
/// `config` (a `--config` file's TOML, or empty).
#[pyfunction(name = "grid_cells")]
#[pyo3(signature = (grid, config = ""))]
pub(crate) fn grid_cells(grid: &str, config: &str) -> PyResult<usize> {
    let cells = GridCells::read(grid, config, "the grid").map_err(lab_error)?;
    Ok(cells.cells.len())
}

/// Plays `count` cells of the grid from cell `first` (from 0) and returns each row as JSON:
/// a part of a grid, which `grid_report_json` reports whole.
#[pyfunction(name = "grid_rows_json")]
#[pyo3(signature = (grid, first, count, config = ""))]
pub(crate) fn grid_rows_json(
    py: Python<'_>,
    grid: &str,
    first: usize,
    count: usize,
    config: &str,
) -> PyResult<Vec<String>> {
    let cells = GridCells::read(grid, config, "the grid").map_err(lab_error)?;
    let total = cells.cells.len();
    if first.checked_add(count).is_none_or(|end| end > total) {
        return Err(PyValueError::new_err(format!(
            "cells {first} to {}: the grid has {total}",
            first.saturating_add(count)
        )));
    }
    let done = interruptible(py, move |stop| {
        (cells.cells[first..first + count].iter())
            .map(|cell| {
                let row = cells.play(cell, &stop)?;
                Ok(serde_json::to_string(&row).expect("a row is JSON"))
            })
            .collect::<Result<Vec<String>, hymas_lab::LabError>>()
    })?;
    done.map_err(lab_error)
}

/// The grid's report, as `hymas sweep run --json` prints it (but its last newline), from
/// every row's JSON in cell order.
#[pyfunction(name = "grid_report_json")]
pub(crate) fn grid_report_json(rows: Vec<String>) -> PyResult<String> {
    let rows = (rows.iter().enumerate())
        .map(|(k, text)| {
            serde_json::from_str::<GridRow>(text)
                .map_err(|e| PyValueError::new_err(format!("row {k} is not a grid row: {e}")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(serde_json::to_string_pretty(&grid_json(&rows)).expect("a report is JSON"))
}

/// The paper's shooting experiment end to end, as `hymas shoot reproduce --json` prints
/// it, its experiments stored in the SQLite file `db`.
#[pyfunction(name = "reproduce_json")]
#[pyo3(signature = (db, seed = 1, eval_trials = 3000))]
pub(crate) fn reproduce_json(
    py: Python<'_>,
    db: std::path::PathBuf,
    seed: u64,
    eval_trials: u64,
) -> PyResult<String> {
    if eval_trials == 0 {
        return Err(PyValueError::new_err("eval_trials must be at least 1"));
    }
    let options = ReproduceOptions {
        seed,
        eval_trials,
        ..ReproduceOptions::default()
    };
    let done = interruptible(py, move |stop| {
        let mut store = Store::open(&db)?;
        let experiment = Config::default().experiment();
        let reproduction = reproduce(&mut store, &experiment, &options, &stop)?;
        Ok::<_, hymas_lab::LabError>(reproduction.report.to_json().to_string())
    })?;
    done.map_err(lab_error)
}

/// A stored experiment's id and rate, as a JSON object.
fn outcome_json(outcome: &hymas_lab::experiments::Outcome) -> String {
    let mut json = serde_json::to_value(outcome.rate()).expect("a rate is JSON");
    json["experiment"] = outcome.id.into();
    json.to_string()
}

/// A lab error as the Python exception it stands for: a database that could not be
/// opened, read or written is the file's fault (`OSError`), a missing or wrong model the
/// argument's (`ValueError`).
fn lab_error(error: hymas_lab::LabError) -> PyErr {
    match error {
        hymas_lab::LabError::Interrupted => HymasError::new_err("interrupted"),
        error @ hymas_lab::LabError::Store { .. } => PyOSError::new_err(error.to_string()),
        error @ (hymas_lab::LabError::MissingModel { .. }
        | hymas_lab::LabError::WrongModel { .. }
        | hymas_lab::LabError::NoVariant(_)
        | hymas_lab::LabError::Grid { .. }
        | hymas_lab::LabError::ConfigValue { .. }
        | hymas_lab::LabError::ConfigSyntax { .. }) => PyValueError::new_err(error.to_string()),
        error => HymasError::new_err(error.to_string()),
    }
}

/// The paper's data collection: `trials` random-angle trials under `seed`, stored in
/// `db` as a `collect` experiment; its id and rate.
#[pyfunction(name = "collect_json")]
#[pyo3(signature = (db, seed = 1, trials = 1000))]
pub(crate) fn collect_json(
    py: Python<'_>,
    db: std::path::PathBuf,
    seed: u64,
    trials: u64,
) -> PyResult<String> {
    let done = interruptible(py, move |stop| {
        let mut store = Store::open(&db)?;
        let experiment = Config::default().experiment();
        hymas_lab::experiments::collect(&mut store, &experiment, seed, trials, &stop)
    })?;
    Ok(outcome_json(&done.map_err(lab_error)?))
}

/// Trains `policy` (rbf-paper or rbf-success) on the collection experiment `experiment`
/// of `db` (the newest when None): `{"model": its file's JSON, "training": ..., "experiment": id}`.
#[pyfunction(name = "train_json")]
#[pyo3(signature = (db, policy = "rbf-success", experiment = None, seed = 1))]
pub(crate) fn train_json(
    py: Python<'_>,
    db: std::path::PathBuf,
    policy: &str,
    experiment: Option<i64>,
    seed: u64,
) -> PyResult<String> {
    let policy = policy
        .parse::<hymas_lab::policies::PolicyKind>()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let model = policy.model().ok_or_else(|| {
        PyValueError::new_err(format!(
            "{policy} learns nothing; train rbf-paper or rbf-success"
        ))
    })?;
    let request = hymas_lab::experiments::TrainRequest {
        model,
        experiment,
        seed,
        paper_variant: hymas_team::shooting::PaperVariant::Paper,
    };
    let trained = py.detach(|| {
        let store = Store::open_existing(&db)?;
        hymas_lab::experiments::train(&store, &request)
    });
    let trained = trained.map_err(lab_error)?;
    let model = trained
        .model
        .to_json()
        .map_err(|e| HymasError::new_err(e.to_string()))?;
    let json = serde_json::json!({
        "model": serde_json::from_str::<serde_json::Value>(&model).expect("a model is JSON"),
        "training": trained.training,
        "experiment": trained.experiment,
    });
    Ok(json.to_string())
}

/// Scores `policy` on `trials` evaluation scenarios under `seed`, with `model` (a model
/// file's JSON text) for rbf-paper and rbf-success, stored in `db`; its id and rate.
#[pyfunction(name = "evaluate_json")]
#[pyo3(signature = (db, policy, model = None, seed = 1, trials = 300))]
pub(crate) fn evaluate_json(
    py: Python<'_>,
    db: std::path::PathBuf,
    policy: &str,
    model: Option<String>,
    seed: u64,
    trials: u64,
) -> PyResult<String> {
    let policy = policy
        .parse::<hymas_lab::policies::PolicyKind>()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let model = model
        .map(|text| hymas_team::shooting::ShotModel::from_json(&text))
        .transpose()
        .map_err(|e| PyValueError::new_err(format!("the model: {e}")))?;
    let request = hymas_lab::experiments::EvalRequest {
        policy,
        model,
        seed,
        trials,
    };
    let done = interruptible(py, move |stop| {
        let mut store = Store::open(&db)?;
        let experiment = Config::default().experiment();
        hymas_lab::experiments::evaluate(&mut store, &experiment, request, &stop)
    })?;
    Ok(outcome_json(&done.map_err(lab_error)?))
}
