//! Closest point on a 2D segment to a point.
//!
//! Behaviour: the segment is {c + t·u : |t| ≤ h} (centre, unit direction, half
//! length, as for rod backbones); the closest point has t = clamp(u·(p − c), −h, h).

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
    }
}
