//! `colony run` with a strain table (issue 19), end to end: bad tables are exit code 2 with the
//! field named and nothing written; a two-strain run from a CSV writes the strains to the GSD
//! (typeid, types), lineage.csv and run.json, and Python's `gsd`, pandas and `colony analyze`
//! read it.

use std::path::{Path, PathBuf};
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
}

const TWO_STRAINS: &str = "aspect_ratio = 5\nmax_cells = 60\nframe_interval = 0.1\nseed = 2\n\
    [[strains]]\nname = \"wild\"\n[[strains]]\nname = \"fast\"\ngrowth_factor = 1.5\ndivision_length = 0.8\n";

#[test]
fn a_bad_strain_table_is_exit_code_2_naming_the_field_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = out.to_str().unwrap();
    let cfg = tmp.path().join("c.toml");
    let c = cfg.to_str().unwrap();
    for (table, field) in [
        ("[[strains]]\nname = \"A\"\ngrowth_factor = -1", "`strains[0].growth_factor`"),
        (
            "[[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\ndivision_length = 0.01",
            "`strains[1].division_length`",
        ),
        ("[[strains]]\nname = \"A\"\ndeath_rate = -0.2", "`strains[0].death_rate`"),
        ("[[strains]]\nname = \"A\"\nspeed = 2", "`strains[0].speed`"),
        ("[[strains]]\ngrowth_factor = 2", "`strains[0].name`"),
        ("[[strains]]\nname = \"A\"\n[[strains]]\nname = \"A\"", "`strains[1].name`"),
        ("mutation = [[0, 0.1], [0, 0]]", "`mutation`"),
        ("mutation = [[0, 0.1], [0.5, 0]]\n[[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\n[[strains]]\nname = \"C\"", "`mutation`"),
        ("mutation = [[0, 1.5], [0, 0]]\n[[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"", "`mutation[0][1]`"),
        ("[assign_strains]\nmode = \"mutant\"\nmutant = \"Z\"\n[[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"", "`assign_strains.mutant`"),
    ] {
        std::fs::write(&cfg, table).unwrap();
        expect_usage_error(&["run", "--config", c, "--out", o], field);
    }
    // an unknown strain in the initial CSV names the file, the line and the value
    std::fs::write(&cfg, TWO_STRAINS).unwrap();
    let csv = tmp.path().join("rods.csv");
    std::fs::write(&csv, "x,y,theta,length,strain\n0,0,0,0.5,wild\n0,3,0,0.5,slow\n").unwrap();
    expect_usage_error(
        &["run", "--config", c, "--initial", csv.to_str().unwrap(), "--out", o],
        "rods.csv:3: column `strain`: `slow` is no strain",
    );
    assert!(!out.exists(), "bad input must write nothing");
    // the table's keys are in --help
    let help = colony().args(["run", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    for key in
        ["[[strains]]", "growth_factor", "division_length", "death_rate", "mutation = ", "[assign_strains]", "place"]
    {
        assert!(help.contains(key), "--help lacks {key}");
    }
}

fn python() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let py =
        std::env::var("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|_| root.join(".venv-test/bin/python"));
    assert!(py.exists(), "Python interpreter {} not found (set COLONY_TEST_PYTHON)", py.display());
    py
}

#[test]
fn a_two_strain_run_writes_its_strains_and_readers_take_them() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("two.toml");
    std::fs::write(&cfg, TWO_STRAINS).unwrap();
    let csv = tmp.path().join("rods.csv");
    std::fs::write(&csv, "x,y,theta,length,strain\n0,-0.15,0,0.5,wild\n0,0.15,0,0.4,1\n").unwrap();
    let out = tmp.path().join("run");
    let args = ["run", "-q", "--config", cfg.to_str().unwrap(), "--initial", csv.to_str().unwrap()];
    let o = colony().args(args).args(["--out", out.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // run.json lists the table
    let rj: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("run.json")).unwrap()).unwrap();
    let strains = &rj["params"]["strains"];
    assert_eq!(strains[1]["name"], "fast");
    assert_eq!(strains[1]["growth_factor"], 1.5);
    assert_eq!(strains[1]["division_length"], 0.8);
    // GSD typeid/types agree with lineage.csv's strain column, every cell its founder's strain
    let script = r#"
import sys, gsd.hoomd, numpy as np, pandas as pd
lin = pd.read_csv(sys.argv[2]).set_index('cell_id')
assert list(lin.columns)[-1] == 'strain'
root = lin.index.to_numpy().copy()
par = lin['parent_id']
for i in range(len(root)):
    c = root[i]
    while not np.isnan(par.loc[c]):
        c = int(par.loc[c])
    root[i] = c
assert (lin['strain'].to_numpy() == lin.loc[root, 'strain'].to_numpy()).all()
assert set(lin['strain']) == {0, 1}
with gsd.hoomd.open(sys.argv[1], 'r') as t:
    for f in t:
        assert list(f.particles.types) == ['wild', 'fast'], f.particles.types
        ids = np.asarray(f.log['particles/cell_id'])
        assert (f.particles.typeid == lin.loc[ids, 'strain'].to_numpy()).all()
    last = t[-1]
    L = np.asarray(last.log['particles/length'])
    assert (L[last.particles.typeid == 1] < 0.8 + 0.01).all() and (L[last.particles.typeid == 0] >= 0.8).any()
print("ok")
"#;
    let o = Command::new(python())
        .args(["-c", script, out.join("trajectory.gsd").to_str().unwrap(), out.join("lineage.csv").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "python check: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    // the analysis reads a run with strains: each rod's strain is its lineage row's
    let o = colony().args(["analyze", "-q", out.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("analysis/summary.json").is_file());
    let reader = colony_analysis::run_dir::RunReader::open(&out).unwrap();
    let snap = reader.snapshot(reader.frame_count() - 1).unwrap();
    let (rows, _) = colony_format::lineage::read_csv(&out.join("lineage.csv")).unwrap();
    for rod in &snap.rods {
        assert_eq!(rod.strain.map(u64::from), rows[rod.id.unwrap() as usize].strain);
    }
    // and a movie coloured by strain is made
    let gif = tmp.path().join("s.gif");
    let o = colony()
        .args(["movie", out.to_str().unwrap(), "--color", "strain", "--frames", "3", "--size", "64", "--out"])
        .arg(&gif)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata(&gif).unwrap().len() > 100);
}

/// The README's two-strain example runs as documented, and the faster strain outgrows the other.
#[test]
fn the_documented_two_strain_example_runs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let o = colony()
        .args(["run", "-q", "--max-cells", "300"])
        .arg("--config")
        .arg(root.join("docs/examples/two-strains.toml"))
        .arg("--initial")
        .arg(root.join("docs/examples/two-founders.csv"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (rows, _) = colony_format::lineage::read_csv(&out.join("lineage.csv")).unwrap();
    let fast = rows.iter().filter(|r| r.strain == Some(1)).count();
    assert!(fast > 2 * (rows.len() - fast), "fast {fast} of {}", rows.len());
}
