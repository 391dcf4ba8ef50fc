//! Walls and obstacles: immovable bodies that the rods touch with the cell–cell Hertz law.
//!
//! A wall ([`Wall`], the `[[walls]]` table of the config) is a segment, an infinite line, a
//! circle (an obstacle the cells stay out of, or with `inside = true` a confinement they stay
//! in) or a closed polygon (cells outside). Walls have zero thickness; a rod of diameter d0
//! with backbone distance δ from a wall's surface overlaps it by
//!
//! h = d0/2 − δ,
//!
//! and feels the force of two cells at the same overlap, F = F0·√d0·h^{3/2}, with the energy
//! (2/5)·F0·√d0·h^{5/2} (docs/MODEL.md, "Walls and obstacles", says why this effective radius).
//! Straight walls (segments, lines, polygon edges) are evaluated as the cell–cell law of
//! [`crate::contact_smoothed`] against a rod of diameter 0 lying on the wall, with the rod's
//! part of the pair's force and Gauss–Newton block (so near parallel alignment the torque is
//! blended with a line contact exactly as between two cells); curved walls touch a straight
//! rod at isolated points (one for an obstacle, one at each end for a confinement), each a
//! point Hertz contact.
//!
//! Lines and polygons have a side: a backbone on or past a line, or reaching into a polygon, is
//! given the signed overlap d0/2 + its depth (`crossed`), so the barrier has no top to tunnel over.
//!
//! Every contact is a one-body term: its force and torque go on the cell, its Gauss–Newton
//! block on the cell's diagonal block of the implicit solver's Newton matrix. Walls are few,
//! so they are not in the neighbour list: each cell checks every wall primitive, skipping
//! those whose bounding box is farther than the rod's reach (cost O(N·W) per evaluation for W
//! primitives, a box test each; docs/MODEL.md).

mod config;
mod crossed;
pub use config::{from_toml, geometry_json, validate, WallError};

use crate::contact::{ContactLaw, RodGeom};
use crate::contact_smoothed::{smoothed_contact, PairContact};
use colony_geometry::{
    closest_points_segment_circle, closest_points_segment_segment, cross, dot, farthest_points_segment_circle,
    line_patch, sub, Vec2,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// One wall as the config gives it (coordinates in l0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Wall {
    /// The segment from `a` to `b`; rods may touch it from either side and at its ends.
    Segment { a: Vec2, b: Vec2 },
    /// The infinite line through `point` along `direction`; rods stay on the side they start on.
    Line { point: Vec2, direction: Vec2 },
    /// The circle of `radius` about `center`: cells stay outside (an obstacle) or, with
    /// `inside`, inside (a confinement).
    Circle { center: Vec2, radius: f64, inside: bool },
    /// The closed polygon through `points` (≥ 3, either orientation); cells stay outside.
    Polygon { points: Vec<Vec2> },
}

/// The pieces a wall is evaluated as.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    /// A segment in centre form, touched anywhere (its ends included).
    Segment { c: Vec2, u: Vec2, h: f64 },
    /// An infinite line through p along unit d; the rods' side is along the unit normal n.
    Line { p: Vec2, d: Vec2, n: Vec2 },
    /// A disk the rods stay out of.
    Disk { o: Vec2, r: f64 },
    /// A disk the rods stay in.
    Ring { o: Vec2, r: f64 },
    /// A polygon edge: touched only where its closest point is inside the edge (the ends
    /// are the vertices' contacts, or, at a reflex vertex, the neighbouring edge's).
    Edge { c: Vec2, u: Vec2, h: f64 },
    /// A convex polygon vertex: touched when the direction to the rod lies in its outward
    /// normal cone, {n : n·e_in ≥ 0, n·e_out ≤ 0}.
    Vertex { o: Vec2, e_in: Vec2, e_out: Vec2 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Piece {
    shape: Shape,
    /// index of the wall in the config
    wall: u32,
    /// bounding box [x_min, y_min, x_max, y_max] (infinite for lines and rings)
    bbox: [f64; 4],
}

/// A polygon as a whole, for the rods that have reached into it (`crossed::polygon`).
#[derive(Clone, Debug, PartialEq)]
struct Poly {
    wall: u32,
    points: Vec<Vec2>,
    /// edges in centre form (c, u, h)
    edges: Vec<(Vec2, Vec2, f64)>,
    bbox: [f64; 4],
}

/// The walls of a run, as the pieces every cell is checked against.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WallSet {
    pieces: Vec<Piece>,
    polygons: Vec<Poly>,
}

/// A shared, immutable wall set (the force evaluations hold one each).
pub type Walls = Arc<WallSet>;

/// Everything the walls do to one cell at one configuration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallTerm {
    /// generalised force −∂U/∂q on the cell: (F_x, F_y, τ)
    pub f: [f64; 3],
    /// Σ of the wall contacts' energies
    pub energy: f64,
    /// Σ of their force magnitudes (the closest-point forces, as for a pair)
    pub force: f64,
    /// number of touching contacts
    pub contacts: u32,
    /// the deepest overlap h (0 when nothing touches) and the wall it is with
    pub overlap: f64,
    pub wall: u32,
    /// Σ of the point stiffnesses (the explicit stability bound)
    pub stiffness: f64,
    /// Gauss–Newton block Σ k g gᵀ, packed symmetric [00, 01, 02, 11, 12, 22]
    pub block: [f64; 6],
}

impl WallTerm {
    fn add_pair(&mut self, pc: &PairContact, wall: u32) {
        if pc.overlap <= 0.0 {
            return;
        }
        for k in 0..3 {
            self.f[k] += pc.f[k];
        }
        self.energy += pc.energy;
        self.force += (pc.f[0] * pc.f[0] + pc.f[1] * pc.f[1]).sqrt();
        self.stiffness += pc.stiffness;
        for t in &pc.terms[..pc.n_terms] {
            self.add_block(&[t.g[0], t.g[1], t.g[2]], t.k);
        }
        self.touch(pc.overlap, wall);
    }

    /// A point contact at overlap h > 0 with g = −∇h = (n, t·(u × n)).
    fn add_point(&mut self, h: f64, g: [f64; 3], f0_sqrt_d0: f64, wall: u32) {
        let s = h.sqrt();
        let f = f0_sqrt_d0 * h * s;
        let k = 1.5 * f0_sqrt_d0 * s;
        for q in 0..3 {
            self.f[q] += f * g[q];
        }
        self.energy += 0.4 * f * h;
        self.force += f;
        self.stiffness += k;
        self.add_block(&g, k);
        self.touch(h, wall);
    }

    fn add_block(&mut self, g: &[f64; 3], k: f64) {
        let b = &mut self.block;
        b[0] += k * g[0] * g[0];
        b[1] += k * g[0] * g[1];
        b[2] += k * g[0] * g[2];
        b[3] += k * g[1] * g[1];
        b[4] += k * g[1] * g[2];
        b[5] += k * g[2] * g[2];
    }

    fn touch(&mut self, h: f64, wall: u32) {
        if self.contacts == 0 || h > self.overlap {
            self.overlap = h;
            self.wall = wall;
        }
        self.contacts += 1;
    }

    /// Whether any wall touches the cell.
    pub fn touching(&self) -> bool {
        self.contacts > 0
    }
}

fn bbox_of(points: &[Vec2], pad: f64) -> [f64; 4] {
    let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
    for p in points {
        b = [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])];
    }
    [b[0] - pad, b[1] - pad, b[2] + pad, b[3] + pad]
}

const EVERYWHERE: [f64; 4] = [f64::NEG_INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::INFINITY];

fn centre_form(a: Vec2, b: Vec2) -> (Vec2, Vec2, f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = (dx * dx + dy * dy).sqrt();
    ([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])], [dx / len, dy / len], 0.5 * len)
}

impl WallSet {
    /// The pieces of validated walls ([`validate`]), each line's side to its left (the side
    /// `direction` turned by +90°).
    pub fn new(walls: &[Wall]) -> WallSet {
        WallSet::facing(walls, &[])
    }

    /// The pieces of validated walls, each line's side the one where most of `centres` (the
    /// cells' centres) lie, its left on a tie. A run's cells start on one side of each line
    /// ([`WallSet::split_by_a_line`] is checked on the founders) and cannot cross it, so the side found from
    /// the cells at a resume is the founders' side.
    pub fn facing(walls: &[Wall], centres: &[Vec2]) -> WallSet {
        let mut pieces = Vec::new();
        let mut polygons = Vec::new();
        for (k, w) in walls.iter().enumerate() {
            let wall = k as u32;
            match w {
                Wall::Segment { a, b } => {
                    let (c, u, h) = centre_form(*a, *b);
                    pieces.push(Piece { shape: Shape::Segment { c, u, h }, wall, bbox: bbox_of(&[*a, *b], 0.0) });
                }
                Wall::Line { point, direction } => {
                    let len = (direction[0] * direction[0] + direction[1] * direction[1]).sqrt();
                    let d = [direction[0] / len, direction[1] / len];
                    let left = centres.iter().filter(|&&x| cross(d, sub(x, *point)) > 0.0).count();
                    let right = centres.iter().filter(|&&x| cross(d, sub(x, *point)) < 0.0).count();
                    let n = if left >= right { [-d[1], d[0]] } else { [d[1], -d[0]] };
                    pieces.push(Piece { shape: Shape::Line { p: *point, d, n }, wall, bbox: EVERYWHERE });
                }
                Wall::Circle { center, radius, inside: false } => pieces.push(Piece {
                    shape: Shape::Disk { o: *center, r: *radius },
                    wall,
                    bbox: bbox_of(&[*center], *radius),
                }),
                Wall::Circle { center, radius, inside: true } => {
                    pieces.push(Piece { shape: Shape::Ring { o: *center, r: *radius }, wall, bbox: EVERYWHERE })
                }
                Wall::Polygon { points } => {
                    let n = points.len();
                    let area2: f64 = (0..n).map(|i| cross(points[i], points[(i + 1) % n])).sum();
                    let mut poly = Poly { wall, points: points.clone(), edges: vec![], bbox: bbox_of(points, 0.0) };
                    for i in 0..n {
                        let (a, b) = (points[i], points[(i + 1) % n]);
                        let (c, u, h) = centre_form(a, b);
                        poly.edges.push((c, u, h));
                        pieces.push(Piece { shape: Shape::Edge { c, u, h }, wall, bbox: bbox_of(&[a, b], 0.0) });
                    }
                    for i in 0..n {
                        let (prev, v, next) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
                        let e_in = [v[0] - prev[0], v[1] - prev[1]];
                        let e_out = [next[0] - v[0], next[1] - v[1]];
                        // convex seen from outside: the turn has the polygon's orientation
                        if cross(e_in, e_out) * area2 > 0.0 {
                            pieces.push(Piece {
                                shape: Shape::Vertex { o: v, e_in, e_out },
                                wall,
                                bbox: bbox_of(&[v], 0.0),
                            });
                        }
                    }
                    polygons.push(poly);
                }
            }
        }
        WallSet { pieces, polygons }
    }

    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    /// The walls' term on one rod (pieces in config order, so the sums have a fixed order).
    pub fn cell_term(&self, g: &RodGeom, law: ContactLaw) -> WallTerm {
        let mut out = WallTerm::default();
        let half = 0.5 * law.d0;
        let reach = g.half_backbone + half;
        let rb = [g.center[0] - reach, g.center[1] - reach, g.center[0] + reach, g.center[1] + reach];
        let apart = |b: &[f64; 4]| b[0] > rb[2] || b[2] < rb[0] || b[1] > rb[3] || b[3] < rb[1];
        let backbone = crossed::Backbone { c: g.center, u: g.axis, h: g.half_backbone };
        // polygons the backbone reaches into (rare: a failure state; no allocation otherwise)
        let mut entered: Vec<u32> = Vec::new();
        for poly in &self.polygons {
            if !apart(&poly.bbox) && crossed::polygon(backbone, poly, half, law.f0_sqrt_d0, &mut out) {
                entered.push(poly.wall);
            }
        }
        for p in &self.pieces {
            if apart(&p.bbox) || (!entered.is_empty() && entered.contains(&p.wall)) {
                continue;
            }
            if let Shape::Line { p: o, n, .. } = p.shape {
                if crossed::line(backbone, o, n, half, law.f0_sqrt_d0, p.wall, &mut out) {
                    continue;
                }
            }
            piece_contact(g, &p.shape, p.wall, law, &mut out);
        }
        out
    }

    /// The first line wall that `centres` lie on both sides of (or on), with the numbers on each
    /// side: a line keeps the rods on one side, so a run's founders must start on one.
    pub fn split_by_a_line(&self, centres: &[Vec2]) -> Option<(u32, usize, usize)> {
        self.pieces.iter().find_map(|piece| match piece.shape {
            Shape::Line { p, n, .. } => {
                let behind = centres.iter().filter(|&&x| dot(n, sub(x, p)) <= 0.0).count();
                (behind > 0).then_some((piece.wall, centres.len() - behind, behind))
            }
            _ => None,
        })
    }
}

/// The rod's contact with a straight wall piece (c, u, h): the cell–cell law against a
/// rod of diameter 0 on the wall (overlap d0/2 − δ), the rod's part of it.
#[inline]
fn straight(g: &RodGeom, c: Vec2, u: Vec2, h: f64, law: ContactLaw) -> PairContact {
    let wall = RodGeom { center: c, axis: u, half_backbone: h };
    smoothed_contact(g, &wall, law.f0_sqrt_d0, 0.5 * law.d0, law.phi_c)
}

fn piece_contact(g: &RodGeom, shape: &Shape, wall: u32, law: ContactLaw, out: &mut WallTerm) {
    let half = 0.5 * law.d0;
    match *shape {
        Shape::Segment { c, u, h } => out.add_pair(&straight(g, c, u, h, law), wall),
        Shape::Line { p, d, .. } => {
            let (m, w) = line_patch(g.center, g.axis, g.half_backbone, p, d, law.d0);
            out.add_pair(&straight(g, m, d, w, law), wall);
        }
        Shape::Edge { c, u, h } => {
            let cp = closest_points_segment_segment(g.center, g.axis, g.half_backbone, c, u, h);
            if cp.dist2 < half * half && cp.t.abs() < h {
                out.add_pair(&straight(g, c, u, h, law), wall);
            }
        }
        Shape::Disk { o, r } => {
            let s = closest_points_segment_circle(g.center, g.axis, g.half_backbone, o, r);
            let h = half - s.gap;
            if h > 0.0 {
                out.add_point(h, [s.n[0], s.n[1], s.t * cross(g.axis, s.n)], law.f0_sqrt_d0, wall);
            }
        }
        Shape::Vertex { o, e_in, e_out } => {
            let s = closest_points_segment_circle(g.center, g.axis, g.half_backbone, o, 0.0);
            let h = half - s.gap;
            if h > 0.0 && dot(s.n, e_in) >= 0.0 && dot(s.n, e_out) <= 0.0 {
                out.add_point(h, [s.n[0], s.n[1], s.t * cross(g.axis, s.n)], law.f0_sqrt_d0, wall);
            }
        }
        Shape::Ring { o, r } => {
            let (ends, n) = farthest_points_segment_circle(g.center, g.axis, g.half_backbone, o, r);
            for s in &ends[..n] {
                let h = half - s.gap;
                if h > 0.0 {
                    out.add_point(h, [s.n[0], s.n[1], s.t * cross(g.axis, s.n)], law.f0_sqrt_d0, wall);
                }
            }
        }
    }
}

/// Whether `p` lies inside the closed polygon `points` (even–odd rule).
pub fn inside_polygon(p: Vec2, points: &[Vec2]) -> bool {
    let n = points.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]) {
            inside = !inside;
        }
    }
    inside
}

#[cfg(test)]
mod tests;
