//! Whether two segments cross: the test the walls use to tell a rod that cuts through a polygon.
//!
//! Behaviour: segments in centre form {c + t·u : |t| ≤ h}; they cross when each one's end points
//! lie strictly on opposite sides of the other's line (orientation signs). Touching at an end
//! point or lying on one line is not a crossing: a rod touching an edge is an ordinary contact.

use crate::{cross, sub, Vec2};

/// Whether the segments (c1, u1, h1) and (c2, u2, h2) cross at a point inside both.
///
/// Example:
/// ```
/// use colony_geometry::segments_cross;
/// // the two diagonals of the unit square cross; a segment that stops short does not
/// let d = std::f64::consts::FRAC_1_SQRT_2;
/// assert!(segments_cross([0.5, 0.5], [d, d], 0.7, [0.5, 0.5], [d, -d], 0.7));
/// assert!(!segments_cross([0.0, 0.0], [1.0, 0.0], 1.0, [3.0, 0.5], [0.0, 1.0], 1.0));
/// ```
#[inline]
pub fn segments_cross(c1: Vec2, u1: Vec2, h1: f64, c2: Vec2, u2: Vec2, h2: f64) -> bool {
    let end = |c: Vec2, u: Vec2, t: f64| [c[0] + t * u[0], c[1] + t * u[1]];
    let (a1, b1, a2, b2) = (end(c1, u1, -h1), end(c1, u1, h1), end(c2, u2, -h2), end(c2, u2, h2));
    let side = |a: Vec2, b: Vec2, p: Vec2| cross(sub(b, a), sub(p, a));
    side(a1, b1, a2) * side(a1, b1, b2) < 0.0 && side(a2, b2, a1) * side(a2, b2, b1) < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closest_points_segment_segment;
    use proptest::prelude::*;

    proptest! {
        /// Against the distance query: crossing segments are at distance 0, and segments at a
        /// positive distance do not cross; a crossing found is confirmed by a sampled sign change.
        #[test]
        fn agrees_with_the_distance_and_a_sampled_sign_change(
            x in -1.0..1.0f64, y in -1.0..1.0f64, a in 0.0..6.3f64, h1 in 0.01..1.0f64, b in 0.0..6.3f64, h2 in 0.01..1.0f64
        ) {
            let (c1, u1, c2, u2) = ([0.0, 0.0], [a.cos(), a.sin()], [x, y], [b.cos(), b.sin()]);
            let crossed = segments_cross(c1, u1, h1, c2, u2, h2);
            prop_assert_eq!(crossed, segments_cross(c2, u2, h2, c1, u1, h1));
            let d2 = closest_points_segment_segment(c1, u1, h1, c2, u2, h2).dist2;
            if d2 > 1e-18 {
                prop_assert!(!crossed);
            }
            if crossed {
                // segment 1's points change side of segment 2's line along it
                let s = |t: f64| cross(u2, sub([c1[0] + t * u1[0], c1[1] + t * u1[1]], c2));
                prop_assert!(s(-h1) * s(h1) < 0.0);
            }
        }
    }

    #[test]
    fn touching_at_an_end_or_collinear_is_no_crossing() {
        // a T: one segment's end on the other
        assert!(!segments_cross([0.0, 0.0], [1.0, 0.0], 1.0, [0.0, 1.0], [0.0, 1.0], 1.0));
        // collinear and overlapping
        assert!(!segments_cross([0.0, 0.0], [1.0, 0.0], 1.0, [0.5, 0.0], [1.0, 0.0], 1.0));
        // a plain X
        assert!(segments_cross([0.0, 0.0], [1.0, 0.0], 1.0, [0.2, 0.0], [0.0, 1.0], 0.5));
    }
}
