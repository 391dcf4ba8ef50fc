//! `colony analyze braid` through the binary: a trajectory table, a run (its tracks.csv, or the
//! defects linked anew), the JSON's shape, the files, and bad input (exit 2, the field named,
//! nothing left behind).

use std::path::Path;
use std::process::{Command, Output};

fn colony(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_colony")).args(args).output().expect("spawn colony")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// The stirring protocol σ1σ2⁻¹ (three points in slots −1, 0, 1; half-turns of slots 1–2
/// clockwise then 2–3 counter-clockwise, each taking time 1) as a t,id,x,y table.
fn taffy_csv(periods: usize) -> String {
    let m = 12;
    let mut slot_of = [0usize, 1, 2];
    let mut rows = vec!["t,id,x,y".to_string()];
    for (p, &s) in slot_of.iter().enumerate() {
        rows.push(format!("0,{p},{},0", s as f64 - 1.0));
    }
    for turn in 0..2 * periods {
        let (left, dir) = if turn % 2 == 0 { (0, -1.0) } else { (1, 1.0) };
        let mid = left as f64 - 0.5;
        for k in 1..=m {
            let t = turn as f64 + k as f64 / m as f64;
            let a = dir * std::f64::consts::PI * k as f64 / m as f64;
            for (p, &s) in slot_of.iter().enumerate() {
                let (x, y) = if s == left || s == left + 1 {
                    let start = if s == left { std::f64::consts::PI } else { 0.0 };
                    (mid + 0.5 * (start + a).cos(), 0.5 * (start + a).sin())
                } else {
                    (s as f64 - 1.0, 0.0)
                };
                rows.push(format!("{t},{p},{x},{y}"));
            }
        }
        for s in slot_of.iter_mut() {
            if *s == left {
                *s = left + 1;
            } else if *s == left + 1 {
                *s = left;
            }
        }
    }
    rows.join("\n") + "\n"
}

#[test]
fn a_trajectory_table_braids_as_stirred() {
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("stir.csv");
    std::fs::write(&csv, taffy_csv(20)).unwrap();
    let c = csv.to_str().unwrap();
    let v = json(&colony(&["analyze", "braid", c, "--window", "10", "--json"]));
    for key in [
        "source",
        "trajectories",
        "window",
        "axis_degrees",
        "windows_total",
        "windows_measured",
        "min_strands",
        "ftbe_mean",
        "ftbe_std",
        "generators_total",
        "log_stretch_mean",
        "windows_repeated",
        "windows",
    ] {
        assert!(v.get(key).is_some(), "key {key} in {v}");
    }
    assert_eq!(v["source"], "table");
    assert_eq!(v["trajectories"], 3);
    assert_eq!(v["windows_total"], 4);
    assert_eq!(v["windows_measured"], 4);
    let w = &v["windows"][1];
    for key in
        ["window", "t_start", "t_end", "strands", "generators", "collisions", "log_stretch", "ftbe", "ids", "word"]
    {
        assert!(w.get(key).is_some(), "window key {key} in {w}");
    }
    assert_eq!(w["strands"], 3);
    assert_eq!(w["word"], serde_json::json!([1, -2, 1, -2, 1, -2, 1, -2, 1, -2]));
    // FTBE per unit time ≈ ln φ² / 2 (period 2), within c/k (k = 5 periods per window).
    let golden = ((3.0 + 5f64.sqrt()) / 2.0).ln() / 2.0;
    let mean = v["ftbe_mean"].as_f64().unwrap();
    assert!((mean - golden).abs() < 0.1, "{mean} vs {golden}");
    // Stirring exchanges the same pairs again and again (each pair once every 1.5 periods).
    assert_eq!(v["windows_repeated"], 4);
    // Without --json: braid.csv and braid.json beside it, nothing on stdout.
    let out = colony(&["analyze", "braid", c, "--window", "10", "-q"]);
    assert!(out.status.success() && out.stdout.is_empty());
    let dir = tmp.path().join("stir_analysis");
    let table = std::fs::read_to_string(dir.join("braid.csv")).unwrap();
    let mut lines = table.lines();
    assert_eq!(
        lines.next(),
        Some("window,t_start,t_end,strands,generators,collisions,max_pair_exchanges,log_stretch,ftbe,ids,word")
    );
    assert_eq!(lines.count(), 4);
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("braid.json")).unwrap()).unwrap();
    assert_eq!(file, v);
    // Another axis: the same entropy within the finite-time error.
    let v = json(&colony(&["analyze", "braid", c, "--window", "40", "--axis", "60", "--json"]));
    assert!((v["ftbe_mean"].as_f64().unwrap() - golden).abs() < 0.02, "{v}");
}

fn bad(args: &[&str], want: &[&str], left: &Path) {
    let out = colony(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for w in want {
        assert!(err.contains(w), "{args:?}: {err:?} should name {w}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!left.exists(), "{} left behind", left.display());
}

#[test]
fn bad_tables_and_flags_exit_2_naming_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = tmp.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let left = |name: &str| tmp.path().join(format!("{name}_analysis"));
    let p = write("a.csv", "t,id,x\n0,1,0\n");
    bad(&["analyze", "braid", &p], &["a.csv", "missing required column `y`"], &left("a"));
    let p = write("b.csv", "t,id,x,y\n0,1,0,0\nzero,1,0,0\n");
    bad(&["analyze", "braid", &p], &["b.csv", "line 3", "`t`", "\"zero\""], &left("b"));
    let p = write("c.csv", "t,id,x,y\n0,1,0,0\n1,1,0,0\n0.5,1,1,1\n");
    bad(&["analyze", "braid", &p], &["c.csv", "line 4", "`t`", "increasing"], &left("c"));
    let p = write("d.csv", "t,id,x,y\n0,1,0,nan\n");
    bad(&["analyze", "braid", &p], &["d.csv", "`y`", "not finite"], &left("d"));
    let p = write("e.csv", "t,id,x,y\n0,-1,0,0\n");
    bad(&["analyze", "braid", &p], &["e.csv", "`id`"], &left("e"));
    let good = write("g.csv", &taffy_csv(2));
    bad(&["analyze", "braid", &good, "--window", "0"], &["--window"], &left("g"));
    bad(&["analyze", "braid", &good, "--window", "100"], &["window", "longer"], &left("g"));
    bad(&["analyze", "braid", &good, "--window", "1e-9"], &["windows, more than 100000"], &left("g"));
    // The default window (5 sampling intervals, here 5) over a span of 10³⁰⁰.
    let p = write("h.csv", "t,id,x,y\n0,1,0,0\n1,1,0,0\n2,1,0,0\n1e300,2,0,0\n");
    bad(&["analyze", "braid", &p], &["windows, more than"], &left("h"));
    bad(&["analyze", "braid", &good, "--axis", "nan"], &["--axis"], &left("g"));
    bad(&["analyze", "braid", &good, "--axis", "x"], &["--axis"], &left("g"));
    bad(&["analyze", "braid", "/nonexistent/t.csv"], &["no such file"], Path::new("/nonexistent"));
}

#[test]
fn a_run_braids_from_its_tracks_or_links_them_anew() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let r = run.to_str().unwrap();
    let ok = |args: &[&str]| {
        let out = colony(args);
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    };
    let run_args = ["run", "-q", "--initial", "plus-half-defect", "--defect-radius", "1.5", "--max-time", "0.3"];
    ok(&[&run_args[..], &["--frame-interval", "0.05", "--out", r]].concat());
    // No analysis yet: the defects are found and linked anew.
    let relinked = json(&colony(&["analyze", "braid", r, "--window", "0.1", "--json", "-q"]));
    assert_eq!(relinked["source"], "relinked");
    assert!(relinked["trajectories"].as_u64().unwrap() >= 1, "{relinked}");
    // With the analysis' tracks.csv: read from it, the same trajectories and windows.
    ok(&["analyze", "track", r, "-q"]);
    let read = json(&colony(&["analyze", "braid", r, "--window", "0.1", "--json", "-q"]));
    assert_eq!(read["source"], "analysis_tracks");
    assert_eq!(read["windows"], relinked["windows"]);
    assert_eq!(read["trajectories"], relinked["trajectories"]);
    // The same tracks.csv given as a table.
    let t = run.join("analysis").join("tracks.csv");
    let table = json(&colony(&["analyze", "braid", t.to_str().unwrap(), "--window", "0.1", "--json"]));
    assert_eq!(table["windows"], read["windows"]);
    // Files go to RUN/analysis.
    ok(&["analyze", "braid", r, "--window", "0.1", "-q"]);
    assert!(run.join("analysis").join("braid.csv").is_file());
}
