//! Point–segment queries in 2D.
//!
//! Behaviour: [`closest_point_on_segment`] takes the segment in centre form
//! {c + t·u : |t| ≤ h} (centre, unit direction, half length, as for rod
//! backbones in the engine); the closest point has t = clamp(u·(p − c), −h, h).
//! [`distance_point_segment`] takes it in endpoint form [a, b] (as the analysis
//! stores backbones) and returns the distance only.

use crate::{dot, sub, Vec2};

/// Closest point of a segment to a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSegmentClosest {
    /// The closest point on the segment.
    pub q: Vec2,
    /// Its parameter along the segment, in [−h, h].
    pub t: f64,
    /// Squared distance |p − q|².
    pub dist2: f64,
}

/// Closest point to `p` on the segment {c + t·u : |t| ≤ h}; `u` a unit vector, `h ≥ 0`.
///
/// Example:
/// ```
/// use colony_geometry::closest_point_on_segment;
/// let c = closest_point_on_segment([2.0, 1.0], [0.0, 0.0], [1.0, 0.0], 1.0);
/// assert_eq!(c.q, [1.0, 0.0]); // beyond the end: the end itself
/// assert!((c.dist2 - 2.0).abs() < 1e-12);
/// ```
#[inline]
pub fn closest_point_on_segment(p: Vec2, c: Vec2, u: Vec2, h: f64) -> PointSegmentClosest {
    let t = dot(u, sub(p, c)).clamp(-h, h);
    let q = [c[0] + t * u[0], c[1] + t * u[1]];
    let d = sub(p, q);
    PointSegmentClosest { q, t, dist2: dot(d, d) }
}

/// Distance from point `p` to the segment [a, b] (a point when `a == b`).
///
/// Example:
/// ```
/// use colony_geometry::distance_point_segment;
/// assert_eq!(distance_point_segment([0.5, 2.0], [0.0, 0.0], [1.0, 0.0]), 2.0);
/// assert_eq!(distance_point_segment([4.0, 4.0], [1.0, 0.0], [1.0, 0.0]), 5.0); // a point
/// ```
#[inline]
pub fn distance_point_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    ((p[0] - a[0] - t * dx).powi(2) + (p[1] - a[1] - t * dy).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Brute force: the minimum over 20,001 sample points of the segment.
        #[test]
        fn matches_sampling(px in -2.0..2.0f64, py in -2.0..2.0f64, a in 0.0..6.3f64, h in 0.0..1.0f64) {
            let u = [a.cos(), a.sin()];
            let got = closest_point_on_segment([px, py], [0.1, -0.2], u, h);
            let n = 20_000;
            let best = (0..=n).map(|k| {
                let t = -h + 2.0 * h * k as f64 / n as f64;
                (px - 0.1 - t * u[0]).powi(2) + (py + 0.2 - t * u[1]).powi(2)
            }).fold(f64::INFINITY, f64::min);
            prop_assert!(got.dist2 <= best + 1e-12);
            prop_assert!(got.dist2.sqrt() >= best.sqrt() - 2.0 * h / n as f64 - 1e-12);
            prop_assert!(got.t.abs() <= h);
        }

        /// The endpoint form gives the same distance as the centre form.
        #[test]
        fn endpoint_form_agrees(px in -2.0..2.0f64, py in -2.0..2.0f64, a in 0.0..6.3f64, h in 0.0..1.0f64) {
            let (c, u) = ([0.1, -0.2], [a.cos(), a.sin()]);
            let centre = closest_point_on_segment([px, py], c, u, h).dist2.sqrt();
            let ends = ([c[0] - h * u[0], c[1] - h * u[1]], [c[0] + h * u[0], c[1] + h * u[1]]);
            let d = distance_point_segment([px, py], ends.0, ends.1);
            prop_assert!((d - centre).abs() <= 1e-12, "endpoint form {} centre form {}", d, centre);
        }
    }
}
