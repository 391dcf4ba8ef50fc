//! Segment–circle queries in 2D (centre form of the segment, as the engine's rod backbones).
//!
//! Behaviour of [`closest_points_segment_circle`]: the gap between a segment and a circle
//! seen from outside, g = |p − o| − r with p the point of the segment closest to the centre o
//! (a point–segment query: the distance to a circle's surface is the distance to its centre
//! less r). Negative when p lies inside the disk. The outward normal n = (p − o)/|p − o| (+x
//! when p is the centre).
//!
//! Behaviour of [`farthest_points_segment_circle`]: the gaps of a segment seen from inside a
//! circle, g_e = r − |e − o| for its two end points e. |x − o| is convex along the segment,
//! so r − |x − o| is concave and its minima are at the ends: a straight segment inside a
//! circle comes closest to the circle at one end or both (two local minima, both reported;
//! one when the segment is a point). Negative when the end lies outside the circle.

use crate::{closest_point_on_segment, Vec2};

/// The point of a segment nearest to a circle's surface, seen from one side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentCircle {
    /// The point on the segment.
    pub p: Vec2,
    /// Its parameter along the segment, in [−h, h].
    pub t: f64,
    /// The unit normal of the circle at that point, pointing away from the circle's surface
    /// towards p (outward for the outside query, inward for the inside one).
    pub n: Vec2,
    /// Signed gap from p to the surface (negative: p is on the wrong side).
    pub gap: f64,
}

#[inline]
fn unit_or_x(d: Vec2) -> (Vec2, f64) {
    let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
    if len > 0.0 {
        ([d[0] / len, d[1] / len], len)
    } else {
        ([1.0, 0.0], 0.0)
    }
}

/// The point of the segment {c + t·u : |t| ≤ h} closest to the circle (centre `o`, radius
/// `r`) seen from outside, and its gap |p − o| − r.
///
/// Example:
/// ```
/// use colony_geometry::closest_points_segment_circle;
/// // a horizontal segment 2 above a unit circle: gap 1 at the middle
/// let s = closest_points_segment_circle([0.5, 2.0], [1.0, 0.0], 1.0, [0.0, 0.0], 1.0);
/// assert_eq!((s.p, s.t, s.n, s.gap), ([0.0, 2.0], -0.5, [0.0, 1.0], 1.0));
/// ```
#[inline]
pub fn closest_points_segment_circle(c: Vec2, u: Vec2, h: f64, o: Vec2, r: f64) -> SegmentCircle {
    let cp = closest_point_on_segment(o, c, u, h);
    let (n, len) = unit_or_x([cp.q[0] - o[0], cp.q[1] - o[1]]);
    SegmentCircle { p: cp.q, t: cp.t, n, gap: len - r }
}

/// The end points of the segment {c + t·u : |t| ≤ h} seen from inside the circle (centre `o`,
/// radius `r`), each with its gap r − |e − o| and the inward normal −(e − o)/|e − o|: the
/// end at t = −h first, then the one at t = +h; one entry when h = 0.
///
/// Example:
/// ```
/// use colony_geometry::farthest_points_segment_circle;
/// // a segment of half length 1 centred 2 to the right of the centre of a circle of radius 4
/// let (ends, n) = farthest_points_segment_circle([2.0, 0.0], [1.0, 0.0], 1.0, [0.0, 0.0], 4.0);
/// assert_eq!(n, 2);
/// assert_eq!((ends[0].gap, ends[1].gap), (3.0, 1.0));
/// assert_eq!(ends[1].n, [-1.0, 0.0]);
/// ```
#[inline]
pub fn farthest_points_segment_circle(c: Vec2, u: Vec2, h: f64, o: Vec2, r: f64) -> ([SegmentCircle; 2], usize) {
    let end = |t: f64| {
        let p = [c[0] + t * u[0], c[1] + t * u[1]];
        let (n, len) = unit_or_x([o[0] - p[0], o[1] - p[1]]);
        SegmentCircle { p, t, n, gap: r - len }
    };
    let a = end(-h);
    if h > 0.0 {
        ([a, end(h)], 2)
    } else {
        ([a, a], 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Brute force: the extremes of |x − o| over 20,001 sample points of the segment.
        #[test]
        fn matches_sampling(cx in -3.0..3.0f64, cy in -3.0..3.0f64, a in 0.0..6.3f64, h in 0.0..1.5f64, r in 0.1..2.0f64) {
            let (c, u, o) = ([cx, cy], [a.cos(), a.sin()], [0.2, -0.1]);
            let n = 20_000;
            let dist = |k: usize| {
                let t = -h + 2.0 * h * k as f64 / n as f64;
                ((c[0] + t * u[0] - o[0]).powi(2) + (c[1] + t * u[1] - o[1]).powi(2)).sqrt()
            };
            let (lo, hi) = (0..=n).map(dist).fold((f64::INFINITY, 0.0f64), |(l, m), d| (l.min(d), m.max(d)));
            let out = closest_points_segment_circle(c, u, h, o, r);
            prop_assert!(out.gap <= lo - r + 1e-12);
            prop_assert!(out.gap >= lo - r - 2.0 * h / n as f64 - 1e-12);
            // the normal points from the circle to p
            prop_assert!(((out.p[0] - o[0]) * out.n[0] + (out.p[1] - o[1]) * out.n[1] - (out.gap + r)).abs() < 1e-12);
            let (ends, m) = farthest_points_segment_circle(c, u, h, o, r);
            let least = ends[..m].iter().map(|e| e.gap).fold(f64::INFINITY, f64::min);
            prop_assert!((least - (r - hi)).abs() < 1e-12, "{} vs {}", least, r - hi);
        }
    }
}
