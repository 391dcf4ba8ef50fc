//! The genetics panels (`gen1_mutant_fraction_vs_aspect_ratio`, issue 19's study, and
//! `gen2_surfing_vs_aspect_ratio`, issue 20's): drawn from runs that give one cell a mutant
//! strain at N0, byte for byte the same from the trajectories as from the committed tables
//! (summary.json's `strains.fates`, strain_front.csv), and skipped with its reason for runs
//! without a mutant; and `gen3_sectors_vs_radius` and `gen4_heterozygosity_vs_radius` from well-mixed
//! runs (strain_sectors.csv, strain_heterozygosity.csv).

use std::path::Path;
use std::process::{Command, Output};

fn colony(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_colony")).args(args).output().expect("spawn colony")
}

fn ok(args: &[&str]) -> String {
    let out = colony(args);
    assert!(out.status.success(), "colony {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn mutant_config(dir: &Path, f: f64) -> String {
    let path = dir.join(format!("mutant-{f}.toml"));
    std::fs::write(
        &path,
        format!(
            "max_cells = 250\n[assign_strains]\nmode = \"mutant\"\nmutant = \"mutant\"\nplace = \"random\"\n\
             [[strains]]\nname = \"wild\"\n[[strains]]\nname = \"mutant\"\ngrowth_factor = {f}\n"
        ),
    )
    .unwrap();
    path.to_str().unwrap().to_string()
}

/// A run's run.json and analysis tables, as a study commits them, into `dst`.
fn copy_tables(run: &Path, dst: &Path) {
    std::fs::create_dir_all(dst.join("analysis")).unwrap();
    std::fs::copy(run.join("run.json"), dst.join("run.json")).unwrap();
    for e in std::fs::read_dir(run.join("analysis")).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            std::fs::copy(&p, dst.join("analysis").join(p.file_name().unwrap())).unwrap();
        }
    }
}

/// The two panels drawn from `full` (trajectories) and `tables` are the same bytes.
fn same_panels(tmp: &Path, full: &Path, tables: &Path, panels: &[&str]) {
    let (a, b) = (tmp.join("fig-a"), tmp.join("fig-b"));
    for (src, out) in [(full, &a), (tables, &b)] {
        ok(&["figures", src.to_str().unwrap(), "--panels", &panels.join(","), "--out", out.to_str().unwrap()]);
    }
    for id in panels {
        let png = panel_file(&a, id);
        let (pa, pb) = (std::fs::read(&png).unwrap(), std::fs::read(b.join(png.file_name().unwrap())).unwrap());
        assert!(pa == pb, "{id} differs between trajectories and tables");
    }
}

/// The PNG of the one panel whose name starts with `id` in `dir`.
fn panel_file(dir: &Path, id: &str) -> std::path::PathBuf {
    let hits: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.extension().is_some_and(|e| e == "png") && p.file_name().unwrap().to_str().unwrap().starts_with(id)
        })
        .collect();
    assert_eq!(hits.len(), 1, "{id}: {hits:?}");
    hits[0].clone()
}

#[test]
fn the_sector_panel_is_the_same_from_trajectories_and_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let (full, tables) = (tmp.path().join("full"), tmp.path().join("tables"));
    let cfg = tmp.path().join("mixed.toml");
    std::fs::write(
        &cfg,
        "max_cells = 300\n[assign_strains]\nmode = \"fractions\"\nfractions = [0.5, 0.5]\nat_cells = 100\n\
         [[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\n",
    )
    .unwrap();
    for (task, a, seed) in [("0000", "5", "1"), ("0001", "5", "2"), ("0002", "2", "1")] {
        let run = full.join("tasks").join(task).join("run");
        let r = run.to_str().unwrap();
        ok(&["run", "-q", "--config", cfg.to_str().unwrap(), "--aspect-ratio", a, "--seed", seed, "--out", r]);
        ok(&["analyze", "-q", r]);
        ok(&["analyze", "strains", "-q", r, "--spatial"]);
        copy_tables(&run, &tables.join("tasks").join(task).join("run"));
    }
    same_panels(tmp.path(), &full, &tables, &["gen3", "gen4"]);
}

#[test]
fn the_mutant_panel_is_the_same_from_trajectories_and_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let (full, tables) = (tmp.path().join("full"), tmp.path().join("tables"));
    for (task, a, seed, f) in [("0000", "5", "1", 1.1), ("0001", "5", "2", 1.1), ("0002", "2", "1", 0.9)] {
        let run = full.join("tasks").join(task).join("run");
        let r = run.to_str().unwrap();
        let cfg = mutant_config(tmp.path(), f);
        ok(&["run", "-q", "--config", &cfg, "--aspect-ratio", a, "--seed", seed, "--out", r]);
        ok(&["analyze", "-q", r]);
        ok(&["analyze", "strains", "-q", r, "--spatial"]);
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("analysis/summary.json")).unwrap()).unwrap();
        let fraction = summary["strains"]["fates"]["mutant"]["final_fraction"].as_f64().unwrap();
        assert!(fraction > 0.0 && fraction < 0.1, "{task}: {fraction}");
        copy_tables(&run, &tables.join("tasks").join(task).join("run"));
    }
    same_panels(tmp.path(), &full, &tables, &["gen1", "gen2"]);

    // runs without a mutant: skipped, with the reason, exit 0
    let plain = tmp.path().join("plain");
    for seed in ["1", "2"] {
        let r = plain.join(seed);
        ok(&["run", "-q", "--max-cells", "50", "--seed", seed, "--out", r.to_str().unwrap()]);
    }
    let (p1, p2, fig_c) = (plain.join("1"), plain.join("2"), tmp.path().join("fig-c"));
    let said = ok(&[
        "figures",
        p1.to_str().unwrap(),
        p2.to_str().unwrap(),
        "--panels",
        "gen1",
        "--out",
        fig_c.to_str().unwrap(),
    ]);
    let line = said.lines().find(|l| l.starts_with("gen1")).unwrap();
    assert!(line.contains("skipped") && line.contains("no run has a single mutant"), "{line}");
}
