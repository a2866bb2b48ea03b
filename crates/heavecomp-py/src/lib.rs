//! Python bindings (`heavecomp._core`). Thin by design (DESIGN.md): each function converts its
//! arguments (dicts → the Rust configuration structs, whose defaults, units and bounds live in
//! Rust), calls one Rust function with the GIL released, and converts back (NumPy arrays inside a
//! dict that the Python package wraps into result objects). Each error kind has its own Python
//! exception class under one base, `HeavecompError`.

use heavecomp_core::model::PositionModel;
use heavecomp_core::mru::{nmea, tss1};
use heavecomp_core::predict::{self, PredictorSpec};
use heavecomp_core::units::M_PER_REV;
use heavecomp_sim::plant::hydraulic::{HydraulicParams, HydraulicPlant};
use heavecomp_sim::prediction::{self, ScoreOptions};
use heavecomp_sim::reference::{set_point_series, ReferenceConfig};
use heavecomp_sim::trace::{Column, COLUMNS};
use heavecomp_sim::{RunResult, Scenario, SimError};
use numpy::PyReadonlyArray1;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, Ordering};

create_exception!(
    heavecomp._core,
    HeavecompError,
    pyo3::exceptions::PyException,
    "Base class of every heavecomp error."
);
create_exception!(
    heavecomp._core,
    ConfigError,
    HeavecompError,
    "A configuration value is out of range, inconsistent or unknown; the message names the field."
);
create_exception!(
    heavecomp._core,
    DataError,
    HeavecompError,
    "Input data (a heave record, ...) is unusable; the message says where."
);

/// The Python exception of a Rust error, variant by variant, with the offending field's path as
/// `.field` and (an out-of-range value) its `.bound` and `.value` as attributes.
fn to_py_err(e: SimError) -> PyErr {
    match e {
        SimError::Config(c) => config_err(c),
        SimError::Interrupted { .. } => {
            pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string())
        }
        SimError::Data { field, .. } => {
            with_attrs(DataError::new_err(e.to_string()), field, None, None)
        }
    }
}

fn config_err(c: heavecomp_core::ConfigError) -> PyErr {
    use heavecomp_core::ConfigError as C;
    let msg = c.to_string();
    match c {
        C::OutOfRange {
            field,
            value,
            bound,
        } => with_attrs(ConfigError::new_err(msg), field, Some(bound), Some(value)),
        C::NotFinite { field, value } => with_attrs(
            ConfigError::new_err(msg),
            field,
            Some("finite"),
            Some(value),
        ),
        C::Inconsistent { field, .. } => with_attrs(ConfigError::new_err(msg), field, None, None),
    }
}

fn with_attrs(err: PyErr, field: &str, bound: Option<&str>, value: Option<f64>) -> PyErr {
    Python::attach(|py| {
        let v = err.value(py);
        // setting attributes on a fresh exception instance cannot fail
        let _ = v.setattr("field", field);
        let _ = v.setattr("bound", bound);
        let _ = v.setattr("value", value);
    });
    err
}

/// Deepest nesting of dicts and lists accepted in a configuration (a scenario is 5 deep).
const MAX_DEPTH: usize = 32;

/// `obj` converted into a configuration struct, after checking its nesting iteratively (a deep or
/// self-containing dict would otherwise overflow the stack). An error names the field's full path
/// (`what` and the path inside) and suggests the nearest name for an unknown one.
fn parse<T: serde::de::DeserializeOwned>(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<T> {
    check_nesting(what, obj)?;
    let (path, msg) = match deserialize::<T>(obj) {
        Ok(v) => return Ok(v),
        Err(e) => e,
    };
    let path = refine_path::<T>(obj, path);
    let field = std::iter::once(what.to_string())
        .chain(path)
        .collect::<Vec<_>>()
        .join(".");
    let msg = heavecomp_core::error::with_suggestion(&msg);
    Err(with_attrs(
        ConfigError::new_err(format!("{field}: {msg}")),
        &field,
        None,
        None,
    ))
}

/// Deserialises `obj`; an error as (the path serde reached, the message).
fn deserialize<T: serde::de::DeserializeOwned>(
    obj: &Bound<'_, PyAny>,
) -> Result<T, (Vec<String>, String)> {
    let mut de = pythonize::Depythonizer::from_object(obj);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e
            .path()
            .iter()
            .map(|s| s.to_string())
            .filter(|s| s != "?")
            .collect();
        (path, e.inner().to_string())
    })
}

/// serde loses the path inside an internally tagged table (`{"kind": ...}`: the reference, the
/// plant, the controller): find the key at fault below `path` — the one whose removal (or, for a
/// required one, a neutral number in its place) makes the error go away, or a table below holding
/// such a key — and descend to it.
fn refine_path<T: serde::de::DeserializeOwned>(
    root: &Bound<'_, PyAny>,
    path: Vec<String>,
) -> Vec<String> {
    culprit::<T>(root, &path).unwrap_or(path)
}

fn culprit<T: serde::de::DeserializeOwned>(
    root: &Bound<'_, PyAny>,
    path: &[String],
) -> Option<Vec<String>> {
    if path.len() >= MAX_DEPTH {
        return None;
    }
    let table = lookup(root, path)?.cast_into::<PyDict>().ok()?;
    let keys: Vec<String> = table
        .keys()
        .iter()
        .filter_map(|k| k.extract().ok())
        .filter(|k| k != "kind")
        .collect();
    let zero = 0.0_f64.into_pyobject(root.py()).ok()?.into_any();
    let below = |key: &String| [path, std::slice::from_ref(key)].concat();
    for key in &keys {
        for value in [None, Some(zero.clone())] {
            let fixed =
                replaced(root, path, key, value).is_ok_and(|c| deserialize::<T>(&c).is_ok());
            if fixed {
                return Some(culprit::<T>(root, &below(key)).unwrap_or_else(|| below(key)));
            }
        }
    }
    // a required table whose own field is at fault
    keys.iter().find_map(|key| culprit::<T>(root, &below(key)))
}

fn lookup<'py>(root: &Bound<'py, PyAny>, path: &[String]) -> Option<Bound<'py, PyAny>> {
    let mut node = root.clone();
    for key in path {
        node = node.cast::<PyDict>().ok()?.get_item(key).ok()??;
    }
    Some(node)
}

/// `root` with the table at `path` copied and its `key` removed (`None`) or replaced; the tables
/// on the way are copied, the rest shared.
fn replaced<'py>(
    root: &Bound<'py, PyAny>,
    path: &[String],
    key: &str,
    value: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let table = root.cast::<PyDict>()?.copy()?;
    match path.split_first() {
        None => match value {
            None => table.del_item(key)?,
            Some(v) => table.set_item(key, v)?,
        },
        Some((head, rest)) => {
            let child = table
                .get_item(head)?
                .ok_or_else(|| ConfigError::new_err("path"))?;
            table.set_item(head, replaced(&child, rest, key, value)?)?;
        }
    }
    Ok(table.into_any())
}

/// Errors if `obj` nests dicts, lists or tuples deeper than [`MAX_DEPTH`] or contains itself.
/// Iterative (an explicit stack), so it cannot overflow on what it rejects.
fn check_nesting(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<()> {
    use pyo3::types::{PyList, PyTuple};
    let too_deep = || {
        with_attrs(
            ConfigError::new_err(format!(
                "{what}: nested deeper than {MAX_DEPTH} levels (or contains itself)"
            )),
            what,
            None,
            None,
        )
    };
    let mut stack = vec![(obj.clone(), 1usize)];
    let mut visited = 0usize;
    while let Some((o, depth)) = stack.pop() {
        let children: Vec<Bound<'_, PyAny>> = if let Ok(d) = o.cast::<PyDict>() {
            d.values().iter().collect()
        } else if let Ok(l) = o.cast::<PyList>() {
            l.iter().collect()
        } else if let Ok(t) = o.cast::<PyTuple>() {
            t.iter().collect()
        } else {
            continue;
        };
        visited += children.len();
        // a container shared many times over (or itself) is walked once per reference: bound the work
        if depth > MAX_DEPTH || visited > 50_000_000 {
            return Err(too_deep());
        }
        stack.extend(children.into_iter().map(|c| (c, depth + 1)));
    }
    Ok(())
}

fn result_to_py<'py>(py: Python<'py>, r: RunResult) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let trace = PyDict::new(py);
    for (name, column) in r.trace.into_columns() {
        match column {
            Column::F64(v) => trace.set_item(name, v.into_pyarray(py))?,
            Column::U8(v) => trace.set_item(name, v.into_pyarray(py))?,
        }
    }
    out.set_item("trace", trace)?;
    out.set_item("metrics", pythonize::pythonize(py, &r.metrics)?)?;
    out.set_item("true_metrics", pythonize::pythonize(py, &r.true_metrics)?)?;
    out.set_item(
        "sensor_metrics",
        pythonize::pythonize(py, &r.sensor_metrics)?,
    )?;
    out.set_item(
        "payload_metrics",
        pythonize::pythonize(py, &r.payload_metrics)?,
    )?;
    out.set_item("solve_time", pythonize::pythonize(py, &r.solve_time)?)?;
    out.set_item("wall_time_s", r.wall_time_s)?;
    out.set_item("controller", r.controller)?;
    out.set_item("plant", r.plant)?;
    out.set_item("fault", pythonize::pythonize(py, &r.fault)?)?;
    out.set_item("hydraulics", pythonize::pythonize(py, &r.hydraulics)?)?;
    out.set_item("touchdown", pythonize::pythonize(py, &r.touchdown)?)?;
    out.set_item("transitions", pythonize::pythonize(py, &r.transitions)?)?;
    out.set_item("safety", pythonize::pythonize(py, &r.safety)?)?;
    Ok(out)
}

/// Runs one scenario (a dict in the layout of `heavecomp_sim::Scenario`; missing fields take their
/// defaults) and returns a dict with `trace` (NumPy arrays), `metrics`, `true_metrics` (a noisy
/// reference's, against the noise-free set-point; else None), `payload_metrics` (an elastic
/// cable's payload motion; else None), `touchdown` (with a seabed, the payload's first contact;
/// else None), `transitions` (each mode request and the largest command step and tension change
/// after it), `safety` (with a line guard, what it did; else None), `solve_time`, `wall_time_s`,
/// `controller` and `plant`, and `scenario`: the scenario as it ran (`Scenario::resolve`).
/// Releases the GIL while simulating.
#[pyfunction]
fn run_scenario<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let sc: Scenario = parse("scenario", scenario)?;
    let resolved = sc.resolve().map_err(to_py_err)?;
    let r = interruptible(py, |stop| heavecomp_sim::runner::run_until(&resolved, stop))?;
    let out = result_to_py(py, r.map_err(to_py_err)?)?;
    out.set_item("scenario", pythonize::pythonize(py, &resolved)?)?;
    Ok(out)
}

/// Runs `f` on a worker thread with the GIL released while this thread checks for signals every
/// 50 ms: Ctrl-C sets the stop flag `f` polls, and its `KeyboardInterrupt` is raised once `f` has
/// returned (within one controller sample).
fn interruptible<T: Send>(py: Python<'_>, f: impl FnOnce(&AtomicBool) -> T + Send) -> PyResult<T> {
    use std::sync::mpsc::{channel, RecvTimeoutError};
    let stop = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let (done, finished) = channel();
        let finished = std::sync::Mutex::new(finished); // shared with the GIL-free closure below
        let stop = &stop;
        let worker = scope.spawn(move || {
            let out = f(stop);
            let _ = done.send(()); // the receiver waits for it; a closed channel changes nothing
            out
        });
        let mut signal = Ok(());
        loop {
            let wait = py.detach(|| match finished.lock() {
                Ok(rx) => rx.recv_timeout(std::time::Duration::from_millis(50)),
                Err(_) => Err(RecvTimeoutError::Disconnected),
            });
            if !matches!(wait, Err(RecvTimeoutError::Timeout)) {
                break;
            }
            if signal.is_ok() {
                signal = py.check_signals();
                if signal.is_err() {
                    stop.store(true, Ordering::Relaxed);
                }
            }
        }
        let out = worker
            .join()
            .map_err(|_| HeavecompError::new_err("the simulation thread panicked"))?;
        signal.map(|()| out)
    })
}

/// The hydraulic plant's right-hand side ẏ = f(y) at state `y` (10 slots, see
/// `heavecomp_sim::plant::hydraulic::slot`) with the spool settled at the signal `valve_v` — for
/// checking the integrator against a reference one.
#[pyfunction]
fn hydraulic_derivative<'py>(
    py: Python<'py>,
    plant: &Bound<'py, PyAny>,
    y: Vec<f64>,
    valve_v: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = hydraulic_plant(plant)?;
    let y: [f64; 10] = y
        .try_into()
        .map_err(|_| DataError::new_err("y: must have 10 values"))?;
    let x = p.initial_state_at(valve_v).spool.x;
    Ok(p.derivative(&y, x).to_vec().into_pyarray(py))
}

/// The hydraulic plant integrated with its own method from rest for `n_steps` steps of `dt_s`
/// at the constant signal `valve_v` (spool settled there from the start): an (n + 1) × 10 array
/// of states, and the fault if one stopped it.
#[pyfunction]
fn hydraulic_trajectory<'py>(
    py: Python<'py>,
    plant: &Bound<'py, PyAny>,
    valve_v: f64,
    dt_s: f64,
    n_steps: usize,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Option<String>)> {
    use heavecomp_sim::plant::Plant;
    let p = hydraulic_plant(plant)?;
    if !(dt_s > 0.0 && dt_s <= 1e-3) || n_steps > 10_000_000 {
        return Err(ConfigError::new_err(format!(
            "dt_s = {dt_s} must be in (0, 0.001] s and n_steps = {n_steps} at most 1e7"
        )));
    }
    let (rows, fault) = py.detach(|| {
        let mut x = p.initial_state_at(valve_v);
        let mut rows = vec![x.y.to_vec()];
        for _ in 0..n_steps {
            p.step(&mut x, valve_v, dt_s);
            if x.fault.is_some() {
                break;
            }
            rows.push(x.y.to_vec());
        }
        (rows, x.fault.map(|f| format!("{} = {}", f.state, f.value)))
    });
    Ok((PyArray2::from_vec2(py, &rows)?, fault))
}

fn hydraulic_plant(plant: &Bound<'_, PyAny>) -> PyResult<HydraulicPlant> {
    let p: HydraulicParams = parse("plant", plant)?;
    HydraulicPlant::new(&p).map_err(config_err)
}

/// Payload control for the plant's load (`heavecomp_core::pipeline::PayloadCompensation` from the
/// cable's stiffness and the payload's weight, default damping), or None for a torque load.
#[pyfunction]
fn payload_compensation<'py>(
    py: Python<'py>,
    load: &Bound<'py, PyAny>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    use heavecomp_sim::plant::hydraulic::load::LoadParams;
    match parse::<LoadParams>("plant.load", load)? {
        LoadParams::Cable(c) => Ok(Some(pythonize::pythonize(py, &c.payload_compensation())?)),
        LoadParams::Torque { .. } => Ok(None),
    }
}

/// A layered drum's revolutions that pay out each of `lines_m` from its start
/// (`heavecomp_core::drum::Drum::rev_for_line`), and its capacity [m].
#[pyfunction]
fn drum_turns(drum: &Bound<'_, PyAny>, lines_m: Vec<f64>) -> PyResult<(Vec<f64>, f64)> {
    let d = heavecomp_core::drum::Drum::new(&parse("drum", drum)?).map_err(config_err)?;
    Ok((
        lines_m.iter().map(|&l| d.rev_for_line(l)).collect(),
        d.capacity_m(),
    ))
}

/// The scenario as it runs (`Scenario::resolve`: every rule applied, every default filled in), as
/// a dict.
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
    Ok(pythonize::pythonize(py, &sc.resolve().map_err(to_py_err)?)?)
}

/// The real-time runtime's configuration (`heavecomp-rt run --config`) and the HIL plant's
/// (`heavecomp-hil plant --config`) that run `scenario` on the machine, as dicts
/// (`heavecomp_hil::from_scenario`): `motion_format` is "tss1" or "psxn23", `mru_rate_hz` the
/// sensor's rate, `key_file` the plant protocol's key (as the files name it), `smoothing_samples`
/// the sensor's smoothing (None: 0.1 s of samples).
#[pyfunction]
#[pyo3(signature = (scenario, motion_format, mru_rate_hz, key_file, smoothing_samples=None))]
fn runtime_configs<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    motion_format: &str,
    mru_rate_hz: f64,
    key_file: std::path::PathBuf,
    smoothing_samples: Option<usize>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    use heavecomp_hil::from_scenario::{hil_config, rt_config, Sensor};
    use heavecomp_rt::config::MotionFormat;
    let sc: Scenario = parse("scenario", scenario)?;
    let format = match motion_format {
        "tss1" => MotionFormat::Tss1,
        "psxn23" => MotionFormat::Psxn23,
        other => {
            return Err(ConfigError::new_err(format!(
                "motion format {other:?} unknown; known: tss1, psxn23"
            )))
        }
    };
    let sensor = Sensor {
        format,
        rate_hz: mru_rate_hz,
        smoothing_samples,
    };
    let rt_err = |e: heavecomp_rt::runtime::RtError| match e {
        heavecomp_rt::runtime::RtError::Config(heavecomp_rt::config::RtConfigError::Value(c)) => {
            config_err(c)
        }
        e => ConfigError::new_err(e.to_string()),
    };
    let rt = rt_config(&sc, sensor, &key_file).map_err(rt_err)?;
    let hil = hil_config(&sc, sensor, &key_file).map_err(rt_err)?;
    Ok((
        pythonize::pythonize(py, &rt)?,
        pythonize::pythonize(py, &hil)?,
    ))
}

/// Writes a new pre-shared key for the authenticated plant protocol to `path` (readable by its
/// owner only; an existing file is never overwritten: `heavecomp-rt keygen`).
#[pyfunction]
fn write_key(path: std::path::PathBuf) -> PyResult<()> {
    heavecomp_rt::auth::Key::generate()
        .and_then(|k| k.write_new(&path))
        .map_err(pyo3::exceptions::PyOSError::new_err)
}

/// The recorded identified model of a simulated plant (a dict in the layout of `PlantConfig`), or
/// None if its parameters differ from the defaults whose models are recorded (`--controller best`
/// then needs its model identified).
#[pyfunction]
fn recorded_model<'py>(
    py: Python<'py>,
    plant: &Bound<'py, PyAny>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    let p: heavecomp_sim::plant::PlantConfig = parse("plant", plant)?;
    heavecomp_sim::scenario::recorded_model(&p)
        .map(|m| Ok(pythonize::pythonize(py, &m)?))
        .transpose()
}

/// The recorded values of a tuning profile of `best` (`default`, `noisy-sensor`, `cable`,
/// `short-cable`), or the untuned values for `untuned`.
#[pyfunction]
fn best_profile<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    use heavecomp_core::best::{Profile, TunedValues};
    let v = if name == "untuned" {
        TunedValues::default()
    } else {
        let p = Profile::RECORDED
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| {
                let names: Vec<_> = Profile::RECORDED.iter().map(|p| p.name()).collect();
                ConfigError::new_err(format!(
                    "profile = {name:?} is not one of {}",
                    names.join(", ")
                ))
            })?;
        TunedValues::recorded(p).map_err(config_err)?
    };
    Ok(pythonize::pythonize(py, &v)?)
}

/// Tuned values (a dict; missing ones untuned) checked against the tuning space (`tuned.*`
/// fields): the complete set as a dict.
#[pyfunction]
fn check_tuned<'py>(py: Python<'py>, values: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    use heavecomp_core::best::{Prefix, TunedValues};
    let v: TunedValues = parse("tuned", values)?;
    v.validate(Prefix::Tuned).map_err(config_err)?;
    Ok(pythonize::pythonize(py, &v)?)
}

/// The set-point of a reference (a dict in the layout of `ReferenceConfig`) at t = k·ts for the
/// duration (default: the reference's own length, else 20 s): a dict of NumPy arrays `time_s`,
/// `heave_m` (= set-point × π·0.4064 m) and `reference_rev`. Raises `ConfigError` for an open-loop
/// reference.
#[pyfunction]
#[pyo3(signature = (reference, ts_s=0.05, duration_s=None))]
fn reference_series<'py>(
    py: Python<'py>,
    reference: &Bound<'py, PyAny>,
    ts_s: f64,
    duration_s: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let r: ReferenceConfig = parse("reference", reference)?;
    let sc = Scenario {
        reference: r,
        duration_s,
        ..Default::default()
    };
    let duration = sc.duration().map_err(to_py_err)?;
    if !(ts_s.is_finite() && ts_s > 0.0 && ts_s <= duration) {
        return Err(ConfigError::new_err(format!(
            "ts_s = {ts_s} must be > 0 and at most the duration {duration} s"
        )));
    }
    let n = (duration / ts_s + 1e-9).floor() as usize + 1;
    let series = py
        .detach(|| set_point_series(&sc.reference, ts_s, n))
        .map_err(to_py_err)?;
    let Some(heavecomp_sim::reference::SetPointSeries {
        time_s: t,
        reference_rev: rev,
    }) = series
    else {
        return Err(ConfigError::new_err(
            "reference: an open-loop valve profile has no set-point to export",
        ));
    };
    let out = PyDict::new(py);
    let heave: Vec<f64> = rev.iter().map(|r| r * M_PER_REV).collect();
    out.set_item("time_s", t.into_pyarray(py))?;
    out.set_item("heave_m", heave.into_pyarray(py))?;
    out.set_item("reference_rev", rev.into_pyarray(py))?;
    Ok(out)
}

/// Scores a heave predictor (`method`: one of `predict::METHODS`, or a full predictor
/// configuration as a dict, e.g. `{"kind": "ar", "order": 120}`) on `measured` [m] (uniform at `rate_hz`,
/// NaN = missing): a dict with `nrmse` and `n_scored` (lists per horizon), `skipped_gap` and, if
/// `snapshot_at_s` is given, `snapshot` (the prediction made then, one value per sample ahead).
#[pyfunction]
#[pyo3(signature = (method, measured, rate_hz=20.0, horizons_s=vec![0.25, 0.5, 1.0, 2.0, 5.0], warmup_s=120.0, window_s=120.0, noise_peak_m=None, seed=0, snapshot_at_s=None))]
#[allow(clippy::too_many_arguments)]
fn score_prediction<'py>(
    py: Python<'py>,
    method: &Bound<'py, PyAny>,
    measured: PyReadonlyArray1<'py, f64>,
    rate_hz: f64,
    horizons_s: Vec<f64>,
    warmup_s: f64,
    window_s: f64,
    noise_peak_m: Option<f64>,
    seed: u64,
    snapshot_at_s: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = parse::<PredictorSpec>("method", method)?
        .resolve()
        .map_err(config_err)?
        .with_rate(rate_hz);
    let data = measured.as_slice()?.to_vec();
    let opt = ScoreOptions {
        horizons_s,
        warmup_s,
        window_s,
        noise_peak_m,
        seed,
        snapshot_at_s,
    };
    let s = py
        .detach(|| prediction::score(&cfg, &data, &opt))
        .map_err(to_py_err)?;
    let out = PyDict::new(py);
    out.set_item("horizons_s", s.horizons_s)?;
    out.set_item("nrmse", s.nrmse)?;
    out.set_item("mean_abs_error_m", s.mean_abs_error_m)?;
    out.set_item("n_scored", s.n_scored)?;
    out.set_item("skipped_gap", s.skipped_gap)?;
    out.set_item("diverged", s.diverged)?;
    out.set_item("snapshot", s.snapshot.map(|v| v.into_pyarray(py)))?;
    Ok(out)
}

/// Resamples an irregular record to `rate_hz` (linear interpolation, NaN across gaps longer than
/// `max_gap_s`).
#[pyfunction]
fn resample_uniform<'py>(
    py: Python<'py>,
    t_s: PyReadonlyArray1<'py, f64>,
    heave_m: PyReadonlyArray1<'py, f64>,
    rate_hz: f64,
    max_gap_s: f64,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let v = prediction::resample_uniform(t_s.as_slice()?, heave_m.as_slice()?, rate_hz, max_gap_s)
        .map_err(to_py_err)?;
    Ok(v.into_pyarray(py))
}

/// Parses motion-sensor messages (`fmt`: "psxn23" or "tss1") with the given heave sign (to make
/// heave positive up): returns (heave [m] array, NaN where rejected or flagged invalid; a list of
/// reasons, None for accepted samples — "invalid_status" for a TSS1 unstable flag).
type ParsedMotion<'py> = (Bound<'py, numpy::PyArray1<f64>>, Vec<Option<&'static str>>);

#[pyfunction]
fn parse_motion<'py>(
    py: Python<'py>,
    fmt: &str,
    messages: Vec<Vec<u8>>,
    heave_sign: f64,
) -> PyResult<ParsedMotion<'py>> {
    let mut heave = Vec::with_capacity(messages.len());
    let mut reasons = Vec::with_capacity(messages.len());
    for m in &messages {
        let r = match fmt {
            "psxn23" => nmea::parse_psxn23(m, &nmea::Psxn23Config { heave_sign }),
            "tss1" => tss1::parse(m, &tss1::Tss1Config { heave_sign }),
            _ => {
                return Err(ConfigError::new_err(format!(
                    "format = {fmt:?} is not one of psxn23, tss1"
                )))
            }
        };
        match r {
            Ok(s) if s.valid => {
                heave.push(s.heave_m);
                reasons.push(None);
            }
            Ok(_) => {
                heave.push(f64::NAN);
                reasons.push(Some("invalid_status"));
            }
            Err(e) => {
                heave.push(f64::NAN);
                reasons.push(Some(e.name()));
            }
        }
    }
    Ok((heave.into_pyarray(py), reasons))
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
    m.validate().map_err(config_err)?;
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
    m.add_function(wrap_pyfunction!(recorded_model, m)?)?;
    m.add_function(wrap_pyfunction!(runtime_configs, m)?)?;
    m.add_function(wrap_pyfunction!(write_key, m)?)?;
    m.add_function(wrap_pyfunction!(best_profile, m)?)?;
    m.add_function(wrap_pyfunction!(check_tuned, m)?)?;
    m.add("MAX_DEPTH", MAX_DEPTH)?;
    m.add("TRACE_COLUMNS", COLUMNS.to_vec())?;
    let statuses: Vec<(u8, &str)> = heavecomp_core::signals::StepStatus::ALL
        .iter()
        .map(|s| (s.code(), s.name()))
        .collect();
    m.add("STATUS_NAMES", statuses)?;
    m.add("M_PER_REV", M_PER_REV)?;
    m.add("DRUM_DIAMETER_M", heavecomp_core::units::DRUM_DIAMETER_M)?;
    m.add(
        "TESTBED_LATENCY_S",
        heavecomp_sim::plant::identified::TESTBED_LATENCY_S,
    )?;
    m.add(
        "BEST_SPACE",
        pythonize::pythonize(py, &heavecomp_core::best::SPACE)?,
    )?;
    m.add_function(wrap_pyfunction!(payload_compensation, m)?)?;
    m.add_function(wrap_pyfunction!(drum_turns, m)?)?;
    m.add_function(wrap_pyfunction!(discretize_model, m)?)?;
    m.add_function(wrap_pyfunction!(reference_series, m)?)?;
    m.add_function(wrap_pyfunction!(score_prediction, m)?)?;
    m.add_function(wrap_pyfunction!(resample_uniform, m)?)?;
    m.add_function(wrap_pyfunction!(parse_motion, m)?)?;
    m.add_function(wrap_pyfunction!(hydraulic_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(hydraulic_trajectory, m)?)?;
    m.add("PREDICT_METHODS", predict::METHODS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
