//! `colony analyze strains RUN --spatial` (issue 19, docs/ANALYSIS.md "Strains in space"): on a
//! run with two neutral strains assigned at N0 = 100, the strain H0 of every frame is the allele
//! H0 of the same labelling (the allele analysis's `mixing_with_labels` with labels = strains,
//! to the bit, through the tables' text), the tables have one block per frame, the heterozygosity
//! on rings samples the sectors' rings, strain_front.csv
//! is consistent with itself and takes `--front-depth`, and --spatial over several runs or a bad
//! front depth is exit 2 writing nothing.

use colony_analysis::alleles::{mixing_with_labels, MixingParams};
use colony_analysis::run_dir::RunReader;
use std::path::Path;
use std::process::Command;

fn colony() -> Command {
    Command::new(env!("CARGO_BIN_EXE_colony"))
}

const NEUTRAL: &str = "aspect_ratio = 5\nmax_cells = 300\nframe_interval = 0.25\nseed = 3\n\
    [[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\n\
    [assign_strains]\nmode = \"fractions\"\nfractions = [0.5, 0.5]\n";

fn grow(tmp: &Path, name: &str) -> std::path::PathBuf {
    let (cfg, out) = (tmp.join(format!("{name}.toml")), tmp.join(name));
    std::fs::write(&cfg, NEUTRAL).unwrap();
    let o = colony().args(["run", "-q", "--config"]).arg(&cfg).arg("--out").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

fn table(p: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(p).unwrap().lines().map(|l| l.split(',').map(str::to_owned).collect()).collect()
}

#[test]
fn two_neutral_strains_give_the_allele_h0_of_the_same_labels() {
    let tmp = tempfile::tempdir().unwrap();
    let run = grow(tmp.path(), "neutral");
    let o = colony().args(["analyze", "strains", "-q", "--spatial"]).arg(&run).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let a = run.join("analysis");
    let frames = table(&a.join("strains.csv")).len() - 1;
    assert_eq!(table(&a.join("strain_space.csv")).len() - 1, frames);
    assert_eq!(table(&a.join("strain_radial.csv")).len() - 1, 10 * frames);
    assert_eq!(table(&a.join("strain_clones.csv")).len() - 1, 2 * frames);
    let pairs = table(&a.join("strain_pairs.csv"));
    assert_eq!(pairs[0][..9], ["frame", "time", "a", "b", "contact", "area_a", "area_b", "H0_ab", "H0_ba"]);
    assert_eq!(pairs.len() - 1, 3 * frames); // (A,A), (A,B), (B,B)
    let reader = RunReader::open(&run).unwrap();
    let mut mixed = 0;
    for row in pairs.iter().skip(1).filter(|r| r[2] == "A" && r[3] == "B") {
        let snap = reader.snapshot(row[0].parse().unwrap()).unwrap();
        let labels: Vec<u32> = snap.rods.iter().map(|r| r.strain.unwrap()).collect();
        let m = mixing_with_labels(&snap, &labels, &MixingParams::default()).unwrap();
        assert_eq!(row[4].parse::<f64>().unwrap(), m.c_by, "frame {}", row[0]);
        assert_eq!(row[5].parse::<f64>().unwrap(), m.a_b);
        assert_eq!(row[6].parse::<f64>().unwrap(), m.a_y);
        assert_eq!(row[7].parse::<f64>().ok(), m.h0, "frame {}", row[0]);
        mixed += (m.c_by > 0.0) as usize;
    }
    assert!(mixed >= 2, "frames after the assignment have both strains: {mixed}");
    // heterozygosity on rings: the sectors' rings (same r, points and coverage, to the bit),
    // five lags each; H and the well-mixed H of two strains are shares in [0, 1] and [0, 1/2]
    let het = table(&a.join("strain_heterozygosity.csv"));
    assert_eq!(
        het[0],
        ["frame", "time", "r", "r_over_R", "points", "covered", "h_mixed", "lag", "lag_points", "arc", "pairs", "h"]
    );
    let sectors = table(&a.join("strain_sectors.csv"));
    assert_eq!(het.len() - 1, 5 * (sectors.len() - 1));
    for (h, g) in het[1..].chunks(5).zip(&sectors[1..]) {
        assert!(h.iter().all(|h| h[..6] == g[..6]), "{h:?} against {g:?}");
        for h in h.iter().filter(|h| !h[11].is_empty()) {
            let (hm, v) = (h[6].parse::<f64>().unwrap(), h[11].parse::<f64>().unwrap());
            assert!((0.0..=0.5).contains(&hm) && (0.0..=1.0).contains(&v), "{h:?}");
        }
    }
    // the JSON has the same numbers under `spatial`
    let o = colony().args(["analyze", "strains", "--json", "--spatial"]).arg(&run).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let last = &v["spatial"]["frames"][frames - 1];
    let row = pairs.iter().rfind(|r| r[2] == "A" && r[3] == "B").unwrap();
    assert_eq!(last["h0"]["pairs"][0]["contact"].as_f64().unwrap(), row[4].parse::<f64>().unwrap());
}

#[test]
fn spatial_over_several_runs_is_exit_2_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let run = grow(tmp.path(), "one");
    let out = tmp.path().join("out");
    let o = colony().args(["analyze", "strains", "--spatial", "--out"]).arg(&out).arg(&run).arg(&run).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--spatial"));
    assert!(!out.exists());
}

/// strain_front.csv: one row per frame whose front counts add up and whose shares of the edge's
/// angle sum to 1; the front depth is a flag, and a depth that is not a positive number is exit
/// 2 naming it, writing nothing.
#[test]
fn the_front_table_and_a_bad_front_depth() {
    let tmp = tempfile::tempdir().unwrap();
    let run = grow(tmp.path(), "one");
    let out = tmp.path().join("front");
    let o = colony()
        .args(["analyze", "strains", "-q", "--spatial", "--front-depth", "2", "--out"])
        .arg(&out)
        .arg(&run)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = table(&out.join("strain_front.csv"));
    assert_eq!(
        rows[0],
        [
            "frame",
            "time",
            "n_cells",
            "depth",
            "edge_bins",
            "reached_bins",
            "edge_radius",
            "front_cells",
            "front_A",
            "front_B",
            "arc_A",
            "arc_B"
        ]
    );
    let frames = RunReader::open(&run).unwrap().frame_count();
    assert_eq!(rows.len() - 1, frames);
    for r in &rows[1..] {
        let n = |k: usize| r[k].parse::<f64>().unwrap();
        assert_eq!(n(3), 2.0);
        assert_eq!(n(7), n(8) + n(9));
        assert!(n(7) >= 1.0 && n(7) <= n(2));
        assert!((n(10) + n(11) - 1.0).abs() < 1e-12, "{r:?}");
    }
    for bad in ["0", "-1", "nan"] {
        let dir = tmp.path().join(format!("bad{bad}"));
        let o = colony()
            .args(["analyze", "strains", "--spatial", &format!("--front-depth={bad}"), "--out"])
            .arg(&dir)
            .arg(&run)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains("depth"), "{bad}");
        assert!(!dir.exists(), "{bad}");
    }
}
