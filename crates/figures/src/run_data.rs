//! A `colony run` directory read for figures: `trajectory.gsd` (frames on demand, so a
//! 25,000-rod run with hundreds of frames is never all in memory), `lineage.csv`
//! (optional: τ and alleles need it) and `run.json` (optional: parameters for labels).
//! Every file is read through colony-format (via colony-analysis's run reader), under the
//! same validation as `colony analyze`.

use crate::error::FiguresError;
use colony_analysis::lineage::{read_lineage_csv, Lineage};
use colony_analysis::run_dir::RunReader;
use colony_analysis::Snapshot;
use colony_format::{run_json, RunDir, RunJson};
use std::path::{Path, PathBuf};

/// One run directory, opened.
pub struct RunData {
    pub dir: PathBuf,
    /// `run.json` when present.
    pub run_json: Option<RunJson>,
    reader: RunReader,
    /// Time of each frame (l0/g); the frame index when a frame has no `log/time`.
    pub times: Vec<f64>,
    /// Number of rods in each frame.
    pub counts: Vec<usize>,
    /// l0/d0: run.json's `aspect_ratio`, else 1/d0 of the first frame.
    aspect_ratio: f64,
    lineage: Option<Lineage>,
    lineage_error: Option<String>,
}

fn input(path: &Path, message: impl Into<String>) -> FiguresError {
    FiguresError::Input { path: path.display().to_string(), message: message.into() }
}

impl RunData {
    /// Open `dir`: it must hold `trajectory.gsd` with at least one frame.
    pub fn open(dir: &Path) -> Result<RunData, FiguresError> {
        let run = RunDir::new(dir);
        if !run.is_run() {
            return Err(FiguresError::Usage(format!(
                "{} is not a colony run directory (no {})",
                dir.display(),
                colony_format::layout::TRAJECTORY
            )));
        }
        let bad = |e: colony_analysis::run_dir::RunDirError| input(&run.trajectory(), e.to_string());
        let reader = RunReader::open(dir).map_err(bad)?;
        let n = reader.frame_count();
        let times = (0..n).map(|k| reader.time(k)).collect::<Result<Vec<_>, _>>().map_err(bad)?;
        let counts = (0..n).map(|k| reader.particles(k)).collect::<Result<Vec<_>, _>>().map_err(bad)?;
        let run_json = match run.run_json().is_file() {
            true => Some(run_json::read(&run.run_json()).map_err(|e| input(&run.run_json(), e.to_string()))?),
            false => None,
        };
        let lin_path = run.lineage();
        let (lineage, lineage_error) = if lin_path.is_file() {
            match read_lineage_csv(&lin_path) {
                Ok(l) => (Some(l), None),
                Err(e) => (None, Some(e.to_string())),
            }
        } else {
            (None, Some(format!("{} is missing", lin_path.display())))
        };
        let from_params = run_json.as_ref().and_then(|j| j.param("aspect_ratio")?.as_f64()).filter(|a| *a >= 1.0);
        let aspect_ratio = match from_params {
            Some(a) => a,
            None => 1.0 / reader.snapshot(0).map_err(bad)?.diameter,
        };
        Ok(RunData { dir: dir.to_path_buf(), run_json, reader, times, counts, aspect_ratio, lineage, lineage_error })
    }

    pub fn frame_count(&self) -> usize {
        self.times.len()
    }
    /// Aspect ratio l0/d0.
    pub fn aspect_ratio(&self) -> f64 {
        self.aspect_ratio
    }
    /// A parameter from run.json's `params` (e.g. "initial", "seed").
    pub fn param(&self, key: &str) -> Option<&serde_json::Value> {
        self.run_json.as_ref()?.param(key)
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
        sample_evenly(self.frame_count(), max)
    }

    /// Frame `k` as an analysis snapshot.
    pub fn snapshot(&self, k: usize) -> Result<Snapshot, FiguresError> {
        self.reader.snapshot(k).map_err(|e| input(self.reader.path(), e.to_string()))
    }
}

/// At most `max` of the indices 0..n spread evenly, always including the first and the last
/// (increasing, no repeats); for `max` = 1 only the last (the grown colony), for 0 none.
pub fn sample_evenly(n: usize, max: usize) -> Vec<usize> {
    if n <= max {
        return (0..n).collect();
    }
    if max <= 1 {
        return (n - max..n).collect();
    }
    let mut v: Vec<usize> = (0..max).map(|i| i * (n - 1) / (max - 1)).collect();
    v.dedup();
    v
}

/// Whether `dir` is a run the figures can read: it holds a trajectory, or the tables of
/// `colony analyze` (`analysis/summary.json`: a study that commits only its tables).
fn is_readable_run(dir: &Path) -> bool {
    let run = RunDir::new(dir);
    run.is_run() || run.summary().is_file()
}

/// How the command's DIR arguments are read: a run, several runs, or a sweep root whose
/// runs lie in `tasks/*/run/` (colony-format's layout), sorted by task. Unlike colony-format's
/// `discover_runs`, a run known only by its analysis tables counts as a run.
pub fn discover_runs(dirs: &[PathBuf]) -> Result<Vec<PathBuf>, FiguresError> {
    use colony_format::layout::{ANALYSIS_DIR, SUMMARY, TASKS_DIR, TASK_RUN, TRAJECTORY};
    let mut out = Vec::new();
    for d in dirs {
        if !d.is_dir() {
            return Err(FiguresError::Usage(format!("{} is not a directory", d.display())));
        }
        if is_readable_run(d) {
            out.push(d.clone());
            continue;
        }
        let mut found: Vec<PathBuf> = match std::fs::read_dir(d.join(TASKS_DIR)) {
            Ok(rd) => {
                rd.filter_map(|e| e.ok()).map(|e| e.path().join(TASK_RUN)).filter(|p| is_readable_run(p)).collect()
            }
            Err(_) => Vec::new(),
        };
        if found.is_empty() {
            return Err(FiguresError::Usage(format!(
                "{} holds neither a run ({TRAJECTORY}, or the tables of `colony analyze`: \
                 {ANALYSIS_DIR}/{SUMMARY}) nor a sweep ({TASKS_DIR}/*/{TASK_RUN}/ holding either)",
                d.display()
            )));
        }
        found.sort();
        out.extend(found);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::sample_evenly;

    /// Regression: `colony movie --frames 1` divided by zero here (max − 1 = 0).
    #[test]
    fn one_frame_is_the_last_and_none_is_none() {
        assert_eq!(sample_evenly(10, 1), vec![9]);
        assert_eq!(sample_evenly(10, 0), Vec::<usize>::new());
        assert_eq!(sample_evenly(1, 1), vec![0]);
        assert_eq!(sample_evenly(0, 1), Vec::<usize>::new());
        assert_eq!(sample_evenly(10, 2), vec![0, 9]);
        assert_eq!(sample_evenly(10, 4), vec![0, 3, 6, 9]);
        assert_eq!(sample_evenly(3, 5), vec![0, 1, 2]);
    }
}
