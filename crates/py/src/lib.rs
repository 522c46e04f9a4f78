//! `slither._core`: the Rust core behind the Python `slither` package.
//! Plain lists, tuples and JSON text cross the boundary;
//! `python/slither/__init__.py` turns them into NumPy arrays, dicts and
//! Gymnasium envs. Everything slow runs with the GIL released.
//!
//! - [`envs`]: the Gymnasium envs' core (one env, n envs in threads, the
//!   reference trace the tests compare against);
//! - [`worlds`]: mazes, occupancy grids, map files and A*;
//! - [`navigation`]: the navigator and the evaluation, started as the CLI
//!   starts them (`slither_nav::RunSetup`, `NavRun`), policy files and
//!   Python callables as local policies;
//! - [`sim`]: the simulator and the gait layer alone, for other engines.

mod envs;
mod navigation;
mod sim;
mod worlds;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use slither_nav::Sample;
use slither_task::LocalNavConfig;

/// A Rust error as Python's `ValueError`, its message kept.
fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An action must have `dim` finite entries.
fn check_action(action: &[f32], dim: usize) -> PyResult<()> {
    if action.len() != dim {
        return Err(PyValueError::new_err(format!("action must have {dim} entries, got {}", action.len())));
    }
    if action.iter().any(|a| !a.is_finite()) {
        return Err(PyValueError::new_err("action entries must be finite"));
    }
    Ok(())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<envs::CoreEnv>()?;
    m.add_class::<envs::CoreVecEnv>()?;
    m.add_class::<worlds::PyMaze>()?;
    m.add_class::<worlds::PyGrid>()?;
    m.add_class::<sim::PySim>()?;
    m.add_class::<navigation::PyPolicyFile>()?;
    m.add_class::<navigation::PyEvaluation>()?;
    m.add_class::<sim::PyGait>()?;
    m.add_function(wrap_pyfunction!(envs::reference_trace, m)?)?;
    m.add_function(wrap_pyfunction!(worlds::load_map, m)?)?;
    m.add_function(wrap_pyfunction!(navigation::navigate, m)?)?;
    m.add_function(wrap_pyfunction!(navigation::save_policy, m)?)?;
    m.add_function(wrap_pyfunction!(navigation::suite, m)?)?;
    m.add("OBS_DIM", slither_task::OBS_DIM)?;
    // Columns of `navigate(..., trajectory=True)`'s rows (trajectory.csv's).
    m.add("TRAJECTORY_COLUMNS", Sample::columns(LocalNavConfig::default().sim.robot.n_links - 1))?;
    Ok(())
}
