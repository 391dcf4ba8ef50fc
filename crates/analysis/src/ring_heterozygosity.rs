//! Heterozygosity on rings versus radius: the probability that two points of the colony on the
//! ring of radius r, a fixed angle Δφ apart, carry different strains — the threshold-free
//! measure of demixing in range expansions (Hallatschek et al. 2007, PNAS 104:19926; Korolev
//! et al. 2010, Rev. Mod. Phys. 82:1691, "Genetic demixing and evolution in linear stepping
//! stone models", where H(t) is the heterozygosity of two demes a fixed distance apart).
//!
//! Estimator. The rings and their points are those of [`crate::sectors`]: on the ring of radius
//! r, M = max(⌈2πr/s⌉, 8) points at angles 2πj/M, each with the strain of the rod it lies in
//! (none in a gap or outside). For an angular lag of q turns, L = max(1, round(q·M)) points:
//!
//!   H(r, q) = #{j : s_j ≠ s_{j+L mod M}} / #{j : both covered},
//!
//! over the pairs whose points are both in a rod. Beside it, the well-mixed value of the same
//! ring, H_mix(r) = 1 − Σ_k p_k² with p_k the share of the covered points of strain k: what
//! H would be if the ring's strains were placed independently of position.
//!
//! What it shows. Sectors of fixed angles (boundaries that move radially, the pattern inflating
//! with the front) give an H(r, q) that does not change with r; boundaries that wander and
//! annihilate (coarsening) make it fall with r at every fixed q. A cell-scale mixture gives
//! H = H_mix at every lag longer than a cell. Unlike a count of sectors with a minimum arc
//! length, H at a fixed angle does not grow with r by inflation alone.

use crate::sectors::RingSampler;
use crate::snapshot::Snapshot;
use crate::strain_labels::{positive, strain_labels, StrainSpaceError};
use serde::Serialize;

/// Parameters of [`heterozygosity_versus_radius`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct HeterozygosityParams {
    /// Distance between rings (and the first ring's radius), in l0. Default 1.
    pub ring_spacing: f64,
    /// Arc length between the points of a ring, in d0. Default 0.5.
    pub arc_step: f64,
    /// Angular lags, in turns (fractions of 2π), each in (0, 1/2]. Default 1/64, 1/32, 1/16,
    /// 1/8, 1/4.
    pub lags: Vec<f64>,
}

impl Default for HeterozygosityParams {
    fn default() -> Self {
        HeterozygosityParams {
            ring_spacing: 1.0,
            arc_step: 0.5,
            lags: vec![1.0 / 64.0, 1.0 / 32.0, 1.0 / 16.0, 0.125, 0.25],
        }
    }
}

/// H at one lag of one ring.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct LagHeterozygosity {
    /// The lag asked for, in turns.
    pub lag: f64,
    /// The lag used, in points of the ring (L).
    pub lag_points: usize,
    /// Its arc length, 2πr·L/M, in l0.
    pub arc: f64,
    /// Pairs with both points in a rod.
    pub pairs: usize,
    /// `None` when no pair is covered.
    pub h: Option<f64>,
}

/// One ring.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct HeterozygosityRing {
    pub r: f64,
    /// Points on the ring (M).
    pub points: usize,
    /// Fraction of them inside a rod.
    pub covered: f64,
    /// 1 − Σ p_k² over the covered points; `None` on a ring with none.
    pub h_mixed: Option<f64>,
    /// One per lag of the parameters, in their order.
    pub lags: Vec<LagHeterozygosity>,
}

/// Rings at r = k·ring_spacing, k = 1, 2, … out to the farthest rod tip from `centre`.
pub fn heterozygosity_versus_radius(
    snap: &Snapshot,
    strains: usize,
    centre: (f64, f64),
    p: &HeterozygosityParams,
) -> Result<Vec<HeterozygosityRing>, StrainSpaceError> {
    let spacing = positive("ring_spacing", p.ring_spacing)?;
    let step = positive("arc_step", p.arc_step)? * snap.diameter;
    if let Some(q) = p.lags.iter().find(|&&q| !(q > 0.0 && q <= 0.5)) {
        return Err(StrainSpaceError::BadParams(format!("lag = {q} turns must be in (0, 0.5]")));
    }
    let labels = strain_labels(snap, strains)?;
    let rings = RingSampler::new(snap, &labels, centre, spacing, step)
        .map(|(r, points)| {
            let m = points.len();
            let lags = p
                .lags
                .iter()
                .map(|&q| {
                    let l = ((q * m as f64).round() as usize).max(1);
                    let (pairs, h) = lag_heterozygosity(&points, l);
                    LagHeterozygosity {
                        lag: q,
                        lag_points: l,
                        arc: std::f64::consts::TAU * r * l as f64 / m as f64,
                        pairs,
                        h,
                    }
                })
                .collect();
            let covered = points.iter().flatten().count();
            HeterozygosityRing {
                r,
                points: m,
                covered: covered as f64 / m as f64,
                h_mixed: mixed_heterozygosity(&points, strains),
                lags,
            }
        })
        .collect();
    Ok(rings)
}

/// (covered pairs, their share of different strains) of the pairs (j, j + lag mod M) of the
/// cyclic sequence `points`.
pub fn lag_heterozygosity(points: &[Option<u32>], lag: usize) -> (usize, Option<f64>) {
    let m = points.len();
    let (mut pairs, mut differ) = (0usize, 0usize);
    for j in 0..m {
        if let (Some(a), Some(b)) = (points[j], points[(j + lag) % m]) {
            pairs += 1;
            differ += (a != b) as usize;
        }
    }
    (pairs, (pairs > 0).then(|| differ as f64 / pairs as f64))
}

/// 1 − Σ_k p_k² over the covered points; `None` when none is covered.
pub fn mixed_heterozygosity(points: &[Option<u32>], strains: usize) -> Option<f64> {
    let mut counts = vec![0usize; strains];
    for s in points.iter().flatten() {
        counts[*s as usize] += 1;
    }
    let n: usize = counts.iter().sum();
    (n > 0).then(|| 1.0 - counts.iter().map(|&c| (c as f64 / n as f64).powi(2)).sum::<f64>())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::Rod;

    fn runs(parts: &[(u32, usize)]) -> Vec<Option<u32>> {
        parts.iter().flat_map(|&(s, n)| vec![Some(s); n]).collect()
    }

    /// k sectors of equal width w = M/k points: a lag of L ≤ w points crosses each of the k
    /// boundaries in L pairs, so H = kL/M exactly; alternating points give 1 at odd lags, 0 at
    /// even ones; uncovered points drop their pairs.
    #[test]
    fn exact_on_sequences() {
        let halves = runs(&[(0, 64), (1, 64)]);
        for l in [1, 5, 32, 64] {
            assert_eq!(lag_heterozygosity(&halves, l), (128, Some(2.0 * l as f64 / 128.0)));
        }
        let quarters = runs(&[(0, 32), (1, 32), (2, 32), (3, 32)]);
        for l in [1, 8, 32] {
            assert_eq!(lag_heterozygosity(&quarters, l), (128, Some(4.0 * l as f64 / 128.0)));
        }
        assert_eq!(lag_heterozygosity(&quarters, 64), (128, Some(1.0)));
        let alternating: Vec<Option<u32>> = (0..40).map(|j| Some(j % 2)).collect();
        assert_eq!(lag_heterozygosity(&alternating, 3), (40, Some(1.0)));
        assert_eq!(lag_heterozygosity(&alternating, 4), (40, Some(0.0)));
        let holes = [Some(0), None, Some(1), None];
        assert_eq!(lag_heterozygosity(&holes, 2), (2, Some(1.0)));
        assert_eq!(lag_heterozygosity(&holes, 1), (0, None));
        assert_eq!(mixed_heterozygosity(&quarters, 4), Some(0.75));
        assert_eq!(mixed_heterozygosity(&[None, None], 2), None);
    }

    /// A rod-filled disk of radius 12 (rods of length 0.5 along x, as in the sectors test):
    /// with strain ⌊k·angle/2π⌋ every ring from r = 4 gives H = k·q (the boundaries' jagged rod
    /// ends add a few pairs: within 0.02 + 10 %); with independent strains (a hash of the rod's
    /// index, 1/2 each) H = H_mix = 1/2 at every lag longer than a rod (within 0.05, the ring's few hundred rods).
    #[test]
    fn sectors_and_a_random_mixture_in_a_disk() {
        let disk = |strain: &dyn Fn(usize, f64) -> u32| {
            let mut rods = Vec::new();
            for i in -25..=25 {
                for j in -140..=140 {
                    let (x, y) = (0.5 * i as f64 + 0.25 * (j % 2) as f64, 0.09 * j as f64);
                    if x.hypot(y) <= 12.0 {
                        let a = y.atan2(x).rem_euclid(std::f64::consts::TAU);
                        rods.push(Rod { strain: Some(strain(rods.len(), a)), ..Rod::new(x, y, 0.0, 0.5) });
                    }
                }
            }
            Snapshot::new(rods, 0.1, 0.0)
        };
        let p = HeterozygosityParams::default();
        for k in [2u32, 4] {
            let snap = disk(&|_, a| ((a / std::f64::consts::TAU * k as f64) as u32).min(k - 1));
            let rings = heterozygosity_versus_radius(&snap, k as usize, (0.0, 0.0), &p).unwrap();
            for g in rings.iter().filter(|g| g.r >= 4.0 && g.r <= 11.0) {
                assert!((g.h_mixed.unwrap() - (1.0 - 1.0 / k as f64)).abs() < 0.02, "{g:?}");
                for h in g.lags.iter().filter(|h| h.lag * k as f64 <= 1.0) {
                    let want = k as f64 * h.lag_points as f64 / g.points as f64;
                    let got = h.h.unwrap();
                    assert!(
                        (got - want).abs() < 0.02 + 0.1 * want,
                        "k = {k}, r = {}, lag {}: {got} against {want}",
                        g.r,
                        h.lag
                    );
                }
            }
        }
        let hash = |i: usize| {
            // splitmix64's finaliser: independent bits for consecutive indices
            let mut z = (i as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 63) as u32
        };
        let snap = disk(&|i, _| hash(i));
        let rings = heterozygosity_versus_radius(&snap, 2, (0.0, 0.0), &p).unwrap();
        for g in rings.iter().filter(|g| g.r >= 4.0 && g.r <= 11.0) {
            assert!((g.h_mixed.unwrap() - 0.5).abs() < 0.01, "{g:?}");
            // lags longer than a rod (0.6 from tip to tip): two points in one rod share its strain
            for h in g.lags.iter().filter(|h| h.arc > 0.6) {
                assert!((h.h.unwrap() - 0.5).abs() < 0.05, "r = {}, lag {}: {:?}", g.r, h.lag, h.h);
            }
        }
    }

    #[test]
    fn bad_lags_are_named() {
        let snap = Snapshot::new(vec![Rod { strain: Some(0), ..Rod::new(0.0, 0.0, 0.0, 0.5) }], 0.1, 0.0);
        for lags in [vec![0.0], vec![0.6], vec![f64::NAN]] {
            let p = HeterozygosityParams { lags, ..Default::default() };
            let e = heterozygosity_versus_radius(&snap, 1, (0.0, 0.0), &p).unwrap_err();
            assert!(e.to_string().contains("lag"), "{e}");
        }
    }
}
