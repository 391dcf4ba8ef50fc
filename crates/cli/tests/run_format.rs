//! The run directory across versions and against damage: a run written before the
//! run-format crate still opens; `--resume` verifies the checkpoint (format, checksum,
//! parameters against run.json) before writing anything, and leaves a finished run untouched.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn colony(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_colony")).args(args).output().expect("spawn colony")
}

fn ok(args: &[&str]) {
    let out = colony(args);
    assert!(out.status.success(), "colony {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
}

/// Every file of a directory with its bytes, sorted by name; not the lock file, which names the
/// last process that held it (a refused resume may have taken the lock to check the trajectory).
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && !p.ends_with(colony_format::layout::RUN_LOCK))
        .collect();
    v.sort();
    v.into_iter().map(|p| (p.clone(), std::fs::read(&p).unwrap())).collect()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, to.join(p.file_name().unwrap())).unwrap();
    }
}

/// The refusal of `colony run --resume dir`: exit 2, `needle` in the message, nothing changed.
fn resume_is_refused(dir: &Path, needle: &str) {
    let before = snapshot(dir);
    let out = colony(&["run", "-q", "--resume", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "expected {needle:?} in {err:?}");
    assert!(snapshot(dir) == before, "a refused resume changed {}", dir.display());
}

fn small(out: &Path, seed: &str, aspect: &str) {
    ok(&[
        "run",
        "-q",
        "--aspect-ratio",
        aspect,
        "--max-cells",
        "12",
        "--frame-interval",
        "0.2",
        "--seed",
        seed,
        "--out",
        out.to_str().unwrap(),
    ]);
}

#[test]
fn a_run_written_before_the_format_crate_still_opens_and_its_checkpoint_says_what_it_is() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("old");
    copy_dir(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/run-format-0"), &dir);
    ok(&["analyze", "-q", dir.to_str().unwrap()]);
    assert!(dir.join("analysis/summary.json").is_file());
    ok(&["figures", dir.to_str().unwrap(), "--panels", "fig2a", "--no-svg"]);
    resume_is_refused(&dir, "checkpoint format 2");
}

#[test]
fn resume_verifies_the_checkpoint_before_writing_anything() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    small(&a, "3", "5");
    small(&b, "4", "10");

    // a finished run: --resume changes nothing, byte for byte
    let before = snapshot(&a);
    ok(&["run", "-q", "--resume", a.to_str().unwrap()]);
    assert!(snapshot(&a) == before, "--resume rewrote a finished run");

    // a checkpoint copied from another run
    let mixed = tmp.path().join("mixed");
    copy_dir(&b, &mixed);
    std::fs::copy(a.join("checkpoint.bin"), mixed.join("checkpoint.bin")).unwrap();
    resume_is_refused(&mixed, "copied from another run");

    // a trajectory copied from another run (more frames, another seed) beside a checkpoint whose
    // run.json says it is not finished
    let c = tmp.path().join("c");
    ok(&[
        "run",
        "-q",
        "--aspect-ratio",
        "5",
        "--max-cells",
        "40",
        "--frame-interval",
        "0.2",
        "--seed",
        "5",
        "--out",
        c.to_str().unwrap(),
    ]);
    let foreign = tmp.path().join("foreign");
    copy_dir(&a, &foreign);
    let running = std::fs::read_to_string(a.join("run.json")).unwrap().replace("\"complete\"", "\"running\"");
    std::fs::write(foreign.join("run.json"), running).unwrap();
    std::fs::copy(c.join("trajectory.gsd"), foreign.join("trajectory.gsd")).unwrap();
    resume_is_refused(&foreign, "a trajectory from another run?");

    // one flipped byte anywhere in the checkpoint
    let ck = std::fs::read(a.join("checkpoint.bin")).unwrap();
    for k in [0, 9, 13, 25, ck.len() / 2, ck.len() - 1] {
        let flipped = tmp.path().join(format!("flip{k}"));
        copy_dir(&a, &flipped);
        let mut bad = ck.clone();
        bad[k] ^= 0x10;
        std::fs::write(flipped.join("checkpoint.bin"), bad).unwrap();
        resume_is_refused(&flipped, "checkpoint");
    }
}
