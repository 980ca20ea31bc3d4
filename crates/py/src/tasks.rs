//! hymas-gym's tasks as Python classes that take and give NumPy arrays.

use hymas_gym::{
    AGENTS, MatchTask, OBSERVATIONS, SHOOT_OBSERVATIONS, Shaping, ShootTask, Split, Team, TeamKind,
    Trial, VssBatch, VssPlayers, VssTask,
};
use hymas_sim::{PlayerId, WorldState};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::to_python;

/// rSoccer's VSS-v0 on hymas's world (`hymas_gym::VssTask`); `hymas.envs.VSSEnv` is the
/// Gymnasium environment around it.
#[pyclass(module = "hymas._hymas", name = "VssTask")]
pub(crate) struct PyVssTask {
    task: VssTask,
}

#[pymethods]
impl PyVssTask {
    #[new]
    #[pyo3(signature = (seed = 0))]
    fn new(seed: u64) -> PyResult<Self> {
        let task = VssTask::new(seed).map_err(to_python)?;
        Ok(Self { task })
    }

    /// Starts an episode, from `seed` when given; returns the first observation (40
    /// float32 values).
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let observation = self.task.reset(seed).map_err(to_python)?;
        Ok(PyArray1::from_slice(py, &observation))
    }

    /// Plays 25 ms with blue robot 0's wheels at `action`, two fractions of rSoccer's top
    /// wheel speed; returns `(observation, reward, terminated, truncated, info)`, `info`
    /// being rSoccer's shaping totals.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<SingleStep<'py>> {
        let action = two_wheels(&action)?;
        let task = &mut self.task;
        let step = py.detach(|| task.step(action)).map_err(to_python)?;
        let observation: [f32; OBSERVATIONS] = step.observation;
        let info = shaping_dict(py, &step.shaping)?;
        Ok((
            PyArray1::from_slice(py, &observation),
            step.reward,
            step.terminated,
            step.truncated,
            info,
        ))
    }

    /// The world's true state: `ball` (x, y, vx, vy), `blue` and `yellow` (a row per
    /// robot in the observation's order: x, y, θ, vx, vy, ω; m, rad, m/s, rad/s), `sent`
    /// (blue robot 0's wheel speeds in the last step, m/s) and `noise` (the other robots'
    /// Ornstein-Uhlenbeck actions: blue 1, 2, yellow 0, 1, 2).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = true_state(py, &self.task.state())?;
        out.set_item("sent", PyArray1::from_slice(py, &self.task.sent()))?;
        let noise: Vec<Vec<f64>> = self.task.noise().iter().map(|n| n.to_vec()).collect();
        let noise = PyArray2::from_vec2(py, &noise).expect("rows of two");
        out.set_item("noise", noise)?;
        Ok(out)
    }

    /// The world now from above: a `(height, width, 3)` uint8 RGB array.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        frame_array(py, self.task.render())
    }

    /// Plays `count` steps with the same `action` in Rust, without coming back to Python,
    /// starting a new episode whenever one ends: the simulator's own cost of a step, which
    /// the benchmarks set against `step`'s.
    fn play(&mut self, py: Python<'_>, count: u64, action: (f64, f64)) -> PyResult<()> {
        let task = &mut self.task;
        py.detach(|| {
            for _ in 0..count {
                let step = task.step([action.0, action.1])?;
                if step.terminated || step.truncated {
                    task.reset(None)?;
                }
            }
            Ok(())
        })
        .map_err(to_python)
    }

    /// Steps played in this episode.
    #[getter]
    fn steps(&self) -> u32 {
        self.task.steps()
    }
}

/// `num_envs` VSS tasks stepped together on `num_threads` threads (`hymas_gym::VssBatch`),
/// with Gymnasium's `NEXT_STEP` autoreset; `hymas.vector.VSSVectorEnv` wraps it.
#[pyclass(module = "hymas._hymas", name = "VssBatch")]
pub(crate) struct PyVssBatch {
    batch: VssBatch,
}

/// A batch step's `(observations, rewards, terminations, truncations, shaping)`.
type BatchArrays<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyDict>,
);

#[pymethods]
impl PyVssBatch {
    #[new]
    fn new(num_envs: usize, num_threads: usize) -> PyResult<Self> {
        let batch = VssBatch::new(num_envs, num_threads).map_err(to_python)?;
        Ok(Self { batch })
    }

    /// Starts every episode, environment `k` from `seeds[k]` when given; returns the
    /// observations, `(num_envs, 40)` float32.
    #[pyo3(signature = (seeds = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Option<Vec<u64>>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let batch = &mut self.batch;
        let observations = py
            .detach(|| batch.reset(seeds.as_deref()))
            .map_err(to_python)?;
        rows(py, observations)
    }

    /// Steps every environment with its row of `actions` (`(num_envs, 2)`), or resets
    /// those whose episode ended at the last step. The arrays are new at every step,
    /// filled in Rust and handed to NumPy without a copy.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<BatchArrays<'py>> {
        let actions = actions.as_array();
        let shape = actions.shape();
        if shape != [self.batch.len(), 2] {
            return Err(PyValueError::new_err(format!(
                "actions must be ({}, 2); these are {shape:?}",
                self.batch.len()
            )));
        }
        // A copy, so that no other Python thread can change them while the GIL is free.
        let actions = actions.iter().copied().collect::<Vec<f64>>();
        let batch = &mut self.batch;
        let step = py.detach(|| batch.step(&actions)).map_err(to_python)?;
        let info = PyDict::new(py);
        let column = |f: fn(&Shaping) -> f64| step.shaping.iter().map(f).collect::<Vec<f64>>();
        info.set_item(
            "goal_score",
            PyArray1::from_vec(py, column(|s| f64::from(s.goal_score))),
        )?;
        info.set_item("move", PyArray1::from_vec(py, column(|s| s.moving)))?;
        info.set_item("ball_grad", PyArray1::from_vec(py, column(|s| s.ball_grad)))?;
        info.set_item("energy", PyArray1::from_vec(py, column(|s| s.energy)))?;
        info.set_item(
            "goals_blue",
            PyArray1::from_vec(py, column(|s| f64::from(s.goals_blue))),
        )?;
        info.set_item(
            "goals_yellow",
            PyArray1::from_vec(py, column(|s| f64::from(s.goals_yellow))),
        )?;
        Ok((
            rows(py, step.observations)?,
            PyArray1::from_vec(py, step.rewards),
            PyArray1::from_vec(py, step.terminated),
            PyArray1::from_vec(py, step.truncated),
            info,
        ))
    }

    /// The number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.batch.len()
    }
}

/// Observations row after row as a `(rows, 40)` array, without copying them.
pub(crate) fn rows(py: Python<'_>, observations: Vec<f32>) -> PyResult<Bound<'_, PyArray2<f32>>> {
    let n = observations.len() / OBSERVATIONS;
    PyArray1::from_vec(py, observations).reshape([n, OBSERVATIONS])
}

/// The paper's shooting experiment, a trial an episode (`hymas_gym::ShootTask`);
/// `hymas.envs.ShootEnv` is the Gymnasium environment around it.
#[pyclass(module = "hymas._hymas", name = "ShootTask")]
pub(crate) struct PyShootTask {
    task: ShootTask,
}

#[pymethods]
impl PyShootTask {
    #[new]
    #[pyo3(signature = (seed = 0))]
    fn new(seed: u64) -> PyResult<Self> {
        let task = ShootTask::new(seed).map_err(to_python)?;
        Ok(Self { task })
    }

    /// Starts an episode: `trial`, a `(run seed, split, index)` of the experiment, when
    /// given, else a collection trial drawn from `seed`. Returns the 14 observed values.
    #[pyo3(signature = (seed = None, trial = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
        trial: Option<(u64, String, u64)>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let trial = match trial {
            Some((seed, split, index)) => {
                let split: Split = split.parse().map_err(|error: hymas_gym::UnknownSplit| {
                    PyValueError::new_err(error.to_string())
                })?;
                Some(Trial { seed, split, index })
            }
            None => None,
        };
        let task = &mut self.task;
        let observation: [f64; SHOOT_OBSERVATIONS] =
            py.detach(|| task.reset(seed, trial)).map_err(to_python)?;
        Ok(PyArray1::from_slice(py, &observation))
    }

    /// Shoots at `angle` (rad from the ball-to-goal-centre direction) and plays the trial
    /// out: `(reward, reason, duration)`.
    fn step(&mut self, py: Python<'_>, angle: f64) -> PyResult<(f64, &'static str, f64)> {
        let task = &mut self.task;
        let step = py.detach(|| task.step(angle)).map_err(to_python)?;
        Ok((step.reward, step.reason, step.duration))
    }

    /// The last trial started, at Step 1, from above, or None before the first reset.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, numpy::PyArray3<u8>>>> {
        self.task
            .render()
            .map(|frame| frame_array(py, frame))
            .transpose()
    }

    /// The trial under way, `(run seed, split, index)`, or None between episodes.
    #[getter]
    fn trial(&self) -> Option<(u64, String, u64)> {
        (self.task.trial()).map(|t| (t.seed, t.split.to_string(), t.index))
    }
}

/// What a one-robot task's step gives Python: `(observation, reward, terminated,
/// truncated, info)`.
pub(crate) type SingleStep<'py> = (
    Bound<'py, PyArray1<f32>>,
    f64,
    bool,
    bool,
    Bound<'py, PyDict>,
);

/// A one-robot action: its two wheel speeds.
pub(crate) fn two_wheels(action: &PyReadonlyArray1<'_, f64>) -> PyResult<[f64; 2]> {
    let action = action.as_slice()?;
    let &[left, right] = action else {
        return Err(PyValueError::new_err(format!(
            "an action is 2 wheel speeds; this one has {}",
            action.len()
        )));
    };
    Ok([left, right])
}

/// A VSS world's true state: `ball` (x, y, vx, vy), `blue` and `yellow` (a row per robot
/// by number: x, y, θ, vx, vy, ω; m, rad, m/s, rad/s).
pub(crate) fn true_state<'py>(py: Python<'py>, state: &WorldState) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let ball = &state.ball;
    let ball = [
        ball.position[0],
        ball.position[1],
        ball.velocity[0],
        ball.velocity[1],
    ];
    out.set_item("ball", PyArray1::from_slice(py, &ball))?;
    for (name, team) in [("blue", Team::Blue), ("yellow", Team::Yellow)] {
        let rows: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                let id = PlayerId::new(team, k);
                let robot = state.robot(id).expect("every robot is in the world");
                let p = robot.pose;
                let v = robot.velocity;
                vec![p.x, p.y, p.theta, v[0], v[1], robot.angular_velocity]
            })
            .collect();
        let rows = PyArray2::from_vec2(py, &rows).expect("rows of six");
        out.set_item(name, rows)?;
    }
    Ok(out)
}

/// rSoccer's `reward_shaping_total` keys.
fn shaping_dict<'py>(py: Python<'py>, shaping: &Shaping) -> PyResult<Bound<'py, PyDict>> {
    let info = PyDict::new(py);
    info.set_item("goal_score", shaping.goal_score)?;
    info.set_item("move", shaping.moving)?;
    info.set_item("ball_grad", shaping.ball_grad)?;
    info.set_item("energy", shaping.energy)?;
    info.set_item("goals_blue", shaping.goals_blue)?;
    info.set_item("goals_yellow", shaping.goals_yellow)?;
    Ok(info)
}

/// VSS-v0's world with all six robots agents (`hymas_gym::VssPlayers`);
/// `hymas.zoo.parallel_env()` is the PettingZoo environment around it.
#[pyclass(module = "hymas._hymas", name = "VssPlayers")]
pub(crate) struct PyVssPlayers {
    players: VssPlayers,
}

#[pymethods]
impl PyVssPlayers {
    #[new]
    #[pyo3(signature = (seed = 0))]
    fn new(seed: u64) -> PyResult<Self> {
        let players = VssPlayers::new(seed).map_err(to_python)?;
        Ok(Self { players })
    }

    /// Starts an episode, from `seed` when given; returns the `(6, 40)` observations,
    /// blue 0, 1, 2 then yellow 0, 1, 2.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let players = &mut self.players;
        let observations = py.detach(|| players.reset(seed)).map_err(to_python)?;
        agent_rows(py, &observations)
    }

    /// The world now from above: a `(height, width, 3)` uint8 RGB array.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        frame_array(py, self.players.render())
    }

    /// Plays 25 ms with each agent's row of `actions` (`(6, 2)`): `(observations, rewards,
    /// terminated, truncated)`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f32>>,
        Bound<'py, PyArray1<f64>>,
        bool,
        bool,
    )> {
        let actions = actions.as_array();
        if actions.shape() != [AGENTS, 2] {
            return Err(PyValueError::new_err(format!(
                "actions must be ({AGENTS}, 2); these are {:?}",
                actions.shape()
            )));
        }
        let actions: [[f64; 2]; AGENTS] =
            std::array::from_fn(|k| [actions[[k, 0]], actions[[k, 1]]]);
        let players = &mut self.players;
        let step = py.detach(|| players.step(actions)).map_err(to_python)?;
        Ok((
            agent_rows(py, &step.observations)?,
            PyArray1::from_slice(py, &step.rewards),
            step.terminated,
            step.truncated,
        ))
    }
}

/// A frame as a `(height, width, 3)` uint8 array, without copying its pixels.
pub(crate) fn frame_array(
    py: Python<'_>,
    frame: hymas_gym::Frame,
) -> PyResult<Bound<'_, numpy::PyArray3<u8>>> {
    let (h, w) = (frame.height as usize, frame.width as usize);
    PyArray1::from_vec(py, frame.rgb).reshape([h, w, 3])
}

fn agent_rows<'py>(
    py: Python<'py>,
    observations: &[[f32; OBSERVATIONS]; AGENTS],
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    rows(py, observations.iter().flatten().copied().collect())
}

/// A full match with blue the agent's (`hymas_gym::MatchTask`); `hymas.envs.MatchEnv` is
/// the Gymnasium environment around it.
#[pyclass(module = "hymas._hymas", name = "MatchTask")]
pub(crate) struct PyMatchTask {
    /// A match's sides are `Send` but not `Sync`; PyO3's classes must be both.
    task: std::sync::Mutex<MatchTask>,
}

impl PyMatchTask {
    fn task(&mut self) -> &mut MatchTask {
        self.task
            .get_mut()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

#[pymethods]
impl PyMatchTask {
    #[new]
    #[pyo3(signature = (opponent = "simple", league = "small", minutes = 5.0, control = "team"))]
    fn new(opponent: &str, league: &str, minutes: f64, control: &str) -> PyResult<Self> {
        let control = match control {
            "team" => hymas_gym::Control::Team,
            "robot" => hymas_gym::Control::Robot,
            other => {
                return Err(PyValueError::new_err(format!(
                    "control={other:?}: the agent drives the \"team\" or one \"robot\""
                )));
            }
        };
        let opponent: TeamKind = opponent
            .parse()
            .map_err(|e: hymas_team::matches::SpecError| PyValueError::new_err(e.to_string()))?;
        let league = league
            .parse()
            .map_err(|e: hymas_sim::UnknownLeague| PyValueError::new_err(e.to_string()))?;
        let task = MatchTask::new(league, opponent, minutes, control).map_err(to_python)?;
        Ok(Self {
            task: std::sync::Mutex::new(task),
        })
    }

    /// Robots a side.
    #[getter]
    fn team_size(&mut self) -> usize {
        self.task().team_size()
    }

    /// Robots the agent drives.
    #[getter]
    fn controlled(&mut self) -> usize {
        self.task().controlled()
    }

    /// Values in an observation.
    #[getter]
    fn observation_size(&mut self) -> usize {
        self.task().observation_size()
    }

    /// The match's world now from above, or None before the first reset.
    fn render<'py>(
        &mut self,
        py: Python<'py>,
    ) -> PyResult<Option<Bound<'py, numpy::PyArray3<u8>>>> {
        self.task()
            .render()
            .map(|frame| frame_array(py, frame))
            .transpose()
    }

    /// Starts a match from `seed`; returns the first observation.
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let task = self.task();
        let observation = py.detach(|| task.reset(seed)).map_err(to_python)?;
        Ok(PyArray1::from_vec(py, observation))
    }

    /// Plays one control cycle with each blue robot's row of `actions`: `(observation,
    /// reward, terminated, (blue goals, yellow goals))`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, f64, bool, (u32, u32))> {
        let actions = actions.as_array();
        if actions.ncols() != 2 {
            return Err(PyValueError::new_err(format!(
                "actions are a row of 2 wheel speeds a robot; these are {:?}",
                actions.shape()
            )));
        }
        let rows: Vec<[f64; 2]> = actions.rows().into_iter().map(|r| [r[0], r[1]]).collect();
        let task = self.task();
        let step = py.detach(|| task.step(&rows)).map_err(to_python)?;
        Ok((
            PyArray1::from_vec(py, step.observation),
            step.reward,
            step.terminated,
            step.score,
        ))
    }
}
