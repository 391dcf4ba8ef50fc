//! Segment–line queries in 2D: the patch of an infinite line that a segment can reach.
//!
//! Behaviour of [`line_patch`]: for the segment {c + t·u : |t| ≤ h} and the line through `p`
//! along the unit direction `d`, the piece of the line {m + s·d : |s| ≤ w} centred at the foot
//! m of c on the line with half length w = h + `margin`. Every point of the segment projects
//! onto the line within h of m, so for margin > 0 the closest points between the segment and
//! this piece are those between the segment and the whole line: the engine evaluates a rod
//! against an infinite wall as against this finite one (a segment–segment query near the rod,
//! free of the rounding of a segment 10⁶ long).
//!
//! Behaviour of [`distance_segment_line`]: min over the segment of the distance to the line:
//! 0 when the end points lie on opposite sides (or on it), else the smaller |n·(e − p)|.

use crate::{cross, dot, sub, Vec2};

/// The piece of the line through `p` along unit `d` that the segment (c, u, h) can reach:
/// (centre, half length), as a segment along `d` in centre form.
///
/// Example:
/// ```
/// use colony_geometry::line_patch;
/// let (m, w) = line_patch([3.0, 2.0], [0.0, 1.0], 0.5, [0.0, 0.0], [1.0, 0.0], 0.1);
/// assert_eq!((m, w), ([3.0, 0.0], 0.6));
/// ```
#[inline]
pub fn line_patch(c: Vec2, _u: Vec2, h: f64, p: Vec2, d: Vec2, margin: f64) -> (Vec2, f64) {
    let s = dot(d, sub(c, p));
    ([p[0] + s * d[0], p[1] + s * d[1]], h + margin)
}

/// Distance from the segment (c, u, h) to the line through `p` along unit `d`.
///
/// Example:
/// ```
/// use colony_geometry::distance_segment_line;
/// assert_eq!(distance_segment_line([0.0, 2.0], [0.0, 1.0], 0.5, [0.0, 0.0], [1.0, 0.0]), 1.5);
/// assert_eq!(distance_segment_line([0.0, 0.2], [0.0, 1.0], 0.5, [0.0, 0.0], [1.0, 0.0]), 0.0);
/// ```
#[inline]
pub fn distance_segment_line(c: Vec2, u: Vec2, h: f64, p: Vec2, d: Vec2) -> f64 {
    let side = |t: f64| cross(d, sub([c[0] + t * u[0], c[1] + t * u[1]], p));
    let (a, b) = (side(-h), side(h));
    if a * b <= 0.0 {
        0.0
    } else {
        a.abs().min(b.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closest_points_segment_segment;
    use proptest::prelude::*;

    proptest! {
        /// The patch gives the line's distance (the analytic one), and the distance is the
        /// minimum over sample points.
        #[test]
        fn patch_holds_the_closest_points(cx in -3.0..3.0f64, cy in -3.0..3.0f64, a in 0.0..6.3f64, h in 0.0..1.5f64, b in 0.0..6.3f64) {
            let (c, u, p, d) = ([cx, cy], [a.cos(), a.sin()], [0.3, -0.4], [b.cos(), b.sin()]);
            let want = distance_segment_line(c, u, h, p, d);
            let (m, w) = line_patch(c, u, h, p, d, 0.1);
            let got = closest_points_segment_segment(c, u, h, m, d, w).dist2.sqrt();
            prop_assert!((got - want).abs() < 1e-9, "{} vs {}", got, want);
            let n = 20_000;
            let least = (0..=n).map(|k| {
                let t = -h + 2.0 * h * k as f64 / n as f64;
                cross(d, sub([c[0] + t * u[0], c[1] + t * u[1]], p)).abs()
            }).fold(f64::INFINITY, f64::min);
            prop_assert!(want <= least + 1e-12 && want >= least - 2.0 * h / n as f64 - 1e-12);
        }
    }
}
