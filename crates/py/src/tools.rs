//! The generic crates from Python: role assignment (`hymas-roles`) and RBF networks
//! (`hymas-rbf`) on NumPy arrays.

use hymas_rbf::{Dataset, Fit, HybridParams, LogisticParams, ParamGuard, RbfNetwork};
use hymas_roles::ProblemFile;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Solves a role-assignment problem given as the JSON `hymas roles solve` reads; returns
/// the report `hymas roles solve --json` prints.
#[pyfunction(name = "roles_solve_json")]
pub(crate) fn roles_solve_json(problem: &str) -> PyResult<String> {
    let file = ProblemFile::from_json(problem).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let report = file
        .solve()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(serde_json::to_string(&report).expect("a report is JSON"))
}

/// A trained Gaussian RBF network (`hymas_rbf::RbfNetwork`); `hymas.rbf.fit` makes one.
#[pyclass(module = "hymas._hymas", name = "RbfNetwork")]
pub(crate) struct PyRbfNetwork {
    network: RbfNetwork,
}

fn rows(array: &PyReadonlyArray2<'_, f64>) -> (usize, usize, Vec<f64>) {
    let view = array.as_array();
    let (n, m) = (view.nrows(), view.ncols());
    (n, m, view.iter().copied().collect())
}

fn rbf_error(error: hymas_rbf::RbfError) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// Trains a network on `inputs` (rows) and `targets` (rows): a regression by the hybrid
/// method (k-means centres, least-squares weights), or, with `classify`, logistic outputs
/// for 0/1 targets.
#[pyfunction(name = "rbf_fit")]
#[pyo3(signature = (inputs, targets, centres = 20, classify = false, ridge = 1e-6, seed = 1))]
pub(crate) fn rbf_fit(
    py: Python<'_>,
    inputs: PyReadonlyArray2<'_, f64>,
    targets: PyReadonlyArray2<'_, f64>,
    centres: usize,
    classify: bool,
    ridge: f64,
    seed: u64,
) -> PyResult<PyRbfNetwork> {
    let (n, n_inputs, x) = rows(&inputs);
    let (m, n_outputs, y) = rows(&targets);
    if n != m {
        return Err(PyValueError::new_err(format!(
            "{n} input rows and {m} target rows"
        )));
    }
    let data = Dataset::new(n_inputs, n_outputs, x, y).map_err(rbf_error)?;
    let mut hybrid = HybridParams::new(centres).seed(seed);
    hybrid.ridge = ridge;
    let network = py.detach(|| {
        if classify {
            LogisticParams::new(hybrid).check()?.fit(&data)
        } else {
            hybrid.check()?.fit(&data)
        }
    });
    Ok(PyRbfNetwork {
        network: network.map_err(rbf_error)?,
    })
}

#[pymethods]
impl PyRbfNetwork {
    /// The outputs for each row of `inputs`: an `(n, outputs)` array.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        inputs: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (n, _, x) = rows(&inputs);
        let out = self.network.predict(&x).map_err(rbf_error)?;
        PyArray1::from_vec(py, out).reshape([n, self.network.n_outputs()])
    }

    /// The network as the JSON file `hymas rbf fit` writes and `hymas rbf predict` reads.
    fn to_json(&self) -> PyResult<String> {
        self.network.to_json().map_err(rbf_error)
    }

    /// A network from such a JSON text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let network = RbfNetwork::from_json(text).map_err(rbf_error)?;
        Ok(Self { network })
    }

    /// Inputs it takes.
    #[getter]
    fn n_inputs(&self) -> usize {
        self.network.n_inputs()
    }

    /// Outputs it gives.
    #[getter]
    fn n_outputs(&self) -> usize {
        self.network.n_outputs()
    }
}

/// A replay (`hymas match --record`, `hymas sim run --record`) read as columns: `time`
/// (frames), `ball` (frames x 4: x, y, vx, vy), `robots` (frames x robots x 6: x, y, θ,
/// vx, vy, ω, in `ids`' order), `ids` ("blue 0", ...) and `header` (its JSON). A malformed
/// line is a `ValueError` naming it; a file that cannot be read an `OSError`.
#[pyfunction(name = "read_replay")]
pub(crate) fn read_replay<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let file = std::fs::File::open(&path)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{}: {e}", path.display())))?;
    let replay = hymas_sim::Replay::read(std::io::BufReader::new(file))
        .map_err(|e| PyValueError::new_err(format!("{}: {e}", path.display())))?;
    let ids: Vec<hymas_sim::PlayerId> = (replay.frames.first())
        .map(|f| f.state.robots.iter().map(|r| r.id).collect())
        .unwrap_or_default();
    let frames = replay.frames.len();
    let mut time = Vec::with_capacity(frames);
    let mut ball = Vec::with_capacity(frames * 4);
    let mut robots = Vec::with_capacity(frames * ids.len() * 6);
    for frame in &replay.frames {
        let state = &frame.state;
        time.push(state.time);
        let b = &state.ball;
        ball.extend([b.position[0], b.position[1], b.velocity[0], b.velocity[1]]);
        for id in &ids {
            match state.robot(*id) {
                Some(r) => robots.extend([
                    r.pose.x,
                    r.pose.y,
                    r.pose.theta,
                    r.velocity[0],
                    r.velocity[1],
                    r.angular_velocity,
                ]),
                None => robots.extend([f64::NAN; 6]),
            }
        }
    }
    let out = pyo3::types::PyDict::new(py);
    out.set_item("time", PyArray1::from_vec(py, time))?;
    out.set_item("ball", PyArray1::from_vec(py, ball).reshape([frames, 4])?)?;
    let robots = PyArray1::from_vec(py, robots).reshape([frames, ids.len(), 6])?;
    out.set_item("robots", robots)?;
    let names: Vec<String> = ids.iter().map(|id| id.to_string()).collect();
    out.set_item("ids", names)?;
    let header = serde_json::to_string(&replay.header).expect("a header is JSON");
    out.set_item("header", header)?;
    Ok(out)
}
