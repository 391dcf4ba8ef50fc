//! `colony run` with walls: bad wall tables are refused (exit 2, the field named, nothing
//! written), run.json carries the geometry, and a run with walls killed and resumed is the
//! uninterrupted run bit for bit (the walls are parameters: the checkpoint's table holds them).

mod common;

use std::path::Path;
use std::process::Command;

fn colony() -> Command {
    Command::new(env!("CARGO_BIN_EXE_colony"))
}

fn expect_usage_error(cfg_text: &str, dir: &Path, needle: &str) {
    let cfg = dir.join("walls.toml");
    std::fs::write(&cfg, cfg_text).unwrap();
    let out = dir.join("out");
    let res = colony()
        .args(["run", "-q", "--config", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(2), "{cfg_text}: {err}");
    assert!(err.contains(needle), "{cfg_text}: expected {needle:?} in {err:?}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "{cfg_text}: bad input must write nothing");
}

/// A channel of width `w` (l0) along x, as config text.
fn channel(w: f64) -> String {
    format!(
        "[[walls]]\nkind = \"line\"\npoint = [0, {}]\ndirection = [1, 0]\n[[walls]]\nkind = \"line\"\npoint = [0, {}]\ndirection = [1, 0]\n",
        -0.5 * w,
        0.5 * w
    )
}

#[test]
fn bad_walls_are_exit_code_2_with_the_field_named_and_nothing_written() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // a wall across the founder rod (at the origin along x, length 0.5)
    expect_usage_error(
        "[[walls]]\nkind = \"segment\"\na = [0, -1]\nb = [0, 1]\n",
        d,
        "`walls[0]`: it overlaps initial rod 0",
    );
    expect_usage_error("[[walls]]\nkind = \"circle\"\ncenter = [3, 0]\nradius = 2.9\n", d, "`walls[0]`");
    // the founder inside a polygon (cells stay outside)
    expect_usage_error(
        "[[walls]]\nkind = \"polygon\"\npoints = [[-2, -2], [2, -2], [2, 2], [-2, 2]]\n",
        d,
        "`walls[0]`",
    );
    // a channel narrower than a rod diameter (d0 = 0.1 at the default aspect ratio 10)
    expect_usage_error(&format!("aspect_ratio = 10\n{}", channel(0.08)), d, "`walls[1]`: 0.08 l0 from walls[0]");
    // a polygon of fewer than 3 points
    expect_usage_error("[[walls]]\nkind = \"polygon\"\npoints = [[5, 5], [6, 5]]\n", d, "`walls[0].points`: 2 points");
    // shapes and keys
    expect_usage_error("[[walls]]\nkind = \"wall\"\n", d, "`walls[0].kind`");
    expect_usage_error("[[walls]]\nkind = \"segment\"\na = [2, 2]\n", d, "`walls[0].b`");
    expect_usage_error("[[walls]]\nkind = \"segment\"\na = [2, 2]\nb = [3, \"x\"]\n", d, "`walls[0].b`");
    expect_usage_error("[[walls]]\nkind = \"segment\"\na = [2, 2]\nb = [2, 2]\n", d, "`walls[0].b`");
    expect_usage_error("[[walls]]\nkind = \"segment\"\na = [2, 2]\nb = [3, 2]\nradius = 1\n", d, "`walls[0].radius`");
    expect_usage_error("[[walls]]\nkind = \"circle\"\ncenter = [0, 0]\nradius = -1\n", d, "`walls[0].radius`");
    expect_usage_error(
        "[[walls]]\nkind = \"circle\"\ncenter = [0, 0]\nradius = 0.05\ninside = true\n",
        d,
        "`walls[0].radius`",
    );
    expect_usage_error("[[walls]]\nkind = \"line\"\npoint = [0, 1]\ndirection = [0, 0]\n", d, "`walls[0].direction`");
    expect_usage_error("walls = 3\n", d, "`walls`");
    // founders on both sides of a line (a line keeps the rods on one side)
    let csv = d.join("two-sides.csv");
    std::fs::write(&csv, "x,y,theta,length\n0,1,0,0.5\n0,-1,0,0.5\n").unwrap();
    expect_usage_error(
        &format!(
            "initial = \"csv\"\ninitial_csv = {:?}\n[[walls]]\nkind = \"line\"\npoint = [0, 0]\ndirection = [1, 0]\n",
            csv.to_str().unwrap()
        ),
        d,
        "`walls[0]`: the initial rods lie on both sides of this line (1 on one, 1 on the other",
    );
}

#[test]
fn a_run_with_walls_resumes_bit_identically_and_records_its_geometry() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("walls.toml");
    let text = format!(
        "{}[[walls]]\nkind = \"circle\"\ncenter = [1.5, 0]\nradius = 0.2\n[[walls]]\nkind = \"polygon\"\npoints = [[-2, -0.2], [-1.8, 0], [-2, 0.2], [-2.2, 0]]\n",
        channel(1.0)
    );
    std::fs::write(&cfg, text).unwrap();
    let args = [
        "run",
        "-q",
        "--config",
        cfg.to_str().unwrap(),
        "--aspect-ratio",
        "5",
        "--max-cells",
        "120",
        "--frame-interval",
        "0.05",
        "--seed",
        "4",
    ];
    let reference = tmp.path().join("ref");
    let ok = colony().args(args).args(["--out", reference.to_str().unwrap()]).output().unwrap();
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let killed = tmp.path().join("killed");
    let child = colony().args(args).args(["--out", killed.to_str().unwrap()]).spawn().unwrap();
    let resumes = common::kill_and_resume(child, &killed, &[10u64, 25], 120, |_| {});
    assert!(resumes >= 1, "the run finished before the first kill");
    for f in ["trajectory.gsd", "lineage.csv"] {
        assert!(
            std::fs::read(reference.join(f)).unwrap() == std::fs::read(killed.join(f)).unwrap(),
            "{f} differs after {resumes} resumes"
        );
    }
    let j: serde_json::Value = serde_json::from_slice(&std::fs::read(killed.join("run.json")).unwrap()).unwrap();
    assert_eq!(j["status"], "complete");
    let g = &j["geometry"]["walls"];
    assert_eq!(g.as_array().map(|a| a.len()), Some(4), "{j}");
    assert_eq!(g[0]["kind"], "line");
    assert_eq!(g[2]["kind"], "circle");
    assert_eq!(g[2]["radius"], 0.2);
    assert_eq!(g[3]["points"][1], serde_json::json!([-1.8, 0.0]));
    assert_eq!(j["params"]["walls"].as_array().map(|a| a.len()), Some(4));
}
