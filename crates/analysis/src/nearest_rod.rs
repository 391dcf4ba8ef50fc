//! Nearest rod backbone to a point, within a reach: a cell list of the backbones, for the
//! spatial strain measures that sample the colony at points (`sectors`, `clone_shape`).
//!
//! Every rod is entered in each cell that its backbone's bounding box, grown by the reach,
//! overlaps, so a query needs only the cell holding the point: every backbone within reach of
//! the point is in that cell.

use crate::neighbors::{backbone, backbone_bounds};
use crate::snapshot::Snapshot;
use colony_geometry::{distance_point_segment, Vec2};

/// Backbones binned for [`NearestRod::nearest`].
pub struct NearestRod {
    bbs: Vec<(Vec2, Vec2)>,
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Rods of cell c: `members[start[c]..start[c + 1]]`, ascending.
    start: Vec<usize>,
    members: Vec<u32>,
    reach: f64,
}

impl NearestRod {
    /// Bins the rods of `snap` for queries within `reach` (> 0, finite; rods finite).
    pub fn new(snap: &Snapshot, reach: f64) -> Self {
        let bbs: Vec<(Vec2, Vec2)> = (0..snap.rods.len()).map(|i| backbone(snap, i)).collect();
        let (x0, y0, x1, y1) = if bbs.is_empty() { (0.0, 0.0, 0.0, 0.0) } else { backbone_bounds(bbs.iter().copied()) };
        let (x0, y0) = (x0 - reach, y0 - reach);
        let (w, h) = (x1 + reach - x0, y1 + reach - y0);
        // cells of 2·reach, coarser when that would give more than ~4 cells per rod
        let cell = (2.0 * reach).max((w * h / (4.0 * bbs.len().max(1) as f64)).sqrt());
        let nx = (w / cell).floor() as usize + 1;
        let ny = (h / cell).floor() as usize + 1;
        let span = |lo: f64, hi: f64, o: f64, n: usize| {
            let a = (((lo - reach - o) / cell).floor().max(0.0) as usize).min(n - 1);
            let b = (((hi + reach - o) / cell).floor().max(0.0) as usize).min(n - 1);
            a..=b
        };
        let mut count = vec![0usize; nx * ny + 1];
        let boxes: Vec<_> = bbs
            .iter()
            .map(|&(a, b)| (span(a[0].min(b[0]), a[0].max(b[0]), x0, nx), span(a[1].min(b[1]), a[1].max(b[1]), y0, ny)))
            .collect();
        for (xs, ys) in &boxes {
            for j in ys.clone() {
                for i in xs.clone() {
                    count[j * nx + i + 1] += 1;
                }
            }
        }
        for c in 0..nx * ny {
            count[c + 1] += count[c];
        }
        let mut fill = count.clone();
        let mut members = vec![0u32; count[nx * ny]];
        for (r, (xs, ys)) in boxes.iter().enumerate() {
            for j in ys.clone() {
                for i in xs.clone() {
                    members[fill[j * nx + i]] = r as u32;
                    fill[j * nx + i] += 1;
                }
            }
        }
        NearestRod { bbs, x0, y0, cell, nx, ny, start: count, members, reach }
    }

    /// The distance from `p` to the nearest backbone of a rod `accept`s, and that rod (the
    /// lower index on a tie), when it is closer than the reach.
    pub fn nearest(&self, p: Vec2, accept: impl Fn(usize) -> bool) -> Option<(f64, usize)> {
        let (fi, fj) = ((p[0] - self.x0) / self.cell, (p[1] - self.y0) / self.cell);
        if !(fi >= 0.0 && fj >= 0.0 && (fi as usize) < self.nx && (fj as usize) < self.ny) {
            return None;
        }
        let c = fj as usize * self.nx + fi as usize;
        let mut best: Option<(f64, usize)> = None;
        for &r in &self.members[self.start[c]..self.start[c + 1]] {
            let r = r as usize;
            if !accept(r) {
                continue;
            }
            let (a, b) = self.bbs[r];
            let d = distance_point_segment(p, a, b);
            if d < self.reach && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, r));
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alleles::{splitmix64, unit_f64};
    use crate::snapshot::Rod;

    /// Against a loop over every rod, at random points of a random patch.
    #[test]
    fn nearest_matches_brute_force() {
        let mut k = 11u64;
        let mut u = || {
            k = splitmix64(k);
            unit_f64(k)
        };
        let rods: Vec<Rod> = (0..300).map(|_| Rod::new(6.0 * u(), 4.0 * u(), 6.3 * u(), 0.1 + 0.9 * u())).collect();
        let snap = Snapshot::new(rods, 0.1, 0.0);
        let reach = 0.15;
        let nr = NearestRod::new(&snap, reach);
        let mut hits = 0;
        for _ in 0..5000 {
            let p = [7.0 * u() - 0.5, 5.0 * u() - 0.5];
            let even = |r: usize| r.is_multiple_of(2);
            let brute = (0..snap.rods.len())
                .filter(|&r| even(r))
                .map(|r| {
                    let (a, b) = backbone(&snap, r);
                    (distance_point_segment(p, a, b), r)
                })
                .filter(|&(d, _)| d < reach)
                .fold(None, |best: Option<(f64, usize)>, (d, r)| match best {
                    Some((bd, _)) if bd <= d => best,
                    _ => Some((d, r)),
                });
            assert_eq!(nr.nearest(p, even), brute, "{p:?}");
            hits += brute.is_some() as usize;
        }
        assert!(hits > 500, "{hits}");
    }
}
