//! The range-expansion panels on runs known by their tables. gen2 (a single mutant at the front
//! versus aspect ratio): the counts per aspect ratio are those of the hand-written
//! `strain_front.csv` last rows, a run whose tables lack it skips the panel naming the file, and
//! runs without a mutant skip it saying so. gen3 (sectors versus radius): per aspect ratio the
//! mean and standard error over runs of the last frame's rings inside the colony. gen4 (H/H_mix
//! versus radius): the same average of the last frame's ratio at the panel's lag, over rings
//! inside with both values, and a run without the table skips it naming the file.

#[allow(dead_code)]
mod common;

use colony_figures::figures::open_runs;
use colony_figures::range_panels::{
    expansion_curves, heterozygosity_curves, sector_curves, surfing_counts, GEN4_LAG, GEN5_BIN,
};
use colony_figures::{make_figures, FiguresOptions};
use std::path::Path;

/// A run at aspect ratio `ar` with a single mutant of growth factor `f`, whose strain_front.csv
/// has `front` mutant rods at its last frame (and one more than that at the first, to check that
/// the last is read), or no strain_front.csv for None.
fn mutant_run(dir: &Path, ar: f64, seed: u64, f: f64, front: Option<usize>) {
    let params = serde_json::json!({
        "aspect_ratio": ar, "seed": seed,
        "strains": [{ "name": "wild", "growth_factor": 1.0 }, { "name": "Mutant", "growth_factor": f }],
        "assign_strains": { "mode": "mutant", "mutant": 1, "at_cells": 100 },
    });
    common::write_tables(dir, params, 10.0, 1.0, None);
    let a = dir.join("analysis");
    std::fs::write(
        a.join("summary.json"),
        r#"{"strains": {"fates": {"Mutant": {"final_fraction": 0.01, "final_count": 1}}}}"#,
    )
    .unwrap();
    if let Some(k) = front {
        std::fs::write(
            a.join("strain_front.csv"),
            format!(
                "frame,time,n_cells,depth,edge_bins,reached_bins,edge_radius,front_cells,front_wild,front_mutant,arc_wild,arc_mutant\n\
                 1,1,150,1,20,20,3,40,{},{},0.9,0.1\n\
                 0,0,1,1,8,1,0.3,1,1,{},1,0\n",
                40 - k,
                k,
                k + 1
            ),
        )
        .unwrap();
    }
}

#[test]
fn the_share_at_the_front_counts_each_run_once_at_its_last_frame() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    // a = 2: 2 of 3 surfed; a = 5: 0 of 2 (the first frame's count, 1, must not be read); f = 0.9: 1 of 1
    for (k, (ar, f, front)) in
        [(2.0, 1.1, 3), (2.0, 1.1, 0), (2.0, 1.1, 7), (5.0, 1.1, 0), (5.0, 1.1, 0), (2.0, 0.9, 2)].iter().enumerate()
    {
        mutant_run(&root.join(format!("tasks/{k:04}/run")), *ar, k as u64 + 1, *f, Some(*front));
    }
    let set = open_runs(std::slice::from_ref(&root), None).unwrap();
    let (by_f, depth) = surfing_counts(&set).unwrap();
    assert_eq!(depth, 1.0);
    assert_eq!(by_f, vec![(0.9, vec![(2.0, 1, 1)]), (1.1, vec![(2.0, 3, 2), (5.0, 2, 0)])]);
    let out = tmp.path().join("out");
    let o = FiguresOptions {
        dirs: vec![root.clone()],
        out: Some(out.clone()),
        panels: Some("gen2".into()),
        svg: true,
        ..Default::default()
    };
    let r = make_figures(&o).unwrap();
    assert!(r.panels.iter().all(|p| p.skipped.is_none()), "{:#?}", r.panels);
    let svg = std::fs::read_to_string(out.join("gen2_surfing_vs_aspect_ratio.svg")).unwrap();
    assert!(svg.contains("f = 1.1 (5 runs)") && svg.contains("f = 0.9 (1 runs)"), "legend");

    // a run without strain_front.csv: skipped, naming the file and the command that writes it
    mutant_run(&root.join("tasks/0006/run"), 10.0, 7, 1.1, None);
    let r = make_figures(&o).unwrap();
    let why = r.panels[0].skipped.as_deref().expect("skipped");
    assert!(why.contains("strain_front.csv") && why.contains("--spatial"), "{why}");
}

#[test]
fn runs_without_strains_skip_both_panels() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    for seed in [1, 2] {
        let dir = root.join(format!("tasks/{seed:04}/run"));
        common::write_tables(&dir, serde_json::json!({ "aspect_ratio": 2.0, "seed": seed }), 1.0, 1.0, None);
    }
    let o = FiguresOptions {
        dirs: vec![root],
        out: Some(tmp.path().join("out")),
        panels: Some("gen2".into()),
        ..Default::default()
    };
    let r = make_figures(&o).unwrap();
    let why = r.panels[0].skipped.as_deref().expect("skipped");
    assert!(why.contains("no run has a single mutant"), "{why}");
    for panel in ["gen3", "gen4", "gen5"] {
        let r = make_figures(&FiguresOptions { panels: Some(panel.into()), ..o.clone() }).unwrap();
        let why = r.panels[0].skipped.as_deref().expect("skipped");
        assert!(why.contains("no run starts well mixed"), "{panel}: {why}");
    }
}

/// A well-mixed run (two strains at random) at aspect ratio `ar` whose strain_sectors.csv has
/// `rings` (r, covered, sectors) at its last frame, after a first frame that must not be read.
fn mixed_run(dir: &Path, ar: f64, seed: u64, rings: &[(f64, f64, usize)]) {
    let params = serde_json::json!({
        "aspect_ratio": ar, "seed": seed,
        "strains": [{ "name": "A" }, { "name": "B" }],
        "assign_strains": { "mode": "fractions", "fractions": [0.5, 0.5], "at_cells": 100 },
    });
    common::write_tables(dir, params, 10.0, 1.0, None);
    let mut csv =
        String::from("frame,time,r,r_over_R,points,covered,raw_changes,changes,sectors\n0,0,1,1,10,1,9,9,9\n");
    for (r, covered, sectors) in rings {
        csv += &format!("3,1,{r},0.5,100,{covered},{sectors},{sectors},{sectors}\n");
    }
    std::fs::write(dir.join("analysis/strain_sectors.csv"), csv).unwrap();
}

#[test]
fn sectors_are_averaged_per_ring_over_the_runs_that_cover_it() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    // a = 2: ring 3 of the first run is mostly outside (covered 0.3) and left out
    mixed_run(&root.join("tasks/0000/run"), 2.0, 1, &[(1.0, 1.0, 1), (2.0, 1.0, 3), (3.0, 0.3, 5)]);
    mixed_run(&root.join("tasks/0001/run"), 2.0, 2, &[(1.0, 1.0, 1), (2.0, 0.9, 5), (3.0, 0.9, 4)]);
    mixed_run(&root.join("tasks/0002/run"), 10.0, 1, &[(1.0, 1.0, 2)]);
    // a run with a mutant is not well mixed: left out
    mutant_run(&root.join("tasks/0003/run"), 10.0, 2, 1.1, Some(1));
    let set = open_runs(std::slice::from_ref(&root), None).unwrap();
    let curves = sector_curves(&set).unwrap();
    assert_eq!(
        curves,
        vec![(2.0, 2, vec![(1.0, 1.0, 0.0), (2.0, 4.0, 1.0), (3.0, 4.0, 0.0)]), (10.0, 1, vec![(1.0, 2.0, 0.0)])]
    );
    let o = FiguresOptions {
        dirs: vec![root],
        out: Some(tmp.path().join("out")),
        panels: Some("gen3".into()),
        svg: true,
        ..Default::default()
    };
    let r = make_figures(&o).unwrap();
    assert!(r.panels.iter().all(|p| p.skipped.is_none()), "{:#?}", r.panels);
    let svg = std::fs::read_to_string(tmp.path().join("out/gen3_sectors_vs_radius.svg")).unwrap();
    assert!(svg.contains("l₀/d₀ = 2 (2 runs)") && svg.contains("min_run = 2 l₀"), "legend");
}

/// Writes strain_heterozygosity.csv beside a well-mixed run's tables: a first frame that must
/// not be read, then per ring (r, covered, h_mixed, H at 1/32 turn) the rows of two lags (1/32
/// and 1/8, the second at H = 0.9 that gen4 must not take).
fn heterozygosity_table(dir: &Path, rings: &[(f64, f64, &str, &str)]) {
    let mut csv = String::from(
        "frame,time,r,r_over_R,points,covered,h_mixed,lag,lag_points,arc,pairs,h\n0,0,1,1,10,1,0.5,0.03125,1,1,10,0.9\n",
    );
    for (r, covered, h_mixed, h) in rings {
        csv += &format!("3,1,{r},0.5,64,{covered},{h_mixed},0.03125,2,1,60,{h}\n");
        csv += &format!("3,1,{r},0.5,64,{covered},{h_mixed},0.125,8,4,60,0.9\n");
    }
    std::fs::write(dir.join("analysis/strain_heterozygosity.csv"), csv).unwrap();
}

#[test]
fn heterozygosity_is_averaged_per_ring_over_the_runs_that_cover_it() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    let ring = [(1.0, 1.0, 1)];
    for (task, ar, seed) in [("0000", 2.0, 1), ("0001", 2.0, 2), ("0002", 10.0, 1)] {
        mixed_run(&root.join(format!("tasks/{task}/run")), ar, seed, &ring);
    }
    // a = 2: H/H_mix 0.5/0.5 and 0.25/0.5 at r = 1; at r = 2 the first run's ring is mostly
    // outside, the second's has no H, so r = 2 comes from neither; r = 3 only from the first
    let a2 = root.join("tasks/0000/run");
    heterozygosity_table(&a2, &[(1.0, 1.0, "0.5", "0.5"), (2.0, 0.3, "0.5", "0.4"), (3.0, 0.9, "0.4", "0.2")]);
    heterozygosity_table(&root.join("tasks/0001/run"), &[(1.0, 1.0, "0.5", "0.25"), (2.0, 1.0, "0.5", "")]);
    heterozygosity_table(&root.join("tasks/0002/run"), &[(1.0, 1.0, "0", "0")]);
    mutant_run(&root.join("tasks/0003/run"), 10.0, 2, 1.1, Some(1));
    let set = open_runs(std::slice::from_ref(&root), None).unwrap();
    let curves = heterozygosity_curves(&set, GEN4_LAG).unwrap();
    // a = 10: its ring has H_mix = 0 (one strain), so no value: an aspect ratio without a curve
    assert_eq!(curves, vec![(2.0, 2, vec![(1.0, 0.75, 0.25), (3.0, 0.5, 0.0)]), (10.0, 1, vec![])]);
    let o = FiguresOptions {
        dirs: vec![root.clone()],
        out: Some(tmp.path().join("out")),
        panels: Some("gen4".into()),
        svg: true,
        ..Default::default()
    };
    let r = make_figures(&o).unwrap();
    assert!(r.panels.iter().all(|p| p.skipped.is_none()), "{:#?}", r.panels);
    let svg = std::fs::read_to_string(tmp.path().join("out/gen4_heterozygosity_vs_radius.svg")).unwrap();
    assert!(svg.contains("l₀/d₀ = 2 (2 runs)") && svg.contains("H = H_mix"), "legend");
    // a well-mixed run without the table: skipped, naming the file and the command that writes it
    std::fs::remove_file(a2.join("analysis/strain_heterozygosity.csv")).unwrap();
    let r = make_figures(&o).unwrap();
    let why = r.panels[0].skipped.as_deref().expect("skipped");
    assert!(why.contains("strain_heterozygosity.csv") && why.contains("--spatial"), "{why}");
}

/// gen5: H/H_mix against the expansion r − R0. The fixtures' frames.csv gives R0 = √(10/π) ≈ 1.784 (mask
/// area 10 at the first frame of ≥ 100 rods, the assignment's at_cells); rings below R0, mostly outside, or
/// without H are left out, each run's rings in a 2 l0 bin are averaged first, then the runs.
#[test]
fn heterozygosity_is_binned_by_expansion_per_run_first() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    for (task, ar, seed) in [("0000", 2.0, 1), ("0001", 2.0, 2)] {
        mixed_run(&root.join(format!("tasks/{task}/run")), ar, seed, &[(1.0, 1.0, 1)]);
    }
    // run 1: r = 1 is inside R0 (left out); r = 2 and 3 fall in bin 0 (0.22 and 1.22 past R0): (1 + 0.5)/2;
    // r = 4 in bin 1 (2.22): 0.4. Run 2: r = 2 in bin 0: 0.5; r = 4 mostly outside (left out)
    heterozygosity_table(
        &root.join("tasks/0000/run"),
        &[(1.0, 1.0, "0.5", "0.1"), (2.0, 1.0, "0.5", "0.5"), (3.0, 1.0, "0.5", "0.25"), (4.0, 1.0, "0.5", "0.2")],
    );
    heterozygosity_table(&root.join("tasks/0001/run"), &[(2.0, 1.0, "0.5", "0.25"), (4.0, 0.3, "0.5", "0.5")]);
    let set = open_runs(std::slice::from_ref(&root), None).unwrap();
    let r0 = set.runs[0].assignment_radius().unwrap().unwrap();
    assert!((r0 - (10.0 / std::f64::consts::PI).sqrt()).abs() < 1e-12, "{r0}");
    let curves = expansion_curves(&set, GEN4_LAG, GEN5_BIN).unwrap();
    // bin 0: runs 0.75 and 0.5, mean 0.625, s.e. 0.125; bin 1: run 1 alone
    assert_eq!(curves, vec![(2.0, 2, vec![(1.0, 0.625, 0.125), (3.0, 0.4, 0.0)])]);
    let o = FiguresOptions {
        dirs: vec![root],
        out: Some(tmp.path().join("out")),
        panels: Some("gen5".into()),
        svg: true,
        ..Default::default()
    };
    let r = make_figures(&o).unwrap();
    assert!(r.panels.iter().all(|p| p.skipped.is_none()), "{:#?}", r.panels);
    let svg = std::fs::read_to_string(tmp.path().join("out/gen5_heterozygosity_vs_expansion.svg")).unwrap();
    assert!(svg.contains("l₀/d₀ = 2 (2 runs)") && svg.contains("r − R₀"), "legend and axis");
}
