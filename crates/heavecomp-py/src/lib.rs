//! Python bindings (`heavecomp._core`). Thin by design (DESIGN.md): each function converts its
//! arguments (dicts → the Rust configuration structs, whose defaults, units and bounds live in
//! Rust), calls one Rust function with the GIL released, and converts back (NumPy arrays inside a
//! dict that the Python package wraps into result objects). Each error kind has its own Python
//! exception class under one base, `HeavecompError`.

use heavecomp_core::model::PositionModel;
use heavecomp_sim::{RunResult, Scenario, SimError};
use numpy::IntoPyArray;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(
    _core,
    HeavecompError,
    pyo3::exceptions::PyException,
    "Base class of every heavecomp error."
);
create_exception!(
    _core,
    ConfigError,
    HeavecompError,
    "A configuration value is out of range, inconsistent or unknown; the message names the field."
);
create_exception!(
    _core,
    DataError,
    HeavecompError,
    "Input data (a heave record, ...) is unusable; the message says where."
);

fn to_py_err(e: SimError) -> PyErr {
    match e {
        SimError::Config(c) => ConfigError::new_err(c.to_string()),
        SimError::Data { .. } => DataError::new_err(e.to_string()),
    }
}

fn parse<T: serde::de::DeserializeOwned>(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<T> {
    pythonize::depythonize(obj).map_err(|e| ConfigError::new_err(format!("{what}: {e}")))
}

fn result_to_py<'py>(py: Python<'py>, r: RunResult) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let t = r.trace;
    let trace = PyDict::new(py);
    trace.set_item("time_s", t.time_s.into_pyarray(py))?;
    trace.set_item("reference_rev", t.reference_rev.into_pyarray(py))?;
    trace.set_item("position_rev", t.position_rev.into_pyarray(py))?;
    trace.set_item("error_rev", t.error_rev.into_pyarray(py))?;
    trace.set_item("velocity_rps", t.velocity_rps.into_pyarray(py))?;
    trace.set_item("model_v", t.model_v.into_pyarray(py))?;
    trace.set_item("valve_v", t.valve_v.into_pyarray(py))?;
    trace.set_item("status", t.status.into_pyarray(py))?;
    trace.set_item("solve_ns", t.solve_ns.into_pyarray(py))?;
    out.set_item("trace", trace)?;
    out.set_item("metrics", pythonize::pythonize(py, &r.metrics)?)?;
    out.set_item("solve_time", pythonize::pythonize(py, &r.solve_time)?)?;
    out.set_item("wall_time_s", r.wall_time_s)?;
    out.set_item("controller", r.controller)?;
    out.set_item("plant", r.plant)?;
    Ok(out)
}

/// Runs one scenario (a dict in the layout of `heavecomp_sim::Scenario`; missing fields take their
/// defaults) and returns a dict with `trace` (NumPy arrays), `metrics`, `solve_time`, `wall_time_s`,
/// `controller` and `plant`. Releases the GIL while simulating.
#[pyfunction]
fn run_scenario<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let sc: Scenario = parse("scenario", scenario)?;
    let r = py.detach(|| heavecomp_sim::run(&sc)).map_err(to_py_err)?;
    result_to_py(py, r)
}

/// The scenario with every default filled in (after merging `scenario`), as a dict.
#[pyfunction]
#[pyo3(signature = (scenario=None))]
fn resolve_scenario<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let sc: Scenario = match scenario {
        Some(s) => parse("scenario", s)?,
        None => Scenario::default(),
    };
    Ok(pythonize::pythonize(py, &sc)?)
}

/// Exact zero-order-hold discretisation of the MPC model (thesis eq. 4.14) at `ts_s`:
/// returns `(phi, gamma)` as nested lists.
#[pyfunction]
#[pyo3(signature = (ts_s, model=None))]
fn discretize_model(
    ts_s: f64,
    model: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Vec<Vec<f64>>, Vec<f64>)> {
    let m: PositionModel = match model {
        Some(m) => parse("model", m)?,
        None => PositionModel::default(),
    };
    m.validate()
        .map_err(|e| ConfigError::new_err(e.to_string()))?;
    if !(ts_s.is_finite() && ts_s > 0.0) {
        return Err(PyValueError::new_err(format!("ts_s = {ts_s} must be > 0")));
    }
    let d = m.discretize(ts_s);
    Ok((d.phi.iter().map(|r| r.to_vec()).collect(), d.gamma.to_vec()))
}

/// The `heavecomp._core` extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HeavecompError", py.get_type::<HeavecompError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("DataError", py.get_type::<DataError>())?;
    m.add_function(wrap_pyfunction!(run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(resolve_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(discretize_model, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
