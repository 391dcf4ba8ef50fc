//! Reading the output directory of `colony run` (see docs/OUTPUT.md) into [`Snapshot`]s.
//!
//! A run directory holds `trajectory.gsd` (hoomd schema, one frame per output time) and
//! `lineage.csv` (every cell ever born). Per frame we read:
//!
//! | GSD chunk | becomes |
//! |---|---|
//! | `particles/position` (N×3 f32) | [`Rod::x`], [`Rod::y`] |
//! | `particles/orientation` (N×4 f32, quaternion (w, x, y, z)) | θ = 2·atan2(z, w) (a rotation by θ about z is (cos θ/2, 0, 0, sin θ/2)) |
//! | `particles/diameter` (N f32) | [`Snapshot::diameter`] (must be the same for every rod) |
//! | `log/particles/length` (N, required) | [`Rod::length`] (tip to tip) |
//! | `log/particles/velocity` (N×2, optional) | [`Rod::vx`], [`Rod::vy`] (0 when absent) |
//! | `log/particles/cell_id` (N integers, optional) | [`Rod::id`] |
//! | `log/particles/parent_id` (N integers, −1 = founder, optional) | [`Rod::parent`] |
//! | `log/time` (scalar, optional) | [`Snapshot::time`] (the frame index when absent) |
//!
//! The diameter is stored as f32; it is turned back into the decimal it was written from
//! (shortest round-trip representation, so 0.1f32 becomes 0.1, not 0.10000000149),
//! because every length scale of the analysis (σ, grid spacing, r_cut) derives from it.
//! Positions, lengths and velocities are widened from f32 as they are.
//!
//! Every value is checked: non-finite numbers, non-positive lengths or diameters, missing
//! or misshapen chunks give a [`RunDirError`] naming the file, the frame, the chunk and the
//! particle.

use crate::lineage::{read_lineage_csv, Lineage, LineageError};
use crate::snapshot::{Rod, Snapshot};
use colony_gsd::hoomd::{read_frame, HoomdFrame, LogArray};
use colony_gsd::{GsdError, GsdReader};
use std::path::{Path, PathBuf};

/// File names inside a run directory (as written by `colony run`).
pub const TRAJECTORY: &str = "trajectory.gsd";
pub const LINEAGE: &str = "lineage.csv";

/// Why a run directory could not be read. All of these are bad input.
#[derive(Debug, thiserror::Error)]
pub enum RunDirError {
    #[error("{}: not found (expected a `colony run` output directory with {TRAJECTORY}, or a .gsd file)", path.display())]
    NotFound { path: PathBuf },
    #[error(transparent)]
    Gsd(#[from] GsdError),
    #[error("{}: the trajectory has no frames", path.display())]
    NoFrames { path: PathBuf },
    #[error("{}: frame {frame}: chunk `{chunk}` is missing", path.display())]
    MissingChunk { path: PathBuf, frame: u64, chunk: &'static str },
    #[error("{}: frame {frame}: chunk `{chunk}`: {what}", path.display())]
    BadChunk { path: PathBuf, frame: u64, chunk: &'static str, what: String },
    #[error("{}: frame {frame}: chunk `{chunk}`, particle {particle}: {what}", path.display())]
    BadValue { path: PathBuf, frame: u64, chunk: &'static str, particle: usize, what: String },
    #[error(transparent)]
    Lineage(#[from] LineageError),
    #[error("--frames {spec:?}: {what}")]
    Selection { spec: String, what: String },
}

/// A trajectory opened for reading frames one at a time.
pub struct RunReader {
    reader: GsdReader,
    path: PathBuf,
}

impl RunReader {
    /// Opens `path`: a run directory (its `trajectory.gsd`) or a `.gsd` file.
    pub fn open(path: &Path) -> Result<Self, RunDirError> {
        let file = if path.is_dir() { path.join(TRAJECTORY) } else { path.to_path_buf() };
        if !file.is_file() {
            return Err(RunDirError::NotFound { path: file });
        }
        let reader = GsdReader::open(&file)?;
        if reader.frame_count() == 0 {
            return Err(RunDirError::NoFrames { path: file });
        }
        Ok(RunReader { reader, path: file })
    }

    /// Path of the trajectory file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Number of frames in the file.
    pub fn frame_count(&self) -> usize {
        self.reader.frame_count() as usize
    }

    /// Number of particles in frame `k` (cheap: reads only `particles/N`, with the
    /// schema's fallback to frame 0).
    pub fn particles(&self, k: usize) -> Result<usize, RunDirError> {
        let f = if self.reader.find_chunk(k as u64, "particles/N").is_some() { k as u64 } else { 0 };
        let n = self.reader.read_chunk::<u32>(f, "particles/N")?.and_then(|v| v.first().copied()).unwrap_or(0);
        Ok(n as usize)
    }

    /// Reads and checks frame `k` as a [`Snapshot`].
    pub fn snapshot(&self, k: usize) -> Result<Snapshot, RunDirError> {
        let f = read_frame(&self.reader, k as u64)?;
        frame_to_snapshot(&f, &self.path, k as u64)
    }
}

/// Converts one hoomd frame (as written by `colony run`) into a snapshot; `path` and
/// `frame` only name the source in errors.
pub fn frame_to_snapshot(f: &HoomdFrame, path: &Path, frame: u64) -> Result<Snapshot, RunDirError> {
    let n = f.n();
    let bad_chunk = |chunk: &'static str, what: String| RunDirError::BadChunk { path: path.into(), frame, chunk, what };
    let bad = |chunk: &'static str, particle: usize, what: String| RunDirError::BadValue {
        path: path.into(),
        frame,
        chunk,
        particle,
        what,
    };
    let log = |name: &str| f.log_particles.iter().find(|(k, _)| k == name).map(|(_, v)| v);
    let length =
        log("length").ok_or(RunDirError::MissingChunk { path: path.into(), frame, chunk: "log/particles/length" })?;
    let length = reals(length, 1, n).map_err(|w| bad_chunk("log/particles/length", w))?;
    let velocity = match log("velocity") {
        Some(v) => Some(reals(v, 2, n).map_err(|w| bad_chunk("log/particles/velocity", w))?),
        None => None,
    };
    let ids = match log("cell_id") {
        Some(v) => Some(integers(v, n).map_err(|w| bad_chunk("log/particles/cell_id", w))?),
        None => None,
    };
    let parents = match log("parent_id") {
        Some(v) => Some(integers(v, n).map_err(|w| bad_chunk("log/particles/parent_id", w))?),
        None => None,
    };
    let diameter = match f.diameter.first() {
        None => f64::NAN, // no particles: checked below
        Some(&d0) => {
            if let Some(i) = f.diameter.iter().position(|&d| d != d0) {
                return Err(bad(
                    "particles/diameter",
                    i,
                    format!("{} differs from {d0} (particle 0); the analysis needs one rod diameter", f.diameter[i]),
                ));
            }
            if !(d0.is_finite() && d0 > 0.0) {
                return Err(bad("particles/diameter", 0, format!("{d0} must be finite and > 0")));
            }
            // Shortest decimal that round-trips the f32, read as f64: 0.1f32 → 0.1.
            d0.to_string().parse::<f64>().expect("a finite f32 prints as a number")
        }
    };
    let time = match f.log_scalars.iter().find(|(k, _)| k == "time") {
        Some((_, v)) => {
            let t = reals(v, 1, 1).map_err(|w| bad_chunk("log/time", w))?[0];
            if !t.is_finite() {
                return Err(bad_chunk("log/time", format!("{t} is not finite")));
            }
            t
        }
        None => frame as f64,
    };
    let mut rods = Vec::with_capacity(n);
    for i in 0..n {
        let [x, y, _] = f.position[i];
        let [w, _, _, z] = f.orientation[i];
        let (x, y) = (x as f64, y as f64);
        if !(x.is_finite() && y.is_finite()) {
            return Err(bad("particles/position", i, format!("({x}, {y}) is not finite")));
        }
        if !(w.is_finite() && z.is_finite()) || (w == 0.0 && z == 0.0) {
            return Err(bad("particles/orientation", i, format!("(w, z) = ({w}, {z}) is not a rotation about z")));
        }
        let theta = 2.0 * (z as f64).atan2(w as f64);
        let l = length[i];
        if !(l.is_finite() && l > 0.0) {
            return Err(bad("log/particles/length", i, format!("{l} must be finite and > 0")));
        }
        let mut rod = Rod::new(x, y, theta, l);
        if let Some(v) = &velocity {
            let (vx, vy) = (v[2 * i], v[2 * i + 1]);
            if !(vx.is_finite() && vy.is_finite()) {
                return Err(bad("log/particles/velocity", i, format!("({vx}, {vy}) is not finite")));
            }
            rod.vx = vx;
            rod.vy = vy;
        }
        if let Some(ids) = &ids {
            rod.id = Some(
                u64::try_from(ids[i])
                    .map_err(|_| bad("log/particles/cell_id", i, format!("{} is negative", ids[i])))?,
            );
        }
        if let Some(p) = &parents {
            rod.parent = match p[i] {
                -1 => None,
                v => Some(
                    u64::try_from(v)
                        .map_err(|_| bad("log/particles/parent_id", i, format!("{v} is neither -1 nor a cell id")))?,
                ),
            };
        }
        rods.push(rod);
    }
    Ok(Snapshot::new(rods, diameter, time))
}

/// A numeric log array as f64, checking that it is `n` rows of `m` columns.
fn reals(v: &LogArray, m: u32, n: usize) -> Result<Vec<f64>, String> {
    let out: Vec<f64> = match v {
        LogArray::F32 { data, .. } => data.iter().map(|&x| x as f64).collect(),
        LogArray::F64 { data, .. } => data.clone(),
        LogArray::Text(_) => return Err("is text, expected numbers".into()),
        other => match integers(other, other.rows() as usize) {
            Ok(v) => v.into_iter().map(|x| x as f64).collect(),
            Err(e) => return Err(e),
        },
    };
    if v.m() != m || out.len() != n * m as usize {
        return Err(format!("has {} values in {} columns, expected {n} rows × {m}", out.len(), v.m()));
    }
    Ok(out)
}

/// An integer log array (one column) as i64.
fn integers(v: &LogArray, n: usize) -> Result<Vec<i64>, String> {
    let out: Vec<i64> = match v {
        LogArray::I64 { data, .. } => data.clone(),
        LogArray::I32 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::I16 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::I8 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::U32 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::U16 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::U8 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::U64 { data, .. } => data
            .iter()
            .map(|&x| i64::try_from(x).map_err(|_| format!("value {x} is too large")))
            .collect::<Result<_, _>>()?,
        _ => return Err("has a non-integer type, expected integers".into()),
    };
    if v.m() != 1 || out.len() != n {
        return Err(format!("has {} values in {} columns, expected {n} rows × 1", out.len(), v.m()));
    }
    Ok(out)
}

/// Which frames to analyse: `--frames` syntax.
///
/// A comma-separated list of items, each an index `k` or a Python-style slice
/// `start:stop` / `start:stop:step` (half-open, step ≥ 1, empty parts = the ends);
/// negative numbers count from the end (−1 = last frame). The words `all`, `first`
/// and `last` are accepted. The result is sorted and without repeats.
///
/// # Example
/// ```
/// use colony_analysis::run_dir::select_frames;
/// assert_eq!(select_frames("all", 4).unwrap(), vec![0, 1, 2, 3]);
/// assert_eq!(select_frames("last", 4).unwrap(), vec![3]);
/// assert_eq!(select_frames("0,-1", 4).unwrap(), vec![0, 3]);
/// assert_eq!(select_frames("::2", 5).unwrap(), vec![0, 2, 4]);
/// assert_eq!(select_frames("-2:", 5).unwrap(), vec![3, 4]);
/// assert!(select_frames("7", 4).is_err());
/// ```
pub fn select_frames(spec: &str, count: usize) -> Result<Vec<usize>, RunDirError> {
    let err = |what: String| RunDirError::Selection { spec: spec.into(), what };
    let resolve = |s: &str, what: &str| -> Result<i64, RunDirError> {
        s.trim().parse::<i64>().map_err(|_| err(format!("{what} {s:?} is not an integer")))
    };
    let c = count as i64;
    let mut out = Vec::new();
    for item in spec.split(',') {
        let item = item.trim();
        match item {
            "all" => out.extend(0..count),
            "first" if count > 0 => out.push(0),
            "last" if count > 0 => out.push(count - 1),
            _ if item.contains(':') => {
                let parts: Vec<&str> = item.split(':').collect();
                if parts.len() > 3 {
                    return Err(err(format!("{item:?} has more than two ':'")));
                }
                let bound = |s: &str, default: i64| -> Result<i64, RunDirError> {
                    if s.trim().is_empty() {
                        return Ok(default);
                    }
                    let v = resolve(s, "bound")?;
                    Ok((if v < 0 { v + c } else { v }).clamp(0, c))
                };
                let start = bound(parts[0], 0)?;
                let stop = bound(parts[1], c)?;
                let step = match parts.get(2) {
                    Some(s) if !s.trim().is_empty() => resolve(s, "step")?,
                    _ => 1,
                };
                if step < 1 {
                    return Err(err(format!("step {step} must be ≥ 1")));
                }
                out.extend((start..stop).step_by(step as usize).map(|k| k as usize));
            }
            _ => {
                let k = resolve(item, "frame")?;
                let j = if k < 0 { k + c } else { k };
                if !(0..c).contains(&j) {
                    return Err(err(format!("frame {k} does not exist (the input has {count} frames)")));
                }
                out.push(j as usize);
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    if out.is_empty() {
        return Err(err(format!("selects no frame (the input has {count} frames)")));
    }
    Ok(out)
}

/// A run read into memory: the selected frames and the lineage.
#[derive(Clone, Debug)]
pub struct RunData {
    /// The trajectory file.
    pub path: PathBuf,
    /// Frame indices (into the file) of `frames`.
    pub indices: Vec<usize>,
    pub frames: Vec<Snapshot>,
    /// From `lineage.csv` next to the trajectory; `None` when that file does not exist.
    pub lineage: Option<Lineage>,
}

/// Reads the frames `indices` of the run at `path` (directory or .gsd file) and the
/// `lineage.csv` beside the trajectory (if present).
pub fn read_run(path: &Path, indices: &[usize]) -> Result<RunData, RunDirError> {
    let r = RunReader::open(path)?;
    let frames = indices.iter().map(|&k| r.snapshot(k)).collect::<Result<Vec<_>, _>>()?;
    Ok(RunData {
        path: r.path().to_path_buf(),
        indices: indices.to_vec(),
        frames,
        lineage: read_lineage_beside(r.path())?,
    })
}

/// The `lineage.csv` in the directory of `trajectory`, if there is one.
pub fn read_lineage_beside(trajectory: &Path) -> Result<Option<Lineage>, RunDirError> {
    let p = trajectory.parent().unwrap_or(Path::new(".")).join(LINEAGE);
    if p.is_file() {
        Ok(Some(read_lineage_csv(&p)?))
    } else {
        Ok(None)
    }
}
