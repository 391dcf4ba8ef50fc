//! Where things are: the files of a run directory and the layout of a sweep.
//!
//! ```text
//! RUN/trajectory.gsd          frames (hoomd schema; docs/OUTPUT.md)
//! RUN/lineage.csv             every cell ever born
//! RUN/run.json                parameters, status, counters
//! RUN/checkpoint.bin          the state to resume from
//! RUN/failure.gsd             the failing state, after a numerical failure
//! RUN/nutrient/000040.npy     the nutrient field at frame 40 (runs with [nutrient]; see `nutrient`)
//! RUN/nutrient/000040.json    its grid
//! RUN/.colony.lock            the writer's lock (held while a `colony run` writes; see `lock`)
//! RUN/analysis/summary.json   `colony analyze` (default --out)
//! RUN/figures/                `colony figures` (default --out)
//!
//! SWEEP/tasks/0007/config.toml   a sweep task: its `colony run` config,
//! SWEEP/tasks/0007/run/          its run directory, and the markers of docs/SWEEP.md
//! ```

use std::path::{Path, PathBuf};

pub const TRAJECTORY: &str = "trajectory.gsd";
pub const LINEAGE: &str = "lineage.csv";
pub const RUN_JSON: &str = "run.json";
pub const CHECKPOINT: &str = "checkpoint.bin";
pub const FAILURE_GSD: &str = "failure.gsd";
/// The run directory's lock file ([`crate::lock::RunLock`]). Not an output: it stays after the
/// run and is never removed, and "is the directory empty" does not count it.
pub const RUN_LOCK: &str = ".colony.lock";
/// Every file `colony run` writes; `--force` removes these and nothing else.
pub const RUN_FILES: [&str; 5] = [TRAJECTORY, LINEAGE, RUN_JSON, CHECKPOINT, FAILURE_GSD];
/// The nutrient field's frames inside a run (a run with `[nutrient]`); `--force` removes it.
pub const NUTRIENT_DIR: &str = "nutrient";

/// Files a finished run must hold.
pub const RUN_OUTPUTS: [&str; 3] = [RUN_JSON, TRAJECTORY, LINEAGE];

/// `colony analyze` output directory inside a run, and its per-run measures.
pub const ANALYSIS_DIR: &str = "analysis";
pub const SUMMARY: &str = "summary.json";
/// `colony figures` and `colony report` output directories inside a run (or a sweep's
/// aggregate directory).
pub const FIGURES_DIR: &str = "figures";
pub const REPORT_DIR: &str = "report";

/// Sweep layout: the tasks directory under the sweep root, and inside each task.
pub const TASKS_DIR: &str = "tasks";
pub const TASK_CONFIG: &str = "config.toml";
pub const TASK_LOG: &str = "log.txt";
pub const TASK_DONE: &str = "done.json";
pub const TASK_FAILED: &str = "failed.json";
pub const TASK_LOCK: &str = "lock";
/// Which config the task's run was started from (its hash), so that an interrupted run of the
/// same config is resumed rather than started again.
pub const TASK_STARTED: &str = "started.json";
/// The task's `colony run --out`, relative to the task directory.
pub const TASK_RUN: &str = "run";

/// A run directory and the paths of its files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunDir(pub PathBuf);

impl RunDir {
    pub fn new(dir: impl Into<PathBuf>) -> RunDir {
        RunDir(dir.into())
    }
    pub fn path(&self) -> &Path {
        &self.0
    }
    pub fn trajectory(&self) -> PathBuf {
        self.0.join(TRAJECTORY)
    }
    pub fn lineage(&self) -> PathBuf {
        self.0.join(LINEAGE)
    }
    pub fn run_json(&self) -> PathBuf {
        self.0.join(RUN_JSON)
    }
    pub fn checkpoint(&self) -> PathBuf {
        self.0.join(CHECKPOINT)
    }
    pub fn failure(&self) -> PathBuf {
        self.0.join(FAILURE_GSD)
    }
    pub fn analysis(&self) -> PathBuf {
        self.0.join(ANALYSIS_DIR)
    }
    pub fn summary(&self) -> PathBuf {
        self.analysis().join(SUMMARY)
    }
    pub fn figures(&self) -> PathBuf {
        self.0.join(FIGURES_DIR)
    }
    pub fn nutrient_dir(&self) -> PathBuf {
        self.0.join(NUTRIENT_DIR)
    }
    /// The nutrient field of trajectory frame `frame` (`.npy`) and its grid (`.json`).
    pub fn nutrient_npy(&self, frame: u64) -> PathBuf {
        self.nutrient_dir().join(format!("{frame:06}.npy"))
    }
    pub fn nutrient_json(&self, frame: u64) -> PathBuf {
        self.nutrient_dir().join(format!("{frame:06}.json"))
    }
    /// Whether the directory holds a trajectory (the mark of a run directory).
    pub fn is_run(&self) -> bool {
        self.trajectory().is_file()
    }
}

/// The directory of task `index` of a sweep with `count` tasks: `ROOT/tasks/0007`, numbers
/// zero-padded to the width of the largest index (at least 4 digits), so they sort.
pub fn task_dir(root: &Path, index: usize, count: usize) -> PathBuf {
    root.join(TASKS_DIR).join(format!("{index:0width$}", width = task_index_width(count)))
}

/// Digits of a task number in a sweep of `count` tasks (at least 4).
pub fn task_index_width(count: usize) -> usize {
    count.saturating_sub(1).to_string().len().max(4)
}

/// Why [`discover_runs`] found nothing to read.
#[derive(Debug, thiserror::Error)]
pub enum DiscoverError {
    #[error("{} is not a directory", .0.display())]
    NotADirectory(PathBuf),
    #[error("{} holds neither a run ({TRAJECTORY}) nor a sweep ({TASKS_DIR}/*/{TASK_RUN}/{TRAJECTORY})", .0.display())]
    Empty(PathBuf),
}

/// The run directories named by command arguments: each argument is a run, or a sweep root
/// whose runs are `tasks/*/run/` (those that hold a trajectory, sorted by task).
pub fn discover_runs(dirs: &[PathBuf]) -> Result<Vec<PathBuf>, DiscoverError> {
    let mut out = Vec::new();
    for d in dirs {
        if !d.is_dir() {
            return Err(DiscoverError::NotADirectory(d.clone()));
        }
        if RunDir::new(d.clone()).is_run() {
            out.push(d.clone());
            continue;
        }
        let mut found: Vec<PathBuf> = match std::fs::read_dir(d.join(TASKS_DIR)) {
            Ok(rd) => rd
                .filter_map(|e| e.ok())
                .map(|e| e.path().join(TASK_RUN))
                .filter(|p| p.join(TRAJECTORY).is_file())
                .collect(),
            Err(_) => Vec::new(),
        };
        if found.is_empty() {
            return Err(DiscoverError::Empty(d.clone()));
        }
        found.sort();
        out.extend(found);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn task_numbers_are_padded_to_sort() {
        assert_eq!(task_index_width(1), 4);
        assert_eq!(task_index_width(10_000), 4);
        assert_eq!(task_index_width(10_001), 5);
        assert_eq!(task_dir(Path::new("s"), 7, 12), Path::new("s/tasks/0007"));
    }

    #[test]
    fn discovers_a_run_and_the_runs_of_a_sweep() {
        let t = tempfile::tempdir().unwrap();
        let run = t.path().join("r");
        std::fs::create_dir_all(&run).unwrap();
        std::fs::write(run.join(TRAJECTORY), b"").unwrap();
        for k in ["0001", "0000"] {
            let r = t.path().join("s").join(TASKS_DIR).join(k).join(TASK_RUN);
            std::fs::create_dir_all(&r).unwrap();
            std::fs::write(r.join(TRAJECTORY), b"").unwrap();
        }
        std::fs::create_dir_all(t.path().join("s/tasks/0002/run")).unwrap(); // no trajectory yet
        let got = discover_runs(&[run.clone(), t.path().join("s")]).unwrap();
        assert_eq!(got, vec![run, t.path().join("s/tasks/0000/run"), t.path().join("s/tasks/0001/run")]);
        let e = discover_runs(&[t.path().join("s/tasks")]).unwrap_err();
        assert!(e.to_string().contains("holds neither a run"), "{e}");
        assert!(matches!(discover_runs(&[t.path().join("nope")]), Err(DiscoverError::NotADirectory(_))));
    }
}
