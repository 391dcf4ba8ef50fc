//! `colony run` with a nutrient field (issue 20), end to end: the same colony with one and two
//! threads (past the implicit solver's parallel block of 1024 cells), kill-and-resume bit for bit
//! with the field carried in the checkpoint, the field's frames, and bad `[nutrient]` tables.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_same_files, colony, config, read, run_ok};

/// Every file of the run that is not a wall-time record (run.json, checkpoint.bin): path and bytes.
fn outputs(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = vec![
        (PathBuf::from("trajectory.gsd"), read(&dir.join("trajectory.gsd"))),
        (PathBuf::from("lineage.csv"), read(&dir.join("lineage.csv"))),
    ];
    let mut names: Vec<PathBuf> = std::fs::read_dir(dir.join("nutrient")).unwrap().map(|e| e.unwrap().path()).collect();
    names.sort();
    for p in names {
        out.push((p.strip_prefix(dir).unwrap().to_path_buf(), read(&p)));
    }
    out
}

const NUTRIENT: &str = "[nutrient]\ndiffusion = 20\nhalf_saturation = 0.5\nmargin = 1.5\nspacing = 0.25\n";

#[test]
fn same_colony_with_one_and_two_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(
        tmp.path(),
        &format!("aspect_ratio = 5\nmax_cells = 1300\nframe_interval = 0.5\nseed = 5\n{NUTRIENT}output_every = 4\n"),
    );
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, threads) in [(&a, "1"), (&b, "2")] {
        run_ok(&["run", "-q", "--config", cfg.to_str().unwrap(), "--threads", threads, "--out", dir.to_str().unwrap()]);
    }
    let (oa, ob) = (outputs(&a), outputs(&b));
    assert!(oa.len() >= 4, "{} files", oa.len());
    assert_same_files(&oa, &ob, "between 1 and 2 threads");
    // the field frames: every 4th frame and the last, a grid sidecar beside each .npy
    let frames = colony_gsd::GsdReader::open(a.join("trajectory.gsd")).unwrap().frame_count();
    let want: Vec<u64> = (0..frames).filter(|k| k % 4 == 0 || *k == frames - 1).collect();
    let npy: Vec<u64> = oa
        .iter()
        .filter_map(|(p, _)| p.to_str().unwrap().strip_prefix("nutrient/")?.strip_suffix(".npy")?.parse().ok())
        .collect();
    assert_eq!(npy, want);
    let last = a.join(format!("nutrient/{:06}.json", frames - 1));
    let grid: serde_json::Value = serde_json::from_slice(&read(&last)).unwrap();
    let (nx, ny) = (grid["nx"].as_u64().unwrap() as usize, grid["ny"].as_u64().unwrap() as usize);
    let ((rows, cols), c) =
        colony_format::nutrient::parse_npy(&read(&a.join(format!("nutrient/{:06}.npy", frames - 1)))).unwrap();
    assert_eq!((rows, cols), (ny, nx));
    // the field is limiting: below c∞ = 1 inside, c∞ at the corners (reservoir)
    let min = c.iter().cloned().fold(f32::INFINITY, f32::min);
    assert!(min < 0.5 && c[0] == 1.0 && c[nx * ny - 1] == 1.0, "min {min}");
    assert!(grid["consumed"].as_f64().unwrap() > 0.0);
}

#[test]
fn killed_runs_resume_bit_identically_with_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(
        tmp.path(),
        &format!("aspect_ratio = 5\nmax_cells = 250\nframe_interval = 0.05\nseed = 8\n{NUTRIENT}output_every = 1\n"),
    );
    let cfg = cfg.to_str().unwrap();
    let reference = tmp.path().join("ref");
    run_ok(&["run", "-q", "--config", cfg, "--out", reference.to_str().unwrap()]);
    let killed = tmp.path().join("killed");
    let child = colony().args(["run", "-q", "--config", cfg, "--out", killed.to_str().unwrap()]).spawn().unwrap();
    let resumes = common::kill_and_resume(child, &killed, &[10u64, 30, 50], 300, |dir| {
        // what a kill can leave behind (a regression: CI found a stray temporary): an interrupted
        // atomic write's temporary and a frame from after the checkpoint; resume removes both
        std::fs::write(dir.join("nutrient/.000999.npy.tmp-1"), b"partial").unwrap();
        std::fs::write(dir.join("nutrient/009999.npy"), b"stale").unwrap();
    });
    assert!(resumes >= 1, "the run finished before the first kill");
    assert_same_files(&outputs(&reference), &outputs(&killed), &format!("after {resumes} resumes"));
}

/// With `solve_every = 3` which steps solve is a function of the checkpointed state (the step
/// index, the field): a killed and resumed run is the uninterrupted one bit for bit.
#[test]
fn killed_runs_resume_bit_identically_solving_every_third_step() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(
        tmp.path(),
        &format!("aspect_ratio = 5\nmax_cells = 250\nframe_interval = 0.05\nseed = 8\n{NUTRIENT}output_every = 1\nsolve_every = 3\n"),
    );
    let cfg = cfg.to_str().unwrap();
    let reference = tmp.path().join("ref");
    run_ok(&["run", "-q", "--config", cfg, "--out", reference.to_str().unwrap()]);
    let killed = tmp.path().join("killed");
    let child = colony().args(["run", "-q", "--config", cfg, "--out", killed.to_str().unwrap()]).spawn().unwrap();
    let resumes = common::kill_and_resume(child, &killed, &[10u64, 30, 50], 300, |_| {});
    assert!(resumes >= 1, "the run finished before the first kill");
    assert_same_files(&outputs(&reference), &outputs(&killed), &format!("after {resumes} resumes"));
}

#[test]
fn bad_nutrient_tables_are_exit_code_2_naming_the_key_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    for (text, needle) in [
        ("[nutrient]\ndiffusion = 0", "nutrient.diffusion"),
        ("[nutrient]\nmargin = 0.01", "nutrient.margin"),
        ("[nutrient]\nspeed = 1", "nutrient.speed"),
    ] {
        let cfg = config(tmp.path(), text);
        let out = tmp.path().join("out");
        let r = colony()
            .args(["run", "-q", "--config", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(needle) && !err.contains("panicked"), "{text}: {err}");
        assert!(!out.exists(), "{text}: wrote {}", out.display());
    }
    // and --help lists the table's keys
    let help = colony().args(["run", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("[nutrient]") && help.contains("half_saturation"), "{help}");
}
