//! `colony sweep task` on a task whose run was interrupted: the run is resumed from its
//! checkpoint (the task's started.json names the config it was started from), and the colony it
//! finishes is the uninterrupted one, bit for bit; a run started from another config is started
//! again; `colony sweep status` lists such a task as resumable. A regression test: every attempt used to start the run again with `--force`, so a
//! long task (an a = 1 colony of the paper preset, ≈ 1.7 h) cut by the end of a session or a
//! SLURM time limit never finished.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BODY: &str = "analyze = false\n[base]\nmax_cells = 1000\nframe_interval = 0.25\n[axes]\nseed = [3]\n";

fn colony() -> Command {
    Command::new(env!("CARGO_BIN_EXE_colony"))
}

fn manifest(dir: &Path, name: &str, body: &str) -> std::path::PathBuf {
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, format!("out = \"{name}-out\"\n{body}")).unwrap();
    p
}

fn task(m: &Path) -> std::process::Output {
    colony().args(["sweep", "task"]).arg(m).args(["--index", "0"]).output().unwrap()
}

fn text(o: &std::process::Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

#[test]
fn an_interrupted_task_resumes_its_run_and_finishes_the_same_colony() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = manifest(tmp.path(), "ref", BODY);
    let o = task(&reference);
    assert!(o.status.success(), "{}", text(&o));

    let m = manifest(tmp.path(), "cut", BODY);
    let dir = tmp.path().join("cut-out/tasks/0000");
    let child = colony()
        .args(["sweep", "task"])
        .arg(&m)
        .args(["--index", "0"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // interrupt once the run has written its first checkpoint
    let deadline = Instant::now() + Duration::from_secs(60);
    while !dir.join("run/checkpoint.bin").is_file() {
        assert!(Instant::now() < deadline, "no checkpoint written");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "interrupted");
    assert!(!dir.join("done.json").exists() && dir.join("started.json").is_file());
    // status names it resumable, with the progress of its last checkpoint
    let o = colony().args(["sweep", "status"]).arg(&m).output().unwrap();
    let report = String::from_utf8_lossy(&o.stdout);
    assert!(report.contains("1 tasks: 0 done, 0 running, 0 failed, 0 missing, 1 resumable"), "{report}");
    assert!(report.contains("resumable task 0: stopped at t = "), "{report}");

    let o = task(&m);
    assert!(o.status.success(), "{}", text(&o));
    let log = std::fs::read_to_string(dir.join("log.txt")).unwrap();
    assert!(log.lines().rfind(|l| l.starts_with("===")).unwrap().contains("run --resume"), "{log}");
    let ref_run = tmp.path().join("ref-out/tasks/0000/run");
    for f in ["trajectory.gsd", "lineage.csv"] {
        assert!(std::fs::read(dir.join("run").join(f)).unwrap() == std::fs::read(ref_run.join(f)).unwrap(), "{f}");
    }
    let json = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p.join("run.json")).unwrap()).unwrap()
    };
    let (a, b) = (json(&dir.join("run")), json(&ref_run));
    for k in ["status", "cells", "steps", "time", "frames", "params_hash"] {
        assert_eq!(a[k], b[k], "{k}");
    }

    // a start marker of another config (the manifest changed under an unfinished run): that run
    // is not resumed but started again
    std::fs::remove_file(dir.join("done.json")).unwrap();
    std::fs::write(dir.join("started.json"), "{\"config_hash\": \"0000000000000000\"}").unwrap();
    let o = task(&m);
    assert!(o.status.success(), "{}", text(&o));
    let log = std::fs::read_to_string(dir.join("log.txt")).unwrap();
    let last = log.lines().rfind(|l| l.starts_with("===")).unwrap();
    assert!(last.contains("--force") && !last.contains("--resume"), "{last}");
}
