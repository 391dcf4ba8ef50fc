//! `colony analyze` through its typed command, written as the command line the tests stand
//! for: JSON shapes and known answers, and bad input (exit code 2, messages with file, line
//! and column). The `colony` binary's parsing into the same command is tested in crates/cli.

mod analyze_common;
use analyze_common::*;

use colony_analysis::{
    run_analyze_with, AnalyzeCommand, AnalyzeError, AnalyzeOptions, CommonOptions, Measure, MeasureOptions, Rod,
};
use serde_json::Value;

/// The typed command of `colony analyze ARGV...` (the flags these tests use).
fn command(argv: &[&str]) -> AnalyzeCommand {
    let measure = Measure::ALL.into_iter().find(|m| m.name() == argv[0]);
    let mut rest = argv[measure.is_some() as usize..].iter().copied();
    let (mut input, mut common, mut json) = (None, CommonOptions::default(), false);
    while let Some(a) = rest.next() {
        let mut value = || rest.next().expect("a value after the flag");
        match a {
            "--json" => json = true,
            "-q" => common.quiet = true,
            "--out" => common.out = Some(value().into()),
            "--frames" => common.frames = value().into(),
            "--diameter" => common.diameter = Some(value().parse().unwrap()),
            "--ensemble" => common.ensemble = value().parse().unwrap(),
            other => {
                assert!(!other.starts_with('-'), "no flag {other} here");
                input = Some(std::path::PathBuf::from(other))
            }
        }
    }
    let input = input.expect("INPUT");
    match measure {
        Some(m) => AnalyzeCommand::Measure(m, MeasureOptions { input, common, json }),
        None => AnalyzeCommand::All(AnalyzeOptions {
            input,
            common,
            grids: colony_analysis::pipeline::GridOutput::Last,
            json,
            timings: false,
        }),
    }
}

/// Runs `colony analyze ARGV...`: what it prints on stdout.
fn run(argv: &[&str]) -> Result<String, AnalyzeError> {
    let mut out = Vec::new();
    run_analyze_with(&command(argv), &mut out)?;
    Ok(String::from_utf8(out).unwrap())
}

fn json(argv: &[&str]) -> Value {
    serde_json::from_str(&run(argv).unwrap()).unwrap()
}

#[test]
fn defects_json_finds_the_plus_half_defect_and_its_heading() {
    let dir = tmp("cli-defects");
    let csv = dir.join("rods.csv");
    let rods = fields_common::rsa_disk((0.0, 0.0), 3.0, 0.3, D0, |x, y| 0.5 * y.atan2(x), 3);
    let mut t = String::from("x,y,theta,length\n");
    for r in &rods {
        t += &format!("{},{},{},{}\n", r.x, r.y, r.theta, r.length);
    }
    std::fs::write(&csv, t).unwrap();
    let v = json(&["defects", csv.to_str().unwrap(), "--diameter", "0.1", "--json", "-q"]);
    let d = v["defects"].as_array().unwrap();
    assert_eq!(d.len(), 1, "{v}");
    assert_eq!(d[0]["charge"], 0.5);
    let (x, y) = (d[0]["x"].as_f64().unwrap(), d[0]["y"].as_f64().unwrap());
    assert!(x.hypot(y) < 0.3, "core at ({x}, {y})");
    let h = d[0]["heading"].as_array().unwrap();
    // θ = φ/2: the comet head points to −x.
    assert!(h[0].as_f64().unwrap() < -0.95, "heading {h:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn order_json_of_aligned_rods() {
    let dir = tmp("cli-order");
    let csv = dir.join("rods.csv");
    let rods = fields_common::aligned_disk(1.5, 0.3, D0, 0.02, 0.4);
    let mut t = String::from("x,y,theta,length,diameter\n");
    for (i, r) in rods.iter().enumerate() {
        // head–tail flips are the same rod
        let th = if i % 2 == 0 { r.theta } else { r.theta + std::f64::consts::PI };
        t += &format!("{},{},{},{},0.1\n", r.x, r.y, th, r.length);
    }
    std::fs::write(&csv, t).unwrap();
    let v = json(&["order", csv.to_str().unwrap(), "--json", "-q"]);
    assert!((v["S"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!(v["correlation_length"].is_null());
    let (r, g) = (v["g_N"]["r"].as_array().unwrap(), v["g_N"]["value"].as_array().unwrap());
    assert_eq!(r.len(), g.len());
    assert!(g.iter().filter_map(Value::as_f64).all(|x| (x - 1.0).abs() < 1e-12));
    assert!(v["cos2"]["value"].as_array().unwrap().iter().filter_map(Value::as_f64).all(|x| (x - 1.0).abs() < 1e-12));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mixing_json_of_a_half_blue_disk_is_4_over_pi_r() {
    let dir = tmp("cli-mixing");
    let csv = dir.join("rods.csv");
    let radius = 2.5;
    // (the disk the rods fill has radius ≈ R − 0.15 + d0/2)
    // Rods along y in columns 0.9 d0 apart, overlapping along y (pitch 0.15 < backbone 0.2), so the colony has
    // no internal gaps; columns left of x = 0 blue: the contact line is the diameter.
    let mut rods: Vec<Rod> = vec![];
    for k in -30i32..30 {
        for j in -20i32..=20 {
            let (x, y) = ((k as f64 + 0.5) * 0.9 * D0, j as f64 * 0.15);
            if x.hypot(y) < radius - 0.15 {
                rods.push(Rod::new(x, y, std::f64::consts::FRAC_PI_2, 0.3));
            }
        }
    }
    let mut t = String::from("x,y,theta,length,allele\n");
    for r in &rods {
        t += &format!("{},{},{},{},{}\n", r.x, r.y, r.theta, r.length, if r.x < 0.0 { 0 } else { 1 });
    }
    std::fs::write(&csv, t).unwrap();
    let v = json(&["mixing", csv.to_str().unwrap(), "--diameter", "0.1", "--json", "-q"]);
    let h0 = v["H0"].as_f64().unwrap();
    let want = 4.0 / (std::f64::consts::PI * (radius - 0.1));
    assert!((h0 / want - 1.0).abs() < 0.05, "H0 {h0} vs 4/(πR) = {want}");
    assert!(v["H0_pairs"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn tau_json_of_a_hand_built_lineage() {
    // Frame 0: cells 1, 2 (daughters of 0, never seen); frame 1: their daughters 3, 4 (of 1)
    // and 5, 6 (of 2), all within r_cut. τ(3,4) = 2, τ(3,5) = τ(3,6) = 4 → τ_i = 10/3 for all.
    let dir = tmp("cli-tau");
    let csv = dir.join("rods.csv");
    let text = "frame,x,y,theta,length,id,parent\n0,0,0,0,1,1,0\n0,0,0.2,0,1,2,0\n\
                1,0,0,0,1,3,1\n1,0,0.1,0,1,4,1\n1,0,0.2,0,1,5,2\n1,0,0.3,0,1,6,2\n";
    std::fs::write(&csv, text).unwrap();
    let v = json(&["tau", csv.to_str().unwrap(), "--diameter", "0.1", "--frames", "-1", "--json", "-q"]);
    assert!((v["summary"]["tau_mean"].as_f64().unwrap() - 10.0 / 3.0).abs() < 1e-12, "{v}");
    assert!(v["summary"]["tau_sd"].as_f64().unwrap().abs() < 1e-12);
    // Both frames: the per-frame shape.
    let v = json(&["tau", csv.to_str().unwrap(), "--diameter", "0.1", "--json", "-q"]);
    let f = v["frames"].as_array().unwrap();
    assert_eq!(f.len(), 2);
    assert_eq!(f[0]["summary"]["tau_mean"], 2.0);
    assert_eq!(f[1]["frame"], 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn full_analysis_writes_every_documented_output() {
    let frames = defect_run(1.4, 8, 3);
    let dir = tmp("cli-all");
    write_run(&dir, &frames, &heap_lineage(8));
    let out = dir.join("out");
    let text =
        run(&[dir.to_str().unwrap(), "--out", out.to_str().unwrap(), "--ensemble", "2", "--json", "-q"]).unwrap();
    let s: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(s, serde_json::from_str::<Value>(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap());
    let docs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/ANALYSIS.md")).unwrap();
    let outputs = &docs[docs.find("## Outputs").expect("docs/ANALYSIS.md has an Outputs section")..];
    for key in s.as_object().unwrap().keys() {
        assert!(outputs.contains(&format!("`{key}`")), "summary key {key} undocumented");
    }
    let mut files = vec![];
    for e in walk(&out) {
        let rel = e.strip_prefix(&out).unwrap().to_string_lossy().replace('\\', "/");
        files.push(rel.clone());
        if rel.ends_with(".csv") {
            let header = std::fs::read_to_string(&e).unwrap().lines().next().unwrap().to_string();
            for col in header.split(',') {
                // as `col` or inside a backticked comma list `a,col,b`
                let listed = [format!("`{col}`"), format!("`{col},"), format!(",{col},"), format!(",{col}`")];
                assert!(listed.iter().any(|p| outputs.contains(p.as_str())), "{rel}: column {col} undocumented");
            }
        }
    }
    for f in [
        "frames.csv",
        "defects.csv",
        "tracks.csv",
        "msd_plus.csv",
        "msd_minus.csv",
        "order.csv",
        "tau_cells.csv",
        "tau_time.csv",
        "mixing.csv",
        "ftle.csv",
        "params.json",
        "summary.json",
        "grids/frame_2/S.npy",
        "grids/frame_2/S.json",
        "grids/ftle_0_2/ftle.npy",
        "distributions/plus_heading_angle.csv",
    ] {
        assert!(files.iter().any(|g| g == f), "{f} missing; have {files:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn walk(d: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut v = vec![];
    for e in std::fs::read_dir(d).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            v.extend(walk(&p))
        } else {
            v.push(p)
        }
    }
    v
}

/// Runs and expects bad input: exit code 2 and every `needle` in the message.
fn bad(argv: &[&str], needles: &[&str]) {
    let e = run(argv).expect_err("should fail");
    let msg = e.to_string();
    assert!(e.is_bad_input(), "{msg}");
    for n in needles {
        assert!(msg.contains(n), "message {msg:?} lacks {n:?}");
    }
}

#[test]
fn malformed_input_is_exit_code_2_naming_file_line_and_column() {
    let dir = tmp("cli-bad");
    let w = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let missing = w("missing.csv", "x,y,length\n0,0,1\n");
    bad(&["order", &missing, "--diameter", "0.1", "--json"], &["missing.csv", "line 1", "theta"]);
    let text = w("text.csv", "x,y,theta,length\n0,0,0,1\n0,0,abc,1\n");
    bad(&["defects", &text, "--diameter", "0.1", "--json"], &["text.csv", "line 3", "theta", "abc"]);
    let nan = w("nan.csv", "x,y,theta,length\n0,NaN,0,1\n");
    bad(&[&nan, "--diameter", "0.1", "-q"], &["nan.csv", "line 2", "`y`"]);
    let empty = w("empty.csv", "x,y,theta,length\n");
    bad(&["mixing", &empty, "--diameter", "0.1", "--json"], &["empty.csv", "empty table"]);
    let ok = w("ok.csv", "x,y,theta,length\n0,0,0,1\n");
    bad(&["order", &ok, "--json"], &["ok.csv", "diameter"]);
    bad(&["order", &ok, "--diameter", "0.1", "--frames", "5", "--json"], &["frame 5"]);
    bad(&["mixing", &ok, "--diameter", "0.1", "--json"], &["allele"]);
    bad(&["tau", &ok, "--diameter", "0.1", "--json"], &["lineage"]);
    bad(&["order", dir.join("nowhere").to_str().unwrap(), "--json"], &["nowhere"]);
    // Run directories: missing trajectory, corrupt GSD, NaN position, bad lineage.
    let run_dir = dir.join("run");
    std::fs::create_dir_all(&run_dir).unwrap();
    bad(&[run_dir.to_str().unwrap(), "-q"], &["trajectory.gsd"]);
    std::fs::write(run_dir.join("trajectory.gsd"), b"not a gsd file at all").unwrap();
    bad(&[run_dir.to_str().unwrap(), "-q"], &["trajectory.gsd"]);
    let mut frames = defect_run(1.4, 8, 2);
    frames[1].rods[5].x = f64::NAN;
    write_run(&run_dir, &frames, &heap_lineage(8));
    bad(
        &["order", run_dir.to_str().unwrap(), "--json"],
        &["trajectory.gsd", "frame 1", "particles/position", "particle 5"],
    );
    let frames = defect_run(1.4, 8, 2);
    write_run(&run_dir, &frames, &heap_lineage(8));
    std::fs::write(run_dir.join("lineage.csv"), "cell_id,parent_id\n0,\n1,0\n2,9\n").unwrap();
    bad(&["tau", run_dir.to_str().unwrap(), "--json"], &["lineage.csv", "line 4", "9"]);
    // A failure that is not the input's fault: the output directory cannot be created.
    std::fs::write(run_dir.join("lineage.csv"), "cell_id,parent_id\n0,\n").unwrap();
    let blocker = w("blocker", "a file");
    let e = run(&[&ok, "--diameter", "0.1", "--out", &format!("{blocker}/sub"), "-q"]).expect_err("cannot write");
    assert!(!e.is_bad_input(), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
