//! Points, rectangles and vector paths in drawing (pixel) coordinates: x right, y down.

/// A point in drawing coordinates (pixels of the nominal-dpi output).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

/// Shorthand for [`Point`] construction.
pub const fn pt(x: f64, y: f64) -> Point {
    Point { x, y }
}

/// An axis-aligned rectangle, `x0 ≤ x1`, `y0 ≤ y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    /// Rectangle from two corners in any order.
    pub fn new(xa: f64, ya: f64, xb: f64, yb: f64) -> Rect {
        Rect { x0: xa.min(xb), y0: ya.min(yb), x1: xa.max(xb), y1: ya.max(yb) }
    }
    /// Rectangle from its top-left corner and size.
    pub fn xywh(x: f64, y: f64, w: f64, h: f64) -> Rect {
        Rect::new(x, y, x + w, y + h)
    }
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }
    pub fn center(&self) -> Point {
        pt(0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))
    }
    /// Shrink by the given margins (left, top, right, bottom); never inverts.
    pub fn inset(&self, l: f64, t: f64, r: f64, b: f64) -> Rect {
        let x0 = self.x0 + l;
        let y0 = self.y0 + t;
        Rect { x0, y0, x1: (self.x1 - r).max(x0), y1: (self.y1 - b).max(y0) }
    }
    pub fn contains(&self, p: Point) -> bool {
        p.x >= self.x0 && p.x <= self.x1 && p.y >= self.y0 && p.y <= self.y1
    }
}

/// One path command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Seg {
    MoveTo(Point),
    LineTo(Point),
    /// Cubic Bézier with two control points and an end point.
    CubicTo(Point, Point, Point),
    Close,
}

/// A vector path: a list of [`Seg`]s, possibly several closed sub-paths.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Path {
    pub segs: Vec<Seg>,
}

/// κ = 4(√2 − 1)/3: control-point distance of the cubic Bézier that best approximates a
/// quarter circle of unit radius (error < 2.7·10⁻⁴ of the radius).
const KAPPA: f64 = 0.552_284_749_830_793_4;

impl Path {
    pub fn new() -> Path {
        Path::default()
    }
    pub fn move_to(&mut self, p: Point) -> &mut Self {
        self.segs.push(Seg::MoveTo(p));
        self
    }
    pub fn line_to(&mut self, p: Point) -> &mut Self {
        self.segs.push(Seg::LineTo(p));
        self
    }
    pub fn cubic_to(&mut self, c1: Point, c2: Point, p: Point) -> &mut Self {
        self.segs.push(Seg::CubicTo(c1, c2, p));
        self
    }
    pub fn close(&mut self) -> &mut Self {
        self.segs.push(Seg::Close);
        self
    }
    pub fn is_empty(&self) -> bool {
        self.segs.is_empty()
    }

    /// Open polyline through `pts` (empty path for fewer than two points).
    pub fn polyline(pts: &[Point]) -> Path {
        let mut p = Path::new();
        if pts.len() >= 2 {
            p.move_to(pts[0]);
            for &q in &pts[1..] {
                p.line_to(q);
            }
        }
        p
    }

    /// Closed polygon through `pts`.
    pub fn polygon(pts: &[Point]) -> Path {
        let mut p = Path::polyline(pts);
        if !p.is_empty() {
            p.close();
        }
        p
    }

    /// Axis-aligned rectangle.
    pub fn rect(r: Rect) -> Path {
        Path::polygon(&[pt(r.x0, r.y0), pt(r.x1, r.y0), pt(r.x1, r.y1), pt(r.x0, r.y1)])
    }

    /// Circle of radius `r` about `c` from four cubic quarter arcs.
    pub fn circle(c: Point, r: f64) -> Path {
        let k = KAPPA * r;
        let mut p = Path::new();
        p.move_to(pt(c.x + r, c.y))
            .cubic_to(pt(c.x + r, c.y + k), pt(c.x + k, c.y + r), pt(c.x, c.y + r))
            .cubic_to(pt(c.x - k, c.y + r), pt(c.x - r, c.y + k), pt(c.x - r, c.y))
            .cubic_to(pt(c.x - r, c.y - k), pt(c.x - k, c.y - r), pt(c.x, c.y - r))
            .cubic_to(pt(c.x + k, c.y - r), pt(c.x + r, c.y - k), pt(c.x + r, c.y))
            .close();
        p
    }

    /// Spherocylinder (2D capsule) outline: the set of points within `radius` of the
    /// segment a–b, i.e. a rectangle |ab| × 2·radius with semicircular caps at a and b.
    /// Tip-to-tip length is |ab| + 2·radius.
    pub fn capsule(a: Point, b: Point, radius: f64) -> Path {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let len = dx.hypot(dy);
        if len < 1e-12 {
            return Path::circle(a, radius);
        }
        // unit axis u and normal n, scaled by radius
        let (ux, uy) = (dx / len * radius, dy / len * radius);
        let (nx, ny) = (-uy, ux);
        let k = KAPPA;
        let mut p = Path::new();
        p.move_to(pt(a.x + nx, a.y + ny)).line_to(pt(b.x + nx, b.y + ny));
        // cap at b: from b+n through b+u to b−n
        p.cubic_to(
            pt(b.x + nx + k * ux, b.y + ny + k * uy),
            pt(b.x + ux + k * nx, b.y + uy + k * ny),
            pt(b.x + ux, b.y + uy),
        )
        .cubic_to(
            pt(b.x + ux - k * nx, b.y + uy - k * ny),
            pt(b.x - nx + k * ux, b.y - ny + k * uy),
            pt(b.x - nx, b.y - ny),
        );
        p.line_to(pt(a.x - nx, a.y - ny));
        // cap at a: from a−n through a−u to a+n
        p.cubic_to(
            pt(a.x - nx - k * ux, a.y - ny - k * uy),
            pt(a.x - ux - k * nx, a.y - uy - k * ny),
            pt(a.x - ux, a.y - uy),
        )
        .cubic_to(
            pt(a.x - ux + k * nx, a.y - uy + k * ny),
            pt(a.x + nx - k * ux, a.y + ny - k * uy),
            pt(a.x + nx, a.y + ny),
        )
        .close();
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Evaluate a cubic Bézier at parameter s.
    fn bez(p0: Point, c1: Point, c2: Point, p3: Point, s: f64) -> Point {
        let m = 1.0 - s;
        let w = [m * m * m, 3.0 * m * m * s, 3.0 * m * s * s, s * s * s];
        pt(w[0] * p0.x + w[1] * c1.x + w[2] * c2.x + w[3] * p3.x, w[0] * p0.y + w[1] * c1.y + w[2] * c2.y + w[3] * p3.y)
    }

    /// Every point of the capsule outline lies at distance `radius` from segment a–b
    /// (to the Bézier arc accuracy), which is the defining property of a spherocylinder.
    #[test]
    fn capsule_outline_is_at_radius_from_axis() {
        let (a, b, r) = (pt(1.0, 2.0), pt(7.0, -1.0), 1.5);
        let path = Path::capsule(a, b, r);
        let dist = |q: Point| {
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let s = (((q.x - a.x) * dx + (q.y - a.y) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            (q.x - a.x - s * dx).hypot(q.y - a.y - s * dy)
        };
        let mut cur = pt(0.0, 0.0);
        let mut n = 0;
        for seg in &path.segs {
            match *seg {
                Seg::MoveTo(p) | Seg::LineTo(p) => {
                    assert!((dist(p) - r).abs() < 1e-9);
                    cur = p;
                }
                Seg::CubicTo(c1, c2, p) => {
                    for i in 0..=10 {
                        let q = bez(cur, c1, c2, p, i as f64 / 10.0);
                        assert!((dist(q) - r).abs() < 3e-4 * r, "{}", dist(q));
                        n += 1;
                    }
                    cur = p;
                }
                Seg::Close => {}
            }
        }
        assert_eq!(n, 44);
    }

    #[test]
    fn rect_helpers() {
        let r = Rect::new(4.0, 3.0, 0.0, 1.0);
        assert_eq!((r.x0, r.y0, r.width(), r.height()), (0.0, 1.0, 4.0, 2.0));
        let i = r.inset(1.0, 0.5, 1.0, 5.0);
        assert_eq!((i.x0, i.y0, i.x1, i.y1), (1.0, 1.5, 3.0, 1.5));
        assert!(r.contains(pt(2.0, 2.0)) && !r.contains(pt(5.0, 2.0)));
    }
}
