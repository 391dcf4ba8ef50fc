//! `colony run` with cell removal (death, outflow) end to end: bad input is exit 2 with the
//! field named and nothing written; a run with deaths is the same bytes with 1 and 2 threads,
//! and `colony analyze` reads it (a strain whose cells all died is extinct).

use std::path::Path;
use std::process::Command;

fn colony() -> Command {
    Command::new(env!("CARGO_BIN_EXE_colony"))
}

fn expect_usage_error(args: &[&str], needle: &str) {
    let out = colony().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: expected {needle:?} in {err:?}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.lines().count() <= 2, "one-line error expected: {err}");
}

fn run_ok(args: &[&str]) {
    let out = colony().args(args).output().expect("spawn colony");
    assert!(out.status.success(), "colony {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn bad_removal_input_is_exit_code_2_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = out.to_str().unwrap();
    let cfg = tmp.path().join("c.toml");
    let c = cfg.to_str().unwrap();
    for (text, needle) in [
        ("[[strains]]\nname = \"A\"\ndeath_rate = -0.1\n", "`strains[0].death_rate`: -0.1"),
        ("[[strains]]\nname = \"A\"\ndeath_rate = \"often\"\n", "`strains[0].death_rate`"),
        ("[outflow]\n", "`outflow`"),
        ("[outflow]\nx_min = 2\nx_max = 1\n", "`outflow.x_max`"),
        ("[outflow]\nleft = 1\n", "`outflow.left`"),
        // the one founder sits at the origin, outside this box
        ("[outflow]\nx_min = 1\n", "initial rod 0"),
    ] {
        std::fs::write(&cfg, text).unwrap();
        expect_usage_error(&["run", "--config", c, "--out", o], needle);
    }
    // a CSV founder outside the box
    let csv = tmp.path().join("rods.csv");
    std::fs::write(&csv, "x,y,theta,length\n0,0,0,0.5\n5,0,0,0.5\n").unwrap();
    std::fs::write(&cfg, "[outflow]\nx_max = 4\n").unwrap();
    expect_usage_error(&["run", "--config", c, "--initial", csv.to_str().unwrap(), "--out", o], "initial rod 1");
    assert!(!out.exists(), "bad input must write nothing");
    // --help documents the table
    let help = colony().args(["run", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("[outflow]") && help.contains("x_min") && help.contains("death hazard"), "{help}");
}

fn death_run(dir: &Path, threads: &str) -> std::path::PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = dir.join(format!("t{threads}"));
    run_ok(&[
        "--threads",
        threads,
        "run",
        "-q",
        "--config",
        root.join("docs/examples/death.toml").to_str().unwrap(),
        "--initial",
        root.join("docs/examples/two-founders-death.csv").to_str().unwrap(),
        "--seed",
        "4",
        "--max-cells",
        "300",
        "--frame-interval",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    out
}

#[test]
fn a_run_with_deaths_is_thread_independent_and_analysable() {
    let tmp = tempfile::tempdir().unwrap();
    let (one, two) = (death_run(tmp.path(), "1"), death_run(tmp.path(), "2"));
    for f in ["trajectory.gsd", "lineage.csv"] {
        assert!(std::fs::read(one.join(f)).unwrap() == std::fs::read(two.join(f)).unwrap(), "{f} differs");
    }
    let run: serde_json::Value = serde_json::from_slice(&std::fs::read(one.join("run.json")).unwrap()).unwrap();
    let deaths = run["deaths"].as_u64().unwrap();
    assert!(deaths >= 10 && run["outflows"] == 0, "{run}");
    let lineage = std::fs::read_to_string(one.join("lineage.csv")).unwrap();
    assert!(lineage.starts_with(
        "cell_id,parent_id,birth_time,division_time,generation,growth_rate,strain,removal_time,removal_reason\n"
    ));
    assert_eq!(lineage.lines().filter(|l| l.ends_with(",death")).count() as u64, deaths);
    // every measure runs on it; the frail strain (δ = 0.9) died out here
    let out = colony().args(["analyze", one.to_str().unwrap(), "-q"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = colony().args(["analyze", "strains", one.to_str().unwrap(), "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let frail = &s["fates"]["frail"];
    assert_eq!(frail["final_count"], 0, "{frail}");
    assert!(frail["extinction_time"].as_f64().is_some(), "{frail}");
}
