//! The `hymas` Python package's extension module, `hymas._hymas`: hymas's tasks
//! (`hymas-gym`) as Python classes that take and give NumPy arrays. The Gymnasium
//! environments around them, their registration and the type stubs are Python
//! (`python/hymas`). Every hymas error is raised as a `hymas.HymasError` (a `ValueError`
//! for bad arguments); PyO3 turns a Rust panic into an exception rather than let it cross.

use hymas_gym::{GymError, OBSERVATIONS, Shaping, Team, VssTask};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(
    _hymas,
    HymasError,
    PyException,
    "The base of every error hymas raises."
);

/// A hymas error as the Python exception it stands for.
fn to_python(error: GymError) -> PyErr {
    match error {
        GymError::NotAnAction { .. } => PyValueError::new_err(error.to_string()),
        _ => HymasError::new_err(error.to_string()),
    }
}

/// rSoccer's VSS-v0 on hymas's world (`hymas_gym::VssTask`); `hymas.envs.VSSEnv` is the
/// Gymnasium environment around it.
#[pyclass(module = "hymas._hymas", name = "VssTask")]
struct PyVssTask {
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
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f32>>,
        f64,
        bool,
        bool,
        Bound<'py, PyDict>,
    )> {
        let action = action.as_slice()?;
        let &[left, right] = action else {
            return Err(PyValueError::new_err(format!(
                "an action is 2 wheel speeds; this one has {}",
                action.len()
            )));
        };
        let task = &mut self.task;
        let step = py.detach(|| task.step([left, right])).map_err(to_python)?;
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
        let state = self.task.state();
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
            let rows: Vec<Vec<f64>> = (self.task.team(team).iter())
                .map(|id| {
                    let robot = state.robot(*id).expect("every robot is in the world");
                    let p = robot.pose;
                    let v = robot.velocity;
                    vec![p.x, p.y, p.theta, v[0], v[1], robot.angular_velocity]
                })
                .collect();
            let rows = PyArray2::from_vec2(py, &rows).expect("rows of six");
            out.set_item(name, rows)?;
        }
        out.set_item("sent", PyArray1::from_slice(py, &self.task.sent()))?;
        let noise: Vec<Vec<f64>> = self.task.noise().iter().map(|n| n.to_vec()).collect();
        let noise = PyArray2::from_vec2(py, &noise).expect("rows of two");
        out.set_item("noise", noise)?;
        Ok(out)
    }

    /// Steps played in this episode.
    #[getter]
    fn steps(&self) -> u32 {
        self.task.steps()
    }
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

#[pymodule]
fn _hymas(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add("HymasError", module.py().get_type::<HymasError>())?;
    module.add("OBSERVATIONS", OBSERVATIONS)?;
    module.add("MAX_STEPS", hymas_gym::MAX_STEPS)?;
    module.add("STEP_SECONDS", hymas_gym::STEP_SECONDS)?;
    module.add("RSOCCER_MAX_V", hymas_gym::RSOCCER_MAX_V)?;
    module.add_class::<PyVssTask>()?;
    Ok(())
}
