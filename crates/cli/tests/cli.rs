//! End-to-end tests of the `colony` binary, each in its own temporary directory.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn colony() -> Command {
    Command::new(env!("CARGO_BIN_EXE_colony"))
}

fn run_ok(args: &[&str]) -> Output {
    let out = colony().args(args).output().expect("spawn colony");
    assert!(out.status.success(), "colony {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    out
}

/// A small, fast colony: aspect ratio 5, 40 cells.
const SMALL: &[&str] =
    &["run", "-q", "--aspect-ratio", "5", "--max-cells", "40", "--frame-interval", "0.1", "--seed", "3"];

fn small_run(dir: &Path, extra: &[&str]) -> PathBuf {
    let out = dir.join("run");
    let mut args: Vec<&str> = SMALL.to_vec();
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", out.to_str().unwrap()]);
    run_ok(&args);
    out
}

/// Every chunk of every frame, as bytes: equal for two trajectories with equal contents
/// even where their layouts differ (the diagnosis when the bytes of two files differ).
fn gsd_contents(p: &Path) -> Vec<(u64, String, Vec<u8>)> {
    let g = colony_gsd::GsdReader::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut out = Vec::new();
    for f in 0..g.frame_count() {
        for (name, _) in g.frame_chunks(f) {
            let (_, bytes) = g.read_bytes(f, name).unwrap().unwrap();
            out.push((f, name.to_string(), bytes));
        }
    }
    out
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(p)).unwrap()
}

struct LineageRow {
    id: u64,
    parent: Option<u64>,
    birth: f64,
    division: Option<f64>,
    generation: u32,
    growth: f64,
}

fn lineage(p: &Path) -> Vec<LineageRow> {
    let text = String::from_utf8(read(p)).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "cell_id,parent_id,birth_time,division_time,generation,growth_rate");
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 6, "{l}");
            LineageRow {
                id: f[0].parse().unwrap(),
                parent: (!f[1].is_empty()).then(|| f[1].parse().unwrap()),
                birth: f[2].parse().unwrap(),
                division: (!f[3].is_empty()).then(|| f[3].parse().unwrap()),
                generation: f[4].parse().unwrap(),
                growth: f[5].parse().unwrap(),
            }
        })
        .collect()
}

#[test]
fn a_run_writes_a_consistent_trajectory_lineage_and_run_json() {
    let tmp = tempfile::tempdir().unwrap();
    let out = small_run(tmp.path(), &[]);
    let rj = json(&out.join("run.json"));
    assert_eq!(rj["status"], "complete");
    let cells = rj["cells"].as_u64().unwrap();
    assert!(cells >= 40, "{rj}");
    assert_eq!(rj["params"]["aspect_ratio"], 5.0);
    // lineage: a consistent binary tree
    let lin = lineage(&out.join("lineage.csv"));
    assert_eq!(lin.len() as u64, rj["cells_ever"].as_u64().unwrap());
    let alive: Vec<&LineageRow> = lin.iter().filter(|r| r.division.is_none()).collect();
    assert_eq!(alive.len() as u64, cells);
    let mut children = vec![0; lin.len()];
    for (k, r) in lin.iter().enumerate() {
        assert_eq!(r.id, k as u64);
        assert!((0.5..1.5).contains(&r.growth));
        match r.parent {
            None => assert_eq!(r.generation, 0),
            Some(p) => {
                let pr = &lin[p as usize];
                assert!(p < r.id, "parent born after child");
                assert_eq!(pr.division, Some(r.birth), "child born when its parent divided");
                assert_eq!(r.generation, pr.generation + 1);
                children[p as usize] += 1;
            }
        }
    }
    for (k, r) in lin.iter().enumerate() {
        assert_eq!(children[k], if r.division.is_some() { 2 } else { 0 }, "cell {k}");
    }
    // trajectory through our own reader: frame count, N and ids of the last frame
    let g = colony_gsd::GsdReader::open(out.join("trajectory.gsd")).unwrap();
    assert_eq!(g.frame_count(), rj["frames"].as_u64().unwrap());
    let last = g.frame_count() - 1;
    let f = colony_gsd::hoomd::read_frame(&g, last).unwrap();
    assert_eq!(f.n() as u64, cells);
    assert_eq!(f.dimensions, 2);
    let ids = g.read_chunk::<i64>(last, "log/particles/cell_id").unwrap().unwrap();
    let mut ids: Vec<u64> = ids.into_iter().map(|v| v as u64).collect();
    ids.sort();
    let mut want: Vec<u64> = alive.iter().map(|r| r.id).collect();
    want.sort();
    assert_eq!(ids, want);
    // every rod inside the box
    let l = f.box_[0] / 2.0;
    assert!(f.position.iter().all(|p| p[0].abs() < l && p[1].abs() < l && p[2] == 0.0));
    // frame times: multiples of frame_interval, then the final time
    let t1 = g.read_chunk::<f64>(1, "log/time").unwrap().unwrap()[0];
    assert_eq!(t1, 0.1);
}

#[test]
fn same_seed_same_colony_with_one_and_two_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    let b = tmp.path().join("b");
    std::fs::create_dir(&a).unwrap();
    std::fs::create_dir(&b).unwrap();
    let ra = small_run(&a, &["--threads", "1"]);
    let rb = small_run(&b, &["--threads", "2"]);
    assert_eq!(json(&ra.join("run.json"))["threads"], 1);
    assert_eq!(json(&rb.join("run.json"))["threads"], 2);
    assert!(read(&ra.join("trajectory.gsd")) == read(&rb.join("trajectory.gsd")), "trajectories differ");
    assert!(read(&ra.join("lineage.csv")) == read(&rb.join("lineage.csv")), "lineages differ");
    // and a different seed gives a different colony
    let c = tmp.path().join("c");
    std::fs::create_dir(&c).unwrap();
    let rc = small_run(&c, &["--seed", "4"]);
    assert!(read(&ra.join("lineage.csv")) != read(&rc.join("lineage.csv")));
}

/// Every file under `dir` (relative path, bytes), sorted by path.
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.push((p.strip_prefix(dir).unwrap().to_path_buf(), read(&p)));
            }
        }
    }
    out.sort();
    out
}

/// `colony analyze` measures frames and the H0 ensemble in parallel: every byte it writes
/// is the same with one thread and with two (a run of 300 cells: several chunks of frames,
/// FTLE windows and an ensemble from the 100-cell frame on; grids of every frame).
#[test]
fn analyze_is_the_same_with_one_and_two_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    run_ok(&[
        "run",
        "-q",
        "--aspect-ratio",
        "5",
        "--max-cells",
        "300",
        "--frame-interval",
        "0.1",
        "--out",
        run.to_str().unwrap(),
    ]);
    let analyse = |threads: &str, name: &str| {
        let out = tmp.path().join(name);
        run_ok(&[
            "--threads",
            threads,
            "analyze",
            "-q",
            "--grids",
            "all",
            run.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        tree(&out)
    };
    let (one, two) = (analyse("1", "one"), analyse("2", "two"));
    assert!(one.iter().any(|(p, _)| p.ends_with("mixing.csv")) && one.iter().any(|(p, _)| p.ends_with("ftle.csv")));
    assert!(one.len() > 100, "{} files", one.len());
    assert_eq!(one.len(), two.len());
    for ((pa, a), (pb, b)) in one.iter().zip(&two) {
        assert_eq!(pa, pb);
        assert!(a == b, "{} differs between 1 and 2 threads", pa.display());
    }
}

#[test]
fn killed_runs_resume_bit_identically() {
    let tmp = tempfile::tempdir().unwrap();
    // reference: uninterrupted, a bit larger so that kills land mid-run
    let reference = tmp.path().join("ref");
    let args = ["run", "-q", "--aspect-ratio", "5", "--max-cells", "150", "--frame-interval", "0.05", "--seed", "8"];
    run_ok(&[&args[..], &["--out", reference.to_str().unwrap()]].concat());
    let killed = tmp.path().join("killed");
    let child = colony().args(args).args(["--out", killed.to_str().unwrap()]).spawn().unwrap();
    // kill (SIGKILL) at a few points, each time damaging the files the way a kill mid-write would
    let resumes = common::kill_and_resume(child, &killed, &[12u64, 30, 55], 120, |dir| {
        // a frame's data appended but never indexed, and a half-written checkpoint temp file
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new().append(true).open(dir.join("trajectory.gsd")).unwrap();
        f.write_all(&[0xAB; 3000]).unwrap();
        std::fs::write(dir.join(".checkpoint.bin.tmp"), [1u8; 100]).unwrap();
    });
    assert!(resumes >= 1, "the run finished before the first kill");
    // byte for byte (`cmp`), not only in content
    assert!(
        read(&reference.join("trajectory.gsd")) == read(&killed.join("trajectory.gsd")),
        "trajectory.gsd differs after {resumes} resumes (contents equal: {})",
        gsd_contents(&reference.join("trajectory.gsd")) == gsd_contents(&killed.join("trajectory.gsd"))
    );
    assert!(read(&reference.join("lineage.csv")) == read(&killed.join("lineage.csv")), "lineage differs");
    let a = json(&reference.join("run.json"));
    let b = json(&killed.join("run.json"));
    for k in [
        "status",
        "stop_reason",
        "params",
        "params_hash",
        "steps",
        "cells",
        "cells_ever",
        "frames",
        "time",
        "divisions",
        "neighbor_rebuilds",
        "pair_evaluations",
        "error",
    ] {
        assert_eq!(a[k], b[k], "run.json {k}");
    }
    // resuming a complete run changes nothing, not a byte of any file
    let files = |d: &Path| -> Vec<(std::ffi::OsString, Vec<u8>)> {
        let mut v: Vec<_> = std::fs::read_dir(d).unwrap().map(|e| e.unwrap().path()).collect();
        v.sort();
        v.into_iter().map(|p| (p.file_name().unwrap().to_owned(), read(&p))).collect()
    };
    let before = files(&killed);
    run_ok(&["run", "-q", "--resume", killed.to_str().unwrap()]);
    assert!(files(&killed) == before, "--resume of a complete run changed a file");
    assert!(read(&reference.join("trajectory.gsd")) == read(&killed.join("trajectory.gsd")));
}

fn expect_usage_error(args: &[&str], needle: &str) {
    let out = colony().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: expected {needle:?} in {err:?}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.lines().count() <= 2, "one-line error expected: {err}");
}

#[test]
fn bad_input_is_exit_code_2_with_the_field_named_and_nothing_written() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = out.to_str().unwrap();
    let cfg = tmp.path().join("c.toml");
    std::fs::write(&cfg, "aspect_ratio = 5\nmax_cels = 10\n").unwrap();
    expect_usage_error(&["run", "--config", cfg.to_str().unwrap(), "--out", o], "max_cels");
    std::fs::write(&cfg, "aspect_ratio = \"five\"\n").unwrap();
    expect_usage_error(&["run", "--config", cfg.to_str().unwrap(), "--out", o], "aspect_ratio");
    expect_usage_error(&["run", "--aspect-ratio", "0.5", "--out", o], "aspect_ratio");
    expect_usage_error(&["run", "--aspect-ratio", "nan", "--out", o], "aspect_ratio");
    // a regression (crates/cli/tests/hostile.rs found it): a number so large that the run would never end
    std::fs::write(&cfg, "aspect_ratio = 4.1e70\n").unwrap();
    expect_usage_error(&["run", "--config", cfg.to_str().unwrap(), "--out", o], "aspect_ratio");
    expect_usage_error(&["run", "--stiffness-ratio", "0", "--out", o], "stiffness_ratio");
    expect_usage_error(&["run", "--stiffness-ratio", "-1e-7", "--out", o], "stiffness_ratio");
    expect_usage_error(&["run", "--max-time", "-1", "--out", o], "max_time");
    expect_usage_error(&["run", "--max-cells", "abc", "--out", o], "max_cells");
    expect_usage_error(
        &["run", "--initial", tmp.path().join("missing.csv").to_str().unwrap(), "--out", o],
        "missing.csv",
    );
    let csv = tmp.path().join("rods.csv");
    std::fs::write(&csv, "x,y,theta,length\n0,0,0,0.5\n1,oops,0,0.5\n").unwrap();
    expect_usage_error(&["run", "--initial", csv.to_str().unwrap(), "--out", o], "rods.csv:3: column `y`");
    expect_usage_error(&["run", "--resume", tmp.path().to_str().unwrap()], "checkpoint.bin");
    expect_usage_error(&["run", "--threads", "0", "--out", o], "--threads");
    assert!(!out.exists(), "bad input must write nothing");
    // an existing run is not overwritten without --force
    let r = small_run(tmp.path(), &[]);
    let before = read(&r.join("trajectory.gsd"));
    expect_usage_error(&[SMALL, &["--out", r.to_str().unwrap()]].concat(), "--force");
    assert!(before == read(&r.join("trajectory.gsd")));
    run_ok(&[SMALL, &["--out", r.to_str().unwrap(), "--force", "--seed", "5"]].concat());
}

#[test]
fn initial_conditions_from_csv_and_defect_patches() {
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("rods.csv");
    std::fs::write(&csv, "x,y,theta,length\n0,0,0,0.6\n0,0.6,1.5707963,0.7\n2,0,0.5,0.9\n").unwrap();
    let out = tmp.path().join("csv");
    run_ok(&[
        "run",
        "-q",
        "--aspect-ratio",
        "5",
        "--initial",
        csv.to_str().unwrap(),
        "--max-time",
        "0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let g = colony_gsd::GsdReader::open(out.join("trajectory.gsd")).unwrap();
    let f0 = colony_gsd::hoomd::read_frame(&g, 0).unwrap();
    assert_eq!(f0.n(), 3);
    assert_eq!(f0.position[2], [2.0, 0.0, 0.0]);
    let lin = lineage(&out.join("lineage.csv"));
    assert_eq!(lin.iter().filter(|r| r.parent.is_none()).count(), 3);
    for kind in ["plus-half-defect", "minus-half-defect"] {
        let out = tmp.path().join(kind);
        run_ok(&[
            "run",
            "-q",
            "--initial",
            kind,
            "--defect-radius",
            "1.5",
            "--max-time",
            "0.05",
            "--out",
            out.to_str().unwrap(),
        ]);
        let g = colony_gsd::GsdReader::open(out.join("trajectory.gsd")).unwrap();
        let f0 = colony_gsd::hoomd::read_frame(&g, 0).unwrap();
        assert!(f0.n() > 50, "{kind}: {}", f0.n());
        // orientation follows θ = ±φ/2 at every rod centre (mod π)
        let k = if kind.starts_with("plus") { 0.5 } else { -0.5 };
        for (p, q) in f0.position.iter().zip(&f0.orientation) {
            let theta = 2.0 * (q[3] as f64).atan2(q[0] as f64);
            let want = k * (p[1] as f64).atan2(p[0] as f64);
            let d = (2.0 * (theta - want)).sin().abs();
            assert!(d < 1e-4, "{kind}: θ {theta} want {want}");
        }
    }
}

/// Independent check with the Python `gsd` package (installed by scripts/setup-python.sh).
#[test]
fn python_gsd_reads_the_trajectory() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let py =
        std::env::var("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|_| root.join(".venv-test/bin/python"));
    assert!(
        py.exists(),
        "Python interpreter {} not found: run scripts/setup-python.sh (or set COLONY_TEST_PYTHON)",
        py.display()
    );
    let tmp = tempfile::tempdir().unwrap();
    let out = small_run(tmp.path(), &[]);
    let rj = json(&out.join("run.json"));
    let script = r#"
import sys, json, gsd.hoomd, numpy as np, pandas as pd
path, frames, cells = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
lin = pd.read_csv(sys.argv[4])
with gsd.hoomd.open(path, 'r') as t:
    assert len(t) == frames, (len(t), frames)
    last = t[-1]
    assert last.particles.N == cells, last.particles.N
    assert last.configuration.dimensions == 2
    ids = np.asarray(last.log['particles/cell_id'])
    alive = lin[lin['division_time'].isna()]['cell_id'].to_numpy()
    assert sorted(ids.tolist()) == sorted(alive.tolist())
    q = last.particles.orientation
    assert np.allclose(np.linalg.norm(q, axis=1), 1, atol=1e-6)
    assert np.allclose(q[:, 1:3], 0)
    v = np.asarray(last.log['particles/velocity'])
    assert v.shape == (cells, 2), v.shape
    L = np.asarray(last.log['particles/length'])
    assert ((L > 0.2) & (L <= 1.01)).all()
    for i, f in enumerate(t):
        assert f.particles.N == len(f.log['particles/cell_id']) == len(f.particles.position)
        assert np.all(f.particles.position[:, 2] == 0)
    # parent ids agree with the lineage
    par = np.asarray(last.log['particles/parent_id'])
    lp = lin.set_index('cell_id').loc[ids, 'parent_id'].fillna(-1).astype(int).to_numpy()
    assert (par == lp).all()
print("ok")
"#;
    let o = Command::new(&py)
        .args([
            "-c",
            script,
            out.join("trajectory.gsd").to_str().unwrap(),
            &rj["frames"].to_string(),
            &rj["cells"].to_string(),
            out.join("lineage.csv").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "python gsd check failed: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn validate_integrators_writes_resumable_rows_and_the_table() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("v");
    let args = |out: &Path, threads: &str| -> Vec<String> {
        [
            "validate-integrators",
            "--cells",
            "40",
            "--seeds",
            "2",
            "--aspects",
            "5",
            "-q",
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec()
    };
    let rows = |dir: &Path| -> Vec<Vec<String>> {
        let text = String::from_utf8(read(&dir.join("runs.csv"))).unwrap();
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        assert_eq!(&header[..4], ["aspect", "seed", "integrator", "gps"]);
        lines
            .map(|l| l.split(',').map(String::from).collect::<Vec<_>>())
            .inspect(|r| assert_eq!(r.len(), header.len(), "{r:?}"))
            .collect()
    };
    let o = colony().args(args(&out, "2")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let first = rows(&out);
    assert_eq!(first.len(), 4, "2 seeds × (explicit + implicit)");
    let text = String::from_utf8(read(&out.join("runs.csv"))).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for r in &first {
        let (side, gps) = (r[2].as_str(), r[3].as_str());
        assert!(side == "explicit" && gps.is_empty() || side == "implicit" && gps == "0.05", "{r:?}");
        // every statistic and the wall time is a finite number (the correlation length may be undefined: empty)
        for (name, v) in header.iter().zip(r).skip(4).take(header.len() - 5) {
            if *name == "correlation_length" && v.is_empty() {
                continue;
            }
            let x: f64 = v.parse().unwrap_or_else(|_| panic!("{name} = {v:?}"));
            assert!(x.is_finite() && x >= 0.0, "{name} = {x}");
        }
        let col = |n: &str| r[header.iter().position(|h| *h == n).unwrap()].parse::<f64>().unwrap();
        assert!(
            col("area_final") > col("area_quarter") && col("overlap_max") >= col("overlap_p95") && col("t_final") > 0.0,
            "{r:?}"
        );
    }
    // the table: every statistic, both columns, printed to stdout too
    let table = String::from_utf8(read(&out.join("table.md"))).unwrap();
    assert_eq!(String::from_utf8_lossy(&o.stdout), table);
    for label in [
        "colony area at N/4",
        "colony area at N/2",
        "colony area at N (",
        "overlap h/d0: mean",
        "median",
        "95th percentile",
        "overlap h/d0: max",
        "global nematic order S",
        "⟨cos 2Δθ⟩",
        "correlation length",
        "+1/2 defects",
        "−1/2 defects",
        "τ̄",
        "H0",
        "time to reach N",
        "wall time",
    ] {
        assert!(table.contains(label), "{label} missing from table.md:\n{table}");
    }
    assert!(table.contains("| statistic | explicit | implicit, gps 0.05 d0 | Δ/SE |"), "{table}");
    // rerun into the same directory: every run is skipped, no row added
    run_ok(&args(&out, "2").iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(rows(&out), first);
    // one thread gives the same statistics (only the wall times differ)
    let one = tmp.path().join("one");
    let t0 = std::time::Instant::now();
    run_ok(&args(&one, "1").iter().map(String::as_str).collect::<Vec<_>>());
    let elapsed = t0.elapsed().as_secs_f64();
    // one run at a time on one thread: the runs' wall times add up to less than the command's
    let wall = header.iter().position(|h| *h == "wall_s").unwrap();
    let total: f64 = rows(&one).iter().map(|r| r[wall].parse::<f64>().unwrap()).sum();
    assert!(total <= elapsed, "runs overlapped: Σ wall_s = {total} s in {elapsed} s");
    let strip = |v: Vec<Vec<String>>| -> Vec<Vec<String>> {
        let wall = header.iter().position(|h| *h == "wall_s").unwrap();
        let mut v: Vec<Vec<String>> = v
            .into_iter()
            .map(|mut r| {
                r.remove(wall);
                r
            })
            .collect();
        v.sort();
        v
    };
    assert_eq!(strip(rows(&one)), strip(first.clone()));
    // killed after its first row, then rerun: the same rows, none twice
    let killed = tmp.path().join("killed");
    let mut child = colony().args(args(&killed, "1")).stdout(std::process::Stdio::null()).spawn().unwrap();
    let csv = killed.join("runs.csv");
    while std::fs::read_to_string(&csv).map(|t| t.lines().count()).unwrap_or(0) < 2
        && child.try_wait().unwrap().is_none()
    {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(rows(&killed).len() < 4, "killed too late to test resuming");
    run_ok(&args(&killed, "1").iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(strip(rows(&killed)), strip(first.clone()));
    // bad flags: exit 2, naming the flag and the field; a different N into the same --out is refused
    let o = out.to_str().unwrap();
    expect_usage_error(
        &["validate-integrators", "--cells", "40", "--seeds", "2", "--aspects", "0.5", "--out", o],
        "aspect_ratio",
    );
    expect_usage_error(
        &["validate-integrators", "--cells", "0", "--seeds", "2", "--aspects", "5", "--out", o],
        "max_cells",
    );
    expect_usage_error(
        &[
            "validate-integrators",
            "--cells",
            "40",
            "--seeds",
            "2",
            "--aspects",
            "5",
            "--set",
            "max_ovrlap=0.1",
            "--out",
            o,
        ],
        "max_ovrlap",
    );
    expect_usage_error(
        &["validate-integrators", "--cells", "41", "--seeds", "2", "--aspects", "5", "--out", o],
        "other settings",
    );
    assert_eq!(rows(&out), first);
}

#[test]
fn validate_integrators_against_the_smallest_step_bound_runs_no_explicit_colony() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("g");
    let o = out.to_str().unwrap();
    let args = [
        "validate-integrators",
        "--cells",
        "40",
        "--seeds",
        "2",
        "--aspects",
        "5",
        "--gps",
        "0.1,0.05",
        "--reference",
        "implicit",
        "-q",
        "--threads",
        "2",
        "--out",
        o,
    ];
    let r = colony().args(args).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let text = String::from_utf8(read(&out.join("runs.csv"))).unwrap();
    let sides: Vec<(&str, &str)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[2], f[3])
        })
        .collect();
    assert_eq!(sides.len(), 4, "2 seeds × 2 bounds: {sides:?}");
    assert!(sides.iter().all(|&(s, g)| s == "implicit" && (g == "0.1" || g == "0.05")), "{sides:?}");
    let table = String::from_utf8(read(&out.join("table.md"))).unwrap();
    assert!(
        table.contains("| statistic | implicit, gps 0.05 d0 (reference) | implicit, gps 0.1 d0 | Δ/SE |"),
        "{table}"
    );
    // the directory holds an implicit-reference study: the explicit one is refused there
    let explicit: Vec<&str> = args.iter().copied().filter(|a| *a != "--reference" && *a != "implicit").collect();
    expect_usage_error(&explicit, "other settings");
    expect_usage_error(
        &[
            "validate-integrators",
            "--cells",
            "40",
            "--seeds",
            "2",
            "--aspects",
            "5",
            "--reference",
            "implicit",
            "--out",
            o,
        ],
        "--gps",
    );
}

/// Values that would make a run unbounded are refused up front (exit 2, the field named,
/// nothing written) instead of running away: frames without time advancing, steps that
/// never end, a patch of ~10¹³ rods, an empty patch, a config that never ends (issue 17).
#[test]
fn values_that_run_away_are_refused_up_front() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = out.to_str().unwrap();
    let t = std::time::Instant::now();
    expect_usage_error(&["run", "--frame-interval", "1e-300", "--out", o], "`frame_interval`");
    expect_usage_error(&["run", "--max-time", "1e9", "--out", o], "at most 10⁶ frames");
    expect_usage_error(
        &["run", "--integrator", "implicit", "--implicit-growth-per-step", "1e-300", "--out", o],
        "`implicit_growth_per_step`",
    );
    expect_usage_error(
        &["run", "--integrator", "implicit", "--implicit-tolerance", "1e-300", "--out", o],
        "`implicit_tolerance`",
    );
    expect_usage_error(
        &["run", "--initial", "plus-half-defect", "--defect-radius", "1e6", "--out", o],
        "`defect_radius`",
    );
    expect_usage_error(
        &["run", "--initial", "plus-half-defect", "--defect-radius", "1e-9", "--out", o],
        "places no rod",
    );
    expect_usage_error(
        &["run", "--initial", "minus-half-defect", "--aspect-ratio", "1", "--out", o],
        "`defect_radius`",
    );
    expect_usage_error(&["run", "--config", "/dev/zero", "--out", o], "larger than 1 MiB");
    let big = tmp.path().join("big.toml");
    std::fs::write(&big, format!("# {}\nseed = 2\n", "x".repeat(1 << 20))).unwrap();
    expect_usage_error(&["run", "--config", big.to_str().unwrap(), "--out", o], "big.toml is larger than 1 MiB");
    let ok = tmp.path().join("ok.toml");
    std::fs::write(&ok, "seed = 2\nmax_cells = 2\n").unwrap();
    run_ok(&["run", "-q", "--config", ok.to_str().unwrap(), "--out", tmp.path().join("ok").to_str().unwrap()]);
    assert!(!out.exists(), "bad input must write nothing");
    assert!(t.elapsed().as_secs_f64() < 20.0, "{:?}", t.elapsed());
}

/// Rods far apart run: the neighbour grid holds the rods, not the bounding box (issue 17:
/// two rods 10⁷ apart aborted asking for 1.6·10¹⁵ bytes).
#[test]
fn far_flung_initial_rods_run() {
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("far.csv");
    std::fs::write(&csv, "x,y,theta,length\n0,0,0,0.5\n1e7,1e7,0,0.5\n-1e7,3e6,1,0.9\n").unwrap();
    let out = tmp.path().join("far");
    run_ok(&["run", "-q", "--initial", csv.to_str().unwrap(), "--max-time", "0.2", "--out", out.to_str().unwrap()]);
    let g = colony_gsd::GsdReader::open(out.join("trajectory.gsd")).unwrap();
    let f0 = colony_gsd::hoomd::read_frame(&g, 0).unwrap();
    assert_eq!(f0.n(), 3);
    let last = colony_gsd::hoomd::read_frame(&g, g.frame_count() - 1).unwrap();
    assert!(last.n() >= 3 && last.position.iter().any(|p| p[0] == 1e7));
}

/// A write that fails mid-run (here the trajectory outgrows a file-size limit, as it would a
/// full disk) ends the run with exit 1 and a run.json that says why, not "running" with no error.
#[test]
fn a_failed_write_is_recorded_in_run_json() {
    use std::os::unix::process::CommandExt;
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let mut cmd = colony();
    cmd.args(SMALL).args(["--max-cells", "60", "--out", out.to_str().unwrap()]);
    // SAFETY: only async-signal-safe calls between fork and exec
    unsafe {
        cmd.pre_exec(|| {
            let limit = libc::rlimit { rlim_cur: 32 * 1024, rlim_max: 32 * 1024 };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            Ok(())
        });
    }
    let res = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(1), "{err}");
    let j = json(&out.join("run.json"));
    assert_eq!(j["status"], "failed", "{j}");
    assert_eq!(j["stop_reason"], "write failure");
    assert!(j["error"].as_str().is_some_and(|e| e.contains("trajectory.gsd")), "{j}");
    // what was written before the failure is intact: the trajectory's committed frames read
    let frames = colony_gsd::GsdReader::open(out.join("trajectory.gsd")).unwrap().frame_count();
    assert!(frames >= 1);
    // and once there is room it resumes to the uninterrupted run, byte for byte
    run_ok(&["run", "-q", "--resume", out.to_str().unwrap()]);
    let clean = small_run(&tmp.path().join("clean"), &["--max-cells", "60"]);
    for f in ["trajectory.gsd", "lineage.csv"] {
        assert!(read(&out.join(f)) == read(&clean.join(f)), "{f} differs after the resume");
    }
    assert_eq!(json(&out.join("run.json"))["status"], "complete");
}

/// `colony --version` names the version and the commit it was built from (issue 21, item 5).
#[test]
fn version_names_the_version_and_the_commit() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_colony")).arg("--version").output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success(), "{text}");
    assert!(text.starts_with(&format!("colony {} (commit ", env!("CARGO_PKG_VERSION"))), "{text}");
    let commit = text.trim_end().trim_end_matches(')').rsplit(' ').next().unwrap();
    assert!(commit == "unknown" || (commit.len() == 12 && commit.chars().all(|c| c.is_ascii_hexdigit())), "{text}");
}
