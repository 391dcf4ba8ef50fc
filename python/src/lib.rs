//! `colony._colony`: the Rust side of the Python package (python/colony/). Plain functions on numpy arrays and
//! paths; the Python side builds DataFrames from them. Errors on bad input are `ValueError` naming what was wrong.
use colony_analysis::alleles::{mixing_with_labels, MixingParams};
use colony_analysis::defects::{find_defects, DefectParams};
use colony_analysis::fields::{compute_fields, FieldParams, FIELD_NAMES};
use colony_analysis::input::load_input;
use colony_analysis::order::{orientational_order, OrderParams};
use colony_analysis::phylo::{tau_map, Phylo, TauParams};
use colony_analysis::pipeline::AnalysisParams;
use colony_analysis::{Rod, Snapshot};
use colony_format::trajectory::TrajectoryReader;
use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::Path;

mod run;

fn bad(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A run's trajectory.gsd, read frame by frame.
#[pyclass(module = "colony._colony")]
struct Trajectory {
    reader: TrajectoryReader,
}

#[pymethods]
impl Trajectory {
    #[new]
    fn new(path: &str) -> PyResult<Self> {
        Ok(Trajectory { reader: TrajectoryReader::open(Path::new(path)).map_err(bad)? })
    }

    fn __len__(&self) -> usize {
        self.reader.frame_count()
    }

    /// The time of every frame (NaN where a frame has none).
    fn times(&self) -> PyResult<Vec<f64>> {
        (0..self.reader.frame_count()).map(|k| Ok(self.reader.time(k).map_err(bad)?.unwrap_or(f64::NAN))).collect()
    }

    /// Frame k (negative counts from the end) as a dict of numpy columns, plus "time", "step" and "diameter".
    fn frame<'py>(&self, py: Python<'py>, k: isize) -> PyResult<Bound<'py, PyDict>> {
        let n = self.reader.frame_count() as isize;
        let i = if k < 0 { k + n } else { k };
        if i < 0 || i >= n {
            return Err(PyValueError::new_err(format!("frame: index {k} out of range for a trajectory of {n} frames")));
        }
        let f = self.reader.read(i as usize).map_err(bad)?;
        let d = PyDict::new(py);
        d.set_item("x", f.x.into_pyarray(py))?;
        d.set_item("y", f.y.into_pyarray(py))?;
        d.set_item("theta", f.theta.into_pyarray(py))?;
        d.set_item("length", f.length.into_pyarray(py))?;
        if let Some(v) = f.cell_id {
            d.set_item("id", v.into_iter().map(|x| x as i64).collect::<Vec<_>>().into_pyarray(py))?;
        }
        if let Some(v) = f.parent_id {
            d.set_item(
                "parent_id",
                v.into_iter().map(|p| p.map_or(-1, |x| x as i64)).collect::<Vec<_>>().into_pyarray(py),
            )?;
        }
        if let Some(v) = f.generation {
            d.set_item("generation", v.into_iter().map(i64::from).collect::<Vec<_>>().into_pyarray(py))?;
        }
        if let Some(v) = f.growth_rate {
            d.set_item("growth_rate", v.into_pyarray(py))?;
        }
        if let Some(v) = f.velocity {
            d.set_item("vx", v.iter().map(|p| p[0]).collect::<Vec<_>>().into_pyarray(py))?;
            d.set_item("vy", v.iter().map(|p| p[1]).collect::<Vec<_>>().into_pyarray(py))?;
        }
        if let Some(v) = f.angular_velocity {
            d.set_item("omega", v.into_pyarray(py))?;
        }
        if let (Some(v), Some(names)) = (f.strain, f.strain_names) {
            d.set_item("strain", v.into_iter().map(i64::from).collect::<Vec<_>>().into_pyarray(py))?;
            d.set_item("strain_names", names)?;
        }
        d.set_item("time", f.time.unwrap_or(f64::NAN))?;
        d.set_item("step", f.step)?;
        d.set_item("diameter", f.diameter)?;
        Ok(d)
    }
}

/// The columns x, y, theta, length of a table of rods (the Python side passes them as one tuple).
#[derive(FromPyObject)]
struct RodColumns<'py>(
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray1<'py, f64>,
);

impl RodColumns<'_> {
    fn snapshot(&self, diameter: f64) -> PyResult<Snapshot> {
        snapshot(self.0.as_slice()?, self.1.as_slice()?, self.2.as_slice()?, self.3.as_slice()?, diameter)
    }
}

fn snapshot(x: &[f64], y: &[f64], theta: &[f64], length: &[f64], diameter: f64) -> PyResult<Snapshot> {
    let n = x.len();
    for (name, len) in [("y", y.len()), ("theta", theta.len()), ("length", length.len())] {
        if len != n {
            return Err(PyValueError::new_err(format!("rods: column {name} has {len} values, x has {n}")));
        }
    }
    if !(diameter.is_finite() && diameter > 0.0) {
        return Err(PyValueError::new_err(format!("diameter: expected a positive number, got {diameter}")));
    }
    for (name, col) in [("x", x), ("y", y), ("theta", theta), ("length", length)] {
        if let Some(i) = col.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "rods: column {name}, row {i}: expected a finite number, got {}",
                col[i]
            )));
        }
    }
    if let Some(i) = length.iter().position(|&l| l <= 0.0) {
        return Err(PyValueError::new_err(format!(
            "rods: column length, row {i}: expected a positive length, got {}",
            length[i]
        )));
    }
    let rods = (0..n).map(|i| Rod::new(x[i], y[i], theta[i], length[i])).collect();
    Ok(Snapshot::new(rods, diameter, 0.0))
}

/// ±1/2 defects of one frame of rods with the command line's defaults (`colony analyze defects`): a dict of
/// columns x, y, charge, heading_x, heading_y (NaN without a heading), candidates.
#[pyfunction]
fn defects<'py>(py: Python<'py>, rods: RodColumns<'py>, diameter: f64) -> PyResult<Bound<'py, PyDict>> {
    let snap = rods.snapshot(diameter)?;
    let fields = compute_fields(&snap, &FieldParams::default()).map_err(bad)?;
    let list = find_defects(&fields, &DefectParams::default());
    let d = PyDict::new(py);
    d.set_item("x", list.iter().map(|v| v.x).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("y", list.iter().map(|v| v.y).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("charge", list.iter().map(|v| v.charge).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item(
        "heading_x",
        list.iter().map(|v| v.heading.map_or(f64::NAN, |h| h[0])).collect::<Vec<_>>().into_pyarray(py),
    )?;
    d.set_item(
        "heading_y",
        list.iter().map(|v| v.heading.map_or(f64::NAN, |h| h[1])).collect::<Vec<_>>().into_pyarray(py),
    )?;
    d.set_item("candidates", list.iter().map(|v| v.candidates as i64).collect::<Vec<_>>().into_pyarray(py))?;
    Ok(d)
}

/// Orientational order of one frame with the command line's defaults (`colony analyze order`): r (bin centres),
/// g_N and cos2 per bin (NaN for an empty bin), pairs per bin, and the frame's S, director and correlation length
/// (NaN if ⟨cos 2Δθ⟩ never falls below 1/e within r_max).
#[pyfunction]
fn order<'py>(py: Python<'py>, rods: RodColumns<'py>, diameter: f64) -> PyResult<Bound<'py, PyDict>> {
    let snap = rods.snapshot(diameter)?;
    let res = orientational_order(&snap, &OrderParams::default()).map_err(bad)?;
    let values = |v: &[Option<f64>]| v.iter().map(|x| x.unwrap_or(f64::NAN)).collect::<Vec<_>>();
    let d = PyDict::new(py);
    d.set_item("r", res.g_n.r.clone().into_pyarray(py))?;
    d.set_item("g_N", values(&res.g_n.value).into_pyarray(py))?;
    d.set_item("cos2", values(&res.cos2.value).into_pyarray(py))?;
    d.set_item("pairs", res.g_n.pairs.iter().map(|&p| p as i64).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("S", res.s)?;
    d.set_item("director", res.director)?;
    d.set_item("correlation_length", res.correlation_length.unwrap_or(f64::NAN))?;
    Ok(d)
}

/// τ̄(t) of a run with the command line's defaults (`colony analyze tau RUN`): per analysed frame its index,
/// time, cells, cells with τ_i defined, τ̄ and the s.d. of τ_i (NaN where undefined), and the neighbourhood radius.
#[pyfunction]
#[pyo3(signature = (run, frames = "all"))]
fn tau_time<'py>(py: Python<'py>, run: &str, frames: &str) -> PyResult<Bound<'py, PyDict>> {
    let input = load_input(Path::new(run), None, frames, AnalysisParams::default().mixing.n_min).map_err(bad)?;
    let lin = input
        .lineage
        .as_ref()
        .ok_or_else(|| PyValueError::new_err(format!("{run}: no lineage.csv: τ needs the lineage")))?;
    let ph = Phylo::new(lin);
    let rows = input
        .frames
        .iter()
        .map(|f| tau_map(f, lin, &ph, &TauParams::default()).map(|r| r.summary).map_err(bad))
        .collect::<PyResult<Vec<_>>>()?;
    let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let d = PyDict::new(py);
    d.set_item("frame", input.indices.iter().map(|&k| k as i64).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("time", rows.iter().map(|r| r.time).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("n_cells", rows.iter().map(|r| r.n_cells as i64).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("n_defined", rows.iter().map(|r| r.n_defined as i64).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("tau_mean", rows.iter().map(|r| nan(r.tau_mean)).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("tau_sd", rows.iter().map(|r| nan(r.tau_sd)).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("r_cut", rows.iter().map(|r| r.r_cut).collect::<Vec<_>>().into_pyarray(py))?;
    Ok(d)
}

/// The coarse-grained fields of one frame with the command line's defaults (`colony analyze fields`, Eqs. 4–6 of
/// the seed): every grid of its `FIELD_NAMES` as a (ny, nx) array (row j at y = origin_y + j·spacing), plus
/// "origin", "spacing" and "sigma". `vx`, `vy`: the rods' velocities (zero when not given); `spacing` in units
/// of the diameter overrides the default grid spacing (1 d0).
#[pyfunction]
#[pyo3(signature = (rods, diameter, vx = None, vy = None, spacing = None))]
fn fields<'py>(
    py: Python<'py>,
    rods: RodColumns<'py>,
    diameter: f64,
    vx: Option<PyReadonlyArray1<'py, f64>>,
    vy: Option<PyReadonlyArray1<'py, f64>>,
    spacing: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut snap = rods.snapshot(diameter)?;
    for (name, col) in [("vx", &vx), ("vy", &vy)] {
        if let Some(c) = col {
            let c = c.as_slice()?;
            if c.len() != snap.rods.len() {
                return Err(PyValueError::new_err(format!(
                    "rods: column {name} has {} values, x has {}",
                    c.len(),
                    snap.rods.len()
                )));
            }
            if let Some(i) = c.iter().position(|v| !v.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "rods: column {name}, row {i}: expected a finite number, got {}",
                    c[i]
                )));
            }
            for (r, v) in snap.rods.iter_mut().zip(c) {
                if name == "vx" {
                    r.vx = *v
                } else {
                    r.vy = *v
                }
            }
        }
    }
    let mut params = FieldParams::default();
    if let Some(s) = spacing {
        if !(s.is_finite() && s > 0.0) {
            return Err(PyValueError::new_err(format!(
                "spacing: expected a positive number (in units of the diameter), got {s}"
            )));
        }
        params.spacing_over_d0 = s;
    }
    let f = compute_fields(&snap, &params).map_err(bad)?;
    let d = PyDict::new(py);
    for name in FIELD_NAMES {
        let g = f.grid(name).expect("a known field name");
        let arr = PyArray1::from_vec(py, g.data).reshape([g.spec.ny, g.spec.nx])?;
        d.set_item(name, arr)?;
    }
    d.set_item("origin", (f.spec.origin[0], f.spec.origin[1]))?;
    d.set_item("spacing", f.spec.spacing)?;
    d.set_item("sigma", f.sigma)?;
    Ok(d)
}

/// Heterozygosity of one labelled frame with the command line's defaults (`colony analyze mixing` of a table with
/// an `allele` column): H0 = C_BY/A_B, the pair form H0_pairs, C_BY, A_B, A_Y, touching and different pairs.
/// `labels`: 0 or 1 per rod.
#[pyfunction]
fn mixing<'py>(
    py: Python<'py>,
    rods: RodColumns<'py>,
    labels: PyReadonlyArray1<'py, i64>,
    diameter: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let snap = rods.snapshot(diameter)?;
    let labels = labels.as_slice()?;
    if labels.len() != snap.rods.len() {
        return Err(PyValueError::new_err(format!(
            "rods: the labels have {} values, x has {}",
            labels.len(),
            snap.rods.len()
        )));
    }
    if let Some(i) = labels.iter().position(|&a| a != 0 && a != 1) {
        return Err(PyValueError::new_err(format!("rods: allele, row {i}: expected 0 or 1, got {}", labels[i])));
    }
    let labels: Vec<u32> = labels.iter().map(|&a| a as u32).collect();
    let m = mixing_with_labels(&snap, &labels, &MixingParams::default()).map_err(bad)?;
    let d = PyDict::new(py);
    d.set_item("H0", m.h0.unwrap_or(f64::NAN))?;
    d.set_item("H0_pairs", m.h0_pairs.unwrap_or(f64::NAN))?;
    d.set_item("C_BY", m.c_by)?;
    d.set_item("A_B", m.a_b)?;
    d.set_item("A_Y", m.a_y)?;
    d.set_item("touching_pairs", m.touching_pairs)?;
    d.set_item("different_pairs", m.different_pairs)?;
    Ok(d)
}

#[pymodule]
fn _colony(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Trajectory>()?;
    m.add_function(wrap_pyfunction!(defects, m)?)?;
    m.add_function(wrap_pyfunction!(order, m)?)?;
    m.add_function(wrap_pyfunction!(fields, m)?)?;
    m.add_function(wrap_pyfunction!(mixing, m)?)?;
    m.add_function(wrap_pyfunction!(tau_time, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::resume, m)?)?;
    m.add_function(wrap_pyfunction!(run::extend, m)?)?;
    Ok(())
}
