//! What `colony analyze` reads: a run of `colony run` (directory or .gsd file) or a rod
//! table (CSV), with a frame selection, and the lineage when there is one.

use crate::analyze_error::AnalyzeError;
use crate::lineage::{Lineage, MissingParents};
use crate::run_dir::{read_lineage_beside, select_frames, RunReader};
use crate::snapshot::Snapshot;
use crate::table::read_rod_table;
use std::path::{Path, PathBuf};

/// Where the frames came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SourceKind {
    /// A `colony run` output (trajectory.gsd + lineage.csv).
    Run,
    /// A rod table (CSV).
    Table,
}

/// Frames to analyse and what else the input provides.
#[derive(Clone, Debug)]
pub struct Input {
    /// The path as given.
    pub path: PathBuf,
    pub kind: SourceKind,
    /// Index in the source of each analysed frame (the order of frames of a table is by
    /// its `frame` column).
    pub indices: Vec<usize>,
    pub frames: Vec<Snapshot>,
    /// Number of frames in the source.
    pub source_frames: usize,
    /// From lineage.csv (runs) or from the `id`/`parent` columns (tables, parents never
    /// seen added as founders); `None` when the input has neither.
    pub lineage: Option<Lineage>,
    /// The first frame of the whole source with at least `n_min` cells, where alleles are
    /// assigned (it may lie outside the selection): (source index, frame).
    pub assignment: Option<(usize, Snapshot)>,
    /// The strain table's names (the trajectory's `particles/types`) of a run with one; `None`
    /// for a run without a strain table and for rod tables.
    pub strain_names: Option<Vec<String>>,
}

impl Input {
    /// A name for messages: "path frame k (t = …)".
    pub fn frame_name(&self, k: usize) -> String {
        format!("{} frame {} (t = {})", self.path.display(), self.indices[k], self.frames[k].time)
    }
    /// True when some rod of some frame has a non-zero velocity (tables may have none).
    pub fn has_velocity(&self) -> bool {
        self.frames.iter().any(|f| f.rods.iter().any(|r| r.vx != 0.0 || r.vy != 0.0))
    }
    /// True when every rod of every frame has an allele label.
    pub fn has_alleles(&self) -> bool {
        self.frames.iter().all(|f| f.rods.iter().all(|r| r.allele.is_some()))
    }
    /// Wraps already-built snapshots (e.g. straight from a simulation) as an input.
    pub fn from_snapshots(frames: Vec<Snapshot>, lineage: Option<Lineage>, n_min: usize) -> Input {
        let assignment = frames.iter().position(|f| f.rods.len() >= n_min.max(1)).map(|k| (k, frames[k].clone()));
        Input {
            path: PathBuf::from("<memory>"),
            kind: SourceKind::Run,
            indices: (0..frames.len()).collect(),
            source_frames: frames.len(),
            frames,
            lineage,
            assignment,
            strain_names: None,
        }
    }
}

/// True when `path` names a run (a directory, or a file ending in `.gsd`).
pub fn is_run(path: &Path) -> bool {
    path.is_dir() || path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gsd"))
}

/// Loads `path` (run directory, .gsd file or CSV rod table) with the frames selected by
/// `frames` (see [`select_frames`]). `diameter` is required for tables without a
/// `diameter` column; for runs it must agree with the file's. `n_min` locates the allele
/// assignment frame.
pub fn load_input(path: &Path, diameter: Option<f64>, frames: &str, n_min: usize) -> Result<Input, AnalyzeError> {
    if !path.exists() {
        return Err(AnalyzeError::Input(format!("{}: no such file or directory", path.display())));
    }
    if is_run(path) {
        load_run(path, diameter, frames, n_min)
    } else {
        load_table(path, diameter, frames, n_min)
    }
}

fn load_run(path: &Path, diameter: Option<f64>, frames: &str, n_min: usize) -> Result<Input, AnalyzeError> {
    let r = RunReader::open(path)?;
    let count = r.frame_count();
    let indices = select_frames(frames, count)?;
    let mut snaps = Vec::with_capacity(indices.len());
    let mut strain_names = None;
    for (j, &k) in indices.iter().enumerate() {
        let (snap, names) = r.snapshot_and_strain_names(k)?;
        // one run has one strain table: a frame that disagrees is a corrupt or spliced file
        if j == 0 {
            strain_names = names;
        } else if names != strain_names {
            return Err(AnalyzeError::Input(format!(
                "{} frame {k}: its strain names (particles/types) {names:?} differ from frame {}'s {strain_names:?}",
                r.path().display(),
                indices[0]
            )));
        }
        snaps.push(snap);
    }
    if let (Some(d), Some(s)) = (diameter, snaps.first()) {
        if (d - s.diameter).abs() > 1e-6 * s.diameter {
            return Err(AnalyzeError::Input(format!(
                "--diameter {d} differs from the rod diameter {} stored in {}",
                s.diameter,
                r.path().display()
            )));
        }
    }
    let lineage = read_lineage_beside(r.path())?;
    // First frame of the whole trajectory with ≥ n_min cells (N only grows, so bisect).
    let (mut lo, mut hi) = (0usize, count);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if r.particles(mid)? >= n_min.max(1) {
            hi = mid
        } else {
            lo = mid + 1
        }
    }
    let assignment = if lo < count {
        let snap = match indices.iter().position(|&k| k == lo) {
            Some(j) => snaps[j].clone(),
            None => r.snapshot(lo)?,
        };
        Some((lo, snap))
    } else {
        None
    };
    Ok(Input {
        path: path.into(),
        kind: SourceKind::Run,
        indices,
        frames: snaps,
        source_frames: count,
        lineage,
        assignment,
        strain_names,
    })
}

fn load_table(path: &Path, diameter: Option<f64>, frames: &str, n_min: usize) -> Result<Input, AnalyzeError> {
    let all = read_rod_table(path, diameter)?;
    let count = all.len();
    let indices = select_frames(frames, count)?;
    let lineage = if all.iter().all(|f| f.rods.iter().all(|r| r.id.is_some())) {
        let lin = Lineage::from_snapshots(&all, MissingParents::AddFounders)
            .map_err(|e| AnalyzeError::Input(format!("{}: {e}", path.display())))?;
        Some(lin)
    } else {
        None
    };
    let assignment = all.iter().position(|f| f.rods.len() >= n_min.max(1)).map(|k| (k, all[k].clone()));
    let snaps = indices.iter().map(|&k| all[k].clone()).collect();
    Ok(Input {
        path: path.into(),
        kind: SourceKind::Table,
        indices,
        frames: snaps,
        source_frames: count,
        lineage,
        assignment,
        strain_names: None,
    })
}

/// Default output directory for `input`.
pub fn default_out(input: &Path) -> PathBuf {
    if input.is_dir() {
        input.join(colony_format::layout::ANALYSIS_DIR)
    } else if is_run(input) {
        input.parent().unwrap_or(Path::new(".")).join(colony_format::layout::ANALYSIS_DIR)
    } else {
        let stem = input.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "rods".into());
        input.parent().unwrap_or(Path::new(".")).join(format!("{stem}_analysis"))
    }
}
