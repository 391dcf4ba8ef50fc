//! Hertzian contact between two spherocylinders of equal diameter d0.
//!
//! Behaviour: with backbone closest points p_i (on i) and p_j (on j) at
//! distance δ, the overlap is h = d0 − δ and, for h > 0,
//!
//! F_ij = F0 · √d0 · h^{3/2} · n_ij,   n_ij = (p_i − p_j)/δ,
//!
//! acting on i at the contact point c = (p_i + p_j)/2, and −F_ij on j. The
//! torque on i is τ_i = (c − r_i) × F_ij (lever arm from the centre of i to the
//! contact point; see docs/MODEL.md for why this is the physical reading of the
//! seed's Eq. 2). Because F is parallel to p_i − p_j, any point on that line
//! gives the same torque, so the choice of c within the line is immaterial.
//!
//! The contact stiffness k = dF/dh = (3/2) F0 √d0 √h is returned for the
//! explicit integrator's stability bound.

use crate::params::Params;
use colony_geometry::{closest_points_segment_segment, cross, Vec2};

/// The constants of the contact law: the diameter, the Hertz prefactor and the blend
/// angle of the smoothed torque.
#[derive(Clone, Copy, Debug)]
pub struct ContactLaw {
    pub d0: f64,
    /// F0·√d0
    pub f0_sqrt_d0: f64,
    /// blend angle φ_c of the smoothed torque ([`crate::contact_smoothed`]); 0 = the seed's point law
    pub phi_c: f64,
}

impl ContactLaw {
    /// The law a run's parameters give.
    pub fn of(params: &Params) -> ContactLaw {
        let d0 = params.diameter();
        ContactLaw { d0, f0_sqrt_d0: params.f0() * d0.sqrt(), phi_c: params.blend_angle() }
    }
}

/// A rod as the contact law sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodGeom {
    pub center: Vec2,
    /// unit axis (cos θ, sin θ)
    pub axis: Vec2,
    /// half backbone length = max(l − d0, 0)/2
    pub half_backbone: f64,
}

impl RodGeom {
    pub fn new(x: f64, y: f64, theta: f64, length: f64, d0: f64) -> Self {
        let (s, c) = theta.sin_cos();
        RodGeom { center: [x, y], axis: [c, s], half_backbone: 0.5 * (length - d0).max(0.0) }
    }
}

/// Whether two rods can touch: their centres are closer than the sum of their half
/// backbones plus d0 (a bound on the backbone distance that costs one product).
#[inline]
pub fn may_touch(a: &RodGeom, b: &RodGeom, d0: f64) -> bool {
    let (dx, dy) = (a.center[0] - b.center[0], a.center[1] - b.center[1]);
    let r = a.half_backbone + b.half_backbone + d0;
    dx * dx + dy * dy < r * r
}

/// Result of one pair contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Force on i (−force on j).
    pub force: Vec2,
    /// Torque on i about its centre (z component).
    pub torque_i: f64,
    /// Torque on j about its centre (z component).
    pub torque_j: f64,
    /// Overlap h = d0 − δ (≤ 0 when not touching; then the rest is zero).
    pub overlap: f64,
    /// Contact stiffness dF/dh.
    pub stiffness: f64,
}

/// Hertz contact between rods i and j.
///
/// Arguments: `f0_sqrt_d0` = F0·√d0 (precomputed), `d0` the diameter.
/// Returns: the force on i, torques on both, overlap and stiffness. When the
/// backbones cross (δ = 0, only at overlaps h = d0, far beyond any physical
/// state) the normal is taken along the line of centres, or along +x when the
/// centres coincide, so the result is always finite.
///
/// Example:
/// ```
/// use colony_sim::contact::{hertz_contact, RodGeom};
/// // two parallel rods side by side, 0.09 apart with d0 = 0.1: h = 0.01
/// let a = RodGeom::new(0.0, 0.0, 0.0, 1.0, 0.1);
/// let b = RodGeom::new(0.0, 0.09, 0.0, 1.0, 0.1);
/// let c = hertz_contact(&a, &b, 2.0 * 0.1f64.sqrt(), 0.1);
/// let want = 2.0 * 0.1f64.sqrt() * 0.01f64.powf(1.5);
/// assert!((c.force[1] + want).abs() < 1e-12); // a is pushed to −y
/// assert!(c.torque_i.abs() < 1e-15);
/// ```
#[inline]
pub fn hertz_contact(a: &RodGeom, b: &RodGeom, f0_sqrt_d0: f64, d0: f64) -> Contact {
    let cp = closest_points_segment_segment(a.center, a.axis, a.half_backbone, b.center, b.axis, b.half_backbone);
    let d02 = d0 * d0;
    if cp.dist2 >= d02 {
        return Contact { overlap: d0 - cp.dist2.sqrt(), ..Contact::default() };
    }
    let dist = cp.dist2.sqrt();
    let n = if dist > 1e-12 * d0 {
        [(cp.p1[0] - cp.p2[0]) / dist, (cp.p1[1] - cp.p2[1]) / dist]
    } else {
        let dx = a.center[0] - b.center[0];
        let dy = a.center[1] - b.center[1];
        let dc = (dx * dx + dy * dy).sqrt();
        if dc > 0.0 {
            [dx / dc, dy / dc]
        } else {
            [1.0, 0.0]
        }
    };
    let h = d0 - dist;
    let sqrt_h = h.sqrt();
    let mag = f0_sqrt_d0 * h * sqrt_h;
    let force = [mag * n[0], mag * n[1]];
    let c = [0.5 * (cp.p1[0] + cp.p2[0]), 0.5 * (cp.p1[1] + cp.p2[1])];
    let arm_i = [c[0] - a.center[0], c[1] - a.center[1]];
    let arm_j = [c[0] - b.center[0], c[1] - b.center[1]];
    Contact {
        force,
        torque_i: cross(arm_i, force),
        torque_j: -cross(arm_j, force),
        overlap: h,
        stiffness: 1.5 * f0_sqrt_d0 * sqrt_h,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D0: f64 = 0.1;

    fn k() -> f64 {
        3.0 * D0.sqrt()
    }

    #[test]
    fn parallel_side_overlap_has_no_torque_and_hertz_magnitude() {
        let a = RodGeom::new(0.0, 0.0, 0.3, 1.0, D0);
        // b displaced perpendicular to the common axis by 0.08 and along it by 0.2
        let (s, c) = 0.3f64.sin_cos();
        let b = RodGeom::new(-0.08 * s + 0.2 * c, 0.08 * c + 0.2 * s, 0.3, 1.0, D0);
        let ct = hertz_contact(&a, &b, k(), D0);
        let h = 0.02;
        assert!((ct.overlap - h).abs() < 1e-12);
        let mag = (ct.force[0].powi(2) + ct.force[1].powi(2)).sqrt();
        assert!((mag - k() * h.powf(1.5)).abs() < 1e-12);
        // direction: away from b, perpendicular to the axis
        assert!((ct.force[0] / mag - s).abs() < 1e-12 && (ct.force[1] / mag + c).abs() < 1e-12);
        // contact point at the middle of the shared interval: s = 0.1 along a, so the
        // lever arm (0.1 along the axis) crossed with a perpendicular force gives torque
        // ±0.1·|F| on a and ∓0.1·|F| on b (arm −0.1 about b's centre)
        assert!((ct.torque_i - (-0.1 * mag)).abs() < 1e-12, "{}", ct.torque_i);
        assert!((ct.torque_j - (-0.1 * mag)).abs() < 1e-12, "{}", ct.torque_j);
    }

    #[test]
    fn centred_parallel_rods_no_torque() {
        let a = RodGeom::new(0.0, 0.0, 0.0, 1.0, D0);
        let b = RodGeom::new(0.0, 0.05, 0.0, 0.7, D0);
        let ct = hertz_contact(&a, &b, k(), D0);
        assert!(ct.torque_i.abs() < 1e-15 && ct.torque_j.abs() < 1e-15);
        assert!(ct.force[1] < 0.0 && ct.force[0].abs() < 1e-15);
    }

    #[test]
    fn tip_to_tip_collinear_pushes_along_axis() {
        // tips overlap by 0.03: a spans [-0.5,0.5], b spans [0.47, 1.47]
        let a = RodGeom::new(0.0, 0.0, 0.0, 1.0, D0);
        let b = RodGeom::new(0.97, 0.0, 0.0, 1.0, D0);
        let ct = hertz_contact(&a, &b, k(), D0);
        assert!((ct.overlap - 0.03).abs() < 1e-12);
        assert!((ct.force[0] + k() * 0.03f64.powf(1.5)).abs() < 1e-12);
        assert!(ct.force[1].abs() < 1e-15);
        assert!(ct.torque_i.abs() < 1e-15 && ct.torque_j.abs() < 1e-15);
    }

    #[test]
    fn crossed_rods_t_junction_torque() {
        // a horizontal; b vertical, its lower tip cap overlapping a at x = 0.3
        let a = RodGeom::new(0.0, 0.0, 0.0, 1.0, D0);
        let b = RodGeom::new(0.3, 0.5 + 0.08 - 0.05, std::f64::consts::FRAC_PI_2, 1.0, D0);
        // b backbone lower end at y = 0.53 − 0.45 = 0.08 → distance 0.08, h = 0.02
        let ct = hertz_contact(&a, &b, k(), D0);
        assert!((ct.overlap - 0.02).abs() < 1e-12, "{}", ct.overlap);
        let f = k() * 0.02f64.powf(1.5);
        assert!((ct.force[1] + f).abs() < 1e-12);
        // contact point x = 0.3 on a's side: torque on a = 0.3 · (−f)
        assert!((ct.torque_i + 0.3 * f).abs() < 1e-12);
        // on b the contact point is straight below its centre: force along the arm, no torque
        assert!(ct.torque_j.abs() < 1e-12);
    }

    #[test]
    fn crossing_backbones_stay_finite() {
        let a = RodGeom::new(0.0, 0.0, 0.0, 1.0, D0);
        let b = RodGeom::new(0.0, 0.0, 1.0, 1.0, D0);
        let ct = hertz_contact(&a, &b, k(), D0);
        assert!(ct.force[0].is_finite() && ct.force[1].is_finite());
        assert!((ct.overlap - D0).abs() < 1e-12);
    }

    #[test]
    fn newton_third_law_and_angular_momentum() {
        // Σ torques about the origin: r_i × F + τ_i + r_j × (−F) + τ_j = 0
        let a = RodGeom::new(0.1, -0.2, 0.4, 0.9, D0);
        let b = RodGeom::new(0.3, -0.15, 1.9, 0.8, D0);
        let ct = hertz_contact(&a, &b, k(), D0);
        assert!(ct.overlap > 0.0);
        let total = cross(a.center, ct.force) + ct.torque_i - cross(b.center, ct.force) + ct.torque_j;
        assert!(total.abs() < 1e-14, "{total}");
        // swapping the roles flips the force
        let ct2 = hertz_contact(&b, &a, k(), D0);
        assert!((ct2.force[0] + ct.force[0]).abs() < 1e-14);
        assert!((ct2.torque_i - ct.torque_j).abs() < 1e-14);
    }
}
