//! Verlet pair list with a skin, built from a cell list in O(N).
//!
//! Two rods can touch only if their backbones are closer than d0. The list
//! holds every pair whose backbones were closer than d0 + skin at build time;
//! it stays complete while no backbone point has moved more than skin/2
//! (bounded per cell by |Δr| + |Δθ|·b + |Δb|, b the half backbone length).
//! At each build the cells are sorted by bin (row-major), so neighbours sit
//! close in memory. The bins are a dense grid over the bounding box while it has at most
//! 16 bins per cell; rods far apart (a bounding box of 10⁷ l0) get a sparse grid of the
//! occupied bins only, with the same sort, pairs and pair order, so memory and work
//! follow the number of rods, not their coordinates. Everything here is deterministic: bins are filled in cell
//! order and pairs are emitted in (i, j) order whatever the thread count.
//!
//! When only a few cells have left their budget (the implicit solver's Newton
//! iterates: typically 1–20 of 16,000 rods), [`VerletList::refresh_cells`] adds
//! their new pairs and resets just their references, without the sort and the
//! full search (measured from a 16,384-rod state: one rebuild ≈ 8 ms on 2 threads).
//!
//! [`NeighborStage`] owns the list and the one policy for keeping it current, which
//! the simulation (before each step, after divisions) and the implicit solver (at its
//! iterates) both ask: current → nothing; a few cells left their budget → refresh just
//! those, where the stage is set to refresh; otherwise → rebuild with the spatial sort,
//! reporting the permutation so callers can carry it to per-cell data of their own.

use crate::colony::Colony;
use crate::parallel::MIN_CHUNK;
use colony_geometry::closest_points_segment_segment;
use rayon::prelude::*;

/// The pair list and what is needed to know when it expires.
#[derive(Clone, Debug, Default)]
pub struct VerletList {
    /// pairs (i, j), i < j, in memory-index space: sorted after a full build, with the
    /// pairs a refresh added appended after them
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
    /// the bins of the last full build (cells sorted by bin): origin, width, columns, rows, CSR starts
    grid: Grid,
    /// cells and pairs at the last full build (a refresh declines once the list has grown
    /// far beyond them: the memory order and the stale pairs then cost more than a build)
    built_cells: usize,
    built_pairs: usize,
}

/// A refresh handles at most 1/REFRESH_SHARE of the cells; more, and a full build is cheaper.
const REFRESH_SHARE: usize = 64;

/// The cell bins of the last full build, kept for [`VerletList::refresh_cells`]:
/// origin, width, columns, rows, the cells of each bin over the sorted cells, and each
/// cell's centre when it was binned.
#[derive(Clone, Debug, Default)]
struct Grid {
    x0: f64,
    y0: f64,
    w: f64,
    nx: u64,
    ny: u64,
    bins: Bins,
    x: Vec<f64>,
    y: Vec<f64>,
}

/// A dense grid is used while it has at most this many bins per cell (plus
/// [`DENSE_BINS_MIN`]); a larger bounding box — rods far apart — gets a sparse grid of
/// its occupied bins only, so memory and work follow the number of rods, not the
/// coordinates. Both bin the cells the same way (row-major bins of width `w`) and give
/// the same sort, pairs and pair order; only the lookup differs.
const DENSE_BINS_PER_CELL: u64 = 16;
const DENSE_BINS_MIN: u64 = 1 << 16;

/// Which sorted cells lie in which bin (the cells are sorted by bin, row-major).
#[derive(Clone, Debug)]
enum Bins {
    /// CSR over every bin of the grid: the cells of bin `by·nx + bx` are `start[b]..start[b+1]`
    Dense { start: Vec<u32> },
    /// only the occupied bins, as (by, bx) in increasing order, with CSR starts over them
    Sparse { keys: Vec<(u64, u64)>, start: Vec<u32> },
}

impl Default for Bins {
    fn default() -> Self {
        Bins::Dense { start: vec![0] }
    }
}

impl Bins {
    /// Bin the cells (sorted by `keys` = (by, bx) of each sorted cell) on an nx × ny grid:
    /// dense while that has at most [`DENSE_BINS_PER_CELL`] bins per cell (plus
    /// [`DENSE_BINS_MIN`]), else sparse.
    fn new(keys: &[(u64, u64)], nx: u64, ny: u64) -> Bins {
        let dense_max = DENSE_BINS_PER_CELL.saturating_mul(keys.len() as u64).saturating_add(DENSE_BINS_MIN);
        match nx.checked_mul(ny).filter(|&b| b <= dense_max) {
            Some(_) => Bins::dense(keys, nx, ny),
            None => Bins::sparse(keys),
        }
    }

    fn dense(keys: &[(u64, u64)], nx: u64, ny: u64) -> Bins {
        let nbins = (nx * ny) as usize;
        let mut start = vec![0u32; nbins + 1];
        for &(by, bx) in keys {
            start[(by * nx + bx) as usize + 1] += 1;
        }
        for b in 0..nbins {
            start[b + 1] += start[b];
        }
        Bins::Dense { start }
    }

    fn sparse(keys: &[(u64, u64)]) -> Bins {
        let mut occupied: Vec<(u64, u64)> = Vec::new();
        let mut start = Vec::new();
        for (i, &k) in keys.iter().enumerate() {
            if occupied.last() != Some(&k) {
                occupied.push(k);
                start.push(i as u32);
            }
        }
        start.push(keys.len() as u32);
        Bins::Sparse { keys: occupied, start }
    }

    /// The sorted cells in the bins (by, x0..=x1) of one row (contiguous: cells are sorted
    /// row-major), in bin order.
    #[inline]
    fn row(&self, nx: u64, by: u64, x0: u64, x1: u64) -> std::ops::Range<usize> {
        match self {
            Bins::Dense { start } => {
                let b = (by * nx) as usize;
                start[b + x0 as usize] as usize..start[b + x1 as usize + 1] as usize
            }
            Bins::Sparse { keys, start } => {
                let lo = keys.partition_point(|&k| k < (by, x0));
                let hi = keys.partition_point(|&k| k <= (by, x1));
                start[lo] as usize..start[hi] as usize
            }
        }
    }

    /// The number of cells binned.
    fn binned(&self) -> usize {
        match self {
            Bins::Dense { start } | Bins::Sparse { start, .. } => *start.last().unwrap_or(&0) as usize,
        }
    }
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
        (0..c.len()).into_par_iter().with_min_len(MIN_CHUNK).any(|i| self.displacement(c, i, d0) > lim)
    }

    /// How far cell i has moved since its reference: |Δr| + |Δθ|·b + |Δb|, which bounds
    /// the displacement of every backbone point.
    #[inline]
    fn displacement(&self, c: &Colony, i: usize, d0: f64) -> f64 {
        let dx = c.x[i] - self.ref_x[i];
        let dy = c.y[i] - self.ref_y[i];
        let b = half_backbone(c.length[i], d0);
        (dx * dx + dy * dy).sqrt() + (c.theta[i] - self.ref_theta[i]).abs() * b + (b - self.ref_half[i]).abs()
    }

    /// The cells that moved more than skin/2 since their reference, in index order
    /// (empty when the list is stale: call [`VerletList::rebuild`] then).
    pub fn moved_cells(&self, c: &Colony, d0: f64) -> Vec<usize> {
        if !self.valid || self.ref_x.len() != c.len() {
            return Vec::new();
        }
        let lim = 0.5 * self.skin;
        (0..c.len()).into_par_iter().with_min_len(MIN_CHUNK).filter(|&i| self.displacement(c, i, d0) > lim).collect()
    }

    /// Bring a valid list up to date after the cells `moved` (sorted, from
    /// [`VerletList::moved_cells`]) left their budget, without a full rebuild: the cell
    /// order is kept, so nothing else has to be permuted.
    ///
    /// Behaviour: every pair of a moved cell i with another cell j whose backbones are now
    /// closer than d0 + skin + s_j is added (s_j: j's own displacement since its reference,
    /// 0 when j moved too, since its reference is reset as well), and the moved cells'
    /// current positions become their references. Then every pair that can touch before
    /// one of its cells moves skin/2 from its (new or old) reference is in the list: for a
    /// missing pair the distance now is ≥ d0 + skin + s_j, i moves at most skin/2 and j at
    /// most s_j + skin/2 from here. Pairs already listed stay (the list may hold more
    /// than needed; the next full build drops them). New pairs are appended (in sorted
    /// order among themselves), so every pair already listed keeps its index.
    /// Candidates come from the bins of the last full build, searched as much wider as
    /// the farthest any centre has drifted from where it was binned; pairs among the
    /// moved cells are tested directly.
    ///
    /// Returns false, changing nothing, when the refresh would not be local — more than
    /// 1/64 of the cells moved, a centre drifted more than a bin width from where it was
    /// binned, the colony grew by 1/16 (cells added by [`VerletList::add_divided`] are in
    /// no bin and are tested directly) or the list doubled since the last full build — or
    /// the list is stale: rebuild then.
    pub fn refresh_cells(&mut self, c: &Colony, d0: f64, moved: &[usize]) -> bool {
        let cut = d0 + self.skin;
        let n = c.len();
        let local = moved.len() <= n / REFRESH_SHARE
            && 16 * n <= 17 * self.built_cells
            && self.pairs.len() <= 2 * self.built_pairs;
        if !self.valid || self.ref_x.len() != n || !local {
            return false;
        }
        let g = &self.grid;
        // (squared: no square root per cell)
        let drift2 = (0..n)
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|j| (c.x[j] - g.x[j]).powi(2) + (c.y[j] - g.y[j]).powi(2))
            .reduce(|| 0.0, f64::max);
        if !(drift2 <= g.w * g.w) {
            return false;
        }
        let drift = drift2.sqrt();
        let half_max = c.length.iter().map(|&l| half_backbone(l, d0)).fold(0.0, f64::max);
        let is_moved = |j: usize| moved.binary_search(&j).is_ok();
        let binned = g.bins.binned();
        let bin = |v: f64, o: f64, m: u64| -> u64 { (((v - o) / g.w).max(0.0) as u64).min(m - 1) };
        let geom = |i: usize| ([c.x[i], c.y[i]], [c.theta[i].cos(), c.theta[i].sin()], half_backbone(c.length[i], d0));
        let mut added: Vec<[u32; 2]> = Vec::new();
        for (a, &i) in moved.iter().enumerate() {
            let (ci, ui, hi) = geom(i);
            let mut pair_if = |j: usize, reach: f64| {
                let (cj, uj, hj) = geom(j);
                let (dx, dy) = (ci[0] - cj[0], ci[1] - cj[1]);
                let r = hi + hj + reach;
                if dx * dx + dy * dy >= r * r {
                    return;
                }
                if closest_points_segment_segment(ci, ui, hi, cj, uj, hj).dist2 < reach * reach {
                    added.push([i.min(j) as u32, i.max(j) as u32]);
                }
            };
            // other moved cells: both references are reset
            for &j in &moved[a + 1..] {
                pair_if(j, cut);
            }
            // cells added since the last full build are in no bin
            for j in binned..n {
                if j != i && !is_moved(j) {
                    pair_if(j, cut + self.displacement(c, j, d0));
                }
            }
            // the rest, found in the bins of the full build, each centre within `drift` of its
            // bin and the pair's reach at most cut + skin/2 (its displacement margin)
            let r = hi + half_max + cut + 0.5 * self.skin + drift;
            let (x0, x1) = (bin(ci[0] - r, g.x0, g.nx), bin(ci[0] + r, g.x0, g.nx));
            let (y0, y1) = (bin(ci[1] - r, g.y0, g.ny), bin(ci[1] + r, g.y0, g.ny));
            for by in y0..=y1 {
                for j in g.bins.row(g.nx, by, x0, x1) {
                    if j != i && !is_moved(j) {
                        pair_if(j, cut + self.displacement(c, j, d0));
                    }
                }
            }
        }
        added.sort_unstable();
        added.dedup();
        let listed_before = self.pairs.len();
        // appended, so the pairs listed so far keep their index (their terms stay valid)
        for p in added {
            let (a, b) = (p[0] as usize, p[1] as usize);
            // (cells added by add_divided have no adjacency yet, hence no pairs)
            let listed = a + 1 < self.adj_start.len()
                && self
                    .neighbours(a)
                    .iter()
                    .any(|&e| self.pairs[(e >> 1) as usize][1 - (e & 1) as usize] as usize == b);
            if !listed {
                self.pairs.push(p);
            }
        }
        if self.pairs.len() > listed_before || self.adj_start.len() != n + 1 {
            // (nothing new: the adjacency stands)
            self.build_adjacency(n);
        }
        for &i in moved {
            self.ref_x[i] = c.x[i];
            self.ref_y[i] = c.y[i];
            self.ref_theta[i] = c.theta[i];
            self.ref_half[i] = half_backbone(c.length[i], d0);
        }
        true
    }

    /// Bring a valid list up to date after divisions, without a full build: `mothers`
    /// (sorted) are the cells that became a daughter in place, the cells from the
    /// list's old count on are the new daughters. Both are treated as moved cells of
    /// [`VerletList::refresh_cells`] (a daughter's backbone lies within its mother's, so
    /// this only adds pairs). Returns false, changing nothing, where that declines.
    pub fn add_divided(&mut self, c: &Colony, d0: f64, mothers: &[usize]) -> bool {
        let (old, n) = (self.ref_x.len(), c.len());
        if !self.valid || n < old || self.grid.x.len() != old {
            return false;
        }
        let mut moved: Vec<usize> = mothers.to_vec();
        moved.extend(old..n);
        for i in old..n {
            self.ref_x.push(c.x[i]);
            self.ref_y.push(c.y[i]);
            self.ref_theta.push(c.theta[i]);
            self.ref_half.push(half_backbone(c.length[i], d0));
            self.grid.x.push(c.x[i]);
            self.grid.y.push(c.y[i]);
        }
        if self.refresh_cells(c, d0, &moved) {
            return true;
        }
        for v in [
            &mut self.ref_x,
            &mut self.ref_y,
            &mut self.ref_theta,
            &mut self.ref_half,
            &mut self.grid.x,
            &mut self.grid.y,
        ] {
            v.truncate(old);
        }
        false
    }

    /// The CSR adjacency of `pairs` over n cells.
    fn build_adjacency(&mut self, n: usize) {
        let mut deg = vec![0u32; n + 1];
        for p in &self.pairs {
            deg[p[0] as usize + 1] += 1;
            deg[p[1] as usize + 1] += 1;
        }
        for i in 0..n {
            deg[i + 1] += deg[i];
        }
        let mut fill = deg.clone();
        self.adj.clear();
        self.adj.resize(2 * self.pairs.len(), 0);
        for (k, p) in self.pairs.iter().enumerate() {
            for side in 0..2 {
                let cell = p[side] as usize;
                self.adj[fill[cell] as usize] = (k as u32) << 1 | side as u32;
                fill[cell] += 1;
            }
        }
        self.adj_start = deg;
    }

    /// Sort the colony spatially and rebuild the list. `skin` is an absolute length.
    /// Returns the permutation the sort applied to the cells: new index k holds the
    /// cell that was at `perm[k]` ([`Colony::permute`]).
    pub fn rebuild(&mut self, c: &mut Colony, d0: f64, skin: f64) -> Vec<u32> {
        let n = c.len();
        self.skin = skin;
        let max_len = c.length.iter().cloned().fold(0.0, f64::max);
        let reach = 2.0 * half_backbone(max_len, d0) + d0 + skin;
        let (mut xmin, mut ymin, mut xmax, mut ymax) =
            (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for i in 0..n {
            xmin = xmin.min(c.x[i]);
            ymin = ymin.min(c.y[i]);
            xmax = xmax.max(c.x[i]);
            ymax = ymax.max(c.y[i]);
        }
        let w = reach.max(1e-9);
        // (saturating: a far-flung rod gives a huge grid, held sparse by `Bins`)
        let nx = (((xmax - xmin) / w).floor() as u64).saturating_add(1).max(1);
        let ny = (((ymax - ymin) / w).floor() as u64).saturating_add(1).max(1);
        let bin_of = |x: f64, y: f64| -> (u64, u64) {
            let bx = (((x - xmin) / w) as u64).min(nx - 1);
            let by = (((y - ymin) / w) as u64).min(ny - 1);
            (by, bx)
        };
        // spatial sort: by bin (row-major), ties by id (ids are unique, so the order is total)
        let keys: Vec<((u64, u64), u64)> = (0..n).map(|i| (bin_of(c.x[i], c.y[i]), c.id[i])).collect();
        let mut perm: Vec<u32> = (0..n as u32).collect();
        perm.sort_unstable_by_key(|&k| keys[k as usize]);
        c.permute(&perm);
        // bins over the now-sorted cells
        let bins: Vec<(u64, u64)> = perm.iter().map(|&k| keys[k as usize].0).collect();
        let grid_bins = Bins::new(&bins, nx, ny);
        // cells are sorted by bin, so the cells of the bins (by, bx−1..=bx+1) are contiguous
        let half: Vec<f64> = c.length.iter().map(|&l| half_backbone(l, d0)).collect();
        let axis: Vec<[f64; 2]> = c.theta.iter().map(|&t| [t.cos(), t.sin()]).collect();
        let cut = d0 + skin;
        let cut2 = cut * cut;
        let per_cell: Vec<Vec<u32>> = (0..n)
            .into_par_iter()
            .with_min_len(64)
            .map(|i| {
                let (by, bx) = bins[i];
                let (x0, x1) = (bx.saturating_sub(1), (bx + 1).min(nx - 1));
                let mut out = Vec::new();
                for oy in by.saturating_sub(1)..=(by + 1).min(ny - 1) {
                    for j in grid_bins.row(nx, oy, x0, x1) {
                        if j <= i {
                            continue;
                        }
                        let dx = c.x[i] - c.x[j];
                        let dy = c.y[i] - c.y[j];
                        let r = half[i] + half[j] + cut;
                        if dx * dx + dy * dy >= r * r {
                            continue;
                        }
                        let cp = closest_points_segment_segment(
                            [c.x[i], c.y[i]],
                            axis[i],
                            half[i],
                            [c.x[j], c.y[j]],
                            axis[j],
                            half[j],
                        );
                        if cp.dist2 < cut2 {
                            out.push(j as u32);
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
        self.build_adjacency(n);
        self.grid = Grid { x0: xmin, y0: ymin, w, nx, ny, bins: grid_bins, x: c.x.clone(), y: c.y.clone() };
        self.built_cells = n;
        self.built_pairs = self.pairs.len();
        self.ref_x = c.x.clone();
        self.ref_y = c.y.clone();
        self.ref_theta = c.theta.clone();
        self.ref_half = half;
        self.valid = true;
        perm
    }
}

/// What [`NeighborStage`] did to bring the list up to date.
#[derive(Clone, Debug, PartialEq)]
pub enum ListUpdate {
    /// the list was current: nothing changed
    Current,
    /// the pairs of the few cells that left their budget were added
    /// ([`VerletList::refresh_cells`]): the cell order is kept and every pair listed
    /// before keeps its index
    Refreshed,
    /// rebuilt with the spatial sort, which reordered the cells: new index k holds the
    /// cell that was at `perm[k]`; per-cell data kept outside the colony must follow
    Rebuilt { perm: Vec<u32> },
}

/// The neighbour stage of the step pipeline: the Verlet list and the one policy that
/// decides when it is refreshed for a few cells and when it is rebuilt.
#[derive(Clone, Debug)]
pub struct NeighborStage {
    list: VerletList,
    d0: f64,
    /// the skin, an absolute length
    skin: f64,
    /// whether a few moved or divided cells may be refreshed instead of a rebuild (the
    /// explicit reference keeps the full rebuilds its validated trajectories were made with)
    refresh_locally: bool,
}

impl NeighborStage {
    /// An empty (stale) list for rods of diameter `d0`, with an absolute `skin`.
    pub fn new(d0: f64, skin: f64, refresh_locally: bool) -> NeighborStage {
        NeighborStage { list: VerletList::default(), d0, skin, refresh_locally }
    }

    pub fn list(&self) -> &VerletList {
        &self.list
    }

    /// True when the list may miss a contact at `c`: stale, or a cell moved more than skin/2.
    pub fn is_stale(&self, c: &Colony) -> bool {
        self.list.needs_rebuild(c, self.d0)
    }

    /// The cells that moved more than skin/2 since their reference ([`VerletList::moved_cells`]).
    pub fn moved_cells(&self, c: &Colony) -> Vec<usize> {
        self.list.moved_cells(c, self.d0)
    }

    /// Bring the list up to date at `c`: nothing when it is current; else refresh the
    /// cells that left their budget, where this stage refreshes and they are few enough
    /// ([`VerletList::refresh_cells`]); else rebuild.
    pub fn update(&mut self, c: &mut Colony) -> ListUpdate {
        if !self.is_stale(c) {
            return ListUpdate::Current;
        }
        let moved = if self.refresh_locally { self.moved_cells(c) } else { Vec::new() };
        self.update_for(c, &moved)
    }

    /// Bring the list up to date at `c` after the cells `moved` (sorted) left their budget
    /// — found here, or at a configuration the caller has since left (the implicit solver's
    /// trial point, the list then being updated at its accepted iterate): refresh those
    /// where this stage refreshes and the refresh is local; else rebuild.
    pub fn update_for(&mut self, c: &mut Colony, moved: &[usize]) -> ListUpdate {
        if self.refresh_locally && !moved.is_empty() && self.list.refresh_cells(c, self.d0, moved) {
            ListUpdate::Refreshed
        } else {
            ListUpdate::Rebuilt { perm: self.rebuild(c) }
        }
    }

    /// Rebuild now, with the spatial sort; returns the permutation it applied ([`VerletList::rebuild`]).
    pub fn rebuild(&mut self, c: &mut Colony) -> Vec<u32> {
        self.list.rebuild(c, self.d0, self.skin)
    }

    /// After divisions (`mothers` sorted: the cells that became a daughter in place; the
    /// new daughters appended): add their pairs where this stage refreshes and that is
    /// local ([`VerletList::add_divided`]), returning true; otherwise mark the list stale,
    /// so the next [`NeighborStage::update`] rebuilds it, and return false.
    pub fn divided(&mut self, c: &Colony, mothers: &[usize]) -> bool {
        if self.refresh_locally && self.list.add_divided(c, self.d0, mothers) {
            true
        } else {
            self.list.invalidate();
            false
        }
    }

    /// After cells were removed (`crate::removal`): the list's indices no longer name the
    /// same cells, so it is marked stale and the next [`NeighborStage::update`] rebuilds it
    /// (a removal is rare next to the steps; dropping and renumbering pairs would also have
    /// to renumber the bins a refresh reuses).
    pub fn removed(&mut self) {
        self.list.invalidate();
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
        let want = pairs_within(&c, d0, d0 + skin);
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

    /// The backbone distance of cells i and j, by the exact segment–segment routine.
    fn backbone_distance(c: &Colony, i: usize, j: usize, d0: f64) -> f64 {
        let g = |k: usize| ([c.x[k], c.y[k]], [c.theta[k].cos(), c.theta[k].sin()], half_backbone(c.length[k], d0));
        let ((ci, ui, hi), (cj, uj, hj)) = (g(i), g(j));
        closest_points_segment_segment(ci, ui, hi, cj, uj, hj).dist2.sqrt()
    }

    /// Brute force: every pair (i < j) whose backbones are closer than `cut`.
    fn pairs_within(c: &Colony, d0: f64, cut: f64) -> Vec<[u32; 2]> {
        let mut out = Vec::new();
        for i in 0..c.len() {
            for j in i + 1..c.len() {
                if backbone_distance(c, i, j, d0) < cut {
                    out.push([i as u32, j as u32]);
                }
            }
        }
        out
    }

    fn touching_pairs(c: &Colony, d0: f64) -> Vec<[u32; 2]> {
        pairs_within(c, d0, d0)
    }

    /// After a refresh for a few cells that left their budget, the list holds every
    /// pair that can touch until some cell leaves its (new or old) budget again: move
    /// every cell anywhere within its budget and compare with brute force.
    #[test]
    fn refresh_keeps_every_pair_that_can_touch() {
        let (d0, skin) = (0.1, 0.05);
        let lim = 0.5 * skin;
        let mut c = random_colony(900, 6.0);
        let mut vl = VerletList::default();
        vl.rebuild(&mut c, d0, skin);
        let u = |i: usize, k: u64| uniform(12, i as u64, Purpose::Initial, k);
        // five cells jump well beyond their budget; every other cell drifts within 90 % of
        // its budget, directly away from the nearest jumper (so that the pairs a refresh
        // must add are the ones its margin is there for)
        let jumpers = [17, 230, 231, 512, 877];
        let nearest = |c: &Colony, i: usize| -> [f64; 2] {
            let k = *jumpers
                .iter()
                .min_by(|&&a, &&b| {
                    (c.x[a] - c.x[i]).hypot(c.y[a] - c.y[i]).total_cmp(&(c.x[b] - c.x[i]).hypot(c.y[b] - c.y[i]))
                })
                .unwrap();
            let (dx, dy) = (c.x[k] - c.x[i], c.y[k] - c.y[i]);
            let d = dx.hypot(dy).max(1e-12);
            [dx / d, dy / d]
        };
        let towards: Vec<[f64; 2]> = (0..c.len()).map(|i| nearest(&c, i)).collect();
        for i in 0..c.len() {
            if jumpers.contains(&i) {
                let a = 6.3 * u(i, 0);
                c.x[i] += 2.5 * lim * a.cos();
                c.y[i] += 2.5 * lim * a.sin();
            } else {
                c.x[i] -= 0.9 * lim * towards[i][0];
                c.y[i] -= 0.9 * lim * towards[i][1];
            }
        }
        assert_eq!(vl.moved_cells(&c, d0), jumpers.to_vec());
        let before = vl.pairs.clone();
        assert!(vl.refresh_cells(&c, d0, &jumpers));
        assert!(vl.pairs.len() > before.len());
        assert!(!vl.needs_rebuild(&c, d0));
        // the pairs listed before keep their index; no pair twice; adjacency consistent
        assert_eq!(vl.pairs[..before.len()], before[..]);
        let mut sorted = vl.pairs.clone();
        sorted.sort_unstable();
        assert!(sorted.windows(2).all(|w| w[0] < w[1]));
        for i in 0..c.len() {
            for &e in vl.neighbours(i) {
                assert_eq!(vl.pairs[(e >> 1) as usize][(e & 1) as usize], i as u32);
            }
        }
        // then every cell moves again within its budget: first straight back towards the
        // nearest jumper, then anywhere (translations and rotations)
        let mut m = c.clone();
        let dist = |c: &Colony, i: usize, j: usize| backbone_distance(c, i, j, d0);
        let mut critical = 0;
        for &i in &jumpers {
            // each jumper heads for a cell just outside the cut that drifted away from it
            let near = (0..c.len())
                .filter(|j| !jumpers.contains(j))
                .map(|j| (dist(&c, i, j), j))
                .filter(|&(d, _)| d >= d0 + skin && d < d0 + skin + 0.9 * lim)
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((_, j)) = near {
                critical += 1;
                let (dx, dy) = (c.x[j] - c.x[i], c.y[j] - c.y[i]);
                let d = dx.hypot(dy);
                m.x[i] += 0.99 * lim * dx / d;
                m.y[i] += 0.99 * lim * dy / d;
            }
        }
        assert!(critical >= 3, "only {critical} jumpers have a cell in the margin");
        for i in 0..m.len() {
            if !jumpers.contains(&i) {
                m.x[i] = vl.ref_x[i] + 0.99 * lim * towards[i][0];
                m.y[i] = vl.ref_y[i] + 0.99 * lim * towards[i][1];
            }
        }
        assert!(!vl.needs_rebuild(&m, d0));
        for p in &touching_pairs(&m, d0) {
            assert!(sorted.binary_search(p).is_ok(), "touching pair {p:?} missing after the move back");
        }
        for trial in 0..4u64 {
            let mut m = c.clone();
            for i in 0..m.len() {
                let b = half_backbone(m.length[i], d0);
                let v = |k| uniform(13 + trial, i as u64, Purpose::Initial, k);
                let (share, a) = (0.99 * v(0), 6.3 * v(1));
                let (rot, tr) = (share * v(2) * lim, share * lim);
                let tr = tr - rot;
                m.x[i] = vl.ref_x[i] + tr * a.cos();
                m.y[i] = vl.ref_y[i] + tr * a.sin();
                m.theta[i] =
                    vl.ref_theta[i] + if b > 0.0 { rot / b } else { 0.0 } * if v(3) < 0.5 { -1.0 } else { 1.0 };
            }
            assert!(!vl.needs_rebuild(&m, d0));
            let want = touching_pairs(&m, d0);
            assert!(want.len() > 100, "{}", want.len());
            for p in &want {
                assert!(sorted.binary_search(p).is_ok(), "trial {trial}: touching pair {p:?} missing");
            }
        }
    }

    /// Divisions handled without a build: the daughters' pairs are all listed, and a later
    /// refresh finds pairs with the daughters appended since the build (they are in no bin).
    #[test]
    fn divided_cells_are_added_and_found_again() {
        let (d0, skin) = (0.1, 0.05);
        let lim = 0.5 * skin;
        let mut c = random_colony(900, 6.0);
        let mut vl = VerletList::default();
        vl.rebuild(&mut c, d0, skin);
        // five cells divide as division::divide_ready does: the first daughter in place, the second appended
        let mothers: Vec<usize> = (0..5).map(|k| 40 + 170 * k).collect();
        for &i in &mothers {
            let (l, u) = (c.length[i], [c.theta[i].cos(), c.theta[i].sin()]);
            let (x, y) = (c.x[i], c.y[i]);
            c.x[i] = x - 0.25 * l * u[0];
            c.y[i] = y - 0.25 * l * u[1];
            c.length[i] = 0.5 * l;
            c.push(x + 0.25 * l * u[0], y + 0.25 * l * u[1], c.theta[i], 0.5 * l, 1.0, 10_000 + i as u64);
        }
        assert!(vl.add_divided(&c, d0, &mothers));
        assert!(!vl.needs_rebuild(&c, d0));
        let listed = |vl: &VerletList| {
            let mut p = vl.pairs.clone();
            p.sort_unstable();
            assert!(p.windows(2).all(|w| w[0] < w[1]), "a pair twice");
            p
        };
        let sorted = listed(&vl);
        for p in &touching_pairs(&c, d0) {
            assert!(sorted.binary_search(p).is_ok(), "touching pair {p:?} missing after the divisions");
        }
        // for three daughters, the nearest old cell not yet paired with it jumps to lie
        // alongside, 0.08 apart (touching); the refresh must find those pairs although the
        // daughters are in no bin
        let daughters = [900usize, 902, 904];
        let jumpers: Vec<usize> = daughters
            .iter()
            .map(|&j| {
                (0..900)
                    .filter(|&i| !mothers.contains(&i) && sorted.binary_search(&[i as u32, j as u32]).is_err())
                    .min_by(|&a, &b| {
                        (c.x[a] - c.x[j]).hypot(c.y[a] - c.y[j]).total_cmp(&(c.x[b] - c.x[j]).hypot(c.y[b] - c.y[j]))
                    })
                    .unwrap()
            })
            .collect();
        for (&i, &j) in jumpers.iter().zip(&daughters) {
            let u = [c.theta[j].cos(), c.theta[j].sin()];
            c.x[i] = c.x[j] - 0.08 * u[1];
            c.y[i] = c.y[j] + 0.08 * u[0];
            c.theta[i] = c.theta[j];
        }
        let mut sorted_jumpers = jumpers.clone();
        sorted_jumpers.sort_unstable();
        let moved = vl.moved_cells(&c, d0);
        assert_eq!(moved, sorted_jumpers);
        assert!(vl.refresh_cells(&c, d0, &moved));
        let sorted = listed(&vl);
        for (&i, &j) in jumpers.iter().zip(&daughters) {
            assert!(sorted.binary_search(&[i as u32, j as u32]).is_ok(), "jumper {i} and daughter {j}");
        }
        for trial in 0..4u64 {
            let mut m = c.clone();
            for i in 0..m.len() {
                let v = |k| uniform(20 + trial, i as u64, Purpose::Initial, k);
                let (r, a) = (0.99 * lim * v(0), 6.3 * v(1));
                m.x[i] = vl.ref_x[i] + r * a.cos();
                m.y[i] = vl.ref_y[i] + r * a.sin();
                m.theta[i] = vl.ref_theta[i];
            }
            assert!(!vl.needs_rebuild(&m, d0));
            let sorted = listed(&vl);
            for p in &touching_pairs(&m, d0) {
                assert!(sorted.binary_search(p).is_ok(), "trial {trial}: touching pair {p:?} missing");
            }
        }
    }

    /// Rods far apart (the bounding box 10⁷ l0 wide, or a rod at 3·10³⁸) cost memory and
    /// work by their number, not their coordinates: the grid is sparse, the pairs are the
    /// brute-force ones and a refresh still finds new pairs (issue 17: two rods 10⁷ apart
    /// asked a dense grid for 1.6·10¹⁵ bytes).
    #[test]
    fn far_flung_rods_get_a_sparse_grid_with_the_same_pairs() {
        let (d0, skin) = (0.1, 0.05);
        for far in [[1e7, 1e7], [-1e7, 3e6], [3e38, -3e38], [1.7e308, 0.0]] {
            let mut c = random_colony(400, 5.0);
            c.push(far[0], far[1], 0.3, 0.8, 1.0, 400);
            c.push(far[0], far[1] + 0.05, 0.3, 0.8, 1.0, 401);
            let mut vl = VerletList::default();
            vl.rebuild(&mut c, d0, skin);
            assert!(matches!(vl.grid.bins, Bins::Sparse { .. }), "{far:?}");
            let want = pairs_within(&c, d0, d0 + skin);
            assert_eq!(vl.pairs, want, "{far:?}");
            let (a, b) = (c.id.iter().position(|&i| i == 400).unwrap(), c.id.iter().position(|&i| i == 401).unwrap());
            assert!(want.contains(&[a.min(b) as u32, a.max(b) as u32]), "the far pair is found: {far:?}");
            // a refresh after a jump within the cluster finds the new pairs from the sparse bins
            let i = (0..c.len()).find(|&k| c.x[k] > 1.0 && c.x[k] < 4.0 && c.y[k] > 1.0 && c.y[k] < 4.0).unwrap();
            c.x[i] += 0.3;
            let moved = vl.moved_cells(&c, d0);
            assert_eq!(moved, vec![i]);
            assert!(vl.refresh_cells(&c, d0, &moved));
            let mut listed = vl.pairs.clone();
            listed.sort_unstable();
            for p in &touching_pairs(&c, d0) {
                assert!(listed.binary_search(p).is_ok(), "{far:?}: touching pair {p:?} missing after a refresh");
            }
        }
    }

    /// The sparse bins give the same cells for every row range as the dense grid, so a
    /// build through either gives the same sort, pairs and pair order.
    #[test]
    fn sparse_and_dense_bins_agree() {
        let (nx, ny) = (7u64, 5u64);
        let mut keys: Vec<(u64, u64)> = (0..300u64)
            .map(|i| {
                ((uniform(3, i, Purpose::Initial, 0) * 5.0) as u64, (uniform(3, i, Purpose::Initial, 1) * 7.0) as u64)
            })
            .collect();
        keys.sort_unstable();
        let (dense, sparse) = (Bins::dense(&keys, nx, ny), Bins::sparse(&keys));
        assert!(matches!(Bins::new(&keys, nx, ny), Bins::Dense { .. }));
        assert!(matches!(Bins::new(&keys, 1 << 20, 1 << 20), Bins::Sparse { .. }));
        assert!(matches!(Bins::new(&keys, u64::MAX, u64::MAX), Bins::Sparse { .. }));
        assert_eq!((dense.binned(), sparse.binned()), (300, 300));
        for by in 0..ny {
            for x0 in 0..nx {
                for x1 in x0..nx {
                    let r = dense.row(nx, by, x0, x1);
                    assert_eq!(r, sparse.row(nx, by, x0, x1), "row {by}, bins {x0}..={x1}");
                    assert!(keys[r].iter().all(|&(y, x)| y == by && (x0..=x1).contains(&x)));
                }
            }
        }
        assert_eq!(Bins::sparse(&[]).row(1, 0, 0, 0), 0..0);
    }

    /// A cell that jumped farther than a bin width is not refreshed: the caller rebuilds.
    #[test]
    fn refresh_declines_a_far_jump() {
        let d0 = 0.1;
        let mut c = random_colony(200, 4.0);
        let mut vl = VerletList::default();
        vl.rebuild(&mut c, d0, 0.05);
        let before = vl.pairs.clone();
        c.x[7] += 5.0;
        assert!(!vl.refresh_cells(&c, d0, &[7]));
        assert_eq!(vl.pairs, before);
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

    /// The permutation a rebuild returns is the one it applied: new index k holds the cell
    /// (by id) that was at perm[k].
    #[test]
    fn rebuild_returns_the_permutation_it_applied() {
        let mut c = random_colony(500, 5.0);
        let before = c.clone();
        let perm = VerletList::default().rebuild(&mut c, 0.1, 0.05);
        assert_ne!(perm, (0..500).collect::<Vec<u32>>(), "the sort moved cells");
        for (k, &old) in perm.iter().enumerate() {
            assert_eq!((c.id[k], c.x[k]), (before.id[old as usize], before.x[old as usize]));
        }
    }

    /// The stage's policy: current → nothing; a few cells out of their budget → refreshed
    /// where the stage refreshes, rebuilt where it does not; after divisions, the daughters
    /// added or the list marked stale.
    #[test]
    fn the_stage_refreshes_a_few_moved_cells_or_rebuilds() {
        let (d0, skin) = (0.1, 0.05);
        for refresh_locally in [true, false] {
            let mut c = random_colony(900, 6.0);
            let mut stage = NeighborStage::new(d0, skin, refresh_locally);
            assert!(matches!(stage.update(&mut c), ListUpdate::Rebuilt { .. }), "an empty list is stale");
            assert_eq!(stage.update(&mut c), ListUpdate::Current);
            c.x[17] += 0.03;
            assert_eq!(stage.moved_cells(&c), vec![17]);
            let update = stage.update(&mut c);
            if refresh_locally {
                assert_eq!(update, ListUpdate::Refreshed);
            } else {
                assert!(matches!(update, ListUpdate::Rebuilt { .. }));
            }
            assert!(!stage.is_stale(&c));
            // a cell divides as division::divide_ready does: first daughter in place, second appended
            let i = 100;
            let (x, y, th, l) = (c.x[i], c.y[i], c.theta[i], c.length[i]);
            let (dx, dy) = (0.25 * l * th.cos(), 0.25 * l * th.sin());
            (c.x[i], c.y[i], c.length[i]) = (x - dx, y - dy, 0.5 * l);
            c.push(x + dx, y + dy, th, 0.5 * l, 1.0, 900);
            assert_eq!(stage.divided(&c, &[i]), refresh_locally);
            assert_eq!(stage.is_stale(&c), !refresh_locally);
        }
    }
}
