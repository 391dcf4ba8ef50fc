//! Verlet pair list with a skin, built from a cell list in O(N).
//!
//! Two rods can touch only if their backbones are closer than d0. The list
//! holds every pair whose backbones were closer than d0 + skin at build time;
//! it stays complete while no backbone point has moved more than skin/2
//! (bounded per cell by |Δr| + |Δθ|·b + |Δb|, b the half backbone length).
//! At each build the cells are sorted by bin (row-major), so neighbours sit
//! close in memory. Everything here is deterministic: bins are filled in cell
//! order and pairs are emitted in (i, j) order whatever the thread count.

use crate::colony::Colony;
use crate::geometry::closest_points_segment_segment;
use rayon::prelude::*;

/// The pair list and what is needed to know when it expires.
#[derive(Clone, Debug, Default)]
pub struct VerletList {
    /// pairs (i, j), i < j, in memory-index space, sorted
    pub pairs: Vec<[u32; 2]>,
    /// CSR adjacency for the per-cell gather: entries of cell i are
    /// `adj[adj_start[i]..adj_start[i+1]]`, each `pair_index << 1 | side`
    /// (side 0: the cell is the first of the pair), in increasing pair index.
    pub adj_start: Vec<u32>,
    pub adj: Vec<u32>,
    ref_x: Vec<f64>,
    ref_y: Vec<f64>,
    ref_theta: Vec<f64>,
    ref_half: Vec<f64>,
    /// skin used at build (absolute length)
    pub skin: f64,
    valid: bool,
}

#[inline]
fn half_backbone(length: f64, d0: f64) -> f64 {
    0.5 * (length - d0).max(0.0)
}

impl VerletList {
    /// Mark the list stale (after divisions change the cell set).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    pub fn is_valid(&self) -> bool {
        self.valid
    }

    /// Cell i's entries of `adj` (pair index × 2 + which side of the pair i is).
    #[inline]
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.adj[self.adj_start[i] as usize..self.adj_start[i + 1] as usize]
    }

    /// True when the list may miss a contact: stale, or some cell moved more than skin/2.
    pub fn needs_rebuild(&self, c: &Colony, d0: f64) -> bool {
        if !self.valid || self.ref_x.len() != c.len() {
            return true;
        }
        let lim = 0.5 * self.skin;
        (0..c.len()).into_par_iter().with_min_len(crate::forces::MIN_CHUNK).any(|i| {
            let dx = c.x[i] - self.ref_x[i];
            let dy = c.y[i] - self.ref_y[i];
            let b = half_backbone(c.length[i], d0);
            let disp = (dx * dx + dy * dy).sqrt() + (c.theta[i] - self.ref_theta[i]).abs() * b + (b - self.ref_half[i]).abs();
            disp > lim
        })
    }

    /// Sort the colony spatially and rebuild the list. `skin` is an absolute length.
    pub fn rebuild(&mut self, c: &mut Colony, d0: f64, skin: f64) {
        let n = c.len();
        self.skin = skin;
        let max_len = c.length.iter().cloned().fold(0.0, f64::max);
        let reach = 2.0 * half_backbone(max_len, d0) + d0 + skin;
        let (mut xmin, mut ymin, mut xmax, mut ymax) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for i in 0..n {
            xmin = xmin.min(c.x[i]);
            ymin = ymin.min(c.y[i]);
            xmax = xmax.max(c.x[i]);
            ymax = ymax.max(c.y[i]);
        }
        let w = reach.max(1e-9);
        let nx = (((xmax - xmin) / w).floor() as usize + 1).max(1);
        let ny = (((ymax - ymin) / w).floor() as usize + 1).max(1);
        let bin_of = |x: f64, y: f64| -> usize {
            let bx = (((x - xmin) / w) as usize).min(nx - 1);
            let by = (((y - ymin) / w) as usize).min(ny - 1);
            by * nx + bx
        };
        // spatial sort: by bin, ties by id (ids are unique, so the order is total)
        let keys: Vec<(usize, u64)> = (0..n).map(|i| (bin_of(c.x[i], c.y[i]), c.id[i])).collect();
        let mut perm: Vec<u32> = (0..n as u32).collect();
        perm.sort_unstable_by_key(|&k| keys[k as usize]);
        c.permute(&perm);
        // bins as CSR over the now-sorted cells
        let nbins = nx * ny;
        let mut bin_start = vec![0u32; nbins + 1];
        let bins: Vec<usize> = perm.iter().map(|&k| keys[k as usize].0).collect();
        for &b in &bins {
            bin_start[b + 1] += 1;
        }
        for b in 0..nbins {
            bin_start[b + 1] += bin_start[b];
        }
        // cells are sorted by bin, so cells of bin b are bin_start[b]..bin_start[b+1]
        let half: Vec<f64> = c.length.iter().map(|&l| half_backbone(l, d0)).collect();
        let axis: Vec<[f64; 2]> = c.theta.iter().map(|&t| [t.cos(), t.sin()]).collect();
        let cut = d0 + skin;
        let cut2 = cut * cut;
        let per_cell: Vec<Vec<u32>> = (0..n)
            .into_par_iter()
            .with_min_len(64)
            .map(|i| {
                let b = bins[i];
                let (bx, by) = (b % nx, b / nx);
                let mut out = Vec::new();
                for oy in by.saturating_sub(1)..=(by + 1).min(ny - 1) {
                    for ox in bx.saturating_sub(1)..=(bx + 1).min(nx - 1) {
                        let nb = oy * nx + ox;
                        for j in bin_start[nb] as usize..bin_start[nb + 1] as usize {
                            if j <= i {
                                continue;
                            }
                            let dx = c.x[i] - c.x[j];
                            let dy = c.y[i] - c.y[j];
                            let r = half[i] + half[j] + cut;
                            if dx * dx + dy * dy >= r * r {
                                continue;
                            }
                            let cp = closest_points_segment_segment([c.x[i], c.y[i]], axis[i], half[i], [c.x[j], c.y[j]], axis[j], half[j]);
                            if cp.dist2 < cut2 {
                                out.push(j as u32);
                            }
                        }
                    }
                }
                out.sort_unstable();
                out
            })
            .collect();
        self.pairs.clear();
        for (i, js) in per_cell.iter().enumerate() {
            self.pairs.extend(js.iter().map(|&j| [i as u32, j]));
        }
        // CSR adjacency
        let mut deg = vec![0u32; n + 1];
        for p in &self.pairs {
            deg[p[0] as usize + 1] += 1;
            deg[p[1] as usize + 1] += 1;
        }
        for i in 0..n {
            deg[i + 1] += deg[i];
        }
        let mut fill = deg.clone();
        self.adj = vec![0; 2 * self.pairs.len()];
        for (k, p) in self.pairs.iter().enumerate() {
            for side in 0..2 {
                let cell = p[side] as usize;
                self.adj[fill[cell] as usize] = (k as u32) << 1 | side as u32;
                fill[cell] += 1;
            }
        }
        self.adj_start = deg;
        self.ref_x = c.x.clone();
        self.ref_y = c.y.clone();
        self.ref_theta = c.theta.clone();
        self.ref_half = half;
        self.valid = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{uniform, Purpose};

    fn random_colony(n: usize, box_: f64) -> Colony {
        let mut c = Colony::default();
        for i in 0..n as u64 {
            let u = |k| uniform(11, i, Purpose::Initial, k);
            c.push(box_ * u(0), box_ * u(1), 6.3 * u(2), 0.5 + 0.5 * u(3), 1.0, i);
        }
        c
    }

    #[test]
    fn finds_exactly_the_brute_force_pairs() {
        let d0 = 0.1;
        let skin = 0.05;
        let mut c = random_colony(600, 6.0);
        let mut vl = VerletList::default();
        vl.rebuild(&mut c, d0, skin);
        let mut want = Vec::new();
        for i in 0..c.len() {
            for j in i + 1..c.len() {
                let (hi, hj) = (half_backbone(c.length[i], d0), half_backbone(c.length[j], d0));
                let cp = closest_points_segment_segment(
                    [c.x[i], c.y[i]], [c.theta[i].cos(), c.theta[i].sin()], hi,
                    [c.x[j], c.y[j]], [c.theta[j].cos(), c.theta[j].sin()], hj,
                );
                if cp.dist2 < (d0 + skin).powi(2) {
                    want.push([i as u32, j as u32]);
                }
            }
        }
        assert!(!want.is_empty());
        assert_eq!(vl.pairs, want);
        // adjacency lists every pair twice, once per side
        assert_eq!(vl.adj.len(), 2 * want.len());
        for i in 0..c.len() {
            for &e in &vl.adj[vl.adj_start[i] as usize..vl.adj_start[i + 1] as usize] {
                assert_eq!(vl.pairs[(e >> 1) as usize][(e & 1) as usize], i as u32);
            }
        }
    }

    #[test]
    fn expires_after_half_skin_motion() {
        let d0 = 0.1;
        let mut c = random_colony(50, 3.0);
        let mut vl = VerletList::default();
        vl.rebuild(&mut c, d0, 0.04);
        assert!(!vl.needs_rebuild(&c, d0));
        c.x[3] += 0.019;
        assert!(!vl.needs_rebuild(&c, d0));
        c.x[3] += 0.002;
        assert!(vl.needs_rebuild(&c, d0));
    }
}
