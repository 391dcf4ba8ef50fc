//! What the integration tests that kill runs and resume them share (`mod common;` in each).
#![allow(dead_code)]

use std::path::Path;
use std::process::{Child, Command};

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
