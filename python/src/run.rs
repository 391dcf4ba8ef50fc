//! `colony.run`: the engine in-process, with the parameters, names, defaults and validation of `colony run`.
use colony_format::layout::CHECKPOINT;
use colony_sim::params::Params;
use colony_sim::run::{
    extend as extend_run, prepare_fresh, resume as resume_run, start, FreshDirError, Limits, Progress, RunError,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::path::Path;

/// A JSON value as the TOML value a config file would hold (`None` has no TOML form).
fn toml_value(key: &str, v: serde_json::Value) -> PyResult<toml::Value> {
    use serde_json::Value as J;
    Ok(match v {
        J::Bool(b) => toml::Value::Boolean(b),
        J::Number(n) => match n.as_i64() {
            Some(i) => toml::Value::Integer(i),
            None => toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        J::String(s) => toml::Value::String(s),
        J::Array(a) => toml::Value::Array(a.into_iter().map(|v| toml_value(key, v)).collect::<PyResult<_>>()?),
        J::Object(o) => toml::Value::Table(
            o.into_iter().map(|(k, v)| Ok((k.clone(), toml_value(&k, v)?))).collect::<PyResult<_>>()?,
        ),
        J::Null => {
            return Err(PyValueError::new_err(format!(
                "{key}: None is not a value (leave the parameter out for its default)"
            )))
        }
    })
}

/// Grow a colony into `out` (see python/colony/__init__.py's `run`). `params_json` is a JSON object of
/// parameters, validated exactly as `colony run` validates a config; `progress(cells, max_cells, time,
/// max_time)` is called about twice a second.
#[pyfunction]
#[pyo3(signature = (out, params_json, force = false, progress = None))]
pub fn run(py: Python<'_>, out: &str, params_json: &str, force: bool, progress: Option<PyObject>) -> PyResult<()> {
    let json: serde_json::Value =
        serde_json::from_str(params_json).map_err(|e| PyValueError::new_err(format!("parameters: {e}")))?;
    let serde_json::Value::Object(map) = json else {
        return Err(PyValueError::new_err("parameters: expected keyword arguments"));
    };
    let table: toml::Table =
        map.into_iter().map(|(k, v)| Ok((k.clone(), toml_value(&k, v)?))).collect::<PyResult<_>>()?;
    let params = Params::from_toml_table(table).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let state = colony_sim::initial::initial_state(&params).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let lock = prepare_fresh(Path::new(out), force).map_err(|e| match e {
        FreshDirError::NotADirectory(p) => {
            PyValueError::new_err(format!("out: {} exists and is not a directory", p.display()))
        }
        FreshDirError::NotEmpty(p) => PyValueError::new_err(format!(
            "out: directory {} is not empty (pass force=True to replace its run; colony run --resume continues it)",
            p.display()
        )),
        e => PyRuntimeError::new_err(e.to_string()),
    })?;
    let mut report = reporter(&progress);
    py.allow_threads(|| start(params, state, &lock, &mut report))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(())
}

/// The engine's progress callback calling `progress(cells, max_cells, time, max_time)`, if given.
fn reporter(progress: &Option<PyObject>) -> impl FnMut(&Progress) + Send + '_ {
    move |p: &Progress| {
        if let Some(f) = progress {
            // a progress display that fails must not stop the run
            Python::with_gil(|py| {
                let _ = f.call1(py, (p.cells, p.max_cells, p.time, p.max_time));
            });
        }
    }
}

/// `out` must hold a run: its checkpoint (ValueError naming `out` otherwise).
fn require_run(out: &str) -> PyResult<()> {
    if Path::new(out).join(CHECKPOINT).is_file() {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!("out: no {CHECKPOINT} in {out} (not a colony run directory?)")))
    }
}

/// Continue the run in `out` from its last checkpoint, as `colony run --resume` does (a complete run is
/// left as it is). A damaged checkpoint, or one of another run, is a ValueError.
#[pyfunction]
#[pyo3(signature = (out, progress = None))]
pub fn resume(py: Python<'_>, out: &str, progress: Option<PyObject>) -> PyResult<()> {
    require_run(out)?;
    let mut report = reporter(&progress);
    py.allow_threads(|| resume_run(Path::new(out), &mut report)).map_err(|e| match e {
        RunError::Checkpoint(_) => PyValueError::new_err(format!("out: {e}")),
        e => PyRuntimeError::new_err(e.to_string()),
    })?;
    Ok(())
}

/// Grow the run in `out` on to new limits, as `colony run --extend` does; a refused extension (a limit
/// not beyond the run, an invalid value, no limit) is a ValueError naming the limit, with `out` unchanged.
#[pyfunction]
#[pyo3(signature = (out, max_cells = None, max_time = None, progress = None))]
pub fn extend(
    py: Python<'_>,
    out: &str,
    max_cells: Option<u64>,
    max_time: Option<f64>,
    progress: Option<PyObject>,
) -> PyResult<()> {
    require_run(out)?;
    let limits = Limits { max_cells, max_time };
    let mut report = reporter(&progress);
    py.allow_threads(|| extend_run(Path::new(out), &limits, &mut report)).map_err(|e| {
        if e.is_bad_input() {
            PyValueError::new_err(e.to_string())
        } else {
            PyRuntimeError::new_err(e.to_string())
        }
    })?;
    Ok(())
}
