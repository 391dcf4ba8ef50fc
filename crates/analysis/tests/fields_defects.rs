//! Validation of defect detection on rods laid out on ideal ±1/2 director fields.
mod fields_common;

use colony_analysis::defects::{find_defects, DefectParams};
use colony_analysis::fields::{compute_fields, FieldParams};
use fields_common::{aligned_disk, rsa_disk, snap, Rng};

const D0: f64 = 0.1;
const CORE: (f64, f64) = (1.234, -0.567);

/// Non-overlapping rods (aspect ratio 3, RSA) in a disk of radius 4 about the
/// core, on θ = s·φ/2 + θ0, with optional angular noise.
fn defect_patch(sign: f64, theta0: f64, noise: f64, seed: u64) -> Vec<colony_analysis::defects::Defect> {
    let rods = rsa_disk(CORE, 4.0, 0.3, D0, |dx, dy| sign * dy.atan2(dx) / 2.0 + theta0, seed);
    let mut rng = Rng(seed ^ 0xABCD);
    let rods = rods
        .into_iter()
        .map(|mut r| {
            r.theta += noise * (2.0 * rng.uniform() - 1.0);
            r
        })
        .collect();
    // RSA packs rods to an area fraction ≈ 0.5, below a colony's ≈ 0.9, so the
    // mask threshold is lowered accordingly.
    let fp = FieldParams { mask_threshold: 0.25, ..Default::default() };
    let f = compute_fields(&snap(rods, D0), &fp).unwrap();
    let inside = f.mask.iter().filter(|&&m| m).count() as f64 * f.spec.spacing.powi(2);
    assert!(inside > 0.8 * std::f64::consts::PI * 16.0, "mask area {inside}: RSA too sparse");
    find_defects(&f, &DefectParams::default())
}

fn check_single(defects: &[colony_analysis::defects::Defect], charge: f64) -> &colony_analysis::defects::Defect {
    assert_eq!(defects.len(), 1, "want exactly one defect, got {defects:?}");
    let d = &defects[0];
    assert_eq!(d.charge, charge);
    let off = (d.x - CORE.0).hypot(d.y - CORE.1);
    eprintln!("charge {charge}: offset {off:.4}");
    assert!(off < D0, "defect at ({}, {}), {off} from the core", d.x, d.y);
    d
}

#[test]
fn plus_half_defect_and_heading() {
    for &(theta0, seed) in &[(0.0, 1u64), (0.4, 2), (-1.1, 3)] {
        let defects = defect_patch(1.0, theta0, 0.0, seed);
        let d = check_single(&defects, 0.5);
        // θ = φ/2 + θ0 is the θ = φ/2 defect rotated by 2θ0; its head is at −x rotated.
        let want = [-(2.0 * theta0).cos(), -(2.0 * theta0).sin()];
        let p = d.heading.expect("+1/2 has a heading");
        let cosang = p[0] * want[0] + p[1] * want[1];
        assert!(cosang > 0.98, "θ0 = {theta0}: heading {p:?}, want {want:?}");
    }
}

#[test]
fn minus_half_defect() {
    for &(theta0, seed) in &[(0.0, 4u64), (0.7, 5)] {
        let defects = defect_patch(-1.0, theta0, 0.0, seed);
        let d = check_single(&defects, -0.5);
        assert!(d.heading.is_none());
    }
}

#[test]
fn robust_to_noise() {
    // Each rod's angle perturbed uniformly in ±0.3 rad (±17°).
    check_single(&defect_patch(1.0, 0.2, 0.3, 6), 0.5);
    check_single(&defect_patch(-1.0, 0.2, 0.3, 7), -0.5);
}

#[test]
fn no_defects_in_uniform_or_bent_colonies() {
    // Aligned disk (sharp colony edge): nothing, not even at the edge of the mask.
    let f = compute_fields(&snap(aligned_disk(3.0, 0.8, D0, 0.05, 0.5), D0), &FieldParams::default()).unwrap();
    assert!(find_defects(&f, &DefectParams::default()).is_empty());
    // Smoothly bent director (θ = 0.3·x), RSA with a ragged edge: nothing.
    let rods = rsa_disk((0.0, 0.0), 3.0, 0.4, D0, |x, _| 0.3 * x, 9);
    let f = compute_fields(&snap(rods, D0), &FieldParams { mask_threshold: 0.25, ..Default::default() }).unwrap();
    let d = find_defects(&f, &DefectParams::default());
    assert!(d.is_empty(), "{d:?}");
}

/// Whole pipeline on a translating +1/2 defect (rods on θ = φ/2 moving rigidly with u).
#[test]
fn pipeline_on_translating_defect() {
    use colony_analysis::defect_pipeline::{analyze_defects, DefectAnalysisParams};
    let u = [-0.23, 0.11];
    let base = rsa_disk((0.0, 0.0), 4.0, 0.3, D0, |dx, dy| dy.atan2(dx) / 2.0, 21);
    let snaps: Vec<colony_analysis::Snapshot> = (0..5)
        .map(|k| {
            let t = k as f64;
            let rods = base
                .iter()
                .map(|r| {
                    let mut q = colony_analysis::Rod::new(r.x + u[0] * t, r.y + u[1] * t, r.theta, r.length);
                    (q.vx, q.vy) = (u[0], u[1]);
                    q
                })
                .collect();
            colony_analysis::Snapshot::new(rods, D0, t)
        })
        .collect();
    let mut p = DefectAnalysisParams::default();
    p.fields.mask_threshold = 0.25; // RSA packing, see defect_patch
    p.msd.min_pairs = 1;
    let a = analyze_defects(&snaps, &p).unwrap();
    assert!(a.frames.iter().all(|f| f.defects.len() == 1), "{:?}", a.frames);
    assert_eq!(a.tracks.len(), 1);
    assert_eq!(a.tracks[0].points.len(), 5);
    for m in &a.motion {
        let (vt, vf) = (m.v_track.unwrap(), m.v_field.unwrap());
        assert!((vt[0] - u[0]).hypot(vt[1] - u[1]) < 0.05, "trajectory velocity {vt:?}");
        assert!((vf[0] - u[0]).hypot(vf[1] - u[1]) < 1e-9, "field velocity {vf:?}");
        // Heading ≈ −x, so v·p ≈ −u_x = 0.23.
        assert!((m.v_heading(true).unwrap() - 0.23).abs() < 0.05);
    }
    assert!((a.plus.heading_field.mean - 0.23).abs() < 0.05);
    assert_eq!(a.minus.speed_track.n, 0);
    assert!((a.msd_plus.exponent.unwrap() - 2.0).abs() < 0.1, "{:?}", a.msd_plus);
    // The JSON of the whole analysis serialises.
    assert!(serde_json::to_string(&a).unwrap().contains("\"msd_plus\""));
}
