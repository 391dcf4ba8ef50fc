//! The shape of one strain's clone: area, perimeter, radial extent and compactness.
//!
//! The clone of strain k is the part of the colony nearer to a rod of k than to any other
//! rod, thickened to close the gaps between its own rods:
//!
//!   Ω_k = {x : d_k(x) < ρ and d_k(x) ≤ d_rest(x)},  ρ = d0/2 + closing·d0,
//!
//! d_k (d_rest) the distance to the nearest backbone of strain k (of another strain). Its
//! boundary is the zero set of φ = max(d_k − ρ, d_k − d_rest), continuous, measured on a
//! raster of spacing h as [`crate::interface`] does: the perimeter P is the marching-squares
//! length of φ = 0 (linear interpolation on every square), the area A is h² × the points with
//! φ < 0 (those with φ = 0 exactly count ½), r_min and r_max are the least and greatest distance from the centre of those points
//! (to within h), and the compactness is the isoperimetric quotient Q = 4πA/P² (1 for a disk,
//! smaller for any other shape: a sector of angle α has Q = 2πα/(2 + α)², a ragged outline less). With closing = 0, Ω_k is the clone's share of the colony in the allele
//! analysis's split (its area is that of [`crate::strain_h0`]); the default closing d0/2 fills
//! the gaps narrower than d0 between touching rods, which otherwise add their edges to P, and
//! grows the clone's free edge (on the colony's rim) outward by d0/2.

use crate::interface::square_length;
use crate::nearest_rod::NearestRod;
use crate::neighbors::{backbone, backbone_bounds};
use crate::snapshot::Snapshot;
use crate::strain_labels::{positive, strain_labels, StrainSpaceError};
use serde::Serialize;

/// Parameters of [`clone_shape`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CloneParams {
    /// Raster spacing h in d0. Default 0.25.
    pub spacing: f64,
    /// Thickening beyond d0/2, in d0 (≥ 0). Default 0.5 (ρ = d0).
    pub closing: f64,
}

impl Default for CloneParams {
    fn default() -> Self {
        CloneParams { spacing: 0.25, closing: 0.5 }
    }
}

/// The shape of one strain's clone.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CloneShape {
    pub strain: usize,
    /// Rods of the strain.
    pub cells: usize,
    pub area: f64,
    pub perimeter: f64,
    /// Least and greatest distance from the centre of a point of the clone; `None` when empty.
    pub r_min: Option<f64>,
    pub r_max: Option<f64>,
    /// 4πA/P²; `None` when P = 0.
    pub compactness: Option<f64>,
}

/// Largest raster of one clone (points).
pub const MAX_CLONE_POINTS: usize = 100_000_000;

/// The shape of strain `k`'s clone (see the module docs), distances from `centre`.
pub fn clone_shape(
    snap: &Snapshot,
    strains: usize,
    k: usize,
    centre: (f64, f64),
    p: &CloneParams,
) -> Result<CloneShape, StrainSpaceError> {
    let h = positive("spacing", p.spacing)? * snap.diameter;
    if !(p.closing.is_finite() && p.closing >= 0.0) {
        return Err(StrainSpaceError::BadParams(format!("closing = {} must be >= 0", p.closing)));
    }
    let labels = strain_labels(snap, strains)?;
    let rho = (0.5 + p.closing) * snap.diameter;
    let cap = rho + 2.0 * h;
    let mine: Vec<usize> = (0..snap.rods.len()).filter(|&i| labels[i] as usize == k).collect();
    let empty =
        CloneShape { strain: k, cells: 0, area: 0.0, perimeter: 0.0, r_min: None, r_max: None, compactness: None };
    if mine.is_empty() {
        return Ok(empty);
    }
    let (x0, y0, x1, y1) = backbone_bounds(mine.iter().map(|&i| backbone(snap, i)));
    let (x0, y0) = (x0 - cap, y0 - cap);
    let nx = ((x1 + cap - x0) / h).ceil() as usize + 1;
    let ny = ((y1 + cap - y0) / h).ceil() as usize + 1;
    if nx.saturating_mul(ny) > MAX_CLONE_POINTS {
        return Err(StrainSpaceError::BadParams(format!(
            "clone raster of {nx} × {ny} points exceeds {MAX_CLONE_POINTS}; use a coarser spacing"
        )));
    }
    let near = NearestRod::new(snap, cap);
    let is_k = |i: usize| labels[i] as usize == k;
    let phi_at = |i: usize, j: usize| -> f64 {
        let q = [x0 + i as f64 * h, y0 + j as f64 * h];
        let dk = near.nearest(q, is_k).map_or(cap, |(d, _)| d);
        let dr = near.nearest(q, |r| !is_k(r)).map_or(cap, |(d, _)| d);
        (dk - rho).max(dk - dr)
    };
    // two rows at a time: squares need the row below
    let (mut below, mut row) = (Vec::new(), vec![0.0f64; nx]);
    // a point on the boundary (φ = 0 exactly: a grid line along a bisector) counts half
    let (mut inside, mut perimeter) = (0.0f64, 0.0f64);
    let (mut r_min, mut r_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for j in 0..ny {
        for (i, v) in row.iter_mut().enumerate() {
            *v = phi_at(i, j);
            if *v <= 0.0 {
                inside += if *v < 0.0 { 1.0 } else { 0.5 };
                let r = (x0 + i as f64 * h - centre.0).hypot(y0 + j as f64 * h - centre.1);
                r_min = r_min.min(r);
                r_max = r_max.max(r);
            }
        }
        if j > 0 {
            for i in 0..nx - 1 {
                perimeter += h * square_length([below[i], below[i + 1], row[i + 1], row[i]]);
            }
        }
        std::mem::swap(&mut below, &mut row);
        row.resize(nx, 0.0);
    }
    let area = inside * h * h;
    Ok(CloneShape {
        strain: k,
        cells: mine.len(),
        area,
        perimeter,
        r_min: (inside > 0.0).then_some(r_min),
        r_max: (inside > 0.0).then_some(r_max),
        compactness: (perimeter > 0.0).then(|| 4.0 * std::f64::consts::PI * area / (perimeter * perimeter)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::Rod;
    use std::f64::consts::PI;

    fn rod(x: f64, y: f64, len: f64, s: u32) -> Rod {
        Rod { strain: Some(s), ..Rod::new(x, y, 0.0, len) }
    }

    const FINE: CloneParams = CloneParams { spacing: 0.02, closing: 0.5 };

    fn close(got: f64, want: f64, rel: f64) {
        assert!((got - want).abs() < rel * want.abs(), "{got} vs {want}");
    }

    /// A rod of length d0 is a disk: with ρ = d0 the clone is the disk of radius ρ about it.
    #[test]
    fn a_disk() {
        let s = Snapshot::new(vec![rod(1.0, 2.0, 0.1, 1)], 0.1, 0.0);
        let c = clone_shape(&s, 2, 1, (1.0, 2.0), &FINE).unwrap();
        close(c.area, PI * 0.01, 0.01);
        close(c.perimeter, 2.0 * PI * 0.1, 0.01);
        close(c.compactness.unwrap(), 1.0, 0.02);
        assert!(c.r_min.unwrap() < 0.002 && (c.r_max.unwrap() - 0.1).abs() < 0.002, "{c:?}");
    }

    /// A rod of length l: a stadium, A = 2ρ(l − d0) + πρ², P = 2(l − d0) + 2πρ.
    #[test]
    fn a_stadium() {
        let s = Snapshot::new(vec![rod(0.0, 0.0, 1.0, 0)], 0.1, 0.0);
        let c = clone_shape(&s, 1, 0, (0.0, 0.0), &FINE).unwrap();
        close(c.area, 0.2 * 0.9 + PI * 0.01, 0.01);
        close(c.perimeter, 1.8 + 2.0 * PI * 0.1, 0.01);
        close(c.r_max.unwrap(), 0.45 + 0.1, 0.01);
    }

    /// Two disks 2s apart, one per strain (s < ρ): each clone is its disk cut by the bisector,
    /// A = πρ² − (ρ² acos(s/ρ) − s√(ρ² − s²)), P = 2ρ(π − acos(s/ρ)) + 2√(ρ² − s²).
    #[test]
    fn a_disk_cut_by_its_neighbour() {
        let (rho, sep) = (0.1, 0.04);
        let s = Snapshot::new(vec![rod(-sep, 0.0, 0.1, 0), rod(sep, 0.0, 0.1, 1)], 0.1, 0.0);
        let (t, chord) = ((sep / rho).acos(), (rho * rho - sep * sep).sqrt());
        for k in 0..2 {
            let c = clone_shape(&s, 2, k, (0.0, 0.0), &FINE).unwrap();
            close(c.area, PI * rho * rho - (rho * rho * t - sep * chord), 0.01);
            close(c.perimeter, 2.0 * rho * (PI - t) + 2.0 * chord, 0.01);
            assert!(c.r_min.unwrap() < 0.002, "{c:?}");
            close(c.r_max.unwrap(), sep + rho, 0.02);
        }
    }

    /// A quarter sector of a rod-filled disk of radius 6: area ≈ π6²/4 (plus the thickening
    /// along the rim), r_min ≈ 0, r_max ≈ 6 + a rod's reach, and the straight sides make the
    /// compactness at most that of a quarter disk, 2π(π/2)/(2 + π/2)² ≈ 0.774 (less: the rim is
    /// ragged at the rods' ends).
    #[test]
    fn a_quarter_sector() {
        let mut rods = Vec::new();
        for i in -14..=14 {
            for j in -70..=70 {
                let (x, y) = (0.45 * i as f64, 0.09 * j as f64);
                if x.hypot(y) <= 6.0 {
                    let s = (x > 0.0 && y > 0.0) as u32;
                    rods.push(rod(x, y, 0.45, s));
                }
            }
        }
        let snap = Snapshot::new(rods, 0.1, 0.0);
        let c = clone_shape(&snap, 2, 1, (0.0, 0.0), &CloneParams::default()).unwrap();
        close(c.area, PI * 36.0 / 4.0, 0.05);
        assert!(c.r_min.unwrap() < 0.3, "{c:?}");
        assert!(c.r_max.unwrap() > 5.9 && c.r_max.unwrap() < 6.4, "{c:?}");
        let quarter = 4.0 * PI * (PI * 9.0) / (12.0 + 3.0 * PI).powi(2);
        let q = c.compactness.unwrap();
        assert!(q < quarter * 1.02 && q > 0.6 * quarter, "{q} vs {quarter}");
    }
}
