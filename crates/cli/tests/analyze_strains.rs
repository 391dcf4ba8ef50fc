//! Strain analysis (issue 19): `colony analyze`'s strains.csv and summary.json `strains`, and
//! `colony analyze strains` on one run, several runs and a sweep root, each against an answer
//! found without the analysis: Python `gsd`'s typeid counts, the exact fate of a run whose
//! mutation turns every daughter into the other strain, Wilson intervals from scipy.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn colony() -> Command {
    Command::new(env!("CARGO_BIN_EXE_colony"))
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn python() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let py =
        std::env::var("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|_| root.join(".venv-test/bin/python"));
    assert!(py.exists(), "Python interpreter {} not found (set COLONY_TEST_PYTHON)", py.display());
    py
}

/// Two strains A and B; `mutation` is the config's matrix line (or empty).
fn config(mutation: &str, seed: u64, max_cells: usize) -> String {
    format!(
        "aspect_ratio = 5\nmax_cells = {max_cells}\nframe_interval = 0.05\nseed = {seed}\n{mutation}\n\
         [[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\ngrowth_factor = 1.5\n"
    )
}

/// Runs `colony run` with `cfg` (and `initial`, a CSV, if given) into `out`.
fn grow(tmp: &Path, cfg: &str, initial: Option<&str>, out: &Path) {
    let c = tmp.join(format!("{}.toml", out.file_name().unwrap().to_string_lossy()));
    std::fs::write(&c, cfg).unwrap();
    let mut cmd = colony();
    cmd.args(["run", "-q", "--config"]).arg(&c).arg("--out").arg(out);
    if let Some(rods) = initial {
        let csv = tmp.join("rods.csv");
        std::fs::write(&csv, rods).unwrap();
        cmd.arg("--initial").arg(&csv);
    }
    ok(cmd.output().unwrap());
}

fn strains_json(args: &[&Path]) -> Value {
    let o = ok(colony().args(["analyze", "strains", "--json"]).args(args).output().unwrap());
    serde_json::from_slice(&o.stdout).unwrap()
}

fn read_json(p: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap()
}

fn expect_bad_input(args: &[&str], needles: &[&str]) {
    let o = colony().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: expected {n:?} in {err:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn counts_per_frame_are_the_gsd_typeid_counts_and_fractions_sum_to_one() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    // two founders and mutation both ways, so both counts move on their own
    grow(
        tmp.path(),
        &config("mutation = [[0.0, 0.2], [0.1, 0.0]]", 3, 150),
        Some("x,y,theta,length,strain\n0,-0.15,0,0.5,A\n0,0.15,0,0.5,B\n"),
        &run,
    );
    ok(colony().args(["analyze", "-q", "--frames", "::3"]).arg(&run).output().unwrap());
    let csv = std::fs::read_to_string(run.join("analysis/strains.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "frame,time,n_cells,count_A,fraction_A,count_B,fraction_B");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    // Python gsd counts each selected frame's typeid itself: "frame N count_A count_B"
    let script = r#"
import sys, gsd.hoomd, numpy as np
with gsd.hoomd.open(sys.argv[1], 'r') as t:
    for k in range(0, len(t), 3):
        f = t[k]
        assert list(f.particles.types) == ['A', 'B'], f.particles.types
        c = np.bincount(f.particles.typeid, minlength=2)
        print(k, f.particles.N, c[0], c[1])
"#;
    let o = ok(Command::new(python()).args(["-c", script]).arg(run.join("trajectory.gsd")).output().unwrap());
    let want: Vec<Vec<f64>> = String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split(' ').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), want.len());
    assert!(want.len() > 10, "{} frames", want.len());
    let mut mixed = false;
    for (r, w) in rows.iter().zip(&want) {
        assert_eq!([r[0], r[2], r[3], r[5]], [w[0], w[1], w[2], w[3]], "strains.csv row {r:?}, gsd {w:?}");
        assert!((r[4] + r[6] - 1.0).abs() < 1e-12, "fractions of {r:?}");
        assert_eq!(r[4], r[3] / r[2]);
        mixed |= r[3] > 1.0 && r[5] > 1.0;
    }
    assert!(mixed, "both strains should have grown");
    // summary.json's fates end at the last analysed frame; the one-measure command agrees
    let summary = read_json(&run.join("analysis/summary.json"));
    let last = want.last().unwrap();
    assert_eq!(summary["strains"]["names"], serde_json::json!(["A", "B"]));
    assert_eq!(summary["strains"]["fates"]["B"]["final_count"].as_f64(), Some(last[3]));
    // keyed by name, so the sweep aggregator's flattening makes a column of it
    let flat = colony_sweep::flatten_numeric(&summary);
    assert_eq!(flat["strains.fates.A.final_count"], last[2]);
    let o = ok(colony().args(["analyze", "strains", "--json", "--frames", "::3"]).arg(&run).output().unwrap());
    let one: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(one["fates"], summary["strains"]["fates"]);
    assert_eq!(one["frames"][1]["frame"].as_f64(), Some(3.0));
    assert_eq!(one["frames"][1]["counts"]["B"].as_f64(), Some(want[1][3]));
}

/// The first frame's time with more than one cell, read straight from the trajectory.
fn first_division_frame_time(run: &Path) -> f64 {
    let r = colony_analysis::run_dir::RunReader::open(run).unwrap();
    let k = (0..r.frame_count()).find(|&k| r.particles(k).unwrap() > 1).unwrap();
    r.time(k).unwrap()
}

#[test]
fn a_mutation_that_converts_every_daughter_fixes_the_mutant_at_the_first_division() {
    let tmp = tempfile::tempdir().unwrap();
    // every daughter of an A mother is born B and B never mutates back: the founder (A) is
    // alone until it divides, then every cell is B — A extinct and B fixed from the first frame
    // after that division; before it, A's fraction 1 and B's count 0 are no fate
    let conv: Vec<PathBuf> = (1..=2).map(|s| tmp.path().join(format!("conv{s}"))).collect();
    for (s, run) in conv.iter().enumerate() {
        grow(tmp.path(), &config("mutation = [[0.0, 1.0], [0.0, 0.0]]", s as u64 + 1, 30), None, run);
    }
    let t = first_division_frame_time(&conv[0]);
    assert!(t > 0.0);
    let v = strains_json(&[&conv[0]]);
    let (a, b) = (&v["fates"]["A"], &v["fates"]["B"]);
    assert_eq!((a["fixation_time"].as_f64(), a["extinction_time"].as_f64()), (None, Some(t)));
    assert_eq!((b["fixation_time"].as_f64(), b["extinction_time"].as_f64()), (Some(t), None));
    assert_eq!(v["frames"][0]["fractions"]["A"].as_f64(), Some(1.0));
    // the written form: strains.csv and strains.json in RUN/analysis
    ok(colony().args(["analyze", "strains", "-q"]).arg(&conv[0]).output().unwrap());
    assert_eq!(read_json(&conv[0].join("analysis/strains.json"))["fates"], v["fates"]);
    assert!(std::fs::read_to_string(conv[0].join("analysis/strains.csv")).unwrap().starts_with("frame,time,n_cells"));

    // an ensemble: the two converting runs and one without mutation, where A is fixed from the
    // start and B extinct from the start. B fixed in 2 of 3 runs; final fractions of B 1, 1, 0:
    // mean 2/3, sample s.d. √(1/3), s.e. 1/3
    let still = tmp.path().join("still");
    grow(tmp.path(), &config("", 1, 30), None, &still);
    let t_still0 = colony_analysis::run_dir::RunReader::open(&still).unwrap().time(0).unwrap();
    let e = strains_json(&[&conv[0], &conv[1], &still]);
    assert_eq!(e["runs"], 3);
    let (sa, sb) = (&e["strains"][0], &e["strains"][1]);
    assert_eq!((sb["fixed"].as_u64(), sb["extinct"].as_u64()), (Some(2), Some(1)));
    assert_eq!((sa["fixed"].as_u64(), sa["extinct"].as_u64()), (Some(1), Some(2)));
    assert_eq!(sb["extinction_time_mean"].as_f64(), Some(t_still0));
    // scipy 1.17.1: binomtest(2, 3).proportion_ci(0.95, method="wilson")
    let (lo, hi) = (sb["fixation_ci"][0].as_f64().unwrap(), sb["fixation_ci"][1].as_f64().unwrap());
    assert!((lo - 0.20765960080204782).abs() < 1e-12 && (hi - 0.9385080552796038).abs() < 1e-12, "{lo} {hi}");
    assert!((sb["final_fraction_mean"].as_f64().unwrap() - 2.0 / 3.0).abs() < 1e-12);
    assert!((sb["final_fraction_se"].as_f64().unwrap() - 1.0 / 3.0).abs() < 1e-12);

    // a sweep root gives the same statistics and writes them into ROOT/analysis
    let root = tmp.path().join("sweep");
    for (i, r) in [&conv[0], &conv[1], &still].iter().enumerate() {
        let task = root.join(format!("tasks/{i:04}"));
        std::fs::create_dir_all(&task).unwrap();
        std::fs::rename(r, task.join("run")).unwrap();
    }
    assert_eq!(strains_json(&[&root])["strains"], e["strains"]);
    ok(colony().args(["analyze", "strains", "-q"]).arg(&root).output().unwrap());
    let csv = std::fs::read_to_string(root.join("analysis/strains_ensemble.csv")).unwrap();
    let b: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(b[..3], ["B", "3", "2"], "{csv}");
    assert!((b[4].parse::<f64>().unwrap() - lo).abs() < 1e-15 && (b[5].parse::<f64>().unwrap() - hi).abs() < 1e-15);
    // several RUNs need --out when writing files
    let runs: Vec<String> =
        (0..2).map(|i| root.join(format!("tasks/{i:04}/run")).to_string_lossy().into_owned()).collect();
    expect_bad_input(&["analyze", "strains", &runs[0], &runs[1]], &["--out"]);
}

#[test]
fn a_run_without_strains_has_no_strain_outputs_and_the_command_says_why() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = tmp.path().join("plain");
    ok(colony().args(["run", "-q", "--max-cells", "20", "--out"]).arg(&plain).output().unwrap());
    ok(colony().args(["analyze", "-q"]).arg(&plain).output().unwrap());
    assert!(!plain.join("analysis/strains.csv").exists());
    assert!(read_json(&plain.join("analysis/summary.json")).get("strains").is_none());
    let p = plain.to_str().unwrap();
    expect_bad_input(&["analyze", "strains", p], &[p, "no strain table"]);
    expect_bad_input(&["analyze", "strains", p, "--json"], &[p, "no strain table"]);
    // in an ensemble too, naming the run without strains
    let two = tmp.path().join("two");
    grow(tmp.path(), &config("", 1, 10), None, &two);
    expect_bad_input(&["analyze", "strains", "--json", two.to_str().unwrap(), p], &[p, "no strain table"]);
    // two strain tables that differ are no ensemble
    let other = tmp.path().join("other");
    grow(tmp.path(), &config("", 1, 10).replace("\"B\"", "\"C\""), None, &other);
    expect_bad_input(&["analyze", "strains", "--json", two.to_str().unwrap(), other.to_str().unwrap()], &["differ"]);
    assert!(!two.join("analysis").exists() && !other.join("analysis").exists(), "bad input writes nothing");
}

#[test]
fn an_input_that_is_not_a_run_is_exit_2_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("missing");
    let text = tmp.path().join("notes.txt");
    std::fs::write(&text, "hello\n").unwrap();
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let bad_gsd = tmp.path().join("bad.gsd");
    std::fs::write(&bad_gsd, "not gsd").unwrap();
    for p in [&missing, &text, &empty, &bad_gsd] {
        let s = p.to_str().unwrap();
        expect_bad_input(&["analyze", "strains", s], &[s]);
    }
    expect_bad_input(&["analyze", "strains"], &["RUN"]);
}
