//! The nutrient panels on a hand-made run: a disk of radius R whose rim is a ring of round cells
//! (so the edge is the circle r = R in every angular bin), inner rods at known radii, and a field
//! written by hand. The tables must hold the exact depths R − r, the Monod factor of the field,
//! the density N/(πR²) and the layer widths of docs/MODEL.md computed from them; a run without a
//! field skips both panels, saying why.

#[allow(dead_code)]
mod common;

use colony_figures::{make_figures, FiguresOptions};
use colony_format::nutrient::{write_frame, NutrientGrid};
use colony_format::{CellFrame, RunDir};
use std::collections::HashMap;
use std::path::Path;

const R: f64 = 4.0;
const D0: f64 = 0.1;
const RIM: usize = 720;
/// inner rods: depth (j + 1/4)·0.5 below the edge, one per depth bin
const INNER: usize = 8;
const G: f64 = 1.25;
const C0: f64 = 0.3;
const K: f64 = 0.5;

fn inner_radius(j: usize) -> f64 {
    R - (j as f64 + 0.25) * 0.5
}

fn write_disk_run(dir: &Path, field: bool) {
    std::fs::create_dir_all(dir).unwrap();
    let mut f = CellFrame {
        step: 0,
        time: Some(2.5),
        diameter: D0,
        x: vec![],
        y: vec![],
        theta: vec![],
        length: vec![],
        velocity: None,
        angular_velocity: None,
        cell_id: Some(vec![]),
        parent_id: None,
        generation: None,
        growth_rate: Some(vec![]),
        strain: None,
        strain_names: None,
    };
    let mut push = |x: f64, y: f64, theta: f64, length: f64| {
        let id = f.x.len() as u64;
        f.x.push(x);
        f.y.push(y);
        f.theta.push(theta);
        f.length.push(length);
        f.cell_id.as_mut().unwrap().push(id);
        f.growth_rate.as_mut().unwrap().push(G);
    };
    // the rim: round cells (length d0) whose outer side is at r = R, at RIM (even) angles, so the
    // bounding box of the tips is centred on the origin
    for k in 0..RIM {
        let phi = (k as f64 + 0.5) / RIM as f64 * std::f64::consts::TAU;
        let r = R - 0.5 * D0;
        push(r * phi.cos(), r * phi.sin(), 0.0, D0);
    }
    // inner rods, tangential (their farthest point stays inside the rim)
    for j in 0..INNER {
        let phi = 0.3 + 0.7 * j as f64;
        let r = inner_radius(j);
        push(r * phi.cos(), r * phi.sin(), phi + std::f64::consts::FRAC_PI_2, 0.5);
    }
    let mut w = colony_format::trajectory::create(&dir.join("trajectory.gsd"), "test").unwrap();
    colony_format::trajectory::write_frame(&mut w, &f, true).unwrap();
    drop(w);
    let params = serde_json::json!({ "aspect_ratio": 1.0 / D0, "seed": 1,
        "nutrient": { "diffusion": 100.0, "c_inf": 1.0, "half_saturation": K, "yield": 2.0 } });
    common::write_run_json(dir, params, "implicit", RIM + INNER, 2.5, 1);
    if field {
        // a uniform field c0 on a grid covering the reservoir circle of radius 6
        let n = 49;
        let grid = NutrientGrid {
            frame: 0,
            time: 2.5,
            nx: n,
            ny: n,
            spacing: 0.25,
            origin: [-6.0, -6.0],
            centre: [0.0, 0.0],
            radius: 6.0,
            c_inf: 1.0,
            half_saturation: K,
            consumed: 0.0,
            supplied: 0.0,
        };
        write_frame(&RunDir::new(dir), &grid, &vec![C0; n * n]).unwrap();
    }
}

/// name → value of a `quantity,value` table.
fn summary(path: &Path) -> HashMap<String, f64> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let (k, v) = l.split_once(',')?;
            Some((k.to_string(), v.parse().ok()?))
        })
        .collect()
}

fn rows(path: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| l.split(',').map(String::from).collect()).collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn tables_hold_the_exact_depths_monod_factors_and_layer_widths_of_a_disk() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    write_disk_run(&run, true);
    let out = tmp.path().join("figs");
    let opts = FiguresOptions {
        dirs: vec![run.clone()],
        out: Some(out.clone()),
        panels: Some("nut".into()),
        svg: false,
        ..FiguresOptions::default()
    };
    let done = make_figures(&opts).unwrap();
    assert_eq!(done.panels.len(), 2);
    for p in &done.panels {
        assert!(p.skipped.is_none() && !p.failed, "{}: {:?}", p.id, p.skipped);
    }
    // the edge is r = R in every angular bin (positions are stored as f32)
    let edge = rows(&out.join("nut1_concentration_map_edge.csv"));
    assert!(edge.len() >= 8);
    for r in &edge {
        assert!(close(r[3].parse().unwrap(), R, 1e-6), "{r:?}");
    }
    // every cell: its depth R − r and the Monod factor c0/(K + c0) of the uniform field
    let cells = rows(&out.join("nut2_growth_vs_edge_depth_cells.csv"));
    assert_eq!(cells.len(), RIM + INNER);
    let m0 = (C0 as f32 as f64) / (K + C0 as f32 as f64);
    for (i, c) in cells.iter().enumerate() {
        let want = if i < RIM { 0.5 * D0 } else { R - inner_radius(i - RIM) };
        let depth: f64 = c[3].parse().unwrap();
        assert!(close(depth, want, 1e-5), "cell {i}: depth {depth}, want {want}");
        assert!(close(c[4].parse().unwrap(), m0, 1e-12), "{c:?}");
        assert!(close(c[5].parse().unwrap(), G * m0, 1e-12), "{c:?}");
    }
    // the bins: depth (j + 1/4)/2 puts inner rod j in bin j; the rim is in bin 0
    let bins = rows(&out.join("nut2_growth_vs_edge_depth.csv"));
    let counts: Vec<usize> = bins.iter().map(|b| b[2].parse().unwrap()).collect();
    let mut want = vec![1; INNER];
    want[0] += RIM;
    assert_eq!(counts, want);
    // the layer: ρ = N/(πR²), ℓ = √(D·Y·K/(g·ρ)), ℓ_eff = ℓ·√(2F(c_e)/K), measured ∫ m = m0 × 8 bins × 0.5
    let s = summary(&out.join("nut2_growth_vs_edge_depth_summary.csv"));
    let n = (RIM + INNER) as f64;
    let rho = n / (std::f64::consts::PI * R * R);
    assert!(close(s["density"], rho, 1e-5), "{} {rho}", s["density"]);
    assert!(close(s["growth_rate_mean"], G, 1e-12));
    let ce = C0 as f32 as f64;
    assert!(close(s["c_edge"], ce, 1e-12));
    let ell = (100.0 * 2.0 * K / (G * rho)).sqrt();
    assert!(close(s["ell"], ell, 1e-5), "{} {ell}", s["ell"]);
    let big_f = ce - K * (1.0 + ce / K).ln();
    assert!(close(s["ell_eff"], ell * (2.0 * big_f / K).sqrt(), 1e-5));
    assert!(close(s["ell_measured"], m0 * INNER as f64 * 0.5, 1e-12));
    assert!(out.join("nut1_concentration_map.png").is_file() && out.join("nut2_growth_vs_edge_depth.png").is_file());
}

#[test]
fn a_run_without_a_field_skips_the_nutrient_panels_saying_why() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    write_disk_run(&run, false);
    let opts = FiguresOptions {
        dirs: vec![run],
        out: Some(tmp.path().join("figs")),
        panels: Some("nut".into()),
        ..FiguresOptions::default()
    };
    let done = make_figures(&opts).unwrap();
    for p in &done.panels {
        let why = p.skipped.as_deref().unwrap_or("");
        assert!(!p.failed && why.contains("no nutrient field") && p.files.is_empty(), "{}: {why}", p.id);
    }
    // and a synthetic run of the other tests (no [nutrient]) too
    let other = tmp.path().join("plain");
    common::write_run(&other, 5.0);
    let opts = FiguresOptions {
        dirs: vec![other],
        out: Some(tmp.path().join("figs2")),
        panels: Some("nut2".into()),
        ..FiguresOptions::default()
    };
    let done = make_figures(&opts).unwrap();
    assert!(done.panels[0].skipped.as_deref().unwrap_or("").contains("no nutrient field"));
}
