//! The contacts of a rod whose backbone has passed a wall's surface: the signed distance.
//!
//! An unsigned wall distance is a barrier of finite height: the overlap d0/2 − δ peaks at
//! d0/2 when the backbone reaches the wall and falls again beyond it, where the force pushes the
//! rod on through (docs/MODEL.md, "Walls and obstacles", the tunnelling found in a channel). A
//! line and a polygon have a side, so their distance can be signed: a backbone that has crossed
//! a line, or reached into a polygon, overlaps by d0/2 + its depth past the surface, more than
//! d0/2 (so more than the default `max_overlap`), and is pushed back the way it came. Such a
//! state is a failure state (the implicit predictor puts the cell back, the failure check names
//! it); what the signed law guarantees is that the energy keeps rising along the way through, so
//! no step is drawn across. Outside these states nothing here is evaluated and the law is the
//! unsigned one bit for bit.

use super::WallTerm;
use colony_geometry::{closest_point_on_segment, cross, dot, sub, Vec2};

/// The rod's backbone {c + t·u : |t| ≤ h} and its end points.
#[derive(Clone, Copy)]
pub(super) struct Backbone {
    pub c: Vec2,
    pub u: Vec2,
    pub h: f64,
}

impl Backbone {
    fn at(&self, t: f64) -> Vec2 {
        [self.c[0] + t * self.u[0], self.c[1] + t * self.u[1]]
    }
}

/// A crossed line: the line through `p` whose allowed side is along the unit normal `n`. When a
/// backbone end lies on or behind the line (signed distance s ≤ 0), the deepest end is a point contact
/// at overlap d0/2 − s pushing along n; returns whether it was.
pub(super) fn line(b: Backbone, p: Vec2, n: Vec2, half: f64, f0_sqrt_d0: f64, wall: u32, out: &mut WallTerm) -> bool {
    let s = |t: f64| dot(n, sub(b.at(t), p));
    let (sa, sb) = (s(-b.h), s(b.h));
    let (depth, t) = if sb < sa { (sb, b.h) } else { (sa, -b.h) };
    // at s = 0 the backbone touches the line and the unsigned normal is undefined: signed already
    if depth > 0.0 {
        return false;
    }
    out.add_point(half - depth, [n[0], n[1], t * cross(b.u, n)], f0_sqrt_d0, wall);
    true
}

/// A polygon entered: each backbone end inside it is a point contact at overlap d0/2 + its
/// distance to the boundary, pushing it towards the nearest boundary point. A backbone that cuts
/// through with both ends outside splits the polygon's vertices by its line; the side whose
/// farthest vertex is nearer is the way out, and that vertex a point contact at overlap
/// d0/2 + its distance from the line, pushing along the backbone's normal towards it (for a
/// corner cut off, the corner). Returns whether anything was added (then the polygon's ordinary
/// edge and vertex contacts, degenerate at a crossing, are skipped).
pub(super) fn polygon(b: Backbone, poly: &super::Poly, half: f64, f0_sqrt_d0: f64, out: &mut WallTerm) -> bool {
    let mut added = false;
    for t in [-b.h, b.h] {
        let e = b.at(t);
        if !super::inside_polygon(e, &poly.points) {
            continue;
        }
        let (mut best, mut q) = (f64::INFINITY, e);
        for &(c, u, h) in &poly.edges {
            let cp = closest_point_on_segment(e, c, u, h);
            if cp.dist2 < best {
                (best, q) = (cp.dist2, cp.q);
            }
        }
        let depth = best.sqrt();
        if depth > 0.0 {
            let n = [(q[0] - e[0]) / depth, (q[1] - e[1]) / depth];
            out.add_point(half + depth, [n[0], n[1], t * cross(b.u, n)], f0_sqrt_d0, poly.wall);
            added = true;
        }
        if b.h == 0.0 {
            break;
        }
    }
    if added || !poly.edges.iter().any(|&(c, u, h)| colony_geometry::segments_cross(b.c, b.u, b.h, c, u, h)) {
        return added;
    }
    // the farthest vertex on each side of the backbone's line (left: cross(u, v − c) > 0)
    let (mut left, mut right) = ((0.0, b.c), (0.0, b.c));
    for &v in &poly.points {
        let d = cross(b.u, sub(v, b.c));
        if d > left.0 {
            left = (d, v);
        } else if -d > right.0 {
            right = (-d, v);
        }
    }
    let normal_left = [-b.u[1], b.u[0]];
    let (depth, v, m) = if right.0 == 0.0 || (left.0 > 0.0 && left.0 <= right.0) {
        (left.0, left.1, normal_left)
    } else {
        (right.0, right.1, [-normal_left[0], -normal_left[1]])
    };
    let t = dot(b.u, sub(v, b.c)).clamp(-b.h, b.h);
    out.add_point(half + depth, [m[0], m[1], t * cross(b.u, m)], f0_sqrt_d0, poly.wall);
    true
}
