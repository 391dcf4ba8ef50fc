//! Reading the output directory of `colony run` (see docs/OUTPUT.md) into [`Snapshot`]s.
//!
//! The files and their codec are colony-format's: it decodes and checks every frame
//! (non-finite numbers, non-positive lengths or diameters, missing or misshapen chunks are an
//! error naming the file, the frame, the chunk and the particle; `colony_format::codec` has
//! the chunk table). Here a decoded frame becomes a [`Snapshot`]: position, θ, length,
//! velocity (0 when absent), cell and parent ids, the diameter (the shortest decimal of the
//! stored f32, so 0.1f32 becomes 0.1) and the time (the frame index when absent).

use crate::lineage::{read_lineage_csv, Lineage, LineageError};
use crate::snapshot::{Rod, Snapshot};
use colony_format::layout::LINEAGE;
use colony_format::{CellFrame, FrameError, TrajectoryReader};
use std::path::{Path, PathBuf};

/// Why a run directory could not be read. All of these are bad input.
#[derive(Debug, thiserror::Error)]
pub enum RunDirError {
    #[error(transparent)]
    Frame(#[from] FrameError),
    #[error(transparent)]
    Lineage(#[from] LineageError),
    #[error("--frames {spec:?}: {what}")]
    Selection { spec: String, what: String },
}

/// A trajectory opened for reading frames one at a time.
pub struct RunReader {
    reader: TrajectoryReader,
}

impl RunReader {
    /// Opens `path`: a run directory (its `trajectory.gsd`) or a `.gsd` file.
    pub fn open(path: &Path) -> Result<Self, RunDirError> {
        Ok(RunReader { reader: TrajectoryReader::open(path)? })
    }

    /// Path of the trajectory file.
    pub fn path(&self) -> &Path {
        self.reader.path()
    }

    /// Number of frames in the file.
    pub fn frame_count(&self) -> usize {
        self.reader.frame_count()
    }

    /// Number of particles in frame `k` (cheap: reads only `particles/N`).
    pub fn particles(&self, k: usize) -> Result<usize, RunDirError> {
        Ok(self.reader.particles(k)?)
    }

    /// The time of frame `k` (cheap: reads only `log/time`; the frame index when absent).
    pub fn time(&self, k: usize) -> Result<f64, RunDirError> {
        Ok(self.reader.time(k)?.unwrap_or(k as f64))
    }

    /// Reads and checks frame `k` as a [`Snapshot`].
    pub fn snapshot(&self, k: usize) -> Result<Snapshot, RunDirError> {
        Ok(snapshot_of(&self.reader.read(k)?, k))
    }

    /// Frame `k` as a [`Snapshot`] with its strain names (`particles/types`; `None` for a run
    /// without a strain table).
    pub fn snapshot_and_strain_names(&self, k: usize) -> Result<(Snapshot, Option<Vec<String>>), RunDirError> {
        let f = self.reader.read(k)?;
        Ok((snapshot_of(&f, k), f.strain_names))
    }
}

/// A decoded frame as a snapshot; `frame` is its index (its time when it has none).
pub fn snapshot_of(f: &CellFrame, frame: usize) -> Snapshot {
    let rods = (0..f.len())
        .map(|i| {
            let mut rod = Rod::new(f.x[i], f.y[i], f.theta[i], f.length[i]);
            if let Some(v) = &f.velocity {
                [rod.vx, rod.vy] = v[i];
            }
            rod.id = f.cell_id.as_ref().map(|v| v[i]);
            rod.parent = f.parent_id.as_ref().and_then(|v| v[i]);
            rod.strain = f.strain.as_ref().map(|v| v[i]);
            rod
        })
        .collect();
    Snapshot::new(rods, f.diameter, f.time.unwrap_or(frame as f64))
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
