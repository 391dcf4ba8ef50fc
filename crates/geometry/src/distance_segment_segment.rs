//! Segment–segment queries in 2D: closest points (centre form, the engine's
//! contact geometry) and distance (endpoint form, the analysis' touching pairs).
//!
//! Behaviour of [`closest_points_segment_segment`]: segments are given by
//! centre, unit direction and half length (the rod backbone: half length =
//! max(l − d0, 0)/2). The result is the pair of closest points and their
//! separation. The algorithm is the clamped parametric one of Ericson,
//! *Real-Time Collision Detection* §5.1.9, written in centre/half-length form
//! so that zero-length backbones (disks) and parallel or collinear backbones
//! need no special geometry: the parallel case picks the midpoint of the
//! overlapping parameter interval, which makes the contact point (and
//! therefore the torque) symmetric for side-by-side rods.
//!
//! Behaviour of [`distance_segment_segment`]: segments are given by their
//! endpoints; 0 when they cross, otherwise the least endpoint-to-segment
//! distance. The two do not agree bit for bit (crate documentation).

use crate::{distance_point_segment, dot, sub, Vec2};

/// Closest points between two segments.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentClosest {
    /// Closest point on segment 1.
    pub p1: Vec2,
    /// Closest point on segment 2.
    pub p2: Vec2,
    /// Parameter along segment 1, in [−half1, half1].
    pub s: f64,
    /// Parameter along segment 2, in [−half2, half2].
    pub t: f64,
    /// Squared distance |p1 − p2|².
    pub dist2: f64,
}

#[inline]
fn clamp(v: f64, lo: f64, hi: f64) -> f64 {
    if v < lo {
        lo
    } else if v > hi {
        hi
    } else {
        v
    }
}

/// Closest points between segment 1 = {c1 + s·u1 : |s| ≤ h1} and
/// segment 2 = {c2 + t·u2 : |t| ≤ h2}; `u1`, `u2` must be unit vectors, `h1`, `h2 ≥ 0`.
///
/// Returns: the closest pair (for parallel segments with an overlapping
/// projection: the midpoint of the overlap interval on segment 1).
///
/// Example:
/// ```
/// use colony_geometry::closest_points_segment_segment;
/// // two parallel horizontal segments one unit apart
/// let c = closest_points_segment_segment([0.0, 0.0], [1.0, 0.0], 1.0, [0.5, 1.0], [1.0, 0.0], 1.0);
/// assert!((c.dist2 - 1.0).abs() < 1e-12);
/// assert!((c.p1[0] - 0.25).abs() < 1e-12); // middle of the shared interval [-0.5, 1]
/// ```
#[inline]
pub fn closest_points_segment_segment(c1: Vec2, u1: Vec2, h1: f64, c2: Vec2, u2: Vec2, h2: f64) -> SegmentClosest {
    // r = c1 − c2; minimise |r + s u1 − t u2|².
    let r = sub(c1, c2);
    let b = dot(u1, u2);
    let d = dot(u1, r);
    let e = dot(u2, r);
    let denom = 1.0 - b * b; // |u1 × u2|², ≥ 0
    let (s, t);
    if denom < 1e-12 || h1 == 0.0 || h2 == 0.0 {
        // Parallel (or a point): the objective is flat along the shared direction.
        // Project segment 2's extent onto segment 1's axis and take the middle of the
        // overlap of [−h1, h1] with it; if there is no overlap, the nearest end.
        if h1 == 0.0 {
            s = 0.0;
        } else {
            // segment 2 in segment-1 coordinates: centre −d, half extent |b|·h2
            let lo = -d - b.abs() * h2;
            let hi = -d + b.abs() * h2;
            let a0 = lo.max(-h1);
            let a1 = hi.min(h1);
            s = if a0 <= a1 { 0.5 * (a0 + a1) } else { clamp(-d, -h1, h1) };
        }
        // best t for that s, clamped
        t = clamp(e + b * s, -h2, h2);
        let s2 = if h1 == 0.0 { 0.0 } else { clamp(b * t - d, -h1, h1) };
        return finish(c1, u1, c2, u2, s2, t);
    }
    // General case: unconstrained minimiser, then clamp s, recompute t, clamp t, recompute s.
    let s0 = (b * e - d) / denom;
    let mut s1 = clamp(s0, -h1, h1);
    let mut t1 = e + b * s1;
    if t1 < -h2 {
        t1 = -h2;
        s1 = clamp(b * t1 - d, -h1, h1);
    } else if t1 > h2 {
        t1 = h2;
        s1 = clamp(b * t1 - d, -h1, h1);
    }
    s = s1;
    t = t1;
    finish(c1, u1, c2, u2, s, t)
}

#[inline]
fn finish(c1: Vec2, u1: Vec2, c2: Vec2, u2: Vec2, s: f64, t: f64) -> SegmentClosest {
    let p1 = [c1[0] + s * u1[0], c1[1] + s * u1[1]];
    let p2 = [c2[0] + t * u2[0], c2[1] + t * u2[1]];
    let dv = sub(p1, p2);
    SegmentClosest { p1, p2, s, t, dist2: dot(dv, dv) }
}

/// Shortest distance between segments [p0, p1] and [q0, q1] in the plane.
///
/// Exact: two segments that do not cross are closest at an endpoint of one of
/// them, so the answer is 0 when they properly intersect and otherwise the
/// minimum of the four endpoint-to-segment distances. Degenerate (zero-length)
/// segments are points and need no special case. Not bit-identical to
/// [`closest_points_segment_segment`] (see the crate documentation).
///
/// Example:
/// ```
/// use colony_geometry::distance_segment_segment;
/// // Parallel unit segments one apart.
/// let d = distance_segment_segment([0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]);
/// assert!((d - 1.0).abs() < 1e-12);
/// // Crossing segments.
/// assert_eq!(distance_segment_segment([-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]), 0.0);
/// ```
#[inline]
pub fn distance_segment_segment(p0: Vec2, p1: Vec2, q0: Vec2, q1: Vec2) -> f64 {
    if segments_cross(p0, p1, q0, q1) {
        return 0.0;
    }
    distance_point_segment(p0, q0, q1)
        .min(distance_point_segment(p1, q0, q1))
        .min(distance_point_segment(q0, p0, p1))
        .min(distance_point_segment(q1, p0, p1))
}

/// True when the segments cross at a single interior point (strict sign
/// changes); touching and collinear cases are left to the endpoint distances,
/// which then give 0 anyway.
#[inline]
fn segments_cross(p0: Vec2, p1: Vec2, q0: Vec2, q1: Vec2) -> bool {
    let orient = |a: Vec2, b: Vec2, c: Vec2| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let (d1, d2) = (orient(q0, q1, p0), orient(q0, q1, p1));
    let (d3, d4) = (orient(p0, p1, q0), orient(p0, p1, q1));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(c1: Vec2, u1: Vec2, h1: f64, c2: Vec2, u2: Vec2, h2: f64) -> f64 {
        let n = 400;
        let mut best = f64::INFINITY;
        // coarse grid, then a local refinement around the best pair
        let (mut bs, mut bt) = (0.0, 0.0);
        for i in 0..=n {
            let s = -h1 + 2.0 * h1 * i as f64 / n as f64;
            for j in 0..=n {
                let t = -h2 + 2.0 * h2 * j as f64 / n as f64;
                let dx = c1[0] + s * u1[0] - c2[0] - t * u2[0];
                let dy = c1[1] + s * u1[1] - c2[1] - t * u2[1];
                let d2 = dx * dx + dy * dy;
                if d2 < best {
                    best = d2;
                    bs = s;
                    bt = t;
                }
            }
        }
        let (ds, dt) = (2.0 * h1 / n as f64, 2.0 * h2 / n as f64);
        for i in -50..=50 {
            let s = clamp(bs + ds * i as f64 / 25.0, -h1, h1);
            for j in -50..=50 {
                let t = clamp(bt + dt * j as f64 / 25.0, -h2, h2);
                let dx = c1[0] + s * u1[0] - c2[0] - t * u2[0];
                let dy = c1[1] + s * u1[1] - c2[1] - t * u2[1];
                best = best.min(dx * dx + dy * dy);
            }
        }
        best.sqrt()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn matches_brute_force(x1 in -1.0..1.0f64, y1 in -1.0..1.0f64, a1 in 0.0..6.3f64, h1 in 0.0..0.6f64,
                               x2 in -1.0..1.0f64, y2 in -1.0..1.0f64, a2 in 0.0..6.3f64, h2 in 0.0..0.6f64,
                               parallel in proptest::bool::weighted(0.2)) {
            let a2 = if parallel { a1 + if x2 > 0.0 { 0.0 } else { std::f64::consts::PI } } else { a2 };
            let u1 = [a1.cos(), a1.sin()];
            let u2 = [a2.cos(), a2.sin()];
            let c = closest_points_segment_segment([x1, y1], u1, h1, [x2, y2], u2, h2);
            let want = brute([x1, y1], u1, h1, [x2, y2], u2, h2);
            let got = c.dist2.sqrt();
            // the returned points lie on their segments
            prop_assert!(c.s.abs() <= h1 + 1e-12 && c.t.abs() <= h2 + 1e-12);
            // brute force is an upper bound; the exact answer may be slightly lower
            prop_assert!(got <= want + 1e-9, "got {} brute {}", got, want);
            prop_assert!(got >= want - 2e-3 * (h1 + h2 + 1e-3), "got {} brute {}", got, want);
        }
    }

    #[test]
    fn crossing_segments_touch() {
        let c = closest_points_segment_segment([0.0, 0.0], [1.0, 0.0], 1.0, [0.0, 0.0], [0.0, 1.0], 1.0);
        assert!(c.dist2 < 1e-24);
    }

    #[test]
    fn collinear_tip_to_tip() {
        // [-1,1] and [1.5, 2.5] on the x axis: closest ends 0.5 apart
        let c = closest_points_segment_segment([0.0, 0.0], [1.0, 0.0], 1.0, [2.0, 0.0], [1.0, 0.0], 0.5);
        assert!((c.dist2.sqrt() - 0.5).abs() < 1e-12);
        assert_eq!(c.p1, [1.0, 0.0]);
        assert_eq!(c.p2, [1.5, 0.0]);
        // antiparallel direction vectors give the same geometry
        let c = closest_points_segment_segment([0.0, 0.0], [1.0, 0.0], 1.0, [2.0, 0.0], [-1.0, 0.0], 0.5);
        assert!((c.dist2.sqrt() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn zero_length_backbones_are_disks() {
        let c = closest_points_segment_segment([0.0, 0.0], [1.0, 0.0], 0.0, [3.0, 4.0], [0.0, 1.0], 0.0);
        assert!((c.dist2 - 25.0).abs() < 1e-12);
        let c = closest_points_segment_segment([0.0, 1.0], [1.0, 0.0], 0.0, [0.0, 0.0], [1.0, 0.0], 2.0);
        assert!((c.dist2 - 1.0).abs() < 1e-12);
        assert_eq!(c.p2, [0.0, 0.0]);
    }

    /// Minimum over a dense sampling of both segments (endpoint form): an upper
    /// bound on the true distance that converges to it from above as O(spacing).
    fn sampled(p0: Vec2, p1: Vec2, q0: Vec2, q1: Vec2, m: usize) -> f64 {
        let at = |a: Vec2, b: Vec2, t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        let mut best = f64::MAX;
        for i in 0..=m {
            let a = at(p0, p1, i as f64 / m as f64);
            for j in 0..=m {
                let b = at(q0, q1, j as f64 / m as f64);
                best = best.min(((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt());
            }
        }
        best
    }

    /// Endpoints of the centre-form segment (c, u, h).
    fn ends(c: Vec2, u: Vec2, h: f64) -> (Vec2, Vec2) {
        ([c[0] - h * u[0], c[1] - h * u[1]], [c[0] + h * u[0], c[1] + h * u[1]])
    }

    proptest! {
        #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::with_cases(200) })]
        #[test]
        fn distance_segment_segment_matches_sampling(c in prop::array::uniform8(-2.0f64..2.0), degenerate in 0usize..3) {
            let p0 = [c[0], c[1]];
            let mut p1 = [c[2], c[3]];
            let q0 = [c[4], c[5]];
            let mut q1 = [c[6], c[7]];
            if degenerate == 1 { p1 = p0; }
            if degenerate == 2 { q1 = q0; p1 = [p0[0] + 1e-9, p0[1]]; }
            let m = 400;
            let d = distance_segment_segment(p0, p1, q0, q1);
            let s = sampled(p0, p1, q0, q1, m);
            // Sampling overestimates by at most half the larger sample spacing on each segment.
            let lp = ((p1[0] - p0[0]).powi(2) + (p1[1] - p0[1]).powi(2)).sqrt();
            let lq = ((q1[0] - q0[0]).powi(2) + (q1[1] - q0[1]).powi(2)).sqrt();
            let slack = 0.5 * (lp + lq) / m as f64 + 1e-12;
            prop_assert!(d <= s + 1e-12, "exact {d} above sampled {s}");
            prop_assert!(s - d <= slack, "exact {d}, sampled {s}, slack {slack}");
            prop_assert!((distance_segment_segment(q1, q0, p0, p1) - d).abs() < 1e-12, "not symmetric");
        }

        /// Away from near-parallel pairs the two forms give the same distance up to rounding.
        #[test]
        fn endpoint_and_centre_forms_agree(x1 in -1.0..1.0f64, y1 in -1.0..1.0f64, a1 in 0.0..6.3f64, h1 in 0.0..0.6f64,
                                           x2 in -1.0..1.0f64, y2 in -1.0..1.0f64, a2 in 0.0..6.3f64, h2 in 0.0..0.6f64,
                                           parallel in proptest::bool::weighted(0.2)) {
            let a2 = if parallel { a1 + if x2 > 0.0 { 0.0 } else { std::f64::consts::PI } } else { a2 };
            let (u1, u2) = ([a1.cos(), a1.sin()], [a2.cos(), a2.sin()]);
            let centre = closest_points_segment_segment([x1, y1], u1, h1, [x2, y2], u2, h2).dist2.sqrt();
            let (e1, e2) = (ends([x1, y1], u1, h1), ends([x2, y2], u2, h2));
            let d = distance_segment_segment(e1.0, e1.1, e2.0, e2.1);
            let near_parallel = !parallel && (1.0 - dot(u1, u2).powi(2)) < 1e-10;
            prop_assume!(!near_parallel);
            prop_assert!((d - centre).abs() <= 1e-12, "endpoint form {} centre form {}", d, centre);
        }
    }

    /// The documented difference: for nearly parallel segments (|u1 × u2|² < 1e-12)
    /// the centre form takes the middle of the overlap, which is off the crossing
    /// point, while the endpoint form sees the crossing and returns 0.
    #[test]
    fn near_parallel_crossing() {
        let angle = 1e-7f64;
        let (c2, u2) = ([0.5, 0.0], [angle.cos(), angle.sin()]);
        let centre = closest_points_segment_segment([0.0, 0.0], [1.0, 0.0], 1.0, c2, u2, 1.0);
        let e2 = ends(c2, u2, 1.0);
        assert_eq!(distance_segment_segment([-1.0, 0.0], [1.0, 0.0], e2.0, e2.1), 0.0);
        // s = 0.25 (middle of the overlap [−0.5, 1]), t ≈ −0.25: |p1 − p2| ≈ 0.25·angle
        assert!((centre.s - 0.25).abs() < 1e-12);
        assert!((centre.dist2.sqrt() - 0.25 * angle).abs() < 1e-12 * angle);
    }
}
