//! The Hertz contact with its torque made continuous at parallel alignment.
//!
//! Why: with the force at the closest backbone points ([`crate::contact`], the
//! seed's law), two rods lying side by side have their contact point at one end
//! of the shared interval, and it jumps to the other end when the relative angle
//! φ changes sign. The energy is then U ≈ U0 + ½|F|·L·|φ| near φ = 0 (L the
//! length of the shared interval): a kink, the torque flips between ±|F|L/2.
//! Forward Euler chatters across it with tiny steps; a Newton solve cannot
//! converge on it. Physically two parallel cylinders touch along a line, not a
//! point.
//!
//! Behaviour: below a relative angle φ_c the closest-point energy is blended
//! with a line contact, the same Hertz law at the two ends e1, e2 of the shared
//! interval with half weight each:
//!
//! U = (1 − w(φ))·u(h_p) + w(φ)·½·[u(h_e1) + u(h_e2)],
//! u(h) = (2/5)·F0·√d0·h^{5/2},  w(φ) = (1 − (φ/φ_c)²)² for φ < φ_c, else 0,
//!
//! with h_p the closest-point overlap and h_e the overlap of the end point of
//! one backbone with the other backbone. The force and torques are exactly
//! −∇U (including the −(U_line − U_point)·∇w torque of the blend), so the
//! mechanics stays a gradient flow (the implicit integrator minimises U).
//!
//! Properties (tested): for φ ≥ φ_c it is the seed's law bit for bit; at φ = 0
//! (h_e1 = h_e2 = h_p) force and torque equal the seed's law too (two half
//! forces at the ends of the shared interval have the torque of one force at its
//! middle, the seed's parallel choice); in between the torque is continuous.
//! φ_c = 0 gives the seed's law everywhere.
//!
//! For the Newton solver the pair also returns its Gauss–Newton Hessian as a sum
//! of rank-one terms k·g gᵀ (k ≥ 0): the point and the two end contacts with
//! their weights, and a relative-rotation term bounding the blend's curvature.

use crate::contact::{hertz_contact, RodGeom};
use colony_geometry::{closest_point_on_segment, cross, dot, Vec2};

/// One rank-one term k·g gᵀ of the pair's Gauss–Newton Hessian, in the pair's
/// generalised coordinates (x_i, y_i, θ_i, x_j, y_j, θ_j): g = −∇h, k = weight·u''(h).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HessianTerm {
    pub g: [f64; 6],
    pub k: f64,
}

/// Result of one pair.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairContact {
    /// generalised force −∂U/∂q: (F_x, F_y, τ) on i, then on j
    pub f: [f64; 6],
    /// the pair's energy U
    pub energy: f64,
    /// closest-point overlap h_p = d0 − δ (≤ 0: not touching, everything else zero)
    pub overlap: f64,
    /// an upper estimate of the point stiffness (for the explicit stability bound)
    pub stiffness: f64,
    /// Gauss–Newton Hessian terms; the first `n_terms` are used
    pub terms: [HessianTerm; 4],
    pub n_terms: usize,
}

impl PairContact {
    fn push(&mut self, g: [f64; 6], k: f64) {
        if k > 0.0 {
            self.terms[self.n_terms] = HessianTerm { g, k };
            self.n_terms += 1;
        }
    }
}

/// Hertz energy, force and stiffness at overlap h > 0: (u, u', u'').
#[inline]
fn hertz(f0_sqrt_d0: f64, h: f64) -> (f64, f64, f64) {
    let s = h.sqrt();
    let f = f0_sqrt_d0 * h * s;
    (0.4 * f * h, f, 1.5 * f0_sqrt_d0 * s)
}

/// u⊥·n for the axis u: the lever factor of a force along n at unit distance along u.
#[inline]
fn lever(u: Vec2, n: Vec2) -> f64 {
    cross(u, n)
}

/// Overlap and −∇h of the end point of backbone x (at parameter s along it) with
/// backbone y, in (x, y) coordinate order; `fallback` is the normal used when
/// the point lies on y.
#[inline]
fn end_contact(x: &RodGeom, s: f64, y: &RodGeom, d0: f64, fallback: Vec2) -> (f64, [f64; 6]) {
    let p = [x.center[0] + s * x.axis[0], x.center[1] + s * x.axis[1]];
    let c = closest_point_on_segment(p, y.center, y.axis, y.half_backbone);
    let d = c.dist2.sqrt();
    let n = if d > 1e-12 * d0 { [(p[0] - c.q[0]) / d, (p[1] - c.q[1]) / d] } else { fallback };
    (d0 - d, [n[0], n[1], s * lever(x.axis, n), -n[0], -n[1], -c.t * lever(y.axis, n)])
}

/// Swap a 6-vector from (y, x) to (x, y) order.
#[inline]
fn swap6(g: [f64; 6]) -> [f64; 6] {
    [g[3], g[4], g[5], g[0], g[1], g[2]]
}

/// The blend weight w(φ) and its derivative w'(φ), second derivative w''(φ).
#[inline]
pub fn blend_weight(phi: f64, phi_c: f64) -> (f64, f64, f64) {
    if phi >= phi_c {
        return (0.0, 0.0, 0.0);
    }
    let x = phi / phi_c;
    let a = 1.0 - x * x;
    (a * a, -4.0 * x * a / phi_c, -4.0 * (1.0 - 3.0 * x * x) / (phi_c * phi_c))
}

/// Whether the relative angle φ ∈ [0, π/2] with |sin φ| = `s` is below the blend angle φ_c > 0,
/// i.e. s < sin φ_c, decided without the sine where it can be: since
/// φ_c(1 − φ_c²/6) ≤ sin φ_c < φ_c, s ≥ φ_c is above and s below the lower bound (less a few
/// rounding units) is below; only the sliver in between computes sin φ_c. (Most pairs are
/// decided by the first test, and in a nematic colony many by the second.)
#[inline]
pub fn below_blend_angle(s: f64, phi_c: f64) -> bool {
    phi_c > 0.0
        && s < phi_c
        && (s < phi_c * (1.0 - phi_c * phi_c / 6.0 - 4.0 * f64::EPSILON) || s < sine_out_of_line(phi_c))
}

/// sin x behind a call: `f64::sin` is an LLVM intrinsic the optimiser treats as free of side
/// effects and computes ahead of the branch (measured: the sine still took 3 % of an
/// evaluation with the short-circuit test written inline); a call is not hoisted.
#[cold]
#[inline(never)]
fn sine_out_of_line(x: f64) -> f64 {
    x.sin()
}

/// The smoothed Hertz contact between rods i (`a`) and j (`b`); see the module docs.
///
/// Arguments: `f0_sqrt_d0` = F0·√d0, `d0` the diameter, `phi_c` the blend angle (rad, ≥ 0).
///
/// Example:
/// ```
/// use colony_sim::contact::{hertz_contact, RodGeom};
/// use colony_sim::contact_smoothed::smoothed_contact;
/// // a T-junction (φ = π/2) is the seed's point contact unchanged
/// let a = RodGeom::new(0.0, 0.0, 0.0, 1.0, 0.1);
/// let b = RodGeom::new(0.3, 0.52, std::f64::consts::FRAC_PI_2, 1.0, 0.1);
/// let k = 2.0 * 0.1f64.sqrt();
/// let (s, p) = (smoothed_contact(&a, &b, k, 0.1, 0.05), hertz_contact(&a, &b, k, 0.1));
/// assert_eq!([s.f[0], s.f[1], s.f[2], s.f[5]], [p.force[0], p.force[1], p.torque_i, p.torque_j]);
/// ```
#[inline]
pub fn smoothed_contact(a: &RodGeom, b: &RodGeom, f0_sqrt_d0: f64, d0: f64, phi_c: f64) -> PairContact {
    let ct = hertz_contact(a, b, f0_sqrt_d0, d0);
    let mut out = PairContact { overlap: ct.overlap, ..PairContact::default() };
    if ct.overlap <= 0.0 {
        return out;
    }
    let (u_p, f_p, k_p) = hertz(f0_sqrt_d0, ct.overlap);
    let inv = 1.0 / f_p;
    let g_p = [
        ct.force[0] * inv,
        ct.force[1] * inv,
        ct.torque_i * inv,
        -ct.force[0] * inv,
        -ct.force[1] * inv,
        ct.torque_j * inv,
    ];
    let (sin, cos) = (cross(a.axis, b.axis), dot(a.axis, b.axis));
    let near = below_blend_angle(sin.abs(), phi_c);
    let (w, dw, ddw) = if near { blend_weight(sin.abs().atan2(cos.abs()), phi_c) } else { (0.0, 0.0, 0.0) };
    if w == 0.0 {
        out.f = [ct.force[0], ct.force[1], ct.torque_i, -ct.force[0], -ct.force[1], ct.torque_j];
        out.energy = u_p;
        out.stiffness = k_p;
        out.push(g_p, k_p);
        return out;
    }
    // the two ends of the shared interval, in a's coordinate along its axis
    let r = [a.center[0] - b.center[0], a.center[1] - b.center[1]];
    let (d, ext) = (dot(a.axis, r), cos.abs() * b.half_backbone);
    let (lo_b, hi_b) = (-d - ext, -d + ext);
    // parameter along b of its end that projects lowest (highest) on a
    let t_lo = if cos >= 0.0 { -b.half_backbone } else { b.half_backbone };
    let n_p = [g_p[0], g_p[1]];
    let n_m = [-g_p[0], -g_p[1]];
    let from_b = |t: f64| {
        let (h, g) = end_contact(b, t, a, d0, n_m);
        (h, swap6(g))
    };
    let ends = [
        if -a.half_backbone >= lo_b { end_contact(a, -a.half_backbone, b, d0, n_p) } else { from_b(t_lo) },
        if a.half_backbone <= hi_b { end_contact(a, a.half_backbone, b, d0, n_p) } else { from_b(-t_lo) },
    ];
    let mut f = [0.0; 6];
    for k in 0..6 {
        f[k] = (1.0 - w) * f_p * g_p[k];
    }
    let (mut u_line, mut tau_line) = (0.0, 0.0);
    let mut k_max = k_p;
    out.push(g_p, (1.0 - w) * k_p);
    for (h, g) in ends {
        if h > 0.0 {
            let (u, fe, ke) = hertz(f0_sqrt_d0, h);
            u_line += 0.5 * u;
            tau_line += 0.5 * fe * g[2];
            for k in 0..6 {
                f[k] += 0.5 * w * fe * g[k];
            }
            k_max = k_max.max(ke);
            out.push(g, 0.5 * w * ke);
        }
    }
    // blend torque −(U_line − U_point)·∂w/∂θ, with ∂φ/∂θ_i = −∂φ/∂θ_j = σ = sign(sin 2(θ_i − θ_j))
    let du = u_line - u_p;
    let sigma = if -sin * cos >= 0.0 { 1.0 } else { -1.0 };
    let t_blend = -du * dw * sigma;
    f[2] += t_blend;
    f[5] -= t_blend;
    out.f = f;
    out.energy = (1.0 - w) * u_p + w * u_line;
    // curvature of the blend term in the relative rotation: |ΔU·w''| + 2|∂ΔU/∂φ·w'|
    // (∂ΔU/∂θ_i = −(τ_line − τ_point) on i)
    let k_rot = (du * ddw).abs() + 2.0 * ((tau_line - f_p * g_p[2]) * dw).abs();
    out.push([0.0, 0.0, 1.0, 0.0, 0.0, -1.0], k_rot);
    // as a point stiffness for the explicit bound: a relative-rotation stiffness K
    // relaxes at ≤ 2·12K/l³ = 6K/l² · (4/l), l the shorter rod
    let l_min = 2.0 * a.half_backbone.min(b.half_backbone) + d0;
    out.stiffness = k_max + 6.0 * k_rot / (l_min * l_min);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The test without the sine decides as the sine test s < sin φ_c does, on a dense sweep
    /// of s around φ_c, sin φ_c and the lower bound, for blend angles from 10⁻⁶ to 0.5.
    #[test]
    fn blend_angle_test_equals_the_sine_test() {
        for &phi_c in &[1e-6f64, 1e-3, 0.01, 0.02, 0.05, 0.2, 0.5] {
            let marks = [phi_c, phi_c.sin(), phi_c * (1.0 - phi_c * phi_c / 6.0)];
            for &m in &marks {
                let mut s = m;
                for _ in 0..200 {
                    s = f64::from_bits(s.to_bits() - 1);
                }
                for _ in 0..400 {
                    assert_eq!(below_blend_angle(s, phi_c), s < phi_c.sin(), "phi_c {phi_c} s {s:e}");
                    s = f64::from_bits(s.to_bits() + 1);
                }
                for k in 0..1000 {
                    let s = m * (0.99 + 0.02 * k as f64 / 1000.0);
                    assert_eq!(below_blend_angle(s, phi_c), s < phi_c.sin(), "phi_c {phi_c} s {s:e}");
                }
            }
        }
        assert!(!below_blend_angle(0.0, 0.0));
    }
    use proptest::prelude::*;

    const D0: f64 = 0.1;
    const PHI_C: f64 = 0.05;

    fn k() -> f64 {
        2e6 * D0.sqrt()
    }

    fn rods(q: [f64; 6], la: f64, lb: f64) -> (RodGeom, RodGeom) {
        (RodGeom::new(q[0], q[1], q[2], la, D0), RodGeom::new(q[3], q[4], q[5], lb, D0))
    }

    /// b beside a (perpendicular offset `gap`, shift `along` a's axis), rotated by φ relative to a.
    fn side_by_side(theta: f64, gap: f64, along: f64, phi: f64) -> [f64; 6] {
        let (s, c) = theta.sin_cos();
        [0.2, -0.1, theta, 0.2 - gap * s + along * c, -0.1 + gap * c + along * s, theta + phi]
    }

    /// Central finite differences of U in all six coordinates.
    fn fd_force(q: [f64; 6], la: f64, lb: f64) -> [f64; 6] {
        let eps = 1e-8;
        let mut out = [0.0; 6];
        for c in 0..6 {
            let (mut p, mut m) = (q, q);
            p[c] += eps;
            m[c] -= eps;
            let (a, b) = rods(p, la, lb);
            let up = smoothed_contact(&a, &b, k(), D0, PHI_C).energy;
            let (a, b) = rods(m, la, lb);
            let um = smoothed_contact(&a, &b, k(), D0, PHI_C).energy;
            out[c] = -(up - um) / (2.0 * eps);
        }
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// The force and torques are −∇U (finite differences), inside and outside the blend window.
        #[test]
        fn force_is_minus_the_energy_gradient(theta in 0.0..6.3f64, gap in 0.085..0.099f64, along in -0.6..0.6f64,
                                              phi in -0.08..0.08f64, la in 0.5..1.0f64, lb in 0.5..1.0f64) {
            let q = side_by_side(theta, gap, along, phi);
            let (a, b) = rods(q, la, lb);
            let c = smoothed_contact(&a, &b, k(), D0, PHI_C);
            prop_assume!(c.overlap > 1e-4);
            let fd = fd_force(q, la, lb);
            let scale = c.f[0].hypot(c.f[1]);
            for i in 0..6 {
                prop_assert!((fd[i] - c.f[i]).abs() < 2e-4 * scale, "coord {}: fd {} vs {} (scale {})", i, fd[i], c.f[i], scale);
            }
            // momentum and angular momentum balance: Σ F = 0, Σ (r × F + τ) = 0
            prop_assert!((c.f[0] + c.f[3]).abs() < 1e-9 * scale && (c.f[1] + c.f[4]).abs() < 1e-9 * scale);
            let l = cross(a.center, [c.f[0], c.f[1]]) + c.f[2] + cross(b.center, [c.f[3], c.f[4]]) + c.f[5];
            prop_assert!(l.abs() < 1e-9 * scale, "{}", l);
        }
    }

    #[test]
    fn outside_the_window_and_with_zero_angle_it_is_the_seed_law() {
        for (phi, phi_c) in [(0.06, PHI_C), (0.3, PHI_C), (0.01, 0.0), (0.0, 0.0)] {
            let (a, b) = rods(side_by_side(0.4, 0.09, 0.2, phi), 0.9, 0.7);
            let s = smoothed_contact(&a, &b, k(), D0, phi_c);
            let p = hertz_contact(&a, &b, k(), D0);
            assert!(p.overlap > 0.0);
            assert_eq!(
                [s.f[0], s.f[1], s.f[2], s.f[3], s.f[4], s.f[5]],
                [p.force[0], p.force[1], p.torque_i, -p.force[0], -p.force[1], p.torque_j]
            );
            let u = 0.4 * p.force[0].hypot(p.force[1]) * p.overlap;
            assert!((s.energy - u).abs() < 1e-14 * u);
        }
    }

    #[test]
    fn parallel_rods_get_the_seed_force_and_torque() {
        // shifted along the axis (torque from the off-centre shared interval) and centred
        for along in [0.25, 0.0, -0.1] {
            let (a, b) = rods(side_by_side(0.7, 0.092, along, 0.0), 1.0, 0.8);
            let s = smoothed_contact(&a, &b, k(), D0, PHI_C);
            let p = hertz_contact(&a, &b, k(), D0);
            let scale = p.force[0].hypot(p.force[1]);
            let want = [p.force[0], p.force[1], p.torque_i, -p.force[0], -p.force[1], p.torque_j];
            for i in 0..6 {
                assert!((s.f[i] - want[i]).abs() < 1e-9 * scale, "along {along} coord {i}: {} vs {}", s.f[i], want[i]);
            }
        }
    }

    #[test]
    fn torque_is_continuous_through_parallel_alignment() {
        let at = |phi: f64| {
            let (a, b) = rods(side_by_side(0.0, 0.09, 0.3, phi), 1.0, 1.0);
            (smoothed_contact(&a, &b, k(), D0, PHI_C).f[2], hertz_contact(&a, &b, k(), D0).torque_i)
        };
        let (s_plus, p_plus) = at(1e-5);
        let (s_minus, p_minus) = at(-1e-5);
        // the seed's torque jumps by about |F|·L (L = 0.6 shared length, |F| ≈ F0√d0 h^{3/2})
        let f = k() * 0.01f64.powf(1.5);
        assert!((p_plus - p_minus).abs() > 0.3 * f, "{p_plus} {p_minus}");
        // the smoothed one changes by the line contact's rotational stiffness × 2e-5 rad only
        assert!((s_plus - s_minus).abs() < 1e-3 * f, "{s_plus} {s_minus}");
        // and is restoring: a positive relative rotation of b gets a torque turning a towards it
        let (s_pos, _) = at(0.01);
        assert!(s_pos > 0.0, "{s_pos}");
    }

    #[test]
    fn blend_weight_is_smooth_at_both_ends() {
        let (w0, d0, _) = blend_weight(0.0, 0.1);
        assert_eq!((w0, d0), (1.0, 0.0));
        let (w1, d1, _) = blend_weight(0.1 - 1e-9, 0.1);
        assert!(w1 < 1e-15 && d1.abs() < 1e-6);
        // derivatives by finite differences
        for phi in [0.01, 0.03, 0.07] {
            let e = 1e-7;
            let (_, d, dd) = blend_weight(phi, 0.1);
            let fd = (blend_weight(phi + e, 0.1).0 - blend_weight(phi - e, 0.1).0) / (2.0 * e);
            let fdd = (blend_weight(phi + e, 0.1).1 - blend_weight(phi - e, 0.1).1) / (2.0 * e);
            assert!((fd - d).abs() < 1e-6 * d.abs().max(1.0) && (fdd - dd).abs() < 1e-4 * dd.abs().max(1.0));
        }
    }
}
