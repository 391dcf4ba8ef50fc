//! Validation of the continuum fields (seed Eqs. 4–6).
mod fields_common;

use colony_analysis::fields::{compute_fields, kernel, vorticity, FieldParams};
use colony_analysis::grid::GridSpec;
use colony_analysis::Rod;
use fields_common::{aligned_disk, snap, Rng};

/// ∫ h_i d²r = l_i·d0 exactly for every σ (each tanh difference integrates
/// to 2·width); the grid Riemann sum with the cutoff must reproduce it.
#[test]
fn kernel_integrates_to_rod_area() {
    for &(theta, len) in &[(0.0, 1.0), (0.7, 0.6), (2.3, 1.4)] {
        let rod = Rod::new(0.03, -0.02, theta, len);
        let f =
            compute_fields(&snap(vec![rod], 0.1), &FieldParams { spacing_over_d0: 0.5, ..Default::default() }).unwrap();
        let h2 = f.spec.spacing * f.spec.spacing;
        let integral: f64 = f.density.iter().sum::<f64>() * h2;
        let want = len * 0.1;
        assert!((integral - want).abs() < 2e-3 * want, "θ={theta} l={len}: ∫h = {integral}, want {want}");
    }
    // σ → 0: h → indicator of the rectangle, value 1 inside, 0 outside.
    let rod = Rod::new(0.0, 0.0, 0.4, 1.0);
    let (c, s) = (0.4f64.cos(), 0.4f64.sin());
    assert!((kernel(&rod, 0.1, 1e-4, 0.3 * c, 0.3 * s) - 1.0).abs() < 1e-12);
    assert!(kernel(&rod, 0.1, 1e-4, 0.6 * c, 0.6 * s).abs() < 1e-12);
    assert!((kernel(&rod, 0.1, 1e-4, -0.045 * s, 0.045 * c) - 1.0).abs() < 1e-12);
}

/// The cut-off, parallel grid sums equal a brute-force sum of the tanh kernel
/// over all rods at every grid point (up to the documented cutoff tail).
#[test]
fn grid_sums_match_brute_force() {
    let mut rng = Rng(7);
    let rods: Vec<Rod> = (0..60)
        .map(|_| {
            let mut r =
                Rod::new(3.0 * rng.uniform(), 2.0 * rng.uniform(), 6.3 * rng.uniform(), 0.5 + 0.5 * rng.uniform());
            r.vx = rng.normal();
            r.vy = rng.normal();
            r
        })
        .collect();
    let d0 = 0.1;
    let f = compute_fields(&snap(rods.clone(), d0), &FieldParams::default()).unwrap();
    let sigma = 2.0 * d0;
    let mut worst = 0.0f64;
    for j in 0..f.spec.ny {
        for i in 0..f.spec.nx {
            let (x, y) = (f.spec.x(i), f.spec.y(j));
            let (mut rho, mut qxx, mut qxy, mut vx, mut vy) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for r in &rods {
                let h = kernel(r, d0, sigma, x, y);
                rho += h;
                qxx += h * (2.0 * r.theta).cos();
                qxy += h * (2.0 * r.theta).sin();
                vx += h * r.vx;
                vy += h * r.vy;
            }
            let k = f.spec.index(i, j);
            for (a, b) in
                [(rho, f.density[k]), (qxx, f.qxx_raw[k]), (qxy, f.qxy_raw[k]), (vx, f.vx_raw[k]), (vy, f.vy_raw[k])]
            {
                worst = worst.max((a - b).abs());
            }
        }
    }
    // Cutoff 4σ: the neglected tail is ≤ 2e^{-8} ≈ 7e-4 per rod factor.
    assert!(worst < 3e-3, "max |grid − brute force| = {worst}");
    assert!(f.density.iter().cloned().fold(0.0, f64::max) > 0.5);
}

/// All rods parallel: the normalised Q is (cos 2θ0, sin 2θ0) everywhere, S = 1.
#[test]
fn aligned_rods_have_unit_order() {
    let theta0 = 0.3;
    let f = compute_fields(&snap(aligned_disk(3.0, 0.8, 0.1, 0.05, theta0), 0.1), &FieldParams::default()).unwrap();
    let inside: Vec<usize> = (0..f.mask.len()).filter(|&k| f.mask[k]).collect();
    assert!(inside.len() > 1000);
    for &k in &inside {
        assert!((f.s[k] - 1.0).abs() < 1e-9, "S = {}", f.s[k]);
        assert!((f.angle[k] - theta0).abs() < 1e-9);
    }
    // Mask area ≈ disk area (edge at the half-density line).
    let area = f.mask_area();
    let disk = std::f64::consts::PI * 9.0;
    assert!((area - disk).abs() < 0.05 * disk, "mask area {area} vs {disk}");
}

/// Mean vorticity in the colony interior for rod velocities v_i = v(r_i).
fn interior_vorticity(v: impl Fn(f64, f64) -> (f64, f64)) -> (f64, f64) {
    let rods: Vec<Rod> = aligned_disk(4.0, 0.8, 0.1, 0.05, 0.2)
        .into_iter()
        .map(|mut r| {
            (r.vx, r.vy) = v(r.x, r.y);
            r
        })
        .collect();
    let f = compute_fields(&snap(rods, 0.1), &FieldParams::default()).unwrap();
    let vals: Vec<f64> = (0..f.mask.len())
        .filter(|&k| f.spec.x(k % f.spec.nx).hypot(f.spec.y(k / f.spec.nx)) < 3.0)
        .map(|k| f.vorticity[k])
        .collect();
    let mean = vals.iter().sum::<f64>() / vals.len() as f64;
    let max_dev = vals.iter().map(|w| (w - mean).abs()).fold(0.0, f64::max);
    (mean, max_dev)
}

#[test]
fn vorticity_of_rotation_and_dilation() {
    let omega = 0.7;
    let (mean, dev) = interior_vorticity(|x, y| (-omega * y, omega * x));
    assert!((mean - 2.0 * omega).abs() < 0.02 * omega, "rotation: mean ω = {mean}, want {}", 2.0 * omega);
    assert!(dev < 0.2 * omega, "rotation: ω spread {dev}");
    let (mean, dev) = interior_vorticity(|x, y| (0.5 * x, 0.5 * y));
    assert!(mean.abs() < 0.01 && dev < 0.1, "dilation: mean ω = {mean}, spread {dev}");
    // On an exact grid field the centred differences are exact for linear v.
    let spec = GridSpec { origin: [-1.0, -1.0], spacing: 0.1, nx: 21, ny: 21 };
    let vx: Vec<f64> = (0..spec.len()).map(|k| -omega * spec.y(k / 21)).collect();
    let vy: Vec<f64> = (0..spec.len()).map(|k| omega * spec.x(k % 21)).collect();
    assert!(vorticity(&spec, &vx, &vy).iter().all(|w| (w - 2.0 * omega).abs() < 1e-12));
}

/// Results do not depend on the number of threads (bitwise).
#[test]
fn deterministic_across_thread_counts() {
    let mut rng = Rng(99);
    let rods: Vec<Rod> = (0..400)
        .map(|_| {
            let mut r =
                Rod::new(6.0 * rng.uniform(), 6.0 * rng.uniform(), 6.3 * rng.uniform(), 0.5 + 0.5 * rng.uniform());
            r.vx = rng.normal();
            r
        })
        .collect();
    let s = snap(rods, 0.1);
    let run = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
        pool.install(|| compute_fields(&s, &FieldParams::default()).unwrap())
    };
    let (a, b) = (run(1), run(3));
    assert_eq!(
        a.density.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.density.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(
        a.vx_raw.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.vx_raw.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
}

/// Timing of a 25,000-rod frame (aspect ratio 10, d0 = 0.1, radius ≈ 25).
/// Run with `cargo test --release -p colony-analysis --test fields_continuum -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing_25k_rods() {
    let mut rng = Rng(11);
    let mut rods = Vec::new();
    while rods.len() < 25_000 {
        let (x, y) = (50.0 * rng.uniform() - 25.0, 50.0 * rng.uniform() - 25.0);
        if x.hypot(y) < 25.0 {
            let mut r = Rod::new(x, y, 6.3 * rng.uniform(), 0.5 + 0.5 * rng.uniform());
            (r.vx, r.vy) = (0.5 * x, 0.5 * y);
            rods.push(r);
        }
    }
    let s = snap(rods, 0.1);
    // CPU seconds of this process (utime + stime, Linux), so the number is
    // meaningful on a loaded machine; wall time is printed too.
    let cpu = || -> f64 {
        let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
        let after = stat.rsplit(')').next().unwrap_or("");
        // Tokens after the command name start at field 3 (state); utime, stime are fields 14, 15.
        let f: Vec<&str> = after.split_whitespace().collect();
        let num = |k: usize| f.get(k).and_then(|x| x.parse::<f64>().ok()).unwrap_or(f64::NAN);
        (num(11) + num(12)) / 100.0
    };
    for threads in [1, 0] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        for _ in 0..3 {
            let (t, c) = (std::time::Instant::now(), cpu());
            let f = pool.install(|| compute_fields(&s, &FieldParams::default()).unwrap());
            eprintln!(
                "25k rods: {} x {} grid, wall {:.3} s, cpu {:.2} s ({} threads)",
                f.spec.nx,
                f.spec.ny,
                t.elapsed().as_secs_f64(),
                cpu() - c,
                pool.current_num_threads()
            );
            let (t2, c2) = (std::time::Instant::now(), cpu());
            let nd = pool.install(|| colony_analysis::defects::find_defects(&f, &Default::default()).len());
            eprintln!("  defects: {nd} found, wall {:.3} s, cpu {:.2} s", t2.elapsed().as_secs_f64(), cpu() - c2);
        }
    }
}
