//! Hostile input (issue 17): every reader of the `colony` binary — TOML configs, CSV rod
//! tables, lineage CSV, GSD trajectories, checkpoint.bin, sweep manifests — fed truncated,
//! byte-flipped, extreme-number and duplicated inputs must end with exit 0, 1 or 2 and a
//! message on failure: never a panic (101), an abort or a signal, never a hang (each case
//! runs under a time limit), and never an output left behind by a command that failed.
//! The classes are listed in docs/OUTPUT.md, "What a bad input gets". Plus the regression
//! tests of the analysis items of issue 17 (far-flung rods, partial outputs, BOM, ensemble
//! limit, sweep validation, integers echoed as integers).

use proptest::prelude::*;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Time limit of one command.
const LIMIT: Duration = Duration::from_secs(20);

struct Ended {
    code: i32,
    stderr: String,
    stdout: String,
}

/// Runs `colony args` in `cwd` under [`LIMIT`]; panics (test failure) on a hang, a signal
/// or a Rust panic (exit 101).
fn colony_in(cwd: &Path, args: &[&str]) -> Ended {
    let mut child = Command::new(env!("CARGO_BIN_EXE_colony"))
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn colony");
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if start.elapsed() > LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("colony {args:?} hung (killed after {LIMIT:?})");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let (stdout, stderr) = (t_out.join().unwrap(), t_err.join().unwrap());
    let Some(code) = status.code() else { panic!("colony {args:?} died of a signal: {status:?}\n{stderr}") };
    assert_ne!(code, 101, "colony {args:?} panicked:\n{stderr}");
    assert!(matches!(code, 0..=2), "colony {args:?}: exit {code}\n{stderr}");
    if code != 0 {
        assert!(stderr.contains("error"), "colony {args:?}: exit {code} without a message:\n{stderr}");
    }
    Ended { code, stderr, stdout }
}

/// Every path under `dir`, sorted (relative).
fn listing(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, d: &Path, v: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            v.push(p.strip_prefix(root).unwrap().to_path_buf());
            if p.is_dir() {
                walk(root, &p, v);
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// Runs a command that may fail; when it fails, nothing new may be left under `dir`.
fn no_leftovers_on_failure(dir: &Path, args: &[&str]) -> Ended {
    let before = listing(dir);
    let e = colony_in(dir, args);
    if e.code != 0 {
        assert_eq!(listing(dir), before, "colony {args:?} exited {} and left outputs behind:\n{}", e.code, e.stderr);
    }
    e
}

const ROD_TABLE: &str =
    "x,y,theta,length,id,parent\n0,0,0,1,0,\n0.5,0.2,0.3,1.2,1,0\n1,0,0.1,1,2,0\n0.2,0.6,1.2,1.1,3,1\n";

/// A tiny finished run (8 cells), made once: its trajectory, lineage and checkpoint are the
/// seeds of the mutations.
fn base_run() -> &'static Path {
    static RUN: OnceLock<PathBuf> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("colony-hostile-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let e = colony_in(
            &dir,
            &["run", "-q", "--aspect-ratio", "4", "--max-cells", "8", "--frame-interval", "0.2", "--out", "run"],
        );
        assert_eq!(e.code, 0, "{}", e.stderr);
        dir.join("run")
    })
}

/// One mutation of a byte string.
#[derive(Clone, Debug)]
enum Mutation {
    Truncate(usize),
    Flip(usize, u8),
    Insert(usize, Vec<u8>),
    Duplicate(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), 1u8..=255).prop_map(|(i, b)| Mutation::Flip(i, b)),
        (any::<usize>(), prop::sample::select(EXTREMES.to_vec()).prop_map(|s| s.as_bytes().to_vec()))
            .prop_map(|(i, b)| Mutation::Insert(i, b)),
        (any::<usize>(), 1usize..64).prop_map(|(i, n)| Mutation::Duplicate(i, n)),
    ]
}

/// Extreme numbers and odd tokens spliced into text inputs.
const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "3e38",
    "1e-320",
    "NaN",
    "inf",
    "-0",
    "18446744073709551615",
    "-9223372036854775809",
    "1e7",
    ",",
    "\n",
    "\u{feff}",
    "\"",
    "=",
    "[",
    "#",
];

fn apply(data: &[u8], m: &Mutation) -> Vec<u8> {
    let n = data.len().max(1);
    let mut v = data.to_vec();
    match m {
        Mutation::Truncate(i) => v.truncate(i % n),
        Mutation::Flip(i, b) => {
            if !v.is_empty() {
                v[i % n] ^= b;
            }
        }
        Mutation::Insert(i, b) => {
            let at = i % (v.len() + 1);
            v.splice(at..at, b.iter().copied());
        }
        Mutation::Duplicate(i, len) => {
            let at = i % n;
            let end = (at + len).min(v.len());
            let piece = v[at.min(v.len())..end].to_vec();
            v.splice(end..end, piece);
        }
    }
    v
}

fn case_dir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn cases(n: u32) -> ProptestConfig {
    ProptestConfig { cases: n, failure_persistence: None, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(cases(64))]

    /// CSV rod tables through `analyze order` (writes order.csv): mutated tables give exit
    /// 0 or 2 with a message, and no outputs on failure.
    #[test]
    fn rod_tables(ms in prop::collection::vec(mutation(), 1..4)) {
        let t = case_dir();
        let mut data = ROD_TABLE.as_bytes().to_vec();
        for m in &ms {
            data = apply(&data, m);
        }
        std::fs::write(t.path().join("rods.csv"), &data).unwrap();
        let e = no_leftovers_on_failure(t.path(), &["analyze", "order", "rods.csv", "--diameter", "0.2", "-q", "--out", "out"]);
        prop_assert!(e.code == 0 || e.code == 2, "exit {}: {}", e.code, e.stderr);
    }

    /// TOML configs through `colony run --config` (flags keep every run that is valid tiny).
    #[test]
    fn configs(ms in prop::collection::vec(mutation(), 1..4)) {
        let t = case_dir();
        let base = b"aspect_ratio = 4.0\nseed = 3\nmax_cells = 4\nframe_interval = 0.5\ninitial = \"single\"\n";
        let mut data = base.to_vec();
        for m in &ms {
            data = apply(&data, m);
        }
        std::fs::write(t.path().join("c.toml"), &data).unwrap();
        let e = colony_in(t.path(), &["run", "-q", "--config", "c.toml", "--max-cells", "4", "--max-time", "3",
            "--frame-interval", "0.5", "--initial", "single", "--defect-radius", "0.5", "--out", "r"]);
        // bad input is refused before the run directory is made
        if e.code == 2 {
            prop_assert!(!t.path().join("r").exists(), "{}", e.stderr);
        }
    }

    /// Sweep manifests through `sweep plan` (nothing written): exit 0 or 2.
    #[test]
    fn sweep_manifests(ms in prop::collection::vec(mutation(), 1..4)) {
        let t = case_dir();
        let base = b"out = \"sw\"\nname = \"s\"\n[base]\nmax_cells = 4\n[axes]\nseed = [1, 2]\naspect_ratio = [2.0, 4.0]\n";
        let mut data = base.to_vec();
        for m in &ms {
            data = apply(&data, m);
        }
        std::fs::write(t.path().join("m.toml"), &data).unwrap();
        let e = no_leftovers_on_failure(t.path(), &["sweep", "plan", "m.toml"]);
        prop_assert!(e.code == 0 || e.code == 2, "exit {}: {}", e.code, e.stderr);
    }
}

proptest! {
    #![proptest_config(cases(32))]

    /// Lineage CSVs beside a trajectory, through `analyze tau` (writes tau tables).
    #[test]
    fn lineages(ms in prop::collection::vec(mutation(), 1..3)) {
        let t = case_dir();
        let run = base_run();
        std::fs::copy(run.join("trajectory.gsd"), t.path().join("trajectory.gsd")).unwrap();
        let mut data = std::fs::read(run.join("lineage.csv")).unwrap();
        for m in &ms {
            data = apply(&data, m);
        }
        std::fs::write(t.path().join("lineage.csv"), &data).unwrap();
        let e = no_leftovers_on_failure(t.path(), &["analyze", "tau", "trajectory.gsd", "-q", "--out", "out"]);
        prop_assert!(e.code == 0 || e.code == 2, "exit {}: {}", e.code, e.stderr);
    }

    /// GSD trajectories through the whole analysis (grids, tables).
    #[test]
    fn trajectories(ms in prop::collection::vec(mutation(), 1..3)) {
        let t = case_dir();
        let run = base_run();
        let mut data = std::fs::read(run.join("trajectory.gsd")).unwrap();
        for m in &ms {
            data = apply(&data, m);
        }
        std::fs::write(t.path().join("t.gsd"), &data).unwrap();
        let e = no_leftovers_on_failure(t.path(), &["analyze", "t.gsd", "-q", "--out", "out"]);
        prop_assert!(e.code == 0 || e.code == 2, "exit {}: {}", e.code, e.stderr);
    }

    /// checkpoint.bin through `colony run --resume` on a copy of the run (run.json says
    /// running, so the checkpoint is read).
    #[test]
    fn checkpoints(ms in prop::collection::vec(mutation(), 1..3)) {
        let t = case_dir();
        let run = base_run();
        let copy = t.path().join("run");
        std::fs::create_dir_all(&copy).unwrap();
        for e in std::fs::read_dir(run).unwrap().flatten() {
            if e.path().is_file() {
                std::fs::copy(e.path(), copy.join(e.file_name())).unwrap();
            }
        }
        let mut data = std::fs::read(copy.join("checkpoint.bin")).unwrap_or_default();
        for m in &ms {
            data = apply(&data, m);
        }
        std::fs::write(copy.join("checkpoint.bin"), &data).unwrap();
        let json = std::fs::read_to_string(copy.join("run.json")).unwrap();
        std::fs::write(copy.join("run.json"), json.replace("\"complete\"", "\"running\"")).unwrap();
        colony_in(t.path(), &["run", "-q", "--resume", "run"]);
    }

    /// run.json and checkpoint.bin, one of them mutated, through `colony run --extend` and then
    /// `--resume` (the extension's commit point is run.json, which resume reads to take it up).
    #[test]
    fn extensions(ms in prop::collection::vec(mutation(), 1..3), which in 0..2usize) {
        let t = case_dir();
        let copy = t.path().join("run");
        std::fs::create_dir_all(&copy).unwrap();
        for e in std::fs::read_dir(base_run()).unwrap().flatten() {
            if e.path().is_file() {
                std::fs::copy(e.path(), copy.join(e.file_name())).unwrap();
            }
        }
        let name = ["run.json", "checkpoint.bin"][which];
        let mut data = std::fs::read(copy.join(name)).unwrap_or_default();
        for m in &ms {
            data = apply(&data, m);
        }
        std::fs::write(copy.join(name), &data).unwrap();
        let e = colony_in(t.path(), &["run", "-q", "--extend", "run", "--max-cells", "20"]);
        prop_assert!([0, 1, 2].contains(&e.code), "exit {}: {}", e.code, e.stderr);
        colony_in(t.path(), &["run", "-q", "--resume", "run"]);
    }
}

/// Library level: the checkpoint envelope reader on mutated files returns a typed result.
#[test]
fn checkpoint_envelopes_never_panic() {
    let run = base_run();
    let Ok(data) = std::fs::read(run.join("checkpoint.bin")) else { return };
    let t = case_dir();
    let p = t.path().join("c.bin");
    let mut runner = proptest::test_runner::TestRunner::new(cases(200));
    runner
        .run(&prop::collection::vec(mutation(), 1..4), |ms| {
            let mut d = data.clone();
            for m in &ms {
                d = apply(&d, m);
            }
            std::fs::write(&p, &d).unwrap();
            let _ = colony_format::checkpoint::load(&p);
            Ok(())
        })
        .unwrap();
}

// ---- regression tests of issue 17 (analysis side and the smaller gaps) ----

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

const FAR: &str = "x,y,theta,length\n0,0,0,1\n0.5,0.2,0.3,1\n1,0,0.1,1\n";

#[test]
fn analyze_order_with_a_rod_at_3e38_does_not_panic() {
    let t = case_dir();
    write(t.path(), "far.csv", &format!("{FAR}3e38,0,0,1\n"));
    let e = colony_in(t.path(), &["analyze", "order", "far.csv", "--diameter", "0.2", "--json"]);
    assert_eq!(e.code, 0, "{}", e.stderr);
    assert!(e.stdout.contains("\"n\":4"), "{}", e.stdout);
}

#[test]
fn analyze_fields_with_a_far_rod_is_refused_and_leaves_no_output() {
    let t = case_dir();
    write(t.path(), "far.csv", &format!("{FAR}1e7,0,0,1\n"));
    for args in [
        &["analyze", "fields", "far.csv", "--diameter", "0.2", "-q"][..],
        &["analyze", "far.csv", "--diameter", "0.2", "-q"][..],
    ] {
        let e = no_leftovers_on_failure(t.path(), args);
        assert_eq!(e.code, 2, "{}", e.stderr);
        assert!(e.stderr.contains("far.csv") && e.stderr.contains("larger than the limit"), "{}", e.stderr);
        assert!(!t.path().join("far_analysis").exists());
    }
}

#[test]
fn analyze_ftle_without_velocities_leaves_no_output() {
    let t = case_dir();
    write(t.path(), "rods.csv", ROD_TABLE);
    let e = no_leftovers_on_failure(t.path(), &["analyze", "ftle", "rods.csv", "--diameter", "0.2", "-q"]);
    assert_eq!(e.code, 2, "{}", e.stderr);
    assert!(!t.path().join("rods_analysis").exists());
    // an existing output directory keeps what it had, and only that
    std::fs::create_dir_all(t.path().join("out")).unwrap();
    write(&t.path().join("out"), "mine.txt", "keep");
    let e =
        no_leftovers_on_failure(t.path(), &["analyze", "ftle", "rods.csv", "--diameter", "0.2", "-q", "--out", "out"]);
    assert_eq!(e.code, 2);
    assert_eq!(std::fs::read_to_string(t.path().join("out/mine.txt")).unwrap(), "keep");
}

#[test]
fn ensemble_beyond_the_limit_is_refused_before_any_work() {
    let t = case_dir();
    write(t.path(), "rods.csv", ROD_TABLE);
    let start = Instant::now();
    let e = no_leftovers_on_failure(
        t.path(),
        &["analyze", "rods.csv", "--diameter", "0.2", "-q", "--ensemble", "100000000"],
    );
    assert_eq!(e.code, 2);
    assert!(e.stderr.contains("--ensemble 100000000") && e.stderr.contains("10000"), "{}", e.stderr);
    assert!(start.elapsed() < Duration::from_secs(5));
}

#[test]
fn a_byte_order_mark_before_the_header_is_ignored() {
    let t = case_dir();
    write(t.path(), "bom.csv", &format!("\u{feff}{ROD_TABLE}"));
    let e = colony_in(t.path(), &["analyze", "order", "bom.csv", "--diameter", "0.2", "--json"]);
    assert_eq!(e.code, 0, "{}", e.stderr);
}

#[test]
fn sweep_plan_refuses_a_misspelt_axis_or_base_key() {
    let t = case_dir();
    write(t.path(), "axis.toml", "out = \"sw\"\n[base]\nmax_cells = 4\n[axes]\nsede = [1, 2]\n");
    write(t.path(), "base.toml", "out = \"sw\"\n[base]\naspect_ratoi = 3.0\n[axes]\nseed = [1, 2]\n");
    write(t.path(), "range.toml", "out = \"sw\"\n[base]\nmax_cells = 4\n[axes]\naspect_ratio = [2.0, 0.5]\n");
    for (m, field) in [("axis.toml", "sede"), ("base.toml", "aspect_ratoi"), ("range.toml", "aspect_ratio")] {
        for cmd in ["plan", "run"] {
            let e = no_leftovers_on_failure(t.path(), &["sweep", cmd, m]);
            assert_eq!(e.code, 2, "sweep {cmd} {m}: {}", e.stderr);
            assert!(e.stderr.contains(&format!("`{field}`")) && e.stderr.contains(m), "{}", e.stderr);
        }
    }
    assert!(!t.path().join("sw").exists());
}

#[test]
fn a_huge_unsigned_value_is_echoed_as_an_integer() {
    let t = case_dir();
    let e = colony_in(t.path(), &["run", "-q", "--seed", "18446744073709551615", "--out", "r"]);
    assert_eq!(e.code, 2);
    assert!(e.stderr.contains("18446744073709551616") && !e.stderr.contains("e19"), "{}", e.stderr);
}
