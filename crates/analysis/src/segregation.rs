//! Radial segregation of strains: the fraction of each strain versus the normalised distance
//! from the colony's centre, and one segregation index.
//!
//! With rod areas a_i = (l_i − d0)·d0 + π d0²/4 (spherocylinders of total length l_i):
//!
//! - centre c = Σ a_i x_i / Σ a_i, r_i = |x_i − c| (rod centres);
//! - colony radius R = √(2 Σ a_i r_i² / Σ a_i): the radius of the uniform disk with the same
//!   second moment of area (exact for a uniform disk; unlike the largest r_i it does not
//!   follow one protruding rod);
//! - per strain s, ρ_s = the mean of r_i/R over its rods (None without rods);
//! - the segregation index of strains (a, b) is S_ab = ρ_b − ρ_a: > 0 when b lies further out.
//!   The reported `index` is S_01 (the second strain of the table against the first); a
//!   well-mixed colony has S = 0 up to noise;
//! - bins of r/R of width 1/B (the last one open, [1 − 1/B, ∞): r/R exceeds 1 at the rim): per
//!   bin the count of each strain, its number fraction and its area fraction.

use crate::snapshot::Snapshot;
use crate::strain_labels::{strain_labels, StrainSpaceError};
use serde::Serialize;

/// Parameters of [`radial_segregation`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SegregationParams {
    /// Number of bins B of r/R. Default 10.
    pub bins: usize,
}

impl Default for SegregationParams {
    fn default() -> Self {
        SegregationParams { bins: 10 }
    }
}

/// One bin of r/R.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct RadialBin {
    pub lo: f64,
    /// `None` for the last, open bin.
    pub hi: Option<f64>,
    pub cells: usize,
    /// Rods of each strain.
    pub counts: Vec<usize>,
    /// counts / cells; `None` in an empty bin.
    pub fractions: Vec<Option<f64>>,
    /// Σ a_i of each strain / Σ a_i; `None` in an empty bin.
    pub area_fractions: Vec<Option<f64>>,
}

/// Radial structure of one frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Segregation {
    pub centre: (f64, f64),
    /// R.
    pub radius: f64,
    /// ρ_s, per strain.
    pub mean_r: Vec<Option<f64>>,
    /// S_01 = ρ_1 − ρ_0; `None` with fewer than two strains present.
    pub index: Option<f64>,
    pub bins: Vec<RadialBin>,
}

/// Spherocylinder area of a rod of total length `l`.
pub fn rod_area(l: f64, d0: f64) -> f64 {
    (l - d0).max(0.0) * d0 + 0.25 * std::f64::consts::PI * d0 * d0
}

/// The area-weighted centre and R of a frame (see the module docs); (0, 0) and 0 when empty.
pub fn centre_and_radius(snap: &Snapshot) -> ((f64, f64), f64) {
    let w: Vec<f64> = snap.rods.iter().map(|r| rod_area(r.length, snap.diameter)).collect();
    let sw: f64 = w.iter().sum();
    if snap.rods.is_empty() || sw <= 0.0 {
        return ((0.0, 0.0), 0.0);
    }
    let cx = snap.rods.iter().zip(&w).map(|(r, w)| w * r.x).sum::<f64>() / sw;
    let cy = snap.rods.iter().zip(&w).map(|(r, w)| w * r.y).sum::<f64>() / sw;
    let m2 = snap.rods.iter().zip(&w).map(|(r, w)| w * ((r.x - cx).powi(2) + (r.y - cy).powi(2))).sum::<f64>() / sw;
    ((cx, cy), (2.0 * m2).sqrt())
}

/// Radial segregation of a frame whose rods carry strains `0..strains`.
pub fn radial_segregation(
    snap: &Snapshot,
    strains: usize,
    p: &SegregationParams,
) -> Result<Segregation, StrainSpaceError> {
    if p.bins == 0 {
        return Err(StrainSpaceError::BadParams("bins must be >= 1".into()));
    }
    let labels = strain_labels(snap, strains)?;
    let (centre, radius) = centre_and_radius(snap);
    let b = p.bins;
    let mut counts = vec![vec![0usize; strains]; b];
    let mut areas = vec![vec![0.0f64; strains]; b];
    let (mut sum_r, mut n) = (vec![0.0f64; strains], vec![0usize; strains]);
    for (r, &s) in snap.rods.iter().zip(&labels) {
        let s = s as usize;
        let rho = if radius > 0.0 { (r.x - centre.0).hypot(r.y - centre.1) / radius } else { 0.0 };
        let k = ((rho * b as f64).floor() as usize).min(b - 1);
        counts[k][s] += 1;
        areas[k][s] += rod_area(r.length, snap.diameter);
        sum_r[s] += rho;
        n[s] += 1;
    }
    let mean_r: Vec<Option<f64>> = (0..strains).map(|s| (n[s] > 0).then(|| sum_r[s] / n[s] as f64)).collect();
    let index = match (mean_r.first(), mean_r.get(1)) {
        (Some(Some(a)), Some(Some(c))) => Some(c - a),
        _ => None,
    };
    let bins = (0..b)
        .map(|k| {
            let cells: usize = counts[k].iter().sum();
            let area: f64 = areas[k].iter().sum();
            RadialBin {
                lo: k as f64 / b as f64,
                hi: (k + 1 < b).then(|| (k + 1) as f64 / b as f64),
                cells,
                fractions: counts[k].iter().map(|&c| (cells > 0).then(|| c as f64 / cells as f64)).collect(),
                area_fractions: areas[k].iter().map(|&a| (cells > 0).then(|| a / area)).collect(),
                counts: counts[k].clone(),
            }
        })
        .collect();
    Ok(Segregation { centre, radius, mean_r, index, bins })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alleles::{splitmix64, unit_f64};
    use crate::snapshot::Rod;

    fn rod(x: f64, y: f64, s: u32) -> Rod {
        Rod { strain: Some(s), ..Rod::new(x, y, 0.0, 0.5) }
    }

    /// 30 rods of strain A at the centre, 10 of B on the unit circle: ⟨r²⟩ = 10/40, so
    /// R = √(2/4), ρ_A = 0, ρ_B = 1/R and S = √2; B fills the last bin, A the first.
    #[test]
    fn strain_b_on_the_rim_gives_the_known_index() {
        let mut rods: Vec<Rod> = (0..30).map(|_| rod(0.0, 0.0, 0)).collect();
        rods.extend((0..10).map(|j| {
            let a = std::f64::consts::TAU * j as f64 / 10.0;
            rod(a.cos(), a.sin(), 1)
        }));
        let s = radial_segregation(&Snapshot::new(rods, 0.1, 0.0), 2, &SegregationParams::default()).unwrap();
        assert!((s.radius - 0.5f64.sqrt()).abs() < 1e-12, "{}", s.radius);
        assert!((s.index.unwrap() - 2f64.sqrt()).abs() < 1e-12);
        assert!(s.mean_r[0].unwrap() < 1e-12); // the centroid of the ring is 0 up to rounding
        assert_eq!(s.bins[0].counts, vec![30, 0]);
        assert_eq!(s.bins[9].counts, vec![0, 10]);
        assert_eq!(s.bins[9].fractions, vec![Some(0.0), Some(1.0)]);
        assert_eq!(s.bins[5].fractions, vec![None, None]);
    }

    /// Both strains uniform on a disk of radius 10: R = 10 (1 %), S = 0 within 4 standard
    /// errors (the s.e. of a difference of two means of r/R, uniform r/R has variance 1/18),
    /// the area fraction of the longer strain B (length 1.0 against 0.5) is its share of the
    /// area in every bin.
    #[test]
    fn a_uniform_mixture_is_not_segregated() {
        let mut k = 5u64;
        let mut u = || {
            k = splitmix64(k);
            unit_f64(k)
        };
        let n = 20000;
        let rods: Vec<Rod> = (0..n)
            .map(|i| {
                let (r, a) = (10.0 * u().sqrt(), std::f64::consts::TAU * u());
                Rod { length: if i % 2 == 1 { 1.0 } else { 0.5 }, ..rod(r * a.cos(), r * a.sin(), (i % 2) as u32) }
            })
            .collect();
        let s = radial_segregation(&Snapshot::new(rods, 0.1, 0.0), 2, &SegregationParams::default()).unwrap();
        assert!((s.radius - 10.0).abs() < 0.1, "{}", s.radius);
        let se = (2.0 / 18.0 / (n as f64 / 2.0)).sqrt();
        assert!(s.index.unwrap().abs() < 4.0 * se, "{} vs s.e. {se}", s.index.unwrap());
        let share = rod_area(1.0, 0.1) / (rod_area(1.0, 0.1) + rod_area(0.5, 0.1));
        for b in &s.bins[..9] {
            let f = b.fractions[1].unwrap();
            let want = f * rod_area(1.0, 0.1) / (f * rod_area(1.0, 0.1) + (1.0 - f) * rod_area(0.5, 0.1));
            assert!((b.area_fractions[1].unwrap() - want).abs() < 1e-12);
            assert!((b.area_fractions[1].unwrap() - share).abs() < 0.05, "{b:?}");
        }
    }
}
