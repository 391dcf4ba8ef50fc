//! Per-task lock file: which process is working on a task right now ("running" in `colony sweep status`).
//!
//! The lock is created complete or not at all: its content is written to a temporary file that is then
//! hard-linked to `lock` (`link(2)` fails if `lock` exists), so two sweeps racing for one task cannot both
//! win and nobody ever reads a half-written lock. A lock whose process is gone (crash, SIGKILL, node loss)
//! is stale and is taken over.

use crate::error::SweepError;
use crate::procs::{hostname, pid_alive, start_time};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// File name of the lock inside a task directory.
pub const LOCK_FILE: &str = colony_format::layout::TASK_LOCK;

/// Who holds a task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LockInfo {
    /// Host name of the holder.
    pub host: String,
    /// Its pid.
    pub pid: u32,
    /// Its start time (clock ticks since boot), to tell a reused pid from the holder.
    pub start_time: Option<u64>,
    /// `JOBID_TASKID` when the holder is a SLURM array task.
    pub slurm_job: Option<String>,
}

impl LockInfo {
    /// The current process.
    pub fn current() -> LockInfo {
        let pid = std::process::id();
        let slurm_job = match (std::env::var("SLURM_ARRAY_JOB_ID"), std::env::var("SLURM_ARRAY_TASK_ID")) {
            (Ok(j), Ok(t)) => Some(format!("{j}_{t}")),
            _ => std::env::var("SLURM_JOB_ID").ok(),
        };
        LockInfo { host: hostname(), pid, start_time: start_time(pid), slurm_job }
    }
}

/// Whether a lock's holder still runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Liveness {
    /// Certainly running.
    Alive,
    /// Certainly gone: the lock is stale.
    Dead,
    /// On another host and not visible to `squeue`: assumed running.
    Unknown,
}

/// Decides whether the holder of `info` is alive. `slurm_live` answers for SLURM jobs (`None`: cannot tell).
pub fn liveness(info: &LockInfo, slurm_live: &dyn Fn(&str) -> Option<bool>) -> Liveness {
    if info.host == hostname() {
        let same = pid_alive(info.pid) && (info.start_time.is_none() || start_time(info.pid) == info.start_time);
        return if same { Liveness::Alive } else { Liveness::Dead };
    }
    match info.slurm_job.as_deref().and_then(slurm_live) {
        Some(true) => Liveness::Alive,
        Some(false) => Liveness::Dead,
        None => Liveness::Unknown,
    }
}

/// Reads a task's lock, if any (an unreadable lock reads as `None` content but `Some` presence).
pub fn read(dir: &Path) -> Option<Option<LockInfo>> {
    let text = std::fs::read_to_string(dir.join(LOCK_FILE)).ok()?;
    Some(serde_json::from_str(&text).ok())
}

/// A held lock; dropping it removes the file.
#[derive(Debug)]
pub struct TaskLock {
    path: PathBuf,
}

impl Drop for TaskLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Result of trying to take a task.
#[derive(Debug)]
pub enum Acquire {
    /// We hold it now.
    Held(TaskLock),
    /// Another live (or unverifiable) process holds it.
    Busy(LockInfo),
}

/// Takes the lock of task directory `dir`, replacing a stale one.
pub fn acquire(dir: &Path, slurm_live: &dyn Fn(&str) -> Option<bool>) -> Result<Acquire, SweepError> {
    let path = dir.join(LOCK_FILE);
    let me = LockInfo::current();
    let tmp = dir.join(format!(".lock.tmp-{}", me.pid));
    let body = serde_json::to_string(&me).expect("LockInfo serializes");
    std::fs::write(&tmp, body).map_err(|e| SweepError::io("writing", &tmp, e))?;
    // Two tries: the second after removing a stale lock.
    let result = (|| {
        for _ in 0..2 {
            match std::fs::hard_link(&tmp, &path) {
                Ok(()) => return Ok(Acquire::Held(TaskLock { path: path.clone() })),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    match read(dir) {
                        Some(Some(info)) if liveness(&info, slurm_live) != Liveness::Dead => {
                            return Ok(Acquire::Busy(info))
                        }
                        // Stale or unparseable (never written by us half-way): take it over.
                        _ => {
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => return Err(SweepError::io("creating lock", &path, e)),
            }
        }
        match read(dir) {
            Some(Some(info)) => Ok(Acquire::Busy(info)),
            _ => Err(SweepError::io(
                "creating lock",
                &path,
                std::io::Error::other("lock keeps reappearing; another sweep is racing for this task"),
            )),
        }
    })();
    let _ = std::fs::remove_file(&tmp);
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_slurm(_: &str) -> Option<bool> {
        None
    }

    #[test]
    fn second_acquire_is_busy_and_release_frees_it() {
        let d = tempfile::tempdir().unwrap();
        let held = acquire(d.path(), &no_slurm).unwrap();
        assert!(matches!(held, Acquire::Held(_)));
        match acquire(d.path(), &no_slurm).unwrap() {
            Acquire::Busy(info) => assert_eq!(info.pid, std::process::id()),
            other => panic!("{other:?}"),
        }
        drop(held);
        assert!(!d.path().join(LOCK_FILE).exists());
        assert!(matches!(acquire(d.path(), &no_slurm).unwrap(), Acquire::Held(_)));
    }

    #[test]
    fn lock_of_a_dead_process_is_taken_over() {
        let d = tempfile::tempdir().unwrap();
        let mut c = std::process::Command::new("true").spawn().unwrap();
        let dead = c.id();
        c.wait().unwrap();
        let stale = LockInfo { host: hostname(), pid: dead, start_time: None, slurm_job: None };
        std::fs::write(d.path().join(LOCK_FILE), serde_json::to_string(&stale).unwrap()).unwrap();
        assert!(matches!(acquire(d.path(), &no_slurm).unwrap(), Acquire::Held(_)));
    }

    #[test]
    fn reused_pid_with_another_start_time_is_dead() {
        let me = LockInfo::current();
        let reused = LockInfo { start_time: me.start_time.map(|t| t + 1), ..me.clone() };
        assert_eq!(liveness(&me, &no_slurm), Liveness::Alive);
        assert_eq!(liveness(&reused, &no_slurm), Liveness::Dead);
    }

    #[test]
    fn remote_holders_are_judged_by_slurm_or_assumed_alive() {
        let remote =
            LockInfo { host: "elsewhere.invalid".into(), pid: 1, start_time: None, slurm_job: Some("7_1".into()) };
        assert_eq!(liveness(&remote, &no_slurm), Liveness::Unknown);
        assert_eq!(liveness(&remote, &|_| Some(false)), Liveness::Dead);
        assert_eq!(liveness(&remote, &|_| Some(true)), Liveness::Alive);
    }
}
