//! `colony run` with `[active_set]` (issue 20, item 4), end to end: cells do fall asleep (a dense
//! patch under a nutrient field, most of it starved), the same colony with one and two threads
//! (the solved copy past the implicit solver's parallel block of 1024 cells), kill-and-resume bit for bit with the
//! sleep states carried in the checkpoint, and bad `[active_set]` tables.

mod common;

use std::path::Path;

use common::{colony, config, read, run_ok};

/// A +1/2-defect patch of 3,253 rods in a nutrient field that starves its interior: about a quarter
/// of the cells stay awake, so each step is solved on a copy of about 1,340 cells (the awake ones and
/// their shells, measured with `examples/active_set_colony`), past the solver's parallel block.
const PATCH: &str = "aspect_ratio = 10\ninitial = \"plus-half-defect\"\ndefect_radius = 8\nseed = 5\n\
                     [nutrient]\ndiffusion = 4\nmargin = 1.5\nspacing = 0.25\noutput_every = 0\n\
                     [active_set]\nspeed = 0.01\nsteps = 5\n";

/// The cells of the last frame whose velocity and angular velocity are exactly 0 (asleep).
fn resting_in_last_frame(dir: &Path) -> (usize, usize) {
    let tr = colony_format::trajectory::TrajectoryReader::open(&dir.join("trajectory.gsd")).unwrap();
    let f = tr.read(tr.frame_count() - 1).unwrap();
    let (v, w) = (f.velocity.unwrap(), f.angular_velocity.unwrap());
    let resting = (0..v.len()).filter(|&i| v[i] == [0.0, 0.0] && w[i] == 0.0).count();
    (resting, v.len())
}

#[test]
fn same_colony_with_one_and_two_threads_with_cells_asleep() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(tmp.path(), &format!("max_time = 0.4\nframe_interval = 0.1\n{PATCH}"));
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, threads) in [(&a, "1"), (&b, "2")] {
        run_ok(&["run", "-q", "--config", cfg.to_str().unwrap(), "--threads", threads, "--out", dir.to_str().unwrap()]);
    }
    for f in ["trajectory.gsd", "lineage.csv"] {
        assert!(read(&a.join(f)) == read(&b.join(f)), "{f} differs between 1 and 2 threads");
    }
    let (resting, n) = resting_in_last_frame(&a);
    assert!(n > 3000 && resting > n / 2, "{resting} of {n} cells asleep");
}

#[test]
fn killed_runs_resume_bit_identically_with_cells_asleep() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(tmp.path(), &format!("max_time = 0.6\nframe_interval = 0.01\n{PATCH}"));
    let cfg = cfg.to_str().unwrap();
    let reference = tmp.path().join("ref");
    run_ok(&["run", "-q", "--config", cfg, "--out", reference.to_str().unwrap()]);
    let (resting, n) = resting_in_last_frame(&reference);
    assert!(resting > n / 2, "{resting} of {n} cells asleep");
    let killed = tmp.path().join("killed");
    let child = colony().args(["run", "-q", "--config", cfg, "--out", killed.to_str().unwrap()]).spawn().unwrap();
    let resumes = common::kill_and_resume(child, &killed, &[12u64, 30, 45], 300, |_| {});
    assert!(resumes >= 1, "the run finished before the first kill");
    for f in ["trajectory.gsd", "lineage.csv"] {
        assert!(read(&reference.join(f)) == read(&killed.join(f)), "{f} differs after {resumes} resumes");
    }
}

#[test]
fn bad_active_set_tables_are_exit_code_2_naming_the_key_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    for (k, (text, needle)) in [
        ("[active_set]\nspeed = -1\n", "active_set.speed"),
        ("[active_set]\nsteps = 0\n", "active_set.steps"),
        ("[active_set]\nwake = 1\n", "active_set.wake"),
        ("integrator = \"explicit\"\n[active_set]\n", "active_set"),
    ]
    .into_iter()
    .enumerate()
    {
        let dir = tmp.path().join(format!("c{k}"));
        let cfg = config(&dir, text);
        let out_dir = dir.join("out");
        let out = colony()
            .args(["run", "-q", "--config", cfg.to_str().unwrap(), "--out", out_dir.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(needle), "{text}: {err}");
        assert!(!out_dir.exists(), "{text}: wrote {}", out_dir.display());
    }
}
