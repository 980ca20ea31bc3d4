//! The `hymas` Python package's extension module, `hymas._hymas`: hymas's tasks
//! (`hymas-gym`) as Python classes that take and give NumPy arrays (`tasks`, and
//! `rsoccer_tasks` for VSSMA-v0 and VSSGk-v0), and matches
//! with a Python object as a side (`team`). The Gymnasium
//! environments around them, their registration and the type stubs are Python
//! (`python/hymas`). Every hymas error is raised as a `hymas.HymasError` (a `ValueError`
//! for bad arguments); PyO3 turns a Rust panic into an exception rather than let it cross.

use pyo3::prelude::*;

mod errors;
mod long_work;
mod rsoccer_tasks;
mod tasks;
mod team;
mod tools;

use errors::HymasError;
use hymas_gym::{OBSERVATIONS, SHOOT_OBSERVATIONS};
use rsoccer_tasks::{PyVssKeeper, PyVssMulti};
use tasks::{PyMatchTask, PyShootTask, PyVssBatch, PyVssPlayers, PyVssTask};

#[pymodule]
fn _hymas(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add("HymasError", module.py().get_type::<HymasError>())?;
    module.add("OBSERVATIONS", OBSERVATIONS)?;
    module.add("MAX_STEPS", hymas_gym::MAX_STEPS)?;
    module.add("STEP_SECONDS", hymas_gym::STEP_SECONDS)?;
    module.add("RSOCCER_MAX_V", hymas_gym::RSOCCER_MAX_V)?;
    module.add_class::<PyVssTask>()?;
    module.add_class::<PyVssBatch>()?;
    module.add_class::<PyShootTask>()?;
    module.add_class::<PyVssPlayers>()?;
    module.add_class::<PyMatchTask>()?;
    module.add_class::<PyVssMulti>()?;
    module.add_class::<PyVssKeeper>()?;
    module.add_function(wrap_pyfunction!(team::match_json, module)?)?;
    module.add_function(wrap_pyfunction!(team::series_of_json, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::series_json, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::series_reports_json, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::grid_cells, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::grid_rows_json, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::grid_report_json, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::reproduce_json, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::collect_json, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::train_json, module)?)?;
    module.add_function(wrap_pyfunction!(long_work::evaluate_json, module)?)?;
    module.add_function(wrap_pyfunction!(tools::roles_solve_json, module)?)?;
    module.add_function(wrap_pyfunction!(tools::rbf_fit, module)?)?;
    module.add_function(wrap_pyfunction!(tools::read_replay, module)?)?;
    module.add_class::<tools::PyRbfNetwork>()?;
    module.add("SHOOT_OBSERVATIONS", SHOOT_OBSERVATIONS)?;
    Ok(())
}
