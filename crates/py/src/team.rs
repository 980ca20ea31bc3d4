//! A Python object as a side of a hymas match (`hymas.match(blue=my_team, ...)`): every
//! control cycle the match's loop gives it the side's view and takes its wheel speeds, as
//! it does the hymas and simple sides, through the match layer's `MatchSide`.

use std::sync::{Arc, Mutex};

use hymas_lab::config::Config;
use hymas_team::TeamError;
use hymas_team::matches::{
    ExternalSide, Match, MatchReport, MatchSetup, MatchSide, SeriesReport, SideContext, SideInput,
    SideOutput, SideTally, TeamKind,
};
use hymas_team::perception::{GameView, SharedView};
use hymas_team::shooting::{GeometricShot, ShotDecision};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::errors::HymasError;

/// The Python side: its object, the view the match writes, and where a Python exception
/// raised in it is kept for the caller.
struct PythonSide {
    team: Py<PyAny>,
    colour: hymas_sim::Team,
    view: SharedView,
    numbers: Vec<u8>,
    raised: Arc<Mutex<Option<PyErr>>>,
}

impl MatchSide for PythonSide {
    fn play(&mut self, _input: &SideInput<'_>) -> hymas_team::Result<SideOutput> {
        let view = self
            .view
            .read()
            .expect("the match writes views whole")
            .clone();
        // The match loop runs with the GIL released; the callback takes it back, on the
        // thread that called hymas.match.
        Python::attach(|py| {
            let commands = view_dict(py, &view)
                .and_then(|view| self.team.bind(py).call_method1("play", (view,)))
                .and_then(|wheels| commands(&wheels, self.colour, &self.numbers));
            match commands {
                Ok(commands) => Ok(SideOutput {
                    commands,
                    ..SideOutput::default()
                }),
                Err(error) => {
                    let message = error.to_string();
                    *self.raised.lock().expect("one match at a time") = Some(error);
                    Err(TeamError::Parameter {
                        field: "the Python side".into(),
                        message,
                    })
                }
            }
        })
    }

    fn robot_failed(&mut self, number: u8, _time: f64) {
        self.numbers.retain(|n| *n != number);
    }

    fn robot_joined(
        &mut self,
        number: u8,
        _robot_type: &hymas_sim::RobotType,
        _pose: hymas_sim::Pose,
    ) -> hymas_team::Result<()> {
        self.numbers.push(number);
        Ok(())
    }

    fn tally(&self) -> SideTally {
        SideTally::default()
    }
}

/// The side's view as a dict: `time`, `time_left`, `score` (for, against), `defends`
/// ("left" or "right"), `ball` (x, y, vx, vy, or None before it is seen), `robots` (its
/// own: number, x, y, θ, vx, vy) and `opponents` (x, y, θ), all filtered from the camera.
fn view_dict<'py>(py: Python<'py>, view: &GameView) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("time", view.time)?;
    out.set_item("time_left", view.time_left)?;
    out.set_item("score", view.score)?;
    let defends = match view.defends {
        hymas_sim::Side::Left => "left",
        hymas_sim::Side::Right => "right",
    };
    out.set_item("defends", defends)?;
    let ball = view.ball.as_ref().map(|b| {
        let ([x, y], [vx, vy]) = (b.position, b.velocity);
        (x, y, vx, vy)
    });
    out.set_item("ball", ball)?;
    let robots = view.mates.iter().filter(|m| m.powered).map(|m| {
        let (p, v) = (m.estimate.pose, m.estimate.velocity);
        (m.number, p.x, p.y, p.theta, v[0], v[1])
    });
    out.set_item("robots", PyList::new(py, robots)?)?;
    let opponents = view.opponents.iter().map(|p| (p.x, p.y, p.theta));
    out.set_item("opponents", PyList::new(py, opponents)?)?;
    Ok(out)
}

/// The side's wheel speeds from what its `play` returned: a dict from robot number to
/// (left, right) in m/s.
fn commands(
    wheels: &Bound<'_, PyAny>,
    colour: hymas_sim::Team,
    numbers: &[u8],
) -> PyResult<Vec<(hymas_sim::PlayerId, hymas_sim::WheelCommand)>> {
    let wheels = wheels.cast::<PyDict>().map_err(|_| {
        PyValueError::new_err("play must return a dict from robot number to (left, right) m/s")
    })?;
    let mut out = Vec::with_capacity(wheels.len());
    for (number, pair) in wheels.iter() {
        let number: u8 = number.extract()?;
        if !numbers.contains(&number) {
            return Err(PyValueError::new_err(format!(
                "play returned wheel speeds for robot {number}, which the side does not have \
                 (it has {numbers:?})"
            )));
        }
        let pair = pair.cast::<PyTuple>().map_err(|_| {
            PyValueError::new_err(format!(
                "robot {number}'s wheel speeds must be a tuple (left, right)"
            ))
        })?;
        let (left, right): (f64, f64) = pair.extract()?;
        out.push((
            hymas_sim::PlayerId::new(colour, number),
            hymas_sim::WheelCommand::new(left, right),
        ));
    }
    Ok(out)
}

/// Cycles between two looks for Ctrl-C: a simulated second.
const SIGNAL_CYCLES: u64 = 60;

/// Which side a `blue=` or `yellow=` argument names.
enum SideArg {
    Kind(TeamKind),
    Python(Py<PyAny>),
}

fn side_arg(name: &str, value: &Bound<'_, PyAny>) -> PyResult<SideArg> {
    if let Ok(text) = value.extract::<String>() {
        return match text.parse::<TeamKind>() {
            Ok(TeamKind::External) | Err(_) => Err(PyValueError::new_err(format!(
                "{name}={text:?}: a side is \"hymas\", \"simple\" or an object with a play(view) method"
            ))),
            Ok(kind) => Ok(SideArg::Kind(kind)),
        };
    }
    if !value.hasattr("play")? {
        return Err(PyValueError::new_err(format!(
            "{name}: a side is \"hymas\", \"simple\" or an object with a play(view) method"
        )));
    }
    Ok(SideArg::Python(value.clone().unbind()))
}

/// Plays a match and returns its report as the CLI's `hymas match --json` prints it.
#[pyfunction(name = "match_json")]
#[pyo3(signature = (blue, yellow, seed = 1, minutes = 5.0, league = "middle"))]
pub(crate) fn match_json(
    py: Python<'_>,
    blue: &Bound<'_, PyAny>,
    yellow: &Bound<'_, PyAny>,
    seed: u64,
    minutes: f64,
    league: &str,
) -> PyResult<String> {
    let (config, mut setup) = match_setup(league, seed, minutes)?;
    let shot: Arc<dyn ShotDecision> = Arc::new(GeometricShot);
    let raised = Arc::new(Mutex::new(None));
    let mut external = None;
    for (colour, name, value) in [
        (hymas_sim::Team::Blue, "blue", blue),
        (hymas_sim::Team::Yellow, "yellow", yellow),
    ] {
        let kind = match side_arg(name, value)? {
            SideArg::Kind(kind) => kind,
            SideArg::Python(team) => {
                if external.is_some() {
                    return Err(PyValueError::new_err(
                        "one side of a match can be a Python object, not both",
                    ));
                }
                external = Some((colour, team));
                TeamKind::External
            }
        };
        match colour {
            hymas_sim::Team::Blue => setup.blue = kind,
            hymas_sim::Team::Yellow => setup.yellow = kind,
        }
    }
    let game = match external {
        None => Match::new(&config.sim, &config.team, &setup, shot),
        Some((colour, team)) => {
            let raised = raised.clone();
            let make: ExternalSide<'_> = Box::new(move |context: &SideContext<'_>| {
                let numbers = (0..context.setup.team_size as u8).collect();
                Ok(Box::new(PythonSide {
                    team,
                    colour: context.colour,
                    view: context.view.clone(),
                    numbers,
                    raised,
                }) as Box<dyn MatchSide>)
            });
            Match::with_external(&config.sim, &config.team, &setup, shot, (colour, make))
        }
    };
    let mut game = game.map_err(team_error)?;
    let played = py.detach(|| {
        let mut cycles = 0u64;
        while !game.is_over() {
            game.step(false).map_err(team_error)?;
            cycles += 1;
            // Ctrl-C, once a simulated second, between cycles: the extension installs no
            // handler of its own, Python's sets the flag this reads.
            if cycles % SIGNAL_CYCLES == 0 {
                Python::attach(|py| py.check_signals())?;
            }
        }
        Ok::<_, PyErr>(())
    });
    if let Some(error) = raised.lock().expect("the match is over").take() {
        return Err(error);
    }
    played?;
    let report = game.report();
    Ok(serde_json::to_string(&report).expect("a report is JSON"))
}

/// The series report, as `hymas match --series N --json` prints it (but its last newline),
/// of matches played one
/// by one with `match_json` from seed `seed` on (a series with a Python side), from the
/// reports it returned; `blue` and `yellow` name the sides (`"external"` for Python's).
#[pyfunction(name = "series_of_json")]
#[pyo3(signature = (reports, blue, yellow, seed = 1, minutes = 5.0, league = "middle"))]
pub(crate) fn series_of_json(
    reports: Vec<String>,
    blue: &str,
    yellow: &str,
    seed: u64,
    minutes: f64,
    league: &str,
) -> PyResult<String> {
    let (_, mut setup) = match_setup(league, seed, minutes)?;
    let kind = |name: &str, text: &str| {
        text.parse::<TeamKind>()
            .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
    };
    setup.blue = kind("blue", blue)?;
    setup.yellow = kind("yellow", yellow)?;
    let reports = (reports.iter().enumerate())
        .map(|(k, text)| {
            let report: MatchReport = serde_json::from_str(text).map_err(|e| {
                PyValueError::new_err(format!("report {k} is not a match report: {e}"))
            })?;
            let expected = seed.checked_add(k as u64);
            if Some(report.seed) != expected {
                return Err(PyValueError::new_err(format!(
                    "report {k} is of seed {}, not {}: a series' matches run from its seed on",
                    report.seed,
                    seed.wrapping_add(k as u64)
                )));
            }
            Ok(report)
        })
        .collect::<PyResult<Vec<_>>>()?;
    let series = SeriesReport::of(&setup, &reports);
    Ok(serde_json::to_string_pretty(&series.to_json(false)).expect("a report is JSON"))
}

/// The defaults and a match of `minutes` in `league` (by name) from `seed`, hymas
/// against simple until the caller says otherwise.
pub(crate) fn match_setup(league: &str, seed: u64, minutes: f64) -> PyResult<(Config, MatchSetup)> {
    let config = Config::default();
    let league = league
        .parse()
        .map_err(|e: hymas_sim::UnknownLeague| PyValueError::new_err(e.to_string()))?;
    let team_size = config.sim.league_spec(league).team_size;
    let mut setup = MatchSetup::new(league, team_size, seed);
    setup.minutes = minutes;
    Ok((config, setup))
}

/// A team error as the Python exception it stands for.
pub(crate) fn team_error(error: TeamError) -> PyErr {
    match error {
        TeamError::Parameter { .. } | TeamError::Match { .. } => {
            PyValueError::new_err(error.to_string())
        }
        other => HymasError::new_err(other.to_string()),
    }
}
