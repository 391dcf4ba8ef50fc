//! Cross-check of the orientational order measures (`order`) against freud
//! (PyPI `freud-analysis`, 3.x) on one partially ordered configuration.
//!
//! Needs the project's test Python with freud:
//! `bash scripts/setup-python.sh trackpy freud-analysis` (interpreter from
//! COLONY_TEST_PYTHON, default `.venv-test/bin/python` at the workspace root).
//! A missing interpreter or package fails the test; it never skips.
//!
//! What freud computes (read from its 3.x source):
//! - `freud.order.Nematic().compute(u)`: Q = ⟨(3/2) u u − I/2⟩ over the unit
//!   vectors u (float32); `.order` = largest eigenvalue, `.director` its
//!   eigenvector. For in-plane u = (cos θ, sin θ, 0) the 2×2 block is
//!   [[1/4 + (3/4)c, (3/4)s], [(3/4)s, 1/4 − (3/4)c]] and Q_zz = −1/2, with
//!   c = ⟨cos 2θ⟩, s = ⟨sin 2θ⟩, so `.order` = (1 + 3S)/4 and the director is at
//!   angle ½ atan2(s, c), exactly our S and director.
//! - `freud.density.CorrelationFunction(bins, r_max)`: over ordered pairs
//!   (i ≠ j, self pairs omitted) with float32 distance r < r_max, bin
//!   ⌊r·bins/r_max⌋, the mean of conj(v_j)·v_i (complex128). With
//!   v = exp(2iθ) the real part is ⟨cos 2Δθ⟩ (each unordered pair appears
//!   twice, the imaginary parts cancel); with the three real fields
//!   x², √2·xy, y² of e = (x, y) the sum of the three means is ⟨(e_i·e_j)²⟩,
//!   which gives g_N = (3⟨(e_i·e_j)²⟩ − 1)/2 without the 2D identity.
//!
//! Precision: freud's values and pair sums are double, so the correlation
//! curves agree to rounding (1e-12) provided both sides put every pair in the
//! same bin. Freud's distances are float32 (error ≲ 1e-6 here); rods in a pair
//! whose distance is within 1e-5 of a bin edge are removed from the
//! configuration beforehand, and positions are rounded to float32 so both
//! sides start from the same numbers. The nematic tensor is float32 (sum of N
//! float32 terms, random-walk error ≈ √N·2⁻²⁴ ≈ 3e-6 for N = 2000; freud
//! sums in threads, so the order varies), so S_freud, the tensor and the
//! director angle are compared to 5e-6 (measured: ≈ 2e-7).
use colony_analysis::alleles::unit_f64;
use colony_analysis::order::{orientational_order, OrderParams};
use colony_analysis::{Rod, Snapshot};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const N: usize = 2000;
const RADIUS: f64 = 12.0;
const BIN_WIDTH: f64 = 0.1;
const R_MAX: f64 = 3.0;
/// Pairs whose distance lies within this of a bin edge could be binned
/// differently by freud's float32 distances; such rods are dropped.
const EDGE_GAP: f64 = 1e-5;
/// freud's box side: periodic images are L − 2R = 36 > r_max apart, so no
/// pair sees an image and the periodic box behaves as open space.
const BOX: f64 = 4.0 * (RADIUS + R_MAX);
const _: () = assert!(BOX - 2.0 * RADIUS > R_MAX && R_MAX < BOX / 2.0);

fn python() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let py =
        std::env::var_os("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|| root.join(".venv-test/bin/python"));
    assert!(
        py.exists(),
        "Python interpreter {} not found: run `bash scripts/setup-python.sh trackpy freud-analysis` (or set COLONY_TEST_PYTHON)",
        py.display()
    );
    py
}

const SCRIPT: &str = r#"
import sys, json
import numpy as np
import freud
d = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1, ndmin=2)
box_l, nbins, r_max = float(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
x, y, th = d[:, 0], d[:, 1], d[:, 2]
box = freud.box.Box.square(box_l)
assert box.is2D
pts = np.column_stack([x, y, np.zeros_like(x)])
ex, ey = np.cos(th), np.sin(th)
nem = freud.order.Nematic()
nem.compute(np.column_stack([ex, ey, np.zeros_like(ex)]))
query = {"mode": "ball", "r_max": r_max, "exclude_ii": True}
def corr(values):
    cf = freud.density.CorrelationFunction(nbins, r_max)
    cf.compute((box, pts), values, neighbors=query)
    return cf
c2 = corr(np.exp(2j * th))
assert c2.is_complex
uu = sum(np.real(corr(v).correlation) for v in (ex * ex, np.sqrt(2.0) * ex * ey, ey * ey))
print(json.dumps({
    "version": freud.__version__,
    "order": float(nem.order),
    "director": [float(v) for v in nem.director],
    "tensor": np.asarray(nem.nematic_tensor, dtype=float).tolist(),
    "edges": [float(v) for v in c2.bin_edges],
    "counts": [int(v) for v in c2.bin_counts],
    "cos2_re": [float(v) for v in np.real(c2.correlation)],
    "cos2_im": [float(v) for v in np.imag(c2.correlation)],
    "uu2": [float(v) for v in uu],
}))
"#;

/// N rods in a disk about the origin, positions rounded to float32; director
/// θ = smooth field + uniform noise, half the rods flipped by π (same rod).
fn configuration() -> Vec<Rod> {
    let mut rods = Vec::with_capacity(N);
    let mut k = 0u64;
    while rods.len() < N {
        let (u, v) = (2.0 * unit_f64(0xf7e0 ^ (4 * k)) - 1.0, 2.0 * unit_f64(0xf7e0 ^ (4 * k + 1)) - 1.0);
        let (noise, flip) = (unit_f64(0xf7e0 ^ (4 * k + 2)) - 0.5, unit_f64(0xf7e0 ^ (4 * k + 3)) < 0.5);
        k += 1;
        if u * u + v * v > 1.0 {
            continue;
        }
        let (x, y) = ((RADIUS * u) as f32 as f64, (RADIUS * v) as f32 as f64);
        let theta =
            0.35 + 0.8 * (0.6 * x + 0.4 * y).sin() + 0.4 * (0.5 * y).cos() + 0.8 * noise + if flip { PI } else { 0.0 };
        rods.push(Rod::new(x, y, theta, 1.0));
    }
    rods
}

/// Drops, for every pair whose distance is within EDGE_GAP of a bin edge
/// (r_max included), the later rod of the pair. Returns the number dropped.
fn drop_edge_pairs(rods: &mut Vec<Rod>) -> usize {
    let nb = (R_MAX / BIN_WIDTH).round() as usize;
    let mut keep = vec![true; rods.len()];
    for i in 0..rods.len() {
        for j in i + 1..rods.len() {
            if !(keep[i] && keep[j]) {
                continue;
            }
            let d = (rods[i].x - rods[j].x).hypot(rods[i].y - rods[j].y);
            let nearest = ((d / BIN_WIDTH).round() as usize).clamp(1, nb);
            if (d - nearest as f64 * BIN_WIDTH).abs() < EDGE_GAP {
                keep[j] = false;
            }
        }
    }
    let before = rods.len();
    let mut it = keep.iter();
    rods.retain(|_| *it.next().unwrap());
    before - rods.len()
}

fn floats(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("freud output lacks {key}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn order_matches_freud() {
    let mut rods = configuration();
    let dropped = drop_edge_pairs(&mut rods);
    assert!(dropped < N / 100, "{dropped} rods dropped near bin edges");
    let snap = Snapshot::new(rods, 0.1, 0.0);
    let ours = orientational_order(&snap, &OrderParams { bin_width: BIN_WIDTH, r_max: R_MAX }).unwrap();
    let nb = ours.g_n.r.len();
    assert_eq!(nb, 30);

    let dir = std::env::temp_dir().join(format!("colony-freud-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("rods.csv");
    let mut text = String::from("x,y,theta\n");
    for r in &snap.rods {
        // f64 Display is shortest round-trip: numpy reads back the same f64
        // (hence the same float32 for positions).
        text.push_str(&format!("{},{},{}\n", r.x, r.y, r.theta));
    }
    std::fs::write(&csv, text).unwrap();
    let script = dir.join("order.py");
    std::fs::write(&script, SCRIPT).unwrap();
    let out = std::process::Command::new(python())
        .arg(&script)
        .arg(&csv)
        .arg(BOX.to_string())
        .arg(nb.to_string())
        .arg(R_MAX.to_string())
        .output()
        .expect("run python");
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        out.status.success(),
        "freud script failed (run `bash scripts/setup-python.sh trackpy freud-analysis`): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let f: serde_json::Value = serde_json::from_slice(&out.stdout).expect("freud JSON");

    // Binning: same edges (float32) and exactly twice our pair counts (ordered pairs).
    let edges = floats(&f, "edges");
    assert_eq!(edges.len(), nb + 1);
    for (a, b) in edges.iter().zip(&ours.g_n.edges) {
        assert!((a - b).abs() < 1e-6, "edge {a} vs {b}");
    }
    let counts: Vec<u64> = f["counts"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
    let doubled: Vec<u64> = ours.g_n.pairs.iter().map(|c| 2 * c).collect();
    assert_eq!(counts, doubled, "pair counts per bin (freud counts ordered pairs)");

    // Curves: cos2 directly, g_N both from cos2 (2D identity) and from ⟨(e_i·e_j)²⟩.
    let (re, im, uu2) = (floats(&f, "cos2_re"), floats(&f, "cos2_im"), floats(&f, "uu2"));
    let (mut dc, mut dg1, mut dg2) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..nb {
        assert!(ours.g_n.pairs[k] > 100, "bin {k} has {} pairs", ours.g_n.pairs[k]);
        let (c, g) = (ours.cos2.value[k].unwrap(), ours.g_n.value[k].unwrap());
        assert!(im[k].abs() < 1e-12, "bin {k}: Im C = {}", im[k]);
        dc = dc.max((c - re[k]).abs());
        dg1 = dg1.max((g - (1.0 + 3.0 * re[k]) / 4.0).abs());
        dg2 = dg2.max((g - (3.0 * uu2[k] - 1.0) / 2.0).abs());
    }
    println!("freud {}: {} rods ({dropped} dropped), max |Δcos2| {dc:.1e}, max |Δg_N| {dg1:.1e} (via cos2), {dg2:.1e} (via (e·e)²)", f["version"], snap.rods.len());
    assert!(dc < 1e-12 && dg1 < 1e-12 && dg2 < 1e-12);
    // The configuration is partially ordered and its correlation decays over r_max.
    let (first, last) = (ours.cos2.value[0].unwrap(), ours.cos2.value[nb - 1].unwrap());
    println!("cos2 {first:.3} (first bin) → {last:.3} (last), ξ = {:?}", ours.correlation_length);
    assert!(first > 0.5 && last < first - 0.2, "cos2 from {first} to {last}");
    assert!(ours.s > 0.2 && ours.s < 0.9, "S = {}", ours.s);

    // Nematic order: S_freud = (1 + 3S)/4, tensor elementwise, director up to sign.
    let (c, s) = (ours.s * (2.0 * ours.director).cos(), ours.s * (2.0 * ours.director).sin());
    let want = [[0.25 + 0.75 * c, 0.75 * s, 0.0], [0.75 * s, 0.25 - 0.75 * c, 0.0], [0.0, 0.0, -0.5]];
    let tensor = f["tensor"].as_array().unwrap();
    let mut dq = 0.0f64;
    for a in 0..3 {
        for b in 0..3 {
            dq = dq.max((tensor[a][b].as_f64().unwrap() - want[a][b]).abs());
        }
    }
    let ds = (f["order"].as_f64().unwrap() - (1.0 + 3.0 * ours.s) / 4.0).abs();
    let d = floats(&f, "director");
    let dphi = (d[1].atan2(d[0]) - ours.director).sin().abs();
    println!(
        "S = {:.6}, S_freud = {:.6}: |ΔS_freud| {ds:.1e}, max |ΔQ| {dq:.1e}, director {dphi:.1e} rad, |d_z| {:.1e}",
        ours.s,
        f["order"],
        d[2].abs()
    );
    assert!(ds < 5e-6 && dq < 5e-6, "S_freud off by {ds}, tensor by {dq}");
    assert!(dphi < 5e-6 && d[2].abs() < 5e-6, "director ({}, {}, {}) vs angle {}", d[0], d[1], d[2], ours.director);
}
