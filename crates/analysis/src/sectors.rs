//! Number of monoclonal sectors versus radius: on rings of radius r about the colony's centre,
//! the number of strain changes along the ring, with runs shorter than an arc length
//! `min_run` taken for noise.
//!
//! Estimator. On the ring of radius r, M = ⌈2πr/s⌉ points at angles 2πj/M (s = `arc_step`·d0)
//! each take the strain of the rod whose backbone is nearest, if the point lies inside a rod
//! (nearer than d0/2 to a backbone); points in no rod are dropped (the gaps between rods, and
//! the outside where the ring leaves the colony), so the covered points, in angular order and
//! closed into a cycle, form runs of one strain each. The raw count is the number of runs
//! (when there are ≥ 2; 0 for a ring of one strain). A single cell crossing the ring makes a
//! run of at most its length (≤ the longest rod); so, as long as a run shorter than `min_run`
//! of arc (its points × 2πr/M) is left, the shortest such run (the first at angles from 0 on a
//! tie) is merged into its neighbours: into both, joining them, when they are of one strain
//! (a single foreign cell inside a sector), else into the longer one (the earlier on a tie).
//! `changes` is the number of runs left (0 if one), and `sectors` = max(changes, 1) for a ring
//! with a covered point (0 for a ring with none). A sector narrower than `min_run` at radius r
//! is not counted there; with the default 2 l0 a sector is counted from radii where it is two
//! cell lengths wide.

use crate::nearest_rod::NearestRod;
use crate::snapshot::Snapshot;
use crate::strain_labels::{positive, strain_labels, StrainSpaceError};
use serde::Serialize;

/// Parameters of [`sectors_versus_radius`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SectorParams {
    /// Distance between rings (and the first ring's radius), in l0. Default 1.
    pub ring_spacing: f64,
    /// Arc length between the points of a ring, in d0. Default 0.5.
    pub arc_step: f64,
    /// Shortest run of one strain counted as a sector, arc length in l0. Default 2.
    pub min_run: f64,
}

impl Default for SectorParams {
    fn default() -> Self {
        SectorParams { ring_spacing: 1.0, arc_step: 0.5, min_run: 2.0 }
    }
}

/// One ring.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Ring {
    pub r: f64,
    /// Points on the ring.
    pub points: usize,
    /// Fraction of them inside a rod.
    pub covered: f64,
    /// Runs of one strain before the filter (0 for a single run).
    pub raw_changes: usize,
    /// Runs left after merging those shorter than `min_run` (0 for a single run).
    pub changes: usize,
    /// max(changes, 1), or 0 on a ring with no covered point.
    pub sectors: usize,
}

/// Rings at r = k·ring_spacing, k = 1, 2, … out to the farthest rod tip from `centre`.
pub fn sectors_versus_radius(
    snap: &Snapshot,
    strains: usize,
    centre: (f64, f64),
    p: &SectorParams,
) -> Result<Vec<Ring>, StrainSpaceError> {
    let spacing = positive("ring_spacing", p.ring_spacing)?;
    let step = positive("arc_step", p.arc_step)? * snap.diameter;
    positive("min_run", p.min_run)?;
    let labels = strain_labels(snap, strains)?;
    let out = RingSampler::new(snap, &labels, centre, spacing, step)
        .map(|(r, points)| {
            let m = points.len();
            let seq: Vec<u32> = points.into_iter().flatten().collect();
            let arc = std::f64::consts::TAU * r / m as f64;
            let (raw, changes) = count_changes(&seq, arc, p.min_run);
            let sectors = if seq.is_empty() { 0 } else { changes.max(1) };
            Ring { r, points: m, covered: seq.len() as f64 / m as f64, raw_changes: raw, changes, sectors }
        })
        .collect();
    Ok(out)
}

/// The rings r = k·spacing, k = 1, 2, … out to the farthest rod tip from the centre, each as
/// (r, the strain at each of its M = max(⌈2πr/step⌉, 8) points at angles 2πj/M, `None` where
/// the point is in no rod): the sampling of [`sectors_versus_radius`] and of
/// [`crate::ring_heterozygosity`].
pub(crate) struct RingSampler<'a> {
    near: NearestRod,
    labels: &'a [u32],
    centre: (f64, f64),
    spacing: f64,
    step: f64,
    r_max: f64,
    k: usize,
}

impl<'a> RingSampler<'a> {
    pub(crate) fn new(snap: &Snapshot, labels: &'a [u32], centre: (f64, f64), spacing: f64, step: f64) -> Self {
        let r_max =
            snap.rods.iter().map(|r| (r.x - centre.0).hypot(r.y - centre.1) + 0.5 * r.length).fold(0.0, f64::max);
        RingSampler { near: NearestRod::new(snap, 0.5 * snap.diameter), labels, centre, spacing, step, r_max, k: 1 }
    }
}

impl Iterator for RingSampler<'_> {
    type Item = (f64, Vec<Option<u32>>);

    fn next(&mut self) -> Option<Self::Item> {
        let r = self.k as f64 * self.spacing;
        if r > self.r_max {
            return None;
        }
        self.k += 1;
        let m = ((std::f64::consts::TAU * r / self.step).ceil() as usize).max(8);
        let points = (0..m)
            .map(|j| {
                let a = std::f64::consts::TAU * j as f64 / m as f64;
                let p = [self.centre.0 + r * a.cos(), self.centre.1 + r * a.sin()];
                self.near.nearest(p, |_| true).map(|(_, i)| self.labels[i])
            })
            .collect();
        Some((r, points))
    }
}

/// (raw runs, runs after the filter) of the cyclic sequence `seq` whose points are `arc` apart;
/// 0 for a single run (see the module docs).
pub fn count_changes(seq: &[u32], arc: f64, min_run: f64) -> (usize, usize) {
    let mut runs: Vec<(u32, usize)> = Vec::new();
    for &s in seq {
        match runs.last_mut() {
            Some((t, n)) if *t == s => *n += 1,
            _ => runs.push((s, 1)),
        }
    }
    if runs.len() > 1 && runs[0].0 == runs[runs.len() - 1].0 {
        let (_, n) = runs.pop().expect("two runs");
        runs[0].1 += n;
    }
    let count = |runs: &[(u32, usize)]| if runs.len() > 1 { runs.len() } else { 0 };
    let raw = count(&runs);
    while runs.len() > 1 {
        let (i, &(_, n)) = runs.iter().enumerate().min_by_key(|&(i, &(_, n))| (n, i)).expect("runs");
        if n as f64 * arc >= min_run {
            break;
        }
        let len = runs.len();
        let (prev, next) = ((i + len - 1) % len, (i + 1) % len);
        if prev == next {
            runs[prev].1 += n;
            runs.remove(i);
        } else if runs[prev].0 == runs[next].0 {
            runs[prev].1 += n + runs[next].1;
            // remove i and next, the higher index first
            let (a, b) = (i.max(next), i.min(next));
            runs.remove(a);
            runs.remove(b);
        } else {
            let to = if runs[next].1 > runs[prev].1 { next } else { prev };
            runs[to].1 += n;
            runs.remove(i);
        }
    }
    (raw, count(&runs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::Rod;

    /// A disk of radius 12 filled with rods of length 0.5 along x (0.5 apart along x, 0.09
    /// across), strain ⌊k·angle/2π⌋: k sectors. Every 37th rod is given another strain (single
    /// cell noise); the raw count sees them, the filtered one gives k on every ring from r = 4.
    #[test]
    fn k_angular_sectors_give_k_with_single_cell_noise() {
        for k in [1u32, 2, 3, 5, 7] {
            let mut rods = Vec::new();
            let mut n = 0;
            for i in -25..=25 {
                for j in -140..=140 {
                    let (x, y) = (0.5 * i as f64 + 0.25 * (j % 2) as f64, 0.09 * j as f64);
                    if x.hypot(y) > 12.0 {
                        continue;
                    }
                    let a = y.atan2(x).rem_euclid(std::f64::consts::TAU);
                    let mut s = ((a / std::f64::consts::TAU * k as f64) as u32).min(k - 1);
                    n += 1;
                    if n % 37 == 0 {
                        s = (s + 1) % k.max(2);
                    }
                    rods.push(Rod { strain: Some(s), ..Rod::new(x, y, 0.0, 0.5) });
                }
            }
            let snap = Snapshot::new(rods, 0.1, 0.0);
            let rings = sectors_versus_radius(&snap, k.max(2) as usize, (0.0, 0.0), &SectorParams::default()).unwrap();
            let inner: Vec<&Ring> = rings.iter().filter(|g| g.r >= 4.0 && g.r <= 11.0).collect();
            assert_eq!(inner.len(), 8);
            for g in inner {
                assert!(g.covered > 0.9, "{g:?}");
                assert!(g.raw_changes > k as usize + 2, "k = {k}: the noise must be seen: {g:?}");
                assert_eq!(g.sectors, k as usize, "k = {k}: {g:?}");
                assert_eq!(g.changes, if k == 1 { 0 } else { k as usize });
            }
        }
    }

    #[test]
    fn runs_are_merged_shortest_first() {
        // A×10 B×1 A×10 C×4 → B joins the As, then C (4 < 5) goes: one run
        let seq: Vec<u32> = [(0, 10), (1, 1), (0, 10), (2, 4)].iter().flat_map(|&(s, n)| vec![s; n]).collect();
        assert_eq!(count_changes(&seq, 1.0, 5.0), (4, 0));
        // A×10 B×6 C×2 D×8 with min 5: C goes to D (longer), leaving A B D
        let seq: Vec<u32> = [(0, 10), (1, 6), (2, 2), (3, 8)].iter().flat_map(|&(s, n)| vec![s; n]).collect();
        assert_eq!(count_changes(&seq, 1.0, 5.0), (4, 3));
        // the cycle closes: B A … A B is two runs
        assert_eq!(count_changes(&[1, 0, 0, 0, 1], 1.0, 0.5), (2, 2));
        assert_eq!(count_changes(&[], 1.0, 0.5), (0, 0));
    }
}
