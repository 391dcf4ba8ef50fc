//! Length of the contact line between two labelled populations of rods and
//! the area each occupies, measured on a fine raster.
//!
//! # Method
//! Grid points x_ij = (x0 + i·h, y0 + j·h), h = spacing (≪ d0). At each point,
//! d_B and d_Y are the distances to the nearest blue (label 0) and yellow
//! (label 1) rod backbones. A point belongs to the colony when
//! min(d_B, d_Y) < d0/2 (inside some spherocylinder) and to the colour whose
//! backbone is nearer, so the blue–yellow contact line is the zero set of
//! φ = d_B − d_Y inside the colony. Its length C_BY is measured by marching
//! squares with linear interpolation of φ on every grid square whose four
//! corners are in the colony (saddles resolved by the mean of the corners).
//! Areas are sums of per-point coverage × h², the coverage ramping linearly
//! from 1 to 0 over the cell that the colony edge crosses (sub-pixel accurate),
//! each point given to its nearer colour (half to each on a tie).
//!
//! Why not count blue–yellow pixel edges: an edge count measures
//! L·(|cos α| + |sin α|) for a line at angle α; the usual π/4 factor removes
//! the bias only on average over isotropic orientations (it is the inverse of
//! ⟨|cos α| + |sin α|⟩ = 4/π), and a straight interface along a grid axis would
//! come out 21 % short. Interpolating a continuous φ is accurate at every
//! angle (tested at several).
//!
//! Errors: O(h²) per unit length on smooth stretches; up to about h lost at
//! each end of a contact line where it meets the colony edge (squares with a
//! corner outside the colony are skipped).

use crate::neighbors::backbone;
use crate::snapshot::Snapshot;
use colony_geometry::distance_point_segment;
use serde::Serialize;

/// Contact line and areas of a two-colour frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Contact {
    /// Blue–yellow contact line length C_BY.
    pub c_by: f64,
    /// Blue area A_B (union of blue rods, split from yellow at the equidistant line).
    pub a_b: f64,
    /// Yellow area A_Y.
    pub a_y: f64,
    /// Grid spacing used.
    pub spacing: f64,
}

/// Why the raster was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum InterfaceError {
    #[error("grid spacing {0} must be finite and > 0")]
    BadSpacing(f64),
    #[error("labels: {given} given for {rods} rods")]
    LabelCount { given: usize, rods: usize },
    #[error("rod {rod} has label {label}; only 0 (blue) and 1 (yellow) are allowed")]
    BadLabel { rod: usize, label: u32 },
    #[error("rod {0} has a non-finite position, angle or length")]
    NonFinite(usize),
    #[error("raster of {nx} × {ny} points is too large (limit {limit}); use a coarser spacing")]
    TooLarge { nx: usize, ny: usize, limit: usize },
}

/// Largest raster accepted (points); 8 bytes each.
pub const MAX_POINTS: usize = 200_000_000;

/// Measures C_BY, A_B and A_Y (see the module docs). `labels[i]` ∈ {0, 1} is
/// rod i's colour.
///
/// # Example
/// ```
/// use colony_analysis::{Rod, Snapshot, interface::contact_line};
/// // Two parallel rods overlapping sideways: the contact is their shared midline.
/// let s = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.0, 2.0), Rod::new(0.0, 0.09, 0.0, 2.0)], 0.1, 0.0);
/// let c = contact_line(&s, &[0, 1], 0.01).unwrap();
/// let exact = 1.9 + (0.1f64 * 0.1 - 0.09 * 0.09).sqrt();
/// assert!((c.c_by - exact).abs() < 0.01 * exact);
/// ```
pub fn contact_line(snap: &Snapshot, labels: &[u32], spacing: f64) -> Result<Contact, InterfaceError> {
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(InterfaceError::BadSpacing(spacing));
    }
    if labels.len() != snap.rods.len() {
        return Err(InterfaceError::LabelCount { given: labels.len(), rods: snap.rods.len() });
    }
    if let Some(rod) = labels.iter().position(|&l| l > 1) {
        return Err(InterfaceError::BadLabel { rod, label: labels[rod] });
    }
    if let Some(i) = snap
        .rods
        .iter()
        .position(|r| !(r.x.is_finite() && r.y.is_finite() && r.theta.is_finite() && r.length.is_finite()))
    {
        return Err(InterfaceError::NonFinite(i));
    }
    let h = spacing;
    let empty = Contact { c_by: 0.0, a_b: 0.0, a_y: 0.0, spacing: h };
    if snap.rods.is_empty() {
        return Ok(empty);
    }
    let radius = 0.5 * snap.diameter;
    // Distances are kept exactly up to `cap` and clamped beyond: enough for every
    // corner of a square that the zero set of φ crosses inside the colony.
    let cap = radius + 3.0 * h;
    debug_assert!(cap > radius + h);
    let bbs: Vec<_> = (0..snap.rods.len()).map(|i| backbone(snap, i)).collect();
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for &(a, b) in &bbs {
        x0 = x0.min(a[0].min(b[0]));
        y0 = y0.min(a[1].min(b[1]));
        x1 = x1.max(a[0].max(b[0]));
        y1 = y1.max(a[1].max(b[1]));
    }
    let (x0, y0) = (x0 - cap, y0 - cap);
    let nx = ((x1 + cap - x0) / h).ceil() as usize + 1;
    let ny = ((y1 + cap - y0) / h).ceil() as usize + 1;
    if nx.saturating_mul(ny) > MAX_POINTS {
        return Err(InterfaceError::TooLarge { nx, ny, limit: MAX_POINTS });
    }
    let mut dist = [vec![cap as f32; nx * ny], vec![cap as f32; nx * ny]];
    for (&(a, b), &lab) in bbs.iter().zip(labels) {
        let buf = &mut dist[lab as usize];
        let i_lo = ((a[0].min(b[0]) - cap - x0) / h).floor().max(0.0) as usize;
        let i_hi = (((a[0].max(b[0]) + cap - x0) / h).ceil() as usize).min(nx - 1);
        let j_lo = ((a[1].min(b[1]) - cap - y0) / h).floor().max(0.0) as usize;
        let j_hi = (((a[1].max(b[1]) + cap - y0) / h).ceil() as usize).min(ny - 1);
        for j in j_lo..=j_hi {
            let y = y0 + j as f64 * h;
            let row = &mut buf[j * nx..(j + 1) * nx];
            for (i, slot) in row.iter_mut().enumerate().take(i_hi + 1).skip(i_lo) {
                let d = distance_point_segment([x0 + i as f64 * h, y], a, b) as f32;
                if d < *slot {
                    *slot = d;
                }
            }
        }
    }
    let [db, dy] = dist;
    let r32 = radius as f32;
    let inside = |k: usize| db[k].min(dy[k]) < r32;
    // Coverage of the cell around each point. Outside the colony,
    // ψ = min(d_B, d_Y) − d0/2 is the exact distance to it, and a cell of side h
    // whose centre is at signed distance ψ from a straight edge is 1/2 − ψ/h
    // covered (exact for edges along a grid axis, unbiased over offsets
    // otherwise). Inside, −ψ is only a lower bound on the depth where rods
    // overlap, so the ramp is used only for points with a 4-neighbour outside
    // (every point within h/2 inside a straight edge has one); others count 1.
    // Points equidistant from both colours (a grid row on a symmetric
    // interface) count half to each, so neither colour is favoured.
    let (mut nb, mut ny_pts) = (0.0f64, 0.0f64);
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let psi = (db[k].min(dy[k]) - r32) as f64;
            let ramp = (0.5 - psi / h).clamp(0.0, 1.0);
            let w = if psi >= 0.0 {
                ramp
            } else {
                let edge = i == 0
                    || j == 0
                    || i + 1 == nx
                    || j + 1 == ny
                    || !inside(k - 1)
                    || !inside(k + 1)
                    || !inside(k - nx)
                    || !inside(k + nx);
                if edge {
                    ramp
                } else {
                    1.0
                }
            };
            if w == 0.0 {
                continue;
            }
            match db[k].partial_cmp(&dy[k]) {
                Some(std::cmp::Ordering::Less) => nb += w,
                Some(std::cmp::Ordering::Greater) => ny_pts += w,
                _ => {
                    nb += 0.5 * w;
                    ny_pts += 0.5 * w
                }
            }
        }
    }
    let mut length = 0.0;
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let k = [j * nx + i, j * nx + i + 1, (j + 1) * nx + i + 1, (j + 1) * nx + i];
            if !k.iter().all(|&k| inside(k)) {
                continue;
            }
            let phi = k.map(|k| (db[k] - dy[k]) as f64);
            length += square_length(phi) * h;
        }
    }
    Ok(Contact { c_by: length, a_b: nb * h * h, a_y: ny_pts * h * h, spacing: h })
}

/// Length (in units of the square's side) of the zero set of the bilinear
/// interpolant's marching-squares approximation in one unit square. Corners
/// counter-clockwise from (0,0): φ0 (0,0), φ1 (1,0), φ2 (1,1), φ3 (0,1).
/// "Negative" means φ < 0 (blue side); φ = 0 counts as non-negative.
fn square_length(phi: [f64; 4]) -> f64 {
    let neg = phi.map(|v| v < 0.0);
    let corner = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    // Crossing point on edge e (corner e → corner e+1), if its ends differ in sign.
    let cross = |e: usize| -> Option<(f64, f64)> {
        let (a, b) = (e, (e + 1) % 4);
        (neg[a] != neg[b]).then(|| {
            let t = phi[a] / (phi[a] - phi[b]);
            let (pa, pb) = (corner[a], corner[b]);
            (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))
        })
    };
    let pts: [Option<(f64, f64)>; 4] = [cross(0), cross(1), cross(2), cross(3)];
    let dist = |p: (f64, f64), q: (f64, f64)| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt();
    let found: Vec<(f64, f64)> = pts.iter().flatten().copied().collect();
    match found.len() {
        2 => dist(found[0], found[1]),
        4 => {
            // Saddle: corners 0 and 2 share a sign. If the centre has that sign too,
            // 0 and 2 are joined and the lines cut off corners 1 and 3.
            let centre_neg = phi.iter().sum::<f64>() < 0.0;
            let (p0, p1, p2, p3) = (found[0], found[1], found[2], found[3]);
            if centre_neg == neg[0] {
                dist(p0, p1) + dist(p2, p3)
            } else {
                dist(p3, p0) + dist(p1, p2)
            }
        }
        _ => 0.0,
    }
}
