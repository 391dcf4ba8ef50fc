//! Validation of the FTLE on flows with known exponents.
mod fields_common;

use std::f64::consts::PI;

use colony_analysis::fields::{compute_fields, FieldParams};
use colony_analysis::ftle::{dilation_rate, ftle, ftle_of_frames, AnalyticFlow, FtleParams};
use colony_analysis::grid::GridSpec;
use colony_analysis::Rod;
use fields_common::{aligned_disk, snap};

fn params(t0: f64, duration: f64, dt: f64) -> FtleParams {
    FtleParams { t0, duration, dt, delta: None }
}

#[test]
fn linear_flows_have_known_exponents() {
    let seeds = GridSpec { origin: [-1.0, -1.0], spacing: 0.25, nx: 9, ny: 9 };
    // Uniform dilation v = c r: FTLE = c, A ∝ e^{2ct} so ½ d ln A/dt = c.
    let c = 0.3;
    let times: Vec<f64> = (0..5).map(|k| k as f64 * 0.5).collect();
    let areas: Vec<f64> = times.iter().map(|t| 7.0 * (2.0 * c * t).exp()).collect();
    let rate = dilation_rate(&times, &areas).unwrap();
    assert!((rate - c).abs() < 1e-12);
    let r = ftle(&AnalyticFlow(|_: f64, x: f64, y: f64| [c * x, c * y]), seeds, None, &params(0.0, 2.0, 0.05), rate);
    assert_eq!(r.n, 81);
    assert!((r.mean - c).abs() < 1e-6 && r.std < 1e-6, "dilation FTLE {} ± {}", r.mean, r.std);
    assert!(r.mean_relative.abs() < 1e-6);
    // Saddle v = (a x, −a y): FTLE = a (forward and backward).
    let a = 0.8;
    for t in [1.5, -1.5] {
        let r = ftle(&AnalyticFlow(|_: f64, x: f64, y: f64| [a * x, -a * y]), seeds, None, &params(0.0, t, 0.01), 0.0);
        assert!((r.mean - a).abs() < 1e-6, "saddle FTLE {} (T = {t})", r.mean);
    }
    // Solid-body rotation: the flow map is a rotation, FTLE = 0.
    let r = ftle(&AnalyticFlow(|_: f64, x: f64, y: f64| [-y, x]), seeds, None, &params(0.0, 3.0, 0.01), 0.0);
    assert!(r.max.abs() < 1e-6, "rotation FTLE max {}", r.max);
}

/// Time-periodic double gyre (Shadden, Lekien & Marsden 2005, A = 0.1, ε = 0.25, ω = 2π/10).
#[test]
fn double_gyre_is_chaotic() {
    let (amp, eps, om) = (0.1, 0.25, 2.0 * PI / 10.0);
    let flow = AnalyticFlow(move |t: f64, x: f64, y: f64| {
        let (a, b) = (eps * (om * t).sin(), 1.0 - 2.0 * eps * (om * t).sin());
        let f = a * x * x + b * x;
        let dfdx = 2.0 * a * x + b;
        [-PI * amp * (PI * f).sin() * (PI * y).cos(), PI * amp * (PI * f).cos() * (PI * y).sin() * dfdx]
    });
    let seeds = GridSpec { origin: [0.02, 0.02], spacing: 0.04, nx: 50, ny: 25 };
    let r = ftle(&flow, seeds, None, &params(0.0, 15.0, 0.1), 0.0);
    assert_eq!(r.n, 1250);
    // Incompressible: no dilation, so relative = raw; clearly positive stretching,
    // with ridges (Shadden et al. Fig. 3) well above the mean.
    assert!(r.mean > 0.05, "double-gyre mean FTLE {}", r.mean);
    assert!(r.max > 0.2, "double-gyre max FTLE {}", r.max);
    eprintln!("double gyre: mean {:.4} median {:.4} max {:.4}", r.mean, r.median, r.max);
    // Chaos versus shear: in the steady gyre (ε = 0) separations grow only
    // linearly, so its FTLE decays like ln T / T, whereas the periodic gyre's
    // stays near its Lyapunov exponent. Compare T = 15 and T = 45 (δ small
    // enough that separations do not saturate at the domain size).
    let steady = AnalyticFlow(move |_t: f64, x: f64, y: f64| {
        [-PI * amp * (PI * x).sin() * (PI * y).cos(), PI * amp * (PI * x).cos() * (PI * y).sin()]
    });
    let coarse = GridSpec { origin: [0.05, 0.05], spacing: 0.1, nx: 20, ny: 10 };
    let fine = |t: f64| FtleParams { t0: 0.0, duration: t, dt: 0.1, delta: Some(1e-7) };
    let med = |f: &dyn colony_analysis::ftle::VelocityField, t: f64| ftle(f, coarse, None, &fine(t), 0.0).median;
    let (p15, p45, s15, s45) = (med(&flow, 15.0), med(&flow, 45.0), med(&steady, 15.0), med(&steady, 45.0));
    eprintln!("median FTLE periodic T15 {p15:.4} T45 {p45:.4}; steady T15 {s15:.4} T45 {s45:.4}");
    assert!(p45 > 0.7 * p15, "periodic gyre FTLE decays: {p15} → {p45}");
    assert!(s45 < 0.6 * s15, "steady gyre FTLE should decay: {s15} → {s45}");
}

/// Frames of a uniformly expanding colony (positions ∝ e^{ct}, v_i = c r_i):
/// the gridded FTLE ≈ c, and relative to the mask-area dilation rate ≈ 0.
#[test]
fn gridded_uniform_dilation_is_zero_relative() {
    let c = 0.2;
    let base = aligned_disk(4.0, 0.8, 0.1, 0.05, 0.3);
    let times: Vec<f64> = (0..5).map(|k| 0.25 * k as f64).collect();
    let fields: Vec<_> = times
        .iter()
        .map(|&t| {
            let g = (c * t).exp();
            let rods: Vec<Rod> = base
                .iter()
                .map(|r| {
                    let mut q = Rod::new(r.x * g, r.y * g, r.theta, r.length * g);
                    (q.vx, q.vy) = (c * q.x, c * q.y);
                    q
                })
                .collect();
            compute_fields(&snap(rods, 0.1 * g), &FieldParams::default()).unwrap()
        })
        .collect();
    let frames: Vec<(f64, &_)> = times.iter().copied().zip(fields.iter()).collect();
    let r = ftle_of_frames(&frames, 4, 0.05).unwrap();
    eprintln!(
        "gridded dilation: n {} mean {:.4} rate {:.4} relative {:.4} std {:.4}",
        r.n, r.mean, r.dilation_rate, r.mean_relative, r.std
    );
    assert!(r.n > 100);
    assert!((r.dilation_rate - c).abs() < 0.02, "mask dilation rate {}", r.dilation_rate);
    assert!((r.mean - c).abs() < 0.02, "raw FTLE {}", r.mean);
    assert!(r.mean_relative.abs() < 0.02, "relative FTLE {}", r.mean_relative);
}

/// Regression: RK4's last stage of a window lands on t0 + (steps − 1)·h + h, which rounding can put an ulp past
/// the window's last frame; the flow used to be undefined there, so every tracer of such a window was lost
/// (n = 0) — in `colony analyze ftle` on study colonies, e.g. 40-frame windows of frames 0.05 l0/g apart.
#[test]
fn window_end_rounding_keeps_the_tracers() {
    let (interval, steps_per_frame) = (0.05, 8.0);
    let dt = interval / steps_per_frame;
    // Frame times k·0.05 and window lengths whose last RK4 stage overshoots in floating point.
    let overshoots = |k0: usize, n: usize| {
        let (t0, t1) = (k0 as f64 * interval, (k0 + n - 1) as f64 * interval);
        let steps = ((t1 - t0) / dt).ceil().max(1.0) as usize;
        let h = (t1 - t0) / steps as f64;
        t0 + (steps - 1) as f64 * h + h > t1
    };
    let cases: Vec<(usize, usize)> =
        (0..40).flat_map(|k0| [5, 10, 20].map(|n| (k0, n))).filter(|&(k0, n)| overshoots(k0, n)).take(3).collect();
    assert!(!cases.is_empty(), "no window overshoots: the test would not exercise the rounding");
    let c = 0.2;
    let base = aligned_disk(4.0, 0.8, 0.1, 0.05, 0.3);
    for (k0, n) in cases {
        let times: Vec<f64> = (k0..k0 + n).map(|k| k as f64 * interval).collect();
        let fields: Vec<_> = times
            .iter()
            .map(|&t| {
                let g = (c * (t - times[0])).exp();
                let rods: Vec<Rod> = base
                    .iter()
                    .map(|r| {
                        let mut q = Rod::new(r.x * g, r.y * g, r.theta, r.length * g);
                        (q.vx, q.vy) = (c * q.x, c * q.y);
                        q
                    })
                    .collect();
                compute_fields(&snap(rods, 0.1 * g), &FieldParams::default()).unwrap()
            })
            .collect();
        let frames: Vec<(f64, &_)> = times.iter().copied().zip(fields.iter()).collect();
        let r = ftle_of_frames(&frames, 4, dt).unwrap();
        assert!(r.n > 100, "window of frames {k0}..{} lost its tracers: n = {}", k0 + n - 1, r.n);
        assert!((r.mean - c).abs() < 0.03, "raw FTLE {} for window {k0}+{n}", r.mean);
    }
}
