//! Process facts (host name, liveness, start time) and child-process supervision.

use crate::error::SweepError;
use crate::signals::stop_requested;
use std::os::unix::process::CommandExt;
use std::process::{Command, ExitStatus};
use std::time::{Duration, Instant};

/// This machine's host name (`gethostname(2)`), or `"unknown"`.
pub fn hostname() -> String {
    let mut buf = [0u8; 256];
    // SAFETY: buf is valid for buf.len() bytes; gethostname NUL-terminates within it or truncates.
    let rc = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) };
    if rc != 0 {
        return "unknown".into();
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    String::from_utf8_lossy(&buf[..end]).into_owned()
}

/// Whether a process with this pid exists on this machine (`kill(pid, 0)`; EPERM still means it exists).
pub fn pid_alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else { return false };
    if pid <= 0 {
        return false;
    }
    // SAFETY: signal 0 performs only the existence and permission check.
    let rc = unsafe { libc::kill(pid, 0) };
    rc == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// The process's start time in clock ticks since boot (field 22 of `/proc/<pid>/stat`), if readable.
/// Together with the pid it identifies a process even after its pid is reused.
pub fn start_time(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) is in parentheses and may contain spaces: split after the last ')'.
    let after = &stat[stat.rfind(')')? + 1..];
    after.split_whitespace().nth(19)?.parse().ok()
}

/// How a supervised child ended.
#[derive(Debug)]
pub enum ChildEnd {
    /// It exited by itself.
    Exited(ExitStatus),
    /// A stop was requested; the child's process group was terminated (SIGTERM, then SIGKILL) and reaped.
    Stopped,
}

/// Makes the child of `cmd` die with the thread that spawns it (Linux: `PR_SET_PDEATHSIG` = SIGKILL, set
/// between fork and exec). A sweep killed with SIGKILL, which it cannot catch, so takes its `colony run`s
/// with it instead of leaving them to write on as orphans. If the parent is already gone when the child
/// sets this up, the child does not start. Elsewhere: nothing (see [`crate::task::run_writer`]).
pub fn die_with_parent(cmd: &mut Command) {
    #[cfg(target_os = "linux")]
    {
        // SAFETY: getpid has no preconditions.
        let parent = unsafe { libc::getpid() };
        // SAFETY: the closure runs in the forked child before exec and only makes two system calls
        // (async-signal-safe) and builds an io::Error from a code (no allocation).
        unsafe {
            cmd.pre_exec(move || {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong, 0, 0, 0) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                // the parent died before prctl: the signal will never come, so do not start
                if libc::getppid() != parent {
                    return Err(std::io::Error::from_raw_os_error(libc::ESRCH));
                }
                Ok(())
            });
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = cmd;
}

/// Spawns `cmd` in its own process group and waits for it, polling the stop flag.
///
/// Behaviour: on a stop request the whole group (the child and anything it started) gets SIGTERM, and
/// SIGKILL if still alive after `grace`; the child is always reaped before returning, so no task process
/// outlives the sweep. Its own group also keeps a terminal's Ctrl-C from reaching it before we decide. If
/// the sweep itself is killed outright (SIGKILL), the child gets SIGKILL from the kernel
/// ([`die_with_parent`]; this function must run on a thread that lives until it returns, as it does).
pub fn supervise(mut cmd: Command, program: &str, grace: Duration) -> Result<ChildEnd, SweepError> {
    cmd.process_group(0);
    die_with_parent(&mut cmd);
    let mut child = cmd.spawn().map_err(|e| SweepError::Spawn { program: program.to_string(), source: e })?;
    let pgid = child.id() as libc::pid_t;
    let wait_err = |e| SweepError::Spawn { program: program.to_string(), source: e };
    let mut nap = Duration::from_millis(5);
    loop {
        if let Some(status) = child.try_wait().map_err(wait_err)? {
            return Ok(if killed_by_our_stop(&status) { ChildEnd::Stopped } else { ChildEnd::Exited(status) });
        }
        if stop_requested() {
            break;
        }
        std::thread::sleep(nap);
        nap = (nap * 2).min(Duration::from_millis(100));
    }
    // SAFETY: negative pid = the process group we created for this child.
    unsafe { libc::kill(-pgid, libc::SIGTERM) };
    let deadline = Instant::now() + grace;
    while Instant::now() < deadline {
        if child.try_wait().map_err(wait_err)?.is_some() {
            // The leader is gone; make sure nothing else of the group survives it.
            unsafe { libc::kill(-pgid, libc::SIGKILL) };
            return Ok(ChildEnd::Stopped);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    unsafe { libc::kill(-pgid, libc::SIGKILL) };
    child.wait().map_err(wait_err)?;
    Ok(ChildEnd::Stopped)
}

/// A child killed by a signal while a signal for us is on its way: `scancel` (and a terminal's Ctrl-C, for
/// processes sharing our group) signals every process of the job, and the child may die before our own
/// handler has run. Waiting briefly for our stop flag tells "interrupted" from a genuine crash.
fn killed_by_our_stop(status: &ExitStatus) -> bool {
    use std::os::unix::process::ExitStatusExt;
    if !matches!(status.signal(), Some(libc::SIGTERM | libc::SIGINT | libc::SIGHUP | libc::SIGKILL)) {
        return false;
    }
    let deadline = Instant::now() + Duration::from_millis(500);
    while Instant::now() < deadline {
        if stop_requested() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    stop_requested()
}

/// Human-readable description of an exit status ("exit code 2", "killed by signal 9").
pub fn describe(status: &ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.code(), status.signal()) {
        (Some(c), _) => format!("exit code {c}"),
        (None, Some(s)) => format!("killed by signal {s}"),
        _ => "unknown exit status".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn own_process_is_alive_with_a_start_time_and_pid_zero_is_not() {
        let me = std::process::id();
        assert!(pid_alive(me));
        assert!(start_time(me).is_some());
        assert!(!pid_alive(0));
    }

    #[test]
    fn reaped_child_is_no_longer_alive() {
        let mut c = Command::new("true").spawn().unwrap();
        let pid = c.id();
        c.wait().unwrap();
        assert!(!pid_alive(pid));
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_child_dies_with_the_thread_that_spawned_it() {
        // an intermediate thread spawns `sleep` and ends without reaping it: the child gets SIGKILL
        let child = std::thread::spawn(|| {
            let mut cmd = Command::new("sleep");
            cmd.arg("30");
            die_with_parent(&mut cmd);
            cmd.spawn().unwrap()
        })
        .join()
        .unwrap();
        let mut child = child;
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(t0.elapsed() < Duration::from_secs(5), "the child outlived its parent thread");
            std::thread::sleep(Duration::from_millis(10));
        };
        use std::os::unix::process::ExitStatusExt;
        assert_eq!(status.signal(), Some(libc::SIGKILL));
    }

    #[test]
    fn supervise_reports_exit_codes() {
        let mut cmd = Command::new("sh");
        cmd.args(["-c", "exit 3"]);
        match supervise(cmd, "sh", Duration::from_secs(1)).unwrap() {
            ChildEnd::Exited(s) => assert_eq!(describe(&s), "exit code 3"),
            other => panic!("{other:?}"),
        }
    }
}
