//! A directory made ready for a fresh run: what `colony run` and the Python package's `colony.run` both do
//! before [`super::start`].
use colony_format::layout::{NUTRIENT_DIR, RUN_FILES, RUN_LOCK};
use colony_format::lock::{LockError, RunLock};
use std::path::{Path, PathBuf};

/// Why a directory cannot take a fresh run.
#[derive(Debug, thiserror::Error)]
pub enum FreshDirError {
    #[error("{} exists and is not a directory", .0.display())]
    NotADirectory(PathBuf),
    #[error("output directory {} is not empty (use --force to replace its run, or --resume to continue it)", .0.display())]
    NotEmpty(PathBuf),
    #[error(transparent)]
    Locked(#[from] LockError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
}

impl FreshDirError {
    /// The directory named is the wrong one (exit code 2); a busy lock or a failing disk is not.
    pub fn is_bad_input(&self) -> bool {
        matches!(self, FreshDirError::NotADirectory(_) | FreshDirError::NotEmpty(_))
    }
}

/// Whether `dir` holds anything but its lock file.
fn holds_files(dir: &Path) -> bool {
    std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok()).any(|e| e.file_name() != std::ffi::OsStr::new(RUN_LOCK)))
        .unwrap_or(false)
}

/// Make `out` ready for a fresh run and take its lock, before anything in it is removed: refuse a non-directory,
/// and a directory holding files (the lock file aside) unless `force`, which removes the files of a run (and
/// nothing else) once the lock is held. A directory another run writes is refused with the holder named.
pub fn prepare_fresh(out: &Path, force: bool) -> Result<RunLock, FreshDirError> {
    if out.exists() && !out.is_dir() {
        return Err(FreshDirError::NotADirectory(out.to_path_buf()));
    }
    // refused before the lock file is created, so a refusal writes nothing
    if !force && holds_files(out) {
        return Err(FreshDirError::NotEmpty(out.to_path_buf()));
    }
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| FreshDirError::Io { path, source }
    };
    std::fs::create_dir_all(out).map_err(io(out))?;
    let lock = RunLock::acquire(out)?;
    // again under the lock: another run may have written here since
    if !force && holds_files(out) {
        return Err(FreshDirError::NotEmpty(out.to_path_buf()));
    }
    for f in RUN_FILES {
        let p = out.join(f);
        if p.exists() {
            std::fs::remove_file(&p).map_err(io(&p))?;
        }
    }
    // the nutrient field's frames (a run with [nutrient]) are the run's too
    let p = out.join(NUTRIENT_DIR);
    if p.is_dir() {
        std::fs::remove_dir_all(&p).map_err(io(&p))?;
    }
    Ok(lock)
}
