//! rSoccer's other two VSS environments as Python classes: `VSSMA-v0`'s three robots
//! against hymas's simple team and `VSSGk-v0`'s goalkeeper against hymas's attacker.

use hymas_gym::{KeeperShaping, OBSERVATIONS, VssKeeper, VssMulti};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::to_python;
use crate::tasks::{SingleStep, frame_array, rows, true_state, two_wheels};

/// rSoccer's VSSMA-v0: the three blue robots against hymas's simple team
/// (`hymas_gym::VssMulti`); `hymas.envs.VSSMAEnv` wraps it.
#[pyclass(module = "hymas._hymas", name = "VssMulti")]
pub(crate) struct PyVssMulti {
    /// A match's sides are `Send` but not `Sync`; PyO3's classes must be both.
    task: std::sync::Mutex<VssMulti>,
}

impl PyVssMulti {
    fn task(&mut self) -> &mut VssMulti {
        self.task
            .get_mut()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

#[pymethods]
impl PyVssMulti {
    #[new]
    fn new() -> Self {
        Self {
            task: std::sync::Mutex::new(VssMulti::new()),
        }
    }

    /// The match's world now from above, a `(height, width, 3)` uint8 RGB array; `None`
    /// before the first reset.
    fn render<'py>(
        &mut self,
        py: Python<'py>,
    ) -> PyResult<Option<Bound<'py, numpy::PyArray3<u8>>>> {
        self.task()
            .render()
            .map(|frame| frame_array(py, frame))
            .transpose()
    }

    /// Starts an episode from the kick-off; the `(3, 40)` observations.
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let task = self.task();
        let observations = py.detach(|| task.reset(seed)).map_err(to_python)?;
        rows(py, observations.iter().flatten().copied().collect())
    }

    /// Plays 25 ms with each blue robot's row of `actions` (`(3, 2)`): `(observations,
    /// rewards, terminated, truncated)`.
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
        if actions.shape() != [3, 2] {
            return Err(PyValueError::new_err(format!(
                "actions must be (3, 2); these are {:?}",
                actions.shape()
            )));
        }
        let actions: [[f64; 2]; 3] = std::array::from_fn(|k| [actions[[k, 0]], actions[[k, 1]]]);
        let task = self.task();
        let step = py.detach(|| task.step(actions)).map_err(to_python)?;
        Ok((
            rows(py, step.observations.iter().flatten().copied().collect())?,
            PyArray1::from_slice(py, &step.rewards),
            step.terminated,
            step.truncated,
        ))
    }
}

/// rSoccer's VSSGk-v0: blue robot 0 keeps goal against hymas's attacker
/// (`hymas_gym::VssKeeper`); `hymas.envs.VSSGkEnv` wraps it.
#[pyclass(module = "hymas._hymas", name = "VssKeeper")]
pub(crate) struct PyVssKeeper {
    task: VssKeeper,
}

#[pymethods]
impl PyVssKeeper {
    #[new]
    #[pyo3(signature = (seed = 0))]
    fn new(seed: u64) -> PyResult<Self> {
        let task = VssKeeper::new(seed).map_err(to_python)?;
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

    /// Plays 25 ms with the keeper's wheels at `action`, two fractions of rSoccer's top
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
        Ok((
            PyArray1::from_slice(py, &observation),
            step.reward,
            step.terminated,
            step.truncated,
            keeper_dict(py, &step.shaping)?,
        ))
    }

    /// The world's true state: `ball` (x, y, vx, vy), `blue` and `yellow` (a row per
    /// robot by number: x, y, θ, vx, vy, ω; m, rad, m/s, rad/s).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        true_state(py, &self.task.state())
    }

    /// The world now from above: a `(height, width, 3)` uint8 RGB array.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        frame_array(py, self.task.render())
    }
}

/// rSoccer's `reward_shaping_total` keys of `VSSGk-v0`; those its code never adds to
/// (`move`, `ball_grad`, `energy`, `goals_blue`) stay 0 as there.
fn keeper_dict<'py>(py: Python<'py>, shaping: &KeeperShaping) -> PyResult<Bound<'py, PyDict>> {
    let info = PyDict::new(py);
    info.set_item("goal_score", shaping.goal_score)?;
    info.set_item("move", 0.0)?;
    info.set_item("ball_grad", 0.0)?;
    info.set_item("energy", 0.0)?;
    info.set_item("goals_blue", 0)?;
    info.set_item("goals_yellow", shaping.goals_yellow)?;
    info.set_item("defense", shaping.defense)?;
    info.set_item("ball_leave_area", shaping.ball_leave_area)?;
    info.set_item("move_y", shaping.move_y)?;
    info.set_item("distance_own_goal_bar", shaping.distance_own_goal_bar)?;
    Ok(info)
}
