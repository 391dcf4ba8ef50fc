//! One writer per run directory, end to end: a second `colony run` (`--resume`, `--force`) on a
//! directory being written fails at once, naming the writer, and leaves it as a clean run's; two
//! resumes at once make one run; a sweep killed with SIGKILL takes its `colony run`s along.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

fn colony() -> Command {
    Command::new(env!("CARGO_BIN_EXE_colony"))
}

/// A small run of a few seconds.
const ARGS: &[&str] =
    &["run", "-q", "--aspect-ratio", "5", "--max-cells", "70", "--frame-interval", "0.05", "--seed", "8"];

fn start(out: &Path) -> Child {
    colony().args(ARGS).args(["--out", out.to_str().unwrap()]).stderr(Stdio::piped()).spawn().unwrap()
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// An uninterrupted run of [`ARGS`], made once for the tests of this file.
fn reference() -> &'static Path {
    static REF: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    &REF.get_or_init(|| {
        let t = tempfile::tempdir().unwrap();
        let out = t.path().join("ref");
        let o = colony().args(ARGS).args(["--out", out.to_str().unwrap()]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (t, out)
    })
    .1
}

/// The run in `dir` is the reference run: trajectory and lineage byte for byte, run.json's counters.
fn assert_is_the_reference_run(dir: &Path) {
    let r = reference();
    assert!(read(&r.join("trajectory.gsd")) == read(&dir.join("trajectory.gsd")), "trajectory.gsd differs");
    assert!(read(&r.join("lineage.csv")) == read(&dir.join("lineage.csv")), "lineage.csv differs");
    let a: serde_json::Value = serde_json::from_slice(&read(&r.join("run.json"))).unwrap();
    let b: serde_json::Value = serde_json::from_slice(&read(&dir.join("run.json"))).unwrap();
    for k in [
        "status",
        "steps",
        "cells",
        "cells_ever",
        "frames",
        "time",
        "divisions",
        "neighbor_rebuilds",
        "pair_evaluations",
    ] {
        assert_eq!(a[k], b[k], "run.json {k}");
    }
}

fn wait_for(what: &str, limit: Duration, mut cond: impl FnMut() -> bool) {
    let t0 = Instant::now();
    while !cond() {
        assert!(t0.elapsed() < limit, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The pid recorded in a run directory's lock file.
fn lock_pid(dir: &Path) -> Option<u32> {
    let text = std::fs::read_to_string(dir.join(".colony.lock")).ok()?;
    serde_json::from_str::<serde_json::Value>(&text).ok()?["pid"].as_u64().map(|p| p as u32)
}

/// `colony args`: must exit 1 within a second or two, naming pid `holder`, and write nothing.
fn refused(args: &[&str], dir: &Path, holder: u32) -> Output {
    let t0 = Instant::now();
    let o = colony().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(err.contains(&format!("pid {holder}")), "{args:?}: the holder is not named: {err}");
    assert!(err.contains(&dir.display().to_string()), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(t0.elapsed() < Duration::from_secs(3), "{args:?} took {:?} to refuse", t0.elapsed());
    o
}

#[test]
fn a_second_writer_fails_at_once_naming_the_first_and_the_first_run_stays_clean() {
    reference();
    let t = tempfile::tempdir().unwrap();
    let dir = t.path().join("run");
    let d = dir.to_str().unwrap();
    let mut first = start(&dir);
    let pid = first.id();
    wait_for("the first run's checkpoint", Duration::from_secs(20), || {
        dir.join("checkpoint.bin").is_file() && lock_pid(&dir) == Some(pid)
    });
    assert!(first.try_wait().unwrap().is_none(), "the first run ended before the test could interfere");
    refused(&["run", "-q", "--resume", d], &dir, pid);
    refused(&[ARGS, &["--out", d, "--force"]].concat(), &dir, pid);
    // without --force the directory is simply not empty (bad input)
    let o = colony().args(ARGS).args(["--out", d]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(first.try_wait().unwrap().is_none(), "the first run ended while the others were refused");
    let o = first.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_is_the_reference_run(&dir);
    // the lock is gone with its process: the directory can be written again
    let o = colony().args(["run", "-q", "--resume", d]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_is_the_reference_run(&dir);
}

#[test]
fn two_resumes_at_once_make_one_run_equal_to_an_uninterrupted_one() {
    reference();
    let t = tempfile::tempdir().unwrap();
    let dir = t.path().join("run");
    let d = dir.to_str().unwrap();
    let mut first = start(&dir);
    let frames = |p: &Path| -> u64 {
        std::fs::read(p.join("run.json"))
            .ok()
            .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
            .and_then(|v| v["frames"].as_u64())
            .unwrap_or(0)
    };
    wait_for("a few frames", Duration::from_secs(20), || frames(&dir) >= 8 || first.try_wait().unwrap().is_some());
    assert!(first.try_wait().unwrap().is_none(), "the run ended before it could be killed");
    first.kill().unwrap();
    first.wait().unwrap();
    let resume = || colony().args(["run", "-q", "--resume", d]).stderr(Stdio::piped()).spawn().unwrap();
    let (a, b) = (resume(), resume());
    let (pa, pb) = (a.id(), b.id());
    let (oa, ob) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    let codes = (oa.status.code(), ob.status.code());
    let (loser, winner) = match codes {
        (Some(0), Some(1)) => (&ob, pa),
        (Some(1), Some(0)) => (&oa, pb),
        _ => panic!(
            "expected one resume to run and one to be refused, got {codes:?}:\n{}\n{}",
            String::from_utf8_lossy(&oa.stderr),
            String::from_utf8_lossy(&ob.stderr)
        ),
    };
    let err = String::from_utf8_lossy(&loser.stderr);
    assert!(err.contains(&format!("pid {winner}")), "{err}");
    assert_is_the_reference_run(&dir);
}

/// Whether `pid` runs (a zombie waiting to be reaped does not).
fn alive(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(stat) => stat.rsplit(')').next().and_then(|r| r.split_whitespace().next()) != Some("Z"),
        Err(_) => false,
    }
}

#[cfg(target_os = "linux")]
#[test]
fn a_sweep_killed_with_sigkill_takes_its_colony_runs_along_and_a_rerun_completes() {
    let t = tempfile::tempdir().unwrap();
    let m = t.path().join("k.toml");
    std::fs::write(
        &m,
        "out = \"k-out\"\n[base]\naspect_ratio = 5.0\nmax_cells = 60\nframe_interval = 0.05\n[axes]\nseed = [1, 2]\n",
    )
    .unwrap();
    let root = t.path().join("k-out");
    let sweep = |args: &[&str]| {
        let mut c = colony();
        c.arg("sweep").args(args).arg(&m).env("RAYON_NUM_THREADS", "1");
        c
    };
    let mut driver = sweep(&["run"]).args(["-j", "2"]).stderr(Stdio::null()).spawn().unwrap();
    let runs: Vec<PathBuf> = (0..2).map(|i| root.join(format!("tasks/{i:04}/run"))).collect();
    let mut pids = Vec::new();
    wait_for("both colony runs", Duration::from_secs(15), || {
        pids = runs.iter().map(|r| lock_pid(r).filter(|&p| alive(p))).collect::<Option<Vec<u32>>>().unwrap_or_default();
        pids.len() == 2
    });
    driver.kill().unwrap(); // SIGKILL: no handler runs
    driver.wait().unwrap();
    for (&p, run) in pids.iter().zip(&runs) {
        // gone, and its lock with it (a killed process's other threads may still be exiting, holding
        // its files, after its main thread shows as a zombie)
        wait_for(&format!("colony run {p} to die with its sweep"), Duration::from_secs(5), || {
            !alive(p) && colony_format::lock::is_held(run) == Some(false)
        });
    }
    let o = sweep(&["status", "--no-squeue"]).output().unwrap();
    let status = String::from_utf8_lossy(&o.stderr).into_owned() + &String::from_utf8_lossy(&o.stdout);
    assert!(status.contains("0 running") && !status.contains("orphaned"), "{status}");
    // the rerun takes the tasks over without colliding with anything
    let o = sweep(&["run"]).args(["-j", "2"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = sweep(&["status", "--no-squeue"]).output().unwrap();
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
}
