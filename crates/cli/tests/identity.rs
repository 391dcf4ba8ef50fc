//! Behaviour identity: a fixed set of runs, analyses and figures whose every output byte is
//! pinned by SHA-256 in `tests/identity/manifest.sha256` (the format of `sha256sum`, so a
//! manifest line can be checked by hand). A refactor that must not change behaviour keeps
//! this test green; a change that means to alter outputs regenerates the manifest with
//! `COLONY_BLESS=1 cargo test -p colony-cli --test identity` and says why in its commit.
//!
//! Covered: trajectory.gsd and lineage.csv of explicit and implicit runs from a single rod
//! and from the ±1/2 defect patches; every file `colony analyze` writes (summary.json
//! included); every PNG and SVG of `colony figures` for one run and for a set of runs (the
//! across-run panels). run.json and checkpoint.bin hold wall times and are not pinned.

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Command;

fn colony(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_colony")).args(args).output().expect("spawn colony");
    assert!(out.status.success(), "colony {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
}

/// (name, `colony run` arguments) of the pinned runs.
const RUNS: &[(&str, &[&str])] = &[
    (
        "explicit_single",
        &[
            "--integrator",
            "explicit",
            "--aspect-ratio",
            "5",
            "--max-cells",
            "100",
            "--frame-interval",
            "0.1",
            "--seed",
            "3",
        ],
    ),
    (
        "implicit_single",
        &[
            "--integrator",
            "implicit",
            "--aspect-ratio",
            "10",
            "--max-cells",
            "400",
            "--frame-interval",
            "0.1",
            "--seed",
            "2",
        ],
    ),
    (
        "explicit_plus",
        &[
            "--integrator",
            "explicit",
            "--initial",
            "plus-half-defect",
            "--defect-radius",
            "1.5",
            "--max-time",
            "0.3",
            "--frame-interval",
            "0.1",
        ],
    ),
    (
        "implicit_minus",
        &[
            "--initial",
            "minus-half-defect",
            "--integrator",
            "implicit",
            "--defect-radius",
            "2",
            "--max-time",
            "1",
            "--frame-interval",
            "0.1",
        ],
    ),
];

/// Every file under `dir`, relative to `root`, sorted.
fn files_under(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files_under(root, &p, out);
        } else {
            out.push(p.strip_prefix(root).unwrap().to_path_buf());
        }
    }
}

fn manifest_of(root: &Path, files: &[PathBuf]) -> String {
    let mut text = String::new();
    for f in files {
        let bytes = std::fs::read(root.join(f)).unwrap();
        let hash = Sha256::digest(&bytes);
        let hex: String = hash.iter().map(|b| format!("{b:02x}")).collect();
        text.push_str(&format!("{hex}  {}\n", f.display()));
    }
    text
}

#[test]
fn outputs_are_byte_identical_to_the_manifest() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    let mut pinned = Vec::new();
    for (name, args) in RUNS {
        let dir = root.join(name);
        let mut a = vec!["run", "-q"];
        a.extend_from_slice(args);
        a.extend_from_slice(&["--out", dir.to_str().unwrap()]);
        colony(&a);
        pinned.push(Path::new(name).join("trajectory.gsd"));
        pinned.push(Path::new(name).join("lineage.csv"));
    }
    for name in ["implicit_single", "explicit_plus", "implicit_minus"] {
        let dir = root.join(name);
        colony(&["analyze", "-q", dir.to_str().unwrap()]);
        files_under(root, &dir.join("analysis"), &mut pinned);
    }
    let single = root.join("implicit_single");
    colony(&["figures", single.to_str().unwrap()]);
    files_under(root, &single.join("figures"), &mut pinned);
    let set = root.join("figures_set");
    let runs: Vec<String> =
        ["explicit_single", "implicit_single"].iter().map(|n| root.join(n).display().to_string()).collect();
    colony(&["figures", &runs[0], &runs[1], "--out", set.to_str().unwrap()]);
    files_under(root, &set, &mut pinned);

    let got = manifest_of(root, &pinned);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/identity/manifest.sha256");
    if std::env::var_os("COLONY_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &got).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path).expect("tests/identity/manifest.sha256 (COLONY_BLESS=1 writes it)");
    let (w, g): (Vec<&str>, Vec<&str>) = (want.lines().collect(), got.lines().collect());
    let differ: Vec<String> = w
        .iter()
        .filter(|l| !g.contains(l))
        .map(|l| format!("pinned: {l}"))
        .chain(g.iter().filter(|l| !w.contains(l)).map(|l| format!("now:    {l}")))
        .collect();
    assert!(differ.is_empty(), "{} output lines differ from the manifest:\n{}", differ.len(), differ.join("\n"));
}
