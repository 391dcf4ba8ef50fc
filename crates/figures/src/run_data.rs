//! A `colony run` directory read for figures: `trajectory.gsd` (frames on demand, so a
//! 25,000-rod run with hundreds of frames is never all in memory), `lineage.csv`
//! (optional: τ and alleles need it) and `run.json` (optional: parameters for labels).
//!
//! GSD layout (docs/GSD.md, hoomd schema): a rod at angle θ has orientation quaternion
//! (cos θ/2, 0, 0, sin θ/2), so θ = 2·atan2(q_z, q_w); per-rod `log/particles/length`
//! (tip to tip), `cell_id`, `parent_id` (−1 for a founder), `velocity` (N × 2) and the
//! frame time `log/time`.

use crate::error::FiguresError;
use colony_analysis::lineage::{read_lineage_csv, Lineage};
use colony_analysis::{Rod, Snapshot};
use colony_gsd::hoomd::{self, LogArray};
use colony_gsd::GsdReader;
use std::path::{Path, PathBuf};

/// One run directory, opened.
pub struct RunData {
    pub dir: PathBuf,
    /// `run.json` when present.
    pub run_json: Option<serde_json::Value>,
    reader: GsdReader,
    /// Time of each frame (l0/g); the frame index when a frame has no `log/time`.
    pub times: Vec<f64>,
    /// Number of rods in each frame.
    pub counts: Vec<usize>,
    /// Rod diameter d0 (l0).
    pub diameter: f64,
    lineage: Option<Lineage>,
    lineage_error: Option<String>,
}

fn input(path: &Path, message: impl Into<String>) -> FiguresError {
    FiguresError::Input { path: path.display().to_string(), message: message.into() }
}

impl RunData {
    /// Open `dir`: it must hold `trajectory.gsd` with at least one frame.
    pub fn open(dir: &Path) -> Result<RunData, FiguresError> {
        let gsd = dir.join("trajectory.gsd");
        if !gsd.is_file() {
            return Err(FiguresError::Usage(format!(
                "{} is not a colony run directory (no trajectory.gsd)",
                dir.display()
            )));
        }
        let reader = GsdReader::open(&gsd)?;
        let n = reader.frame_count();
        if n == 0 {
            return Err(input(&gsd, "the trajectory has no frames"));
        }
        let mut times = Vec::with_capacity(n as usize);
        let mut counts = Vec::with_capacity(n as usize);
        for k in 0..n {
            let t = reader.read_chunk::<f64>(k, "log/time")?.and_then(|v| v.first().copied());
            times.push(t.unwrap_or(k as f64));
            let rows = reader
                .find_chunk(k, "particles/position")
                .or_else(|| reader.find_chunk(0, "particles/position"))
                .map(|c| c.n as usize)
                .unwrap_or(0);
            counts.push(rows);
        }
        let run_json = match std::fs::read_to_string(dir.join("run.json")) {
            Ok(text) => Some(
                serde_json::from_str(&text)
                    .map_err(|e| input(&dir.join("run.json"), format!("not valid JSON: {e}")))?,
            ),
            Err(_) => None,
        };
        let lin_path = dir.join("lineage.csv");
        let (lineage, lineage_error) = if lin_path.is_file() {
            match read_lineage_csv(&lin_path) {
                Ok(l) => (Some(l), None),
                Err(e) => (None, Some(e.to_string())),
            }
        } else {
            (None, Some(format!("{} is missing", lin_path.display())))
        };
        let diameter = run_json
            .as_ref()
            .and_then(|j: &serde_json::Value| j.pointer("/params/aspect_ratio")?.as_f64())
            .filter(|a| *a >= 1.0)
            .map(|a| 1.0 / a);
        let mut run =
            RunData { dir: dir.to_path_buf(), run_json, reader, times, counts, diameter: 0.1, lineage, lineage_error };
        run.diameter = match diameter {
            Some(d) => d,
            None => {
                let f = hoomd::read_frame(&run.reader, 0)?;
                f.diameter.first().map(|&d| d as f64).filter(|d| *d > 0.0).unwrap_or(0.1)
            }
        };
        Ok(run)
    }

    pub fn frame_count(&self) -> usize {
        self.times.len()
    }
    /// Aspect ratio l0/d0.
    pub fn aspect_ratio(&self) -> f64 {
        1.0 / self.diameter
    }
    /// A parameter from run.json's `params` (e.g. "initial", "seed").
    pub fn param(&self, key: &str) -> Option<&serde_json::Value> {
        self.run_json.as_ref()?.get("params")?.get(key)
    }
    /// The lineage, or a usage error saying why there is none.
    pub fn lineage(&self) -> Result<&Lineage, FiguresError> {
        self.lineage
            .as_ref()
            .ok_or_else(|| FiguresError::Usage(self.lineage_error.clone().unwrap_or_else(|| "no lineage".into())))
    }
    pub fn last(&self) -> usize {
        self.frame_count() - 1
    }
    /// Index of the first frame holding at least `n` rods (the last frame if none does).
    pub fn frame_with_at_least(&self, n: usize) -> usize {
        self.counts.iter().position(|&c| c >= n).unwrap_or(self.last())
    }
    /// At most `max` frame indices spread evenly over the run, always including the last.
    pub fn sampled_frames(&self, max: usize) -> Vec<usize> {
        let n = self.frame_count();
        if n <= max.max(2) {
            return (0..n).collect();
        }
        let mut v: Vec<usize> = (0..max).map(|i| i * (n - 1) / (max - 1)).collect();
        v.dedup();
        v
    }

    /// Frame `k` as an analysis snapshot.
    pub fn snapshot(&self, k: usize) -> Result<Snapshot, FiguresError> {
        let f = hoomd::read_frame(&self.reader, k as u64)?;
        let n = f.n();
        let path = self.dir.join("trajectory.gsd");
        let col = |name: &str| f.log_particles.iter().find(|(k, _)| k == name).map(|(_, a)| a);
        let as_f64 = |a: &LogArray| -> Vec<f64> {
            match a {
                LogArray::F32 { data, .. } => data.iter().map(|&v| v as f64).collect(),
                LogArray::F64 { data, .. } => data.clone(),
                _ => Vec::new(),
            }
        };
        let as_i64 = |a: &LogArray| -> Vec<i64> {
            match a {
                LogArray::I64 { data, .. } => data.clone(),
                LogArray::I32 { data, .. } => data.iter().map(|&v| v as i64).collect(),
                LogArray::U64 { data, .. } => data.iter().map(|&v| v as i64).collect(),
                LogArray::U32 { data, .. } => data.iter().map(|&v| v as i64).collect(),
                _ => Vec::new(),
            }
        };
        let length = col("length").map(as_f64).unwrap_or_default();
        let ids = col("cell_id").map(as_i64).unwrap_or_default();
        let parents = col("parent_id").map(as_i64).unwrap_or_default();
        let vel = col("velocity").map(as_f64).unwrap_or_default();
        for (name, len, want) in [("length", length.len(), n), ("velocity", vel.len(), 2 * n)] {
            if len != 0 && len != want {
                return Err(input(&path, format!("frame {k}: log/particles/{name} has {len} values for {n} rods")));
            }
        }
        let mut rods = Vec::with_capacity(n);
        for i in 0..n {
            let p = f.position[i];
            let q = f.orientation.get(i).copied().unwrap_or([1.0, 0.0, 0.0, 0.0]);
            let theta = 2.0 * (q[3] as f64).atan2(q[0] as f64);
            let mut r = Rod::new(p[0] as f64, p[1] as f64, theta, length.get(i).copied().unwrap_or(1.0));
            if !vel.is_empty() {
                r.vx = vel[2 * i];
                r.vy = vel[2 * i + 1];
            }
            r.id = ids.get(i).and_then(|&v| u64::try_from(v).ok());
            r.parent = parents.get(i).and_then(|&v| u64::try_from(v).ok());
            rods.push(r);
        }
        Ok(Snapshot::new(rods, self.diameter, self.times[k]))
    }
}

/// How the command's DIR arguments are read: a run, several runs, or a sweep root whose
/// runs lie in `tasks/*/run/`.
pub fn discover_runs(dirs: &[PathBuf]) -> Result<Vec<PathBuf>, FiguresError> {
    let mut out = Vec::new();
    for d in dirs {
        if !d.is_dir() {
            return Err(FiguresError::Usage(format!("{} is not a directory", d.display())));
        }
        if d.join("trajectory.gsd").is_file() {
            out.push(d.clone());
            continue;
        }
        let tasks = d.join("tasks");
        let mut found: Vec<PathBuf> = match std::fs::read_dir(&tasks) {
            Ok(rd) => rd
                .filter_map(|e| e.ok())
                .map(|e| e.path().join("run"))
                .filter(|p| p.join("trajectory.gsd").is_file())
                .collect(),
            Err(_) => Vec::new(),
        };
        if found.is_empty() {
            return Err(FiguresError::Usage(format!(
                "{} holds neither a run (trajectory.gsd) nor a sweep (tasks/*/run/trajectory.gsd)",
                d.display()
            )));
        }
        found.sort();
        out.extend(found);
    }
    Ok(out)
}
