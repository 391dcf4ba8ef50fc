//! `colony run --extend DIR --max-cells N`: a complete run grown on to new limits. Its frames
//! are kept, the extension is deterministic and recorded in run.json, a killed extension
//! resumes bit for bit (also when killed at its commit point, before any checkpoint holds the
//! new limits), a nutrient run carries its field on, and a refused extension is exit code 2 with
//! the directory unchanged.

mod common;

use colony_gsd::{hoomd, GsdReader};
use common::{assert_same_files, colony, read, run_ok};
use std::path::{Path, PathBuf};

const CONFIG: &str = "aspect_ratio = 4\nmax_cells = 120\nframe_interval = 0.05\nseed = 3\n";

/// The run's outputs that carry no wall time: the trajectory and the lineage.
fn outputs(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    ["trajectory.gsd", "lineage.csv"].iter().map(|f| (PathBuf::from(f), read(&dir.join(f)))).collect()
}

fn run_json(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(&dir.join("run.json"))).unwrap()
}

/// A complete 120-cell run in `dir`.
fn grown(tmp: &Path, name: &str) -> PathBuf {
    let cfg = common::config(tmp, CONFIG);
    let dir = tmp.join(name);
    run_ok(&["run", "-q", "--config", cfg.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

fn frames(dir: &Path) -> Vec<hoomd::HoomdFrame> {
    let r = GsdReader::open(dir.join("trajectory.gsd")).unwrap();
    (0..r.frame_count()).map(|k| hoomd::read_frame(&r, k).unwrap()).collect()
}

fn time_of(f: &hoomd::HoomdFrame) -> f64 {
    match f.log_scalars.iter().find(|s| s.0 == "time").map(|s| &s.1) {
        Some(hoomd::LogArray::F64 { data, .. }) => data[0],
        other => panic!("log/time: {other:?}"),
    }
}

#[test]
fn an_extension_keeps_the_frames_continues_on_cadence_and_is_recorded() {
    let tmp = tempfile::tempdir().unwrap();
    let a = grown(tmp.path(), "a");
    let before = frames(&a);
    let old = run_json(&a);
    let b = tmp.path().join("b");
    copy_dir(&a, &b);
    run_ok(&["run", "-q", "--extend", a.to_str().unwrap(), "--max-cells", "300"]);
    run_ok(&["run", "-q", "--extend", b.to_str().unwrap(), "--max-cells", "300"]);
    // the same extension of the same run: the same bytes
    assert_same_files(&outputs(&a), &outputs(&b), "between two extensions of one run");
    let after = frames(&a);
    assert!(after.len() > before.len() + 5, "{} frames after, {} before", after.len(), before.len());
    assert_eq!(after[..before.len()], before[..], "the frames written before the extension changed");
    let r = run_json(&a);
    assert_eq!((r["status"].as_str(), r["params"]["max_cells"].as_u64()), (Some("complete"), Some(300)));
    assert!(r["cells"].as_u64().unwrap() >= 300);
    let e = &r["extensions"][0];
    assert_eq!(e["frames"].as_u64(), old["frames"].as_u64());
    assert_eq!((e["from_max_cells"].as_u64(), e["max_cells"].as_u64()), (Some(120), Some(300)));
    assert_eq!((e["time"].as_f64(), e["cells"].as_u64()), (old["time"].as_f64(), old["cells"].as_u64()));
    // the old last frame stopped between frame times; the next one is back on the cadence
    let t_next = time_of(&after[before.len()]);
    let t_old = old["time"].as_f64().unwrap();
    assert!(t_next > t_old, "{t_next} after {t_old}");
    assert!(((t_next / 0.05).round() * 0.05 - t_next).abs() < 1e-9, "frame at t = {t_next}, off the 0.05 cadence");
    // extended again: the record grows
    run_ok(&["run", "-q", "--extend", a.to_str().unwrap(), "--max-cells", "400", "--max-time", "50"]);
    let r = run_json(&a);
    let e = r["extensions"].as_array().unwrap();
    assert_eq!(e.len(), 2);
    assert_eq!((e[1]["from_max_cells"].as_u64(), e[1]["max_time"].as_f64()), (Some(300), Some(50.0)));
}

#[test]
fn a_killed_extension_resumes_bit_identically() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = grown(tmp.path(), "ref");
    let killed = tmp.path().join("killed");
    copy_dir(&reference, &killed);
    run_ok(&["run", "-q", "--extend", reference.to_str().unwrap(), "--max-cells", "400"]);
    let start = common::frames_in(&killed.join("run.json"));
    let child =
        colony().args(["run", "-q", "--extend", killed.to_str().unwrap(), "--max-cells", "400"]).spawn().unwrap();
    let resumes = common::kill_and_resume(child, &killed, &[start + 5, start + 15, start + 25], 300, |_| {});
    assert!(resumes >= 1, "the extension finished before the first kill");
    assert_same_files(&outputs(&reference), &outputs(&killed), &format!("after {resumes} resumes"));
    assert_eq!(run_json(&reference)["extensions"][0]["frames"], run_json(&killed)["extensions"][0]["frames"]);
}

/// Killed at the commit point: run.json holds the new limits and the extension, the checkpoint
/// is still the complete run's. `--resume` continues the extension.
#[test]
fn an_extension_killed_at_its_commit_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = grown(tmp.path(), "ref");
    let pending = tmp.path().join("pending");
    copy_dir(&reference, &pending);
    run_ok(&["run", "-q", "--extend", reference.to_str().unwrap(), "--max-cells", "250"]);
    let mut r = run_json(&pending);
    r["params"]["max_cells"] = 250.into();
    r["params_hash"] = colony_format::run_json::params_hash(&r["params"]).into();
    r["status"] = "running".into();
    r["extensions"] = serde_json::json!([{
        "frames": r["frames"], "time": r["time"], "cells": r["cells"], "from_max_cells": 120,
        "from_max_time": r["params"]["max_time"], "max_cells": 250, "max_time": r["params"]["max_time"],
        "date": "2026-12-24T00:00:00Z"
    }]);
    std::fs::write(pending.join("run.json"), serde_json::to_vec_pretty(&r).unwrap()).unwrap();
    run_ok(&["run", "-q", "--resume", pending.to_str().unwrap()]);
    assert_same_files(&outputs(&reference), &outputs(&pending), "after a resume at the commit point");
    assert_eq!(run_json(&pending)["status"], "complete");
    // a run.json that differs in any other parameter is still refused
    let other = tmp.path().join("other");
    copy_dir(&grown(tmp.path(), "again"), &other);
    let mut r = run_json(&other);
    r["params"]["max_cells"] = 250.into();
    r["params"]["seed"] = 4.into();
    r["params_hash"] = colony_format::run_json::params_hash(&r["params"]).into();
    r["status"] = "running".into();
    r["extensions"] = serde_json::json!([{"frames": 1, "time": 0.0, "cells": 1, "from_max_cells": 120,
        "from_max_time": 100.0, "max_cells": 250, "max_time": r["params"]["max_time"], "date": ""}]);
    std::fs::write(other.join("run.json"), serde_json::to_vec_pretty(&r).unwrap()).unwrap();
    let out = colony().args(["run", "-q", "--resume", other.to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("not those of run.json"), "{err}");
}

#[test]
fn a_refused_extension_is_exit_2_naming_the_limit_and_changes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let a = grown(tmp.path(), "a");
    let snapshot = |d: &Path| {
        let mut v: Vec<(PathBuf, Vec<u8>)> =
            std::fs::read_dir(d).unwrap().map(|e| e.unwrap().path()).map(|p| (p.clone(), read(&p))).collect();
        v.sort();
        v
    };
    let before = snapshot(&a);
    let cells = run_json(&a)["cells"].as_u64().unwrap().to_string();
    for (args, needle) in [
        (vec!["--max-cells", "50"], "already has"),
        (vec!["--max-cells", cells.as_str()], "already has"),
        (vec!["--max-time", "0.5"], "expected a later time"),
        (vec!["--max-time", "200"], "would stop at once"),
        (vec!["--max-cells", "x"], "--max-cells x"),
        (vec!["--max-time", "-1"], "max_time"),
        (vec!["--max-cells", "4000000000"], "max_cells"),
        (vec![], "--max-cells N and/or --max-time T"),
        (vec!["--max-cells", "500", "--seed", "2"], "cannot be used with"),
    ] {
        let out = colony().args(["run", "-q", "--extend", a.to_str().unwrap()]).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(snapshot(&a), before, "{args:?} changed the run directory");
    }
    let none = tmp.path().join("none");
    let out = colony().args(["run", "-q", "--extend", none.to_str().unwrap(), "--max-cells", "5"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no checkpoint.bin"));
}

/// A nutrient-limited run: the field travels in the checkpoint, so the extension carries it on,
/// and its nutrient frames continue on their cadence (every frame here), the same for two copies.
#[test]
fn a_nutrient_run_extends_with_its_field() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = common::config(
        tmp.path(),
        "aspect_ratio = 5\nmax_cells = 150\nframe_interval = 0.1\nseed = 2\n[nutrient]\ndiffusion = 20\n\
         half_saturation = 0.5\nmargin = 1.5\nspacing = 0.25\noutput_every = 1\n",
    );
    let a = tmp.path().join("a");
    run_ok(&["run", "-q", "--config", cfg.to_str().unwrap(), "--out", a.to_str().unwrap()]);
    let b = tmp.path().join("b");
    copy_dir(&a, &b);
    copy_dir(&a.join("nutrient"), &b.join("nutrient"));
    let before = std::fs::read_dir(a.join("nutrient")).unwrap().count();
    for d in [&a, &b] {
        run_ok(&["run", "-q", "--extend", d.to_str().unwrap(), "--max-cells", "300"]);
    }
    let with_field = |d: &Path| {
        let mut v = outputs(d);
        let mut names: Vec<PathBuf> =
            std::fs::read_dir(d.join("nutrient")).unwrap().map(|e| e.unwrap().path()).collect();
        names.sort();
        v.extend(names.into_iter().map(|p| (p.strip_prefix(d).unwrap().to_path_buf(), read(&p))));
        v
    };
    assert_same_files(&with_field(&a), &with_field(&b), "between two extensions of one nutrient run");
    // a .npy and a .json per frame (output_every = 1), the extension's frames included
    let after = std::fs::read_dir(a.join("nutrient")).unwrap().count();
    assert!(after > before, "{before} nutrient files before the extension, {after} after");
    assert_eq!(after, 2 * frames(&a).len(), "{after} nutrient files for {} frames", frames(&a).len());
}
