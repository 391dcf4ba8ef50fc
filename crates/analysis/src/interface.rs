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

use crate::neighbors::{backbone, backbone_bounds};
use crate::snapshot::Snapshot;
use serde::Serialize;

mod raster;
#[cfg(test)]
mod reference;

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

/// Largest raster accepted (points): it bounds the time of a measurement (the memory is that
/// of one band of rows at a time).
pub const MAX_POINTS: usize = 200_000_000;

/// Labellings [`contact_lines`] measures in one sweep of the raster (more take more sweeps).
pub const LABELLINGS_PER_PASS: usize = raster::GROUP;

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
    Ok(contact_lines(snap, &[labels], spacing)?.pop().expect("one labelling, one contact"))
}

/// [`contact_line`] of several labellings of the same rods (an allele ensemble), one
/// [`Contact`] per labelling, in order, each the same to the bit as `contact_line` alone.
///
/// The raster's distances do not depend on the colours: min(d_B, d_Y) is the distance to
/// the nearest rod of either colour, so the colony, the coverage weights and the squares
/// inside it are computed once; per labelling only the colour of each point (that of its
/// nearest rods) and, on the squares whose corners differ in colour, φ = d_B − d_Y from the
/// rods within reach of each corner are needed. Sums run over the points in the same order
/// as for one labelling, so every result is bit for bit the same.
pub fn contact_lines(snap: &Snapshot, labellings: &[&[u32]], spacing: f64) -> Result<Vec<Contact>, InterfaceError> {
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(InterfaceError::BadSpacing(spacing));
    }
    for labels in labellings {
        if labels.len() != snap.rods.len() {
            return Err(InterfaceError::LabelCount { given: labels.len(), rods: snap.rods.len() });
        }
        if let Some(rod) = labels.iter().position(|&l| l > 1) {
            return Err(InterfaceError::BadLabel { rod, label: labels[rod] });
        }
    }
    if let Some(i) = snap
        .rods
        .iter()
        .position(|r| !(r.x.is_finite() && r.y.is_finite() && r.theta.is_finite() && r.length.is_finite()))
    {
        return Err(InterfaceError::NonFinite(i));
    }
    let h = spacing;
    if snap.rods.is_empty() {
        return Ok(vec![Contact { c_by: 0.0, a_b: 0.0, a_y: 0.0, spacing: h }; labellings.len()]);
    }
    let radius = 0.5 * snap.diameter;
    // Distances are kept exactly up to `cap` and clamped beyond: enough for every
    // corner of a square that the zero set of φ crosses inside the colony.
    let cap = radius + 3.0 * h;
    debug_assert!(cap > radius + h);
    let bbs: Vec<_> = (0..snap.rods.len()).map(|i| backbone(snap, i)).collect();
    let (x0, y0, x1, y1) = backbone_bounds(bbs.iter().copied());
    let (x0, y0) = (x0 - cap, y0 - cap);
    let nx = ((x1 + cap - x0) / h).ceil() as usize + 1;
    let ny = ((y1 + cap - y0) / h).ceil() as usize + 1;
    if nx.saturating_mul(ny) > MAX_POINTS {
        return Err(InterfaceError::TooLarge { nx, ny, limit: MAX_POINTS });
    }
    let raster = raster::Raster { x0, y0, h, nx, ny, cap, radius };
    let mut out = Vec::with_capacity(labellings.len());
    for group in labellings.chunks(raster::GROUP) {
        out.extend(raster.measure(&bbs, group));
    }
    Ok(out)
}

/// Length (in units of the square's side) of the zero set of the bilinear
/// interpolant's marching-squares approximation in one unit square. Corners
/// counter-clockwise from (0,0): φ0 (0,0), φ1 (1,0), φ2 (1,1), φ3 (0,1).
/// "Negative" means φ < 0 (blue side); φ = 0 counts as non-negative.
pub(crate) fn square_length(phi: [f64; 4]) -> f64 {
    let neg = phi.map(|v| v < 0.0);
    let corner = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    // Crossing point on edge e (corner e → corner e+1); its ends differ in sign.
    let cross = |e: usize| -> (f64, f64) {
        let (a, b) = (e, (e + 1) % 4);
        let t = phi[a] / (phi[a] - phi[b]);
        let (pa, pb) = (corner[a], corner[b]);
        (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))
    };
    let dist = |p: (f64, f64), q: (f64, f64)| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt();
    // Bit e: edge e is crossed (neg[e] ≠ neg[e + 1 mod 4]).
    let mask = neg.iter().enumerate().fold(0u32, |m, (e, &n)| m | ((n as u32) << e));
    let crossed = mask ^ ((mask >> 1) | ((mask & 1) << 3));
    match crossed.count_ones() {
        2 => {
            let first = crossed.trailing_zeros() as usize;
            let second = (crossed & (crossed - 1)).trailing_zeros() as usize;
            dist(cross(first), cross(second))
        }
        4 => {
            // Saddle: corners 0 and 2 share a sign. If the centre has that sign too,
            // 0 and 2 are joined and the lines cut off corners 1 and 3.
            let centre_neg = phi.iter().sum::<f64>() < 0.0;
            let (p0, p1, p2, p3) = (cross(0), cross(1), cross(2), cross(3));
            if centre_neg == neg[0] {
                dist(p0, p1) + dist(p2, p3)
            } else {
                dist(p3, p0) + dist(p1, p2)
            }
        }
        _ => 0.0,
    }
}
