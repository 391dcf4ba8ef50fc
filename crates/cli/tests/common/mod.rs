//! What the integration tests that kill runs and resume them share (`mod common;` in each).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command};

/// The `colony` binary under test.
pub fn colony() -> Command {
    Command::new(env!("CARGO_BIN_EXE_colony"))
}

/// Runs `colony args…` and asserts that it succeeds.
pub fn run_ok(args: &[&str]) {
    let out = colony().args(args).output().expect("spawn colony");
    assert!(out.status.success(), "colony {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
}

pub fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// `text` as `dir/config.toml` (dir created); its path.
pub fn config(dir: &Path, text: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join("config.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Asserts that two runs' files (path relative to the run, bytes) are the same list, byte for
/// byte; `why` says what differs between the runs ("after 3 resumes").
pub fn assert_same_files(a: &[(PathBuf, Vec<u8>)], b: &[(PathBuf, Vec<u8>)], why: &str) {
    assert_eq!(a.iter().map(|f| &f.0).collect::<Vec<_>>(), b.iter().map(|f| &f.0).collect::<Vec<_>>());
    for ((pa, x), (_, y)) in a.iter().zip(b) {
        assert!(x == y, "{} differs {why}", pa.display());
    }
}

/// run.json's frame count; 0 while the file is missing or being replaced.
pub fn frames_in(run_json: &Path) -> u64 {
    std::fs::read(run_json)
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .and_then(|v| v["frames"].as_u64())
        .unwrap_or(0)
}

/// SIGKILL `child`, a `colony run` writing into `dir`, once its run.json counts each of `targets`
/// frames (waiting at most `timeout_s` for each), and resume it with `colony run --resume dir`
/// after each kill, calling `before_resume(dir)` first. Asserts that the last run succeeds;
/// returns the number of resumes (fewer than the targets if the run finished first).
pub fn kill_and_resume(
    mut child: Child,
    dir: &Path,
    targets: &[u64],
    timeout_s: u64,
    mut before_resume: impl FnMut(&Path),
) -> usize {
    let mut resumes = 0;
    for &target in targets {
        let t0 = std::time::Instant::now();
        while frames_in(&dir.join("run.json")) < target && t0.elapsed().as_secs() < timeout_s {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        child.kill().unwrap();
        child.wait().unwrap();
        before_resume(dir);
        child = Command::new(env!("CARGO_BIN_EXE_colony"))
            .args(["run", "-q", "--resume", dir.to_str().unwrap()])
            .spawn()
            .unwrap();
        resumes += 1;
    }
    assert!(child.wait().unwrap().success());
    resumes
}
