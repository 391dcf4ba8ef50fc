//! The raster of [`super::contact_lines`]: the rods within reach of every grid point found
//! once, then every labelling of a group measured on it.
//!
//! The raster is swept in bands of [`BAND`] rows (plus one row above and below, which the
//! coverage's neighbour test and the squares need). In each band:
//!
//! 1. every rod whose box (the backbone's bounding box grown by `cap`, in whole grid
//!    points: the box a single labelling scans) reaches the band gives an entry
//!    (point, rod, d) for each point of its box with d = |point − backbone| (as f32) below
//!    [`Raster::reach`] (< cap); a labelling's d_B at a point is the least d of its entries
//!    with a blue rod (cap if none) wherever d_B matters, which is within reach;
//! 2. per point, the least d over all entries is min(d_B, d_Y) for every labelling (where it
//!    is within reach; beyond, the point is outside the colony with coverage 0 either way),
//!    and the rods at that distance give each labelling's colour at the point (blue, yellow
//!    or a tie);
//! 3. coverage weights, the sums A_B and A_Y and the marching squares run over the points
//!    and squares in the same row-major order as for one labelling, each labelling with its
//!    own sums; a square adds to C_BY only when its corners differ in colour (otherwise the
//!    zero set of φ misses it and it adds exactly 0), and only there are φ = d_B − d_Y
//!    computed, from the corners' entries.
//!
//! Each labelling's numbers are therefore the same to the bit as when it is measured alone:
//! the minima do not depend on the order of the rods, and each sum adds the same terms in the
//! same order (a term of exactly +0 leaves a non-negative sum unchanged).

use super::{square_length, Contact};
use colony_geometry::{distance_point_segment, Vec2};

/// Labellings measured together (one bit each in a `u64`).
pub(super) const GROUP: usize = 64;

/// Rows per band.
const BAND: usize = 32;

/// The raster of one frame: point (i, j) at (x0 + i·h, y0 + j·h), distances exact below `cap`.
pub(super) struct Raster {
    pub x0: f64,
    pub y0: f64,
    pub h: f64,
    pub nx: usize,
    pub ny: usize,
    pub cap: f64,
    /// d0/2: a point is in the colony when it is closer than this to a backbone.
    pub radius: f64,
}

/// Grid-point box of a rod, inclusive (empty when lo > hi), and the strip of its rows
/// ([`Raster::columns`]).
struct RodBox {
    i_lo: usize,
    i_hi: usize,
    j_lo: usize,
    j_hi: usize,
    /// A point (x, y) of the backbone's line, dx/dy along it, and the strip's half width
    /// along x; `None`: the whole box (a backbone near the x axis, or a point).
    strip: Option<(Vec2, f64, f64)>,
}

/// Colours of one point for every labelling of a group: bit m of `blue` (`yellow`) is set
/// when labelling m has d_B < d_Y (d_B > d_Y); neither bit: a tie.
#[derive(Clone, Copy, PartialEq, Eq)]
struct Colours {
    blue: u64,
    yellow: u64,
}

/// One band's entries and what follows from them, reused from band to band.
#[derive(Default)]
struct Band {
    /// (point, d, the rod's yellow bits) as the rods give them.
    found: Vec<(u32, f32, u64)>,
    /// Distances along one row of one rod's box.
    row: Vec<f32>,
    /// x of each column, x0 + i·h.
    xs: Vec<f64>,
    /// Entries of point p: `yellow[start[p]..start[p + 1]]` (its rod's yellow bits), `d[…]`.
    start: Vec<usize>,
    yellow: Vec<u64>,
    d: Vec<f32>,
    /// min(d_B, d_Y) (the same for every labelling) and the colours of each point.
    nearest: Vec<f32>,
    colours: Vec<Colours>,
}

impl Raster {
    /// How far from a backbone a distance can matter: a point further than radius + h/2
    /// from every rod has coverage 0 and is outside the colony, and on a square with corners
    /// of both colours every corner is within h√2 of a corner of the other colour, which lies
    /// inside a rod of that colour, so its d_B and d_Y are below radius + h√2. Entries stop at
    /// radius + 1.5h (below cap = radius + 3h; the margin 0.09h is far above any rounding).
    fn reach(&self) -> f64 {
        debug_assert!(self.radius + 1.5 * self.h < self.cap);
        self.radius + 1.5 * self.h
    }

    /// The boxes of [`super::contact_line`]'s scan (the backbone's bounding box grown by cap),
    /// one per backbone, cut to the points within [`Raster::reach`] of the bounding box
    /// (and a grid step more).
    fn boxes(&self, bbs: &[(Vec2, Vec2)]) -> Vec<RodBox> {
        let (x0, y0, h, cap, reach) = (self.x0, self.y0, self.h, self.cap, self.reach());
        let lo = |v: f64, o: f64, cap_lo: usize| {
            let k = ((v - reach - o) / h).floor() - 1.0;
            if k > cap_lo as f64 {
                k as usize
            } else {
                cap_lo
            }
        };
        let hi = |v: f64, o: f64, cap_hi: usize| {
            let k = ((v + reach - o) / h).ceil() + 1.0;
            if k < cap_hi as f64 {
                k.max(0.0) as usize
            } else {
                cap_hi
            }
        };
        bbs.iter()
            .map(|&(a, b)| {
                let (xa, xb, ya, yb) = (a[0].min(b[0]), a[0].max(b[0]), a[1].min(b[1]), a[1].max(b[1]));
                let i_lo = ((xa - cap - x0) / h).floor().max(0.0) as usize;
                let i_hi = (((xb + cap - x0) / h).ceil() as usize).min(self.nx - 1);
                let j_lo = ((ya - cap - y0) / h).floor().max(0.0) as usize;
                let j_hi = (((yb + cap - y0) / h).ceil() as usize).min(self.ny - 1);
                // |(x − a_x)·dy − (y − a_y)·dx| / len < reach, for |sin| above 1/8 (below, the
                // strip is nearly as long as the box).
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let len = (dx * dx + dy * dy).sqrt();
                let strip =
                    (len > 0.0 && dy.abs() > 0.125 * len).then(|| (a, dx / dy, reach * len / dy.abs() + 2.0 * h));
                RodBox {
                    i_lo: lo(xa, x0, i_lo),
                    i_hi: hi(xb, x0, i_hi),
                    j_lo: lo(ya, y0, j_lo),
                    j_hi: hi(yb, y0, j_hi),
                    strip,
                }
            })
            .collect()
    }

    /// The points of row `j` in a rod's box that can be closer than [`Raster::reach`] to its
    /// backbone: the box's columns, narrowed to the strip within reach of the backbone's line
    /// (a point outside it is further from the segment) widened by two grid steps on each
    /// side, far more than any rounding. The distance test decides for the points kept.
    fn columns(&self, bx: &RodBox, j: usize) -> (usize, usize) {
        let Some((a, slope, half)) = bx.strip else {
            return (bx.i_lo, bx.i_hi);
        };
        let mid = a[0] + (self.y0 + j as f64 * self.h - a[1]) * slope;
        let lo = ((mid - half - self.x0) / self.h).floor();
        let hi = ((mid + half - self.x0) / self.h).ceil();
        let lo = if lo > bx.i_lo as f64 { lo as usize } else { bx.i_lo };
        let hi = if hi < bx.i_hi as f64 { hi.max(0.0) as usize } else { bx.i_hi };
        (lo, hi)
    }

    /// The contacts of each labelling of `group` (at most [`GROUP`]).
    pub(super) fn measure(&self, bbs: &[(Vec2, Vec2)], group: &[&[u32]]) -> Vec<Contact> {
        debug_assert!(group.len() <= GROUP);
        let (nx, ny, h) = (self.nx, self.ny, self.h);
        let members = group.len();
        // Bit m of yellow[rod]: the rod is yellow (label 1) in labelling m.
        let yellow: Vec<u64> = (0..bbs.len())
            .map(|r| group.iter().enumerate().fold(0u64, |acc, (m, l)| acc | ((l[r] as u64 & 1) << m)))
            .collect();
        let all = if members == 64 { !0u64 } else { (1u64 << members) - 1 };
        let boxes = self.boxes(bbs);
        let bands = ny.div_ceil(BAND);
        // Rods by the bands (rows ja − 1 ..= jb of band [ja, jb)) their boxes reach.
        let mut by_band: Vec<Vec<u32>> = vec![Vec::new(); bands];
        for (r, bx) in boxes.iter().enumerate() {
            if bx.i_lo > bx.i_hi || bx.j_lo > bx.j_hi {
                continue;
            }
            let first = (bx.j_lo / BAND).saturating_sub(1);
            let last = ((bx.j_hi + 1) / BAND).min(bands - 1);
            for list in &mut by_band[first..=last] {
                list.push(r as u32);
            }
        }
        let cap32 = self.cap as f32;
        let r32 = self.radius as f32;
        // Per labelling (A_B, A_Y) point sums and C_BY.
        let (mut areas, mut length) = (vec![[0.0f64; 2]; members], vec![0.0f64; members]);
        // Factors of w added to A_B and A_Y per labelling, for the colours of the last point.
        let mut factors = vec![[0.0f64; 2]; members];
        let mut right: Vec<(usize, f64, f64)> = vec![(usize::MAX, 0.0, 0.0); members];
        let mut last: Option<Colours> = None;
        let mut band = Band { xs: (0..nx).map(|i| self.x0 + i as f64 * h).collect(), ..Band::default() };
        for (bi, rods) in by_band.iter().enumerate() {
            let (ja, jb) = (bi * BAND, ((bi + 1) * BAND).min(ny));
            let (ra, rb) = (ja.saturating_sub(1), (jb + 1).min(ny));
            self.fill_band(&mut band, bbs, &boxes, rods, (&yellow, all), ra, rb);
            let inside = |p: usize| band.nearest[p] < r32;
            // Coverage (see the module docs of `interface`), rows ja..jb.
            for j in ja..jb {
                for i in 0..nx {
                    let p = (j - ra) * nx + i;
                    let psi = (band.nearest[p] - r32) as f64;
                    let ramp = (0.5 - psi / h).clamp(0.0, 1.0);
                    let w = if psi >= 0.0 {
                        ramp
                    } else {
                        let edge = i == 0
                            || j == 0
                            || i + 1 == nx
                            || j + 1 == ny
                            || !inside(p - 1)
                            || !inside(p + 1)
                            || !inside(p - nx)
                            || !inside(p + nx);
                        if edge {
                            ramp
                        } else {
                            1.0
                        }
                    };
                    if w == 0.0 {
                        continue;
                    }
                    let c = band.colours[p];
                    if last != Some(c) {
                        for m in 0..members {
                            let (b, y) = ((c.blue >> m) & 1 == 1, (c.yellow >> m) & 1 == 1);
                            factors[m] = if b {
                                [1.0, 0.0]
                            } else if y {
                                [0.0, 1.0]
                            } else {
                                [0.5, 0.5]
                            };
                        }
                        last = Some(c);
                    }
                    // w·1 = w, w·½ = ½w, and adding w·0 = +0 leaves the (non-negative) sum as it is.
                    for (a, f) in areas.iter_mut().zip(&factors) {
                        a[0] += w * f[0];
                        a[1] += w * f[1];
                    }
                }
            }
            // Marching squares with lower-left corner in rows ja..jb (below the last row).
            let phi_at = |p: usize, m: usize| {
                let (db, dy) = band.distances(p, m, cap32);
                (db - dy) as f64
            };
            for j in ja..jb.min(ny - 1) {
                // Per labelling, φ at the right corners (p0 + 1, p0 + nx + 1) of the last
                // square it crossed in this row, with p0 + 1: the left corners of the next
                // square when that is the neighbour.
                right.fill((usize::MAX, 0.0, 0.0));
                for i in 0..nx - 1 {
                    let p0 = (j - ra) * nx + i;
                    let corners = [p0, p0 + 1, p0 + nx + 1, p0 + nx];
                    if !corners.iter().all(|&p| inside(p)) {
                        continue;
                    }
                    let blue = corners.map(|p| band.colours[p].blue);
                    // φ < 0 exactly where d_B < d_Y: blue corners are the negative ones.
                    let mut mixed = (blue[0] | blue[1] | blue[2] | blue[3]) & !(blue[0] & blue[1] & blue[2] & blue[3]);
                    while mixed != 0 {
                        let m = mixed.trailing_zeros() as usize;
                        mixed &= mixed - 1;
                        let (left0, left3) = match right[m] {
                            (next, a, b) if next == p0 => (a, b),
                            _ => (phi_at(p0, m), phi_at(p0 + nx, m)),
                        };
                        let phi = [left0, phi_at(p0 + 1, m), phi_at(p0 + nx + 1, m), left3];
                        right[m] = (p0 + 1, phi[1], phi[2]);
                        length[m] += square_length(phi) * h;
                    }
                }
            }
        }
        (0..members)
            .map(|m| Contact { c_by: length[m], a_b: areas[m][0] * h * h, a_y: areas[m][1] * h * h, spacing: h })
            .collect()
    }

    /// Entries, nearest distance and colours of rows ra..rb; `all` has a bit per labelling.
    fn fill_band(
        &self,
        band: &mut Band,
        bbs: &[(Vec2, Vec2)],
        boxes: &[RodBox],
        rods: &[u32],
        (yellow, all): (&[u64], u64),
        ra: usize,
        rb: usize,
    ) {
        let (nx, h) = (self.nx, self.h);
        let (cap32, reach32) = (self.cap as f32, self.reach() as f32);
        let points = (rb - ra) * nx;
        let xs = &band.xs;
        band.found.clear();
        for &r in rods {
            let (bx, (a, b), ybits) = (&boxes[r as usize], bbs[r as usize], yellow[r as usize]);
            for j in bx.j_lo.max(ra)..=bx.j_hi.min(rb - 1) {
                let y = self.y0 + j as f64 * h;
                let (lo, hi) = self.columns(bx, j);
                if lo > hi {
                    continue;
                }
                let row = (j - ra) * nx;
                // The row's distances first (a loop the compiler can vectorise), then the entries.
                band.row.clear();
                band.row.resize(hi + 1 - lo, 0.0);
                for (d, &x) in band.row.iter_mut().zip(&xs[lo..=hi]) {
                    *d = distance_point_segment([x, y], a, b) as f32;
                }
                for (i, &d) in (lo..=hi).zip(&band.row) {
                    if d < reach32 {
                        band.found.push(((row + i) as u32, d, ybits));
                    }
                }
            }
        }
        // Counting sort by point.
        band.start.clear();
        band.start.resize(points + 1, 0);
        for &(p, _, _) in &band.found {
            band.start[p as usize + 1] += 1;
        }
        for p in 0..points {
            band.start[p + 1] += band.start[p];
        }
        band.yellow.resize(band.found.len(), 0);
        band.d.resize(band.found.len(), 0.0);
        band.nearest.clear();
        band.nearest.resize(points, cap32);
        band.colours.clear();
        band.colours.resize(points, Colours { blue: 0, yellow: 0 });
        {
            let mut fill = band.start[..points].to_vec();
            for &(p, d, y) in &band.found {
                let k = &mut fill[p as usize];
                band.yellow[*k] = y;
                band.d[*k] = d;
                *k += 1;
            }
        }
        for p in 0..points {
            let (s, e) = (band.start[p], band.start[p + 1]);
            if s == e {
                continue; // d_B = d_Y = cap: a tie
            }
            let dmin = band.d[s..e].iter().copied().fold(f32::INFINITY, f32::min);
            let (mut any_yellow, mut all_yellow) = (0u64, !0u64);
            for k in s..e {
                if band.d[k] == dmin {
                    let y = band.yellow[k];
                    any_yellow |= y;
                    all_yellow &= y;
                }
            }
            band.nearest[p] = dmin;
            band.colours[p] = Colours { blue: !any_yellow & all, yellow: all_yellow & all };
        }
    }
}

impl Band {
    /// (d_B, d_Y) of labelling `m` at point `p`: the least d of its blue (yellow) entries, cap if none.
    fn distances(&self, p: usize, m: usize, cap32: f32) -> (f32, f32) {
        let (mut db, mut dy) = (cap32, cap32);
        for k in self.start[p]..self.start[p + 1] {
            let d = self.d[k];
            if (self.yellow[k] >> m) & 1 == 1 {
                if d < dy {
                    dy = d;
                }
            } else if d < db {
                db = d;
            }
        }
        (db, dy)
    }
}
