//! `colony-geometry`: geometric queries between rod backbones (2D segments) and
//! points, shared by the engine (`colony-sim`) and the analysis
//! (`colony-analysis`). Plain `std`, no dependencies; one file per query and
//! shape pair (parry's layout), this list the whole public API.
//!
//! # Segment forms
//!
//! - **Centre form** `(c, u, h)`: the segment {c + t·u : |t| ≤ h}, `u` a unit
//!   vector, `h ≥ 0` the half length. A rod backbone of length l and diameter
//!   d0 is (centre, axis, max(l − d0, 0)/2). The engine's form.
//! - **Endpoint form** `(a, b)`: the segment [a, b] = {a + t·(b − a) : 0 ≤ t ≤ 1};
//!   a = b is a point. The analysis' form.
//!
//! # Queries
//!
//! - [`closest_points_segment_segment`]`(c1, u1, h1, c2, u2, h2)` (file
//!   `distance_segment_segment.rs`), centre form: parameters s, t with |s| ≤ h1,
//!   |t| ≤ h2 minimising |c1 + s·u1 − (c2 + t·u2)|², the two points and that
//!   squared distance ([`SegmentClosest`]). Clamped parametric minimisation
//!   (Ericson, *Real-Time Collision Detection* §5.1.9). Segments with
//!   |u1 × u2|² < 1e-12, or a zero half length, are treated as parallel: s is
//!   the middle of the overlap of [−h1, h1] with segment 2's projection (the
//!   nearest end without overlap), which keeps side-by-side contacts symmetric.
//! - [`distance_segment_segment`]`(p0, p1, q0, q1)` (file
//!   `distance_segment_segment.rs`), endpoint form: min |p − q| over p ∈ [p0, p1],
//!   q ∈ [q0, q1]; exactly 0 when the segments cross at an interior point
//!   (strict orientation sign changes), otherwise the least of the four
//!   endpoint-to-segment distances ([`distance_point_segment`]).
//! - [`closest_point_on_segment`]`(p, c, u, h)` (file `distance_point_segment.rs`),
//!   centre form: t = clamp(u·(p − c), −h, h), the point c + t·u and its
//!   squared distance to p ([`PointSegmentClosest`]).
//! - [`distance_point_segment`]`(p, a, b)` (file `distance_point_segment.rs`),
//!   endpoint form: |p − (a + t·(b − a))| with t = clamp((p − a)·(b − a)/|b − a|², 0, 1),
//!   t = 0 when a = b.
//! - [`closest_points_segment_circle`]`(c, u, h, o, r)` (file `distance_segment_circle.rs`),
//!   centre form: the segment point nearest the circle from outside (the point–segment query
//!   of the centre o) and its gap |p − o| − r ([`SegmentCircle`]).
//! - [`farthest_points_segment_circle`]`(c, u, h, o, r)` (same file): seen from inside, the
//!   segment's two ends (the minima of the concave gap r − |x − o|), each with its gap.
//! - [`line_patch`]`(c, u, h, p, d, margin)` (file `distance_segment_line.rs`): the finite
//!   piece of the line through p along d that holds the closest points to the segment.
//! - [`distance_segment_line`]`(c, u, h, p, d)` (same file): the segment's distance to a line.
//! - [`dot`], [`sub`], [`cross`] (z component of a × b) on [`Vec2`].
//!
//! # The two segment–segment distances are not interchangeable
//!
//! Both give the exact distance in exact arithmetic, and the engine and the
//! analysis each keep the one they were validated (and their outputs pinned)
//! with. In floating point they differ: on random segments about a third of
//! the results differ in the last bits (|Δ| ≲ 4e-15 for lengths ~1); crossing
//! segments come out as exactly 0 from [`distance_segment_segment`] but often
//! as a tiny positive number (≲ 1e-14) from [`closest_points_segment_segment`];
//! and nearly parallel segments (angle below ~1e-6 rad, where the centre form
//! takes its parallel branch) can come out longer from the centre form by up
//! to about h·angle, since the middle of the overlap is not the exact
//! minimiser there (test `near_parallel_crossing` in
//! `distance_segment_segment.rs`).

mod distance_point_segment;
mod distance_segment_circle;
mod distance_segment_line;
mod distance_segment_segment;
mod intersection_segment_segment;

pub use distance_point_segment::{closest_point_on_segment, distance_point_segment, PointSegmentClosest};
pub use distance_segment_circle::{closest_points_segment_circle, farthest_points_segment_circle, SegmentCircle};
pub use distance_segment_line::{distance_segment_line, line_patch};
pub use distance_segment_segment::{closest_points_segment_segment, distance_segment_segment, SegmentClosest};
pub use intersection_segment_segment::segments_cross;

/// A 2D vector as a plain pair; the hot loops stay free of abstractions.
pub type Vec2 = [f64; 2];

/// a · b.
#[inline]
pub fn dot(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// a − b.
#[inline]
pub fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// z component of the 2D cross product a × b.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
