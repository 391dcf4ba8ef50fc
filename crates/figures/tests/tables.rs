//! Runs known only by their `colony analyze` tables (hand-written here, in the columns
//! crates/analysis writes): the across-run panels are drawn, the maps skipped with the reason,
//! Fig. 4 pools the largest aspect ratio that has defect tables, and a malformed table is bad
//! input. (crates/cli/tests/figures_tables.rs checks that real tables give the very bytes of
//! the trajectory path.)

#[allow(dead_code)]
mod common;

use colony_figures::figures::open_runs;
use colony_figures::source::RunSource;
use colony_figures::{make_figures, FiguresOptions};
use std::path::Path;

fn write_tables(dir: &Path, ar: f64, seed: u64, tau: f64, h0: f64, tracks: Option<(&str, f64, usize)>) {
    common::write_tables(dir, serde_json::json!({ "aspect_ratio": ar, "seed": seed }), tau, h0, tracks);
}

/// A +1/2 defect row with trajectory velocity (vx, vy).
fn plus_row(track: usize, frame: usize, vx: f64, vy: f64) -> String {
    format!("{track},{frame},{frame},0.5,1,0,1,0,1,0,{vx},{vy},,,0\n")
}

/// Two runs at aspect ratio 4 with defect tables, one at 6 without: the study's situation.
fn sweep(root: &Path) {
    let r1 = plus_row(0, 0, 3.0, 4.0) + &plus_row(0, 1, 3.0, 4.0);
    let r2 = plus_row(0, 0, 6.0, 8.0);
    write_tables(&root.join("tasks/0000/run"), 4.0, 1, 10.0, 2.0, Some((&r1, 1.0, 1)));
    write_tables(&root.join("tasks/0001/run"), 4.0, 2, 12.0, 3.0, Some((&r2, 4.0, 3)));
    write_tables(&root.join("tasks/0002/run"), 6.0, 1, 20.0, 5.0, None);
}

#[test]
fn a_sweep_of_tables_draws_the_across_run_panels_and_skips_the_maps() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    sweep(&root);
    let out = tmp.path().join("out");
    let o = FiguresOptions { dirs: vec![root], out: Some(out.clone()), svg: true, ..Default::default() };
    let r = make_figures(&o).unwrap();
    assert_eq!(r.failed(), 0, "{:#?}", r.panels);
    let drawn: Vec<&str> = r.panels.iter().filter(|p| p.skipped.is_none()).map(|p| p.id).collect();
    assert_eq!(
        drawn,
        [
            "fig3f_orientational_order",
            "fig4a_defect_speed",
            "fig4b_radial_velocity",
            "fig4c_heading_velocity",
            "fig4d_heading_angle",
            "fig4e_defect_msd",
            "fig5d_tau_time",
            "fig5e_tau_vs_aspect_ratio",
            "fig6c_h0_vs_aspect_ratio"
        ]
    );
    for p in r.panels.iter().filter(|p| p.skipped.is_some()) {
        let why = p.skipped.as_deref().unwrap();
        if p.id.starts_with("gen") {
            // these runs have no strains: the genetics panels say so
            assert!(
                why.contains("no run has a single mutant") || why.contains("no run starts well mixed"),
                "{}: {why}",
                p.id
            );
            continue;
        }
        assert!(why.contains("has no trajectory.gsd") && why.contains("per-cell data"), "{}: {why}", p.id);
    }
    // Fig. 4 is pooled over the two runs of aspect ratio 4: the largest, 6, has no tracks.csv
    let svg = std::fs::read_to_string(out.join("fig4a_defect_speed.svg")).unwrap();
    assert!(svg.contains("defect speed (2 runs, l₀/d₀ = 4)"), "title of fig4a");
}

#[test]
fn pooled_defects_bin_every_row_and_weight_the_msd_by_pairs() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    sweep(&root);
    let set = open_runs(&[root], None).unwrap();
    assert!(set.runs.iter().all(|r| matches!(r, RunSource::Tables(_))));
    let p = set.pooled_defects().unwrap();
    // speeds |(3, 4)| = 5 twice and |(6, 8)| = 10 once: n = 3, mean 20/3
    assert_eq!(p.plus.speed_track.n, 3);
    assert!((p.plus.speed_track.mean - 20.0 / 3.0).abs() < 1e-12);
    assert_eq!(p.minus.speed_track.n, 0);
    // lag 1: MSD 1 over 1 pair and 4 over 3 pairs → (1 + 12) / 4
    assert_eq!(p.msd_plus.pairs, vec![4]);
    assert!((p.msd_plus.msd[0] - 3.25).abs() < 1e-12);
    // τ̄ and H0 of each run are its last analysed frame's
    let last = set.largest();
    assert_eq!(last.aspect_ratio(), 6.0);
    assert_eq!(last.tau_bar().unwrap(), (Some(20.0), Some(0.5)));
    assert_eq!(last.h0().unwrap(), Some((5.0, 0.25)));
    assert_eq!(last.time_and_cells(), (1.0, 150));
    assert_eq!(last.tau_time().unwrap().len(), 2);
}

#[test]
fn a_malformed_or_inconsistent_table_is_bad_input_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    sweep(&root);
    let opts = || FiguresOptions { dirs: vec![root.clone()], out: Some(tmp.path().join("out")), ..Default::default() };
    let frames = root.join("tasks/0001/run/analysis/frames.csv");
    let good = std::fs::read_to_string(&frames).unwrap();
    std::fs::write(&frames, good.replace("1,1,150,0.5", "1,1,150,zero")).unwrap();
    let e = make_figures(&opts()).unwrap_err();
    let msg = e.to_string();
    assert!(e.is_bad_input(), "{msg}");
    assert!(msg.contains("tasks/0001/run/analysis/frames.csv: line 3, column `s`"), "{msg}");
    std::fs::write(&frames, good).unwrap();
    // τ̄(t) rows must be those of the analysed frames
    let tau = root.join("tasks/0002/run/analysis/tau_time.csv");
    let text = std::fs::read_to_string(&tau).unwrap();
    std::fs::write(&tau, text.replace("\n1,150", "\n2,150")).unwrap();
    let e = make_figures(&opts()).unwrap_err();
    assert!(e.is_bad_input() && e.to_string().contains("time 2 differs from frames.csv's 1"), "{e}");
    std::fs::write(&tau, text).unwrap();
    // without a trajectory the aspect ratio must come from run.json
    std::fs::remove_file(root.join("tasks/0000/run").join(colony_format::layout::RUN_JSON)).unwrap();
    let e = make_figures(&opts()).unwrap_err();
    assert!(e.is_bad_input() && e.to_string().contains("params.aspect_ratio"), "{e}");
    // and --frame names a frame of a trajectory
    let one = FiguresOptions { dirs: vec![root.join("tasks/0001/run")], frame: Some(0), ..opts() };
    let e = make_figures(&one).unwrap_err();
    assert!(e.is_bad_input() && e.to_string().contains("--frame 0"), "{e}");
}

/// g_N has no curve at aspect ratio 1: every cell there is a disk, its orientation a label no
/// torque turns (g_N ≡ 1 in the study's a = 1 colony), while the other panels keep the run.
#[test]
fn the_orientational_order_leaves_out_colonies_of_disks() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    write_tables(&root.join("tasks/0000/run"), 1.0, 1, 15.0, 1.0, None);
    write_tables(&root.join("tasks/0001/run"), 4.0, 1, 10.0, 2.0, None);
    let out = tmp.path().join("out");
    let panels = Some("fig3f,fig5e".into());
    let o = FiguresOptions { dirs: vec![root], out: Some(out.clone()), svg: true, panels, ..Default::default() };
    let r = make_figures(&o).unwrap();
    assert_eq!(r.failed(), 0, "{:#?}", r.panels);
    let g = std::fs::read_to_string(out.join("fig3f_orientational_order.svg")).unwrap();
    assert!(g.contains("l₀/d₀ = 4<") && !g.contains("l₀/d₀ = 1<"), "legend of fig3f");
    // τ̄ versus aspect ratio still has both points (its x axis reaches down to 1)
    let t = std::fs::read_to_string(out.join("fig5e_tau_vs_aspect_ratio.svg")).unwrap();
    assert!(t.contains("15") && t.contains("10"), "fig5e");
}
