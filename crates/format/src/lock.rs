//! One writer per run directory: an exclusive OS file lock on `RUN/.colony.lock`.
//!
//! `colony run` (fresh, `--force`, `--resume`) takes the lock before it writes or removes
//! anything in the directory and holds it until it ends. The lock is the operating system's
//! (`flock(2)` through [`std::fs::File::try_lock`]), so it belongs to the open file: it is
//! released when the process exits or is killed, however that happens, and there is never a
//! stale lock to judge. A second writer fails at once with [`LockError::Busy`], which names the
//! holder.
//!
//! The file stays in the directory after the run (removing it would let two processes lock two
//! different files); it holds one line of JSON about its last holder ([`LockHolder`]: pid,
//! start time, host, command), which only says something while the lock is held.

use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::layout::RUN_LOCK;

/// Who took a run directory's lock.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct LockHolder {
    pub pid: u32,
    /// Start time of the process in clock ticks since boot (field 22 of `/proc/PID/stat`), which
    /// tells the holder from a later process that reuses its pid; `None` where there is no /proc.
    pub start_time: Option<u64>,
    /// Host name (`/proc/sys/kernel/hostname`), or "unknown".
    pub host: String,
    /// The holder's command line.
    pub command: String,
}

impl LockHolder {
    /// The current process.
    pub fn current() -> LockHolder {
        let pid = std::process::id();
        let mut command = std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect::<Vec<_>>().join(" ");
        if command.len() > 1000 {
            let mut end = 1000;
            while !command.is_char_boundary(end) {
                end -= 1;
            }
            command.truncate(end);
            command.push('…');
        }
        LockHolder { pid, start_time: process_start_time(pid), host: host_name(), command }
    }
}

impl std::fmt::Display for LockHolder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "pid {} on {} (`{}`)", self.pid, self.host, self.command)
    }
}

/// Start time of process `pid` in clock ticks since boot, from `/proc/PID/stat` (Linux).
pub fn process_start_time(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // the command name (field 2) is in parentheses and may hold spaces: split after the last ')'
    let after = &stat[stat.rfind(')')? + 1..];
    after.split_whitespace().nth(19)?.parse().ok()
}

fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// Why the lock could not be taken.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    #[error(
        "{}: another `colony run` is writing this run directory: {}; wait for it to end, or stop it",
        dir.display(),
        holder.as_ref().map_or_else(|| "a process whose pid is not recorded holds its lock".to_string(), |h| h.to_string())
    )]
    Busy { dir: PathBuf, holder: Option<LockHolder> },
    #[error("{}: cannot take the run directory's lock: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
}

/// The exclusive lock of a run directory, held until dropped (or the process ends).
#[derive(Debug)]
pub struct RunLock {
    dir: PathBuf,
    #[allow(dead_code)] // held for its lock
    file: File,
    exclusive: bool,
}

impl RunLock {
    /// Take the lock of run directory `dir` (which must exist), or fail at once if another
    /// process holds it. Creates `dir/.colony.lock` if needed and records this process in it.
    ///
    /// On a file system without file locks the lock is granted without exclusion
    /// ([`RunLock::is_exclusive`] is false), so that runs still work there.
    pub fn acquire(dir: &Path) -> Result<RunLock, LockError> {
        let path = dir.join(RUN_LOCK);
        let io = |source| LockError::Io { path: path.clone(), source };
        let mut file =
            OpenOptions::new().read(true).write(true).create(true).truncate(false).open(&path).map_err(io)?;
        let exclusive = match file.try_lock() {
            Ok(()) => true,
            Err(TryLockError::WouldBlock) => {
                return Err(LockError::Busy { dir: dir.to_path_buf(), holder: read_holder_settled(&path) })
            }
            Err(TryLockError::Error(e)) if locks_unsupported(&e) => false,
            Err(TryLockError::Error(e)) => return Err(io(e)),
        };
        let mut line = serde_json::to_string(&LockHolder::current()).expect("LockHolder serializes");
        line.push('\n');
        (|| {
            file.set_len(0)?;
            file.seek(SeekFrom::Start(0))?;
            file.write_all(line.as_bytes())
        })()
        .map_err(io)?;
        Ok(RunLock { dir: dir.to_path_buf(), file, exclusive })
    }

    /// The run directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// False when the file system does not support locks and nothing excludes a second writer.
    pub fn is_exclusive(&self) -> bool {
        self.exclusive
    }
}

fn locks_unsupported(e: &std::io::Error) -> bool {
    // ENOLCK (no lock manager, e.g. some NFS mounts); ENOSYS and EOPNOTSUPP read as Unsupported
    e.kind() == std::io::ErrorKind::Unsupported || (cfg!(target_os = "linux") && e.raw_os_error() == Some(37))
}

/// The last holder recorded in `dir`'s lock file, if it reads as one. This says nothing about
/// whether the lock is held now; a holder whose process still runs (same pid and start time)
/// does hold it, since a run keeps its lock for as long as it lives.
pub fn holder(dir: &Path) -> Option<LockHolder> {
    read_holder(&dir.join(RUN_LOCK))
}

/// Whether a process holds `dir`'s lock now: `Some(false)` when nobody does, `None` when there is
/// no lock file or the file system cannot tell. Probes with a shared lock, so when nobody holds the
/// lock it is held (shared) for the instant of the probe, and a writer starting at exactly that
/// instant would be refused: ask only where a holder is expected (say, [`holder`]'s process runs).
pub fn is_held(dir: &Path) -> Option<bool> {
    let file = File::open(dir.join(RUN_LOCK)).ok()?;
    match file.try_lock_shared() {
        Ok(()) => Some(false),
        Err(TryLockError::WouldBlock) => Some(true),
        Err(TryLockError::Error(_)) => None,
    }
}

fn read_holder(path: &Path) -> Option<LockHolder> {
    let mut text = String::new();
    File::open(path).ok()?.read_to_string(&mut text).ok()?;
    serde_json::from_str(text.trim()).ok()
}

/// The holder of a lock just found held. It writes its line right after taking the lock, so until
/// then the file holds nothing or the line of an earlier holder, which has ended: wait (up to a
/// second) for the line of a process that runs.
fn read_holder_settled(path: &Path) -> Option<LockHolder> {
    let t0 = Instant::now();
    loop {
        if let Some(h) = read_holder(path).filter(still_runs) {
            return Some(h);
        }
        if t0.elapsed() > Duration::from_secs(1) {
            return None;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Whether the process of `h` may still run: false only when this host's /proc says it is gone
/// (no such pid, or a pid reused by a process that started at another time).
fn still_runs(h: &LockHolder) -> bool {
    if h.host != host_name() || !Path::new("/proc/self/stat").exists() {
        return true;
    }
    match (h.start_time, process_start_time(h.pid)) {
        (_, None) => false,
        (Some(a), Some(b)) => a == b,
        (None, Some(_)) => true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_naming_the_holder_and_dropping_frees_it() {
        let t = tempfile::tempdir().unwrap();
        let held = RunLock::acquire(t.path()).unwrap();
        assert!(held.is_exclusive());
        assert_eq!(held.dir(), t.path());
        // a second open file is a second lock, even in the same process
        match RunLock::acquire(t.path()) {
            Err(LockError::Busy { holder: Some(h), .. }) => {
                assert_eq!(h.pid, std::process::id());
                assert_eq!(h, LockHolder::current());
            }
            other => panic!("{other:?}"),
        }
        let e = RunLock::acquire(t.path()).unwrap_err().to_string();
        assert!(e.contains(&format!("pid {}", std::process::id())), "{e}");
        assert_eq!(is_held(t.path()), Some(true));
        drop(held);
        assert_eq!(is_held(t.path()), Some(false));
        let again = RunLock::acquire(t.path()).unwrap();
        assert_eq!(holder(t.path()).unwrap().pid, std::process::id());
        drop(again);
        // the file stays, with its last holder
        assert!(t.path().join(RUN_LOCK).is_file());
    }

    #[test]
    fn a_missing_directory_is_an_io_error_and_a_lock_file_of_junk_is_taken_over() {
        let t = tempfile::tempdir().unwrap();
        assert!(matches!(RunLock::acquire(&t.path().join("nope")), Err(LockError::Io { .. })));
        assert_eq!(is_held(t.path()), None);
        std::fs::write(t.path().join(RUN_LOCK), "x".repeat(5000)).unwrap();
        assert_eq!(holder(t.path()), None);
        let _l = RunLock::acquire(t.path()).unwrap();
        assert_eq!(holder(t.path()).unwrap().pid, std::process::id());
    }

    #[test]
    fn the_line_of_an_earlier_holder_that_has_ended_is_not_named() {
        let t = tempfile::tempdir().unwrap();
        let held = RunLock::acquire(t.path()).unwrap();
        let mut c = std::process::Command::new("true").spawn().unwrap();
        let dead = LockHolder { pid: c.id(), ..LockHolder::current() };
        c.wait().unwrap();
        // as the file reads between another process taking the lock and writing its line
        std::fs::write(t.path().join(RUN_LOCK), serde_json::to_string(&dead).unwrap()).unwrap();
        if Path::new("/proc/self/stat").exists() {
            assert!(!still_runs(&dead));
            match RunLock::acquire(t.path()) {
                Err(LockError::Busy { holder: None, .. }) => {}
                other => panic!("{other:?}"),
            }
        }
        assert!(still_runs(&LockHolder::current()));
        drop(held);
    }

    #[test]
    fn start_time_is_read_for_this_process() {
        if Path::new("/proc/self/stat").exists() {
            assert!(process_start_time(std::process::id()).is_some());
        }
        assert_eq!(process_start_time(0), None);
    }
}
