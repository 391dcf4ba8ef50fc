//! Geometric queries between rod backbones (2D segments).

pub mod distance_point_segment;
pub mod distance_segment_segment;

pub use distance_point_segment::{closest_point_on_segment, PointSegmentClosest};
pub use distance_segment_segment::{closest_points_segment_segment, SegmentClosest};

/// A 2D vector as a plain pair; the hot loops stay free of abstractions.
pub type Vec2 = [f64; 2];

#[inline]
pub fn dot(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

#[inline]
pub fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// z component of the 2D cross product a × b.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
