//! Phylogenetic distance τ between cells, and its local average τ_i.
//!
//! Source: seed paper (Schwarzendahl & Beller 2022), "Genetic mixing": τ is the
//! number of generations separating two cells, twice the generations since the
//! most recent common ancestor; τ_i is the mean of τ over the neighbours of i
//! within r_cut = √(λ d0 l0 / π), λ = 125; τ̄ = (1/N) Σ τ_i.
//!
//! Definition used here (it reduces to the seed's for cells of equal depth):
//! τ(a, b) = depth(a) + depth(b) − 2·depth(LCA(a, b)), the number of divisions
//! on the tree path a → LCA → b. Sisters have τ = 2, a mother and daughter 1.
//! Cells in different trees (different founders) have no common ancestor: τ
//! is undefined (`None`), such neighbour pairs are left out of τ_i and counted
//! in [`CellTau::unrelated`].
//!
//! LCA queries are O(1): Euler tour of the forest + sparse table of range
//! minima of (depth, node) (Bender & Farach-Colton 2000).

use crate::lineage::Lineage;
use crate::neighbors::{for_each_pair_within, NeighborError};
use crate::snapshot::Snapshot;
use serde::Serialize;
use std::io::Write;

/// Constant-time lowest-common-ancestor queries on a [`Lineage`].
#[derive(Clone, Debug)]
pub struct Phylo {
    /// Position of each node's first visit in the Euler tour.
    first: Vec<u32>,
    depth: Vec<u32>,
    root: Vec<u32>,
    /// levels[k][i] = min of tour[i .. i + 2^k], as (depth << 32 | node).
    levels: Vec<Vec<u64>>,
    /// Each node's path from its root, one bit per division from the top bit down (0: the
    /// first child, 1: the second), when every node has at most two children and no node is
    /// deeper than [`MAX_PATH_DEPTH`] (a division tree); empty otherwise.
    path: Vec<u64>,
}

/// Deepest node a [`PathKey`] describes.
pub const MAX_PATH_DEPTH: u32 = 63;

/// What τ needs of a node of a division tree: its root, depth and path from the root
/// ([`Phylo::path_key`]). The depth of the common ancestor of two nodes is the length of the
/// common beginning of their paths, so τ costs two keys and no table lookup.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathKey {
    path: u64,
    depth: u32,
    root: u32,
}

impl PathKey {
    /// τ between the two nodes, as [`Phylo::tau`]; `None` across different founders.
    #[inline]
    pub fn tau(self, other: PathKey) -> Option<u32> {
        if self.root != other.root {
            return None;
        }
        let common = (self.path ^ other.path).leading_zeros().min(self.depth).min(other.depth);
        Some(self.depth + other.depth - 2 * common)
    }
}

impl Phylo {
    /// Euler tour (iterative DFS, children in index order) and sparse table:
    /// O(n log n) time and memory.
    pub fn new(lin: &Lineage) -> Self {
        let n = lin.len();
        let mut start = vec![0usize; n + 1];
        for k in 0..n {
            if let Some(p) = lin.parent(k) {
                start[p + 1] += 1;
            }
        }
        for k in 0..n {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut kids = vec![0u32; start[n]];
        for k in 0..n {
            if let Some(p) = lin.parent(k) {
                kids[fill[p]] = k as u32;
                fill[p] += 1;
            }
        }
        let depth: Vec<u32> = (0..n).map(|k| lin.depth(k)).collect();
        let key = |v: usize| ((depth[v] as u64) << 32) | v as u64;
        let (mut first, mut root) = (vec![0u32; n], vec![0u32; n]);
        let mut tour = Vec::with_capacity(2 * n);
        let mut stack: Vec<(usize, usize)> = Vec::new();
        for r in (0..n).filter(|&k| lin.parent(k).is_none()) {
            first[r] = tour.len() as u32;
            root[r] = r as u32;
            tour.push(key(r));
            stack.push((r, start[r]));
            while let Some(top) = stack.last_mut() {
                let v = top.0;
                if top.1 < start[v + 1] {
                    let c = kids[top.1] as usize;
                    top.1 += 1;
                    first[c] = tour.len() as u32;
                    root[c] = r as u32;
                    tour.push(key(c));
                    stack.push((c, start[c]));
                } else {
                    stack.pop();
                    if let Some(&(p, _)) = stack.last() {
                        tour.push(key(p));
                    }
                }
            }
        }
        // Level k holds windows of 2^k entries, so it has len − 2^k + 1 of them.
        let len = tour.len();
        let mut levels = vec![tour];
        let mut width = 1;
        while 2 * width <= len {
            let prev = &levels[levels.len() - 1];
            let next: Vec<u64> = (0..prev.len() - width).map(|i| prev[i].min(prev[i + width])).collect();
            levels.push(next);
            width *= 2;
        }
        // Paths, parents before children (the tour visits them in that order).
        let binary = (0..n).all(|v| start[v + 1] - start[v] <= 2) && depth.iter().all(|&d| d <= MAX_PATH_DEPTH);
        let mut path = Vec::new();
        if binary {
            path = vec![0u64; n];
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by_key(|&k| first[k]);
            for v in order {
                for (q, &c) in kids[start[v]..start[v + 1]].iter().enumerate() {
                    path[c as usize] = path[v] | ((q as u64) << (63 - depth[v]));
                }
            }
        }
        Phylo { first, depth, root, levels, path }
    }

    /// The [`PathKey`] of node `v`; `None` when the lineage is not a division tree (a node
    /// with more than two children, or deeper than [`MAX_PATH_DEPTH`]).
    pub fn path_key(&self, v: usize) -> Option<PathKey> {
        let path = *self.path.get(v)?;
        Some(PathKey { path, depth: self.depth[v], root: self.root[v] })
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.depth.len()
    }
    pub fn is_empty(&self) -> bool {
        self.depth.is_empty()
    }

    /// Lowest common ancestor of nodes `a` and `b` (a node is its own
    /// ancestor); `None` when they are in different trees.
    pub fn lca(&self, a: usize, b: usize) -> Option<usize> {
        if self.root[a] != self.root[b] {
            return None;
        }
        let (mut l, mut r) = (self.first[a] as usize, self.first[b] as usize);
        if l > r {
            std::mem::swap(&mut l, &mut r);
        }
        let k = (usize::BITS - 1 - (r - l + 1).leading_zeros()) as usize;
        let m = self.levels[k][l].min(self.levels[k][r + 1 - (1 << k)]);
        Some((m & 0xffff_ffff) as usize)
    }

    /// τ(a, b) = depth(a) + depth(b) − 2·depth(LCA): divisions on the tree path
    /// between nodes a and b. `None` across different founders.
    ///
    /// # Example
    /// ```
    /// use colony_analysis::lineage::{Lineage, LineageRecord, MissingParents};
    /// use colony_analysis::phylo::Phylo;
    /// // 0 → {1, 2}; 1 → {3, 4}
    /// let recs = [(0, None), (1, Some(0)), (2, Some(0)), (3, Some(1)), (4, Some(1))]
    ///     .map(|(i, p)| LineageRecord::new(i, p)).to_vec();
    /// let lin = Lineage::from_records(recs, MissingParents::Error, "example", None).unwrap();
    /// let ph = Phylo::new(&lin);
    /// let n = |id| lin.node(id).unwrap();
    /// assert_eq!(ph.tau(n(3), n(4)), Some(2)); // sisters
    /// assert_eq!(ph.tau(n(3), n(2)), Some(3)); // niece and aunt
    /// ```
    pub fn tau(&self, a: usize, b: usize) -> Option<u32> {
        self.lca(a, b).map(|c| self.depth[a] + self.depth[b] - 2 * self.depth[c])
    }
}

/// Parameters of [`tau_map`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TauParams {
    /// Neighbourhood size λ in r_cut = √(λ d0 l0 / π). Default 125 (seed).
    pub lambda: f64,
    /// Division length l0. Default 1 (simulation units).
    pub l0: f64,
}

impl Default for TauParams {
    fn default() -> Self {
        TauParams { lambda: 125.0, l0: 1.0 }
    }
}

impl TauParams {
    /// r_cut = √(λ d0 l0 / π).
    pub fn r_cut(&self, d0: f64) -> f64 {
        (self.lambda * d0 * self.l0 / std::f64::consts::PI).sqrt()
    }
}

/// τ_i of one cell.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CellTau {
    pub id: u64,
    pub x: f64,
    pub y: f64,
    /// Mean τ over related neighbours; `None` if it has none.
    pub tau: Option<f64>,
    /// Neighbours within r_cut with a common ancestor (those averaged).
    pub neighbors: u32,
    /// Neighbours within r_cut descending from another founder (left out).
    pub unrelated: u32,
}

/// τ̄ of one frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TauSummary {
    pub time: f64,
    pub r_cut: f64,
    pub n_cells: usize,
    /// Cells whose τ_i is defined (they enter τ̄).
    pub n_defined: usize,
    /// τ̄ = mean of τ_i over cells with τ_i defined.
    pub tau_mean: Option<f64>,
    /// Spread: population standard deviation of τ_i over the same cells.
    pub tau_sd: Option<f64>,
}

/// Per-cell τ_i and the summary of one frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TauResult {
    pub summary: TauSummary,
    pub cells: Vec<CellTau>,
}

/// Why τ could not be computed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum PhyloError {
    #[error("rod {rod} of the frame at time {time} has no id, so it cannot be placed in the lineage")]
    MissingId { rod: usize, time: f64 },
    #[error("rod {rod} of the frame at time {time} has id {id}, which is not in the lineage")]
    UnknownCell { rod: usize, time: f64, id: u64 },
    #[error("lambda {lambda} and l0 {l0} must be finite and > 0")]
    BadParams { lambda: f64, l0: f64 },
    #[error(transparent)]
    Neighbors(#[from] NeighborError),
}

/// τ_i for every rod of a frame, and τ̄ with its spread.
///
/// Neighbours: rod centres closer than r_cut (strictly), found with a cell
/// list; each pair costs one O(1) LCA query.
pub fn tau_map(snap: &Snapshot, lin: &Lineage, ph: &Phylo, p: &TauParams) -> Result<TauResult, PhyloError> {
    if !(p.lambda.is_finite() && p.lambda > 0.0 && p.l0.is_finite() && p.l0 > 0.0) {
        return Err(PhyloError::BadParams { lambda: p.lambda, l0: p.l0 });
    }
    let nodes = snap
        .rods
        .iter()
        .enumerate()
        .map(|(rod, r)| {
            let id = r.id.ok_or(PhyloError::MissingId { rod, time: snap.time })?;
            lin.node(id).ok_or(PhyloError::UnknownCell { rod, time: snap.time, id })
        })
        .collect::<Result<Vec<usize>, _>>()?;
    let r_cut = p.r_cut(snap.diameter);
    let n = nodes.len();
    let (mut sum, mut cnt, mut unrel) = (vec![0u64; n], vec![0u32; n], vec![0u32; n]);
    if n >= 2 {
        let centres: Vec<(f64, f64)> = snap.rods.iter().map(|r| (r.x, r.y)).collect();
        // Each rod's path key once (a division tree), else the table lookup per pair: the
        // same integers either way.
        let keys: Option<Vec<PathKey>> = nodes.iter().map(|&v| ph.path_key(v)).collect();
        let tau = |i: usize, j: usize| match &keys {
            Some(k) => k[i].tau(k[j]),
            None => ph.tau(nodes[i], nodes[j]),
        };
        for_each_pair_within(&centres, r_cut, |i, j, _| {
            let (i, j) = (i as usize, j as usize);
            match tau(i, j) {
                Some(t) => {
                    sum[i] += t as u64;
                    sum[j] += t as u64;
                    cnt[i] += 1;
                    cnt[j] += 1;
                }
                None => {
                    unrel[i] += 1;
                    unrel[j] += 1;
                }
            }
        })?;
    }
    let cells: Vec<CellTau> = (0..n)
        .map(|i| CellTau {
            id: snap.rods[i].id.unwrap_or_default(),
            x: snap.rods[i].x,
            y: snap.rods[i].y,
            tau: (cnt[i] > 0).then(|| sum[i] as f64 / cnt[i] as f64),
            neighbors: cnt[i],
            unrelated: unrel[i],
        })
        .collect();
    let defined: Vec<f64> = cells.iter().filter_map(|c| c.tau).collect();
    let (tau_mean, tau_sd) = mean_sd(&defined);
    let summary = TauSummary { time: snap.time, r_cut, n_cells: n, n_defined: defined.len(), tau_mean, tau_sd };
    Ok(TauResult { summary, cells })
}

/// τ̄ versus time: [`tau_map`] summaries of every frame, in order.
pub fn tau_versus_time(
    frames: &[Snapshot],
    lin: &Lineage,
    ph: &Phylo,
    p: &TauParams,
) -> Result<Vec<TauSummary>, PhyloError> {
    frames.iter().map(|f| tau_map(f, lin, ph, p).map(|r| r.summary)).collect()
}

/// Mean and population standard deviation; `None` for an empty slice.
pub(crate) fn mean_sd(v: &[f64]) -> (Option<f64>, Option<f64>) {
    if v.is_empty() {
        return (None, None);
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64;
    (Some(m), Some(var.sqrt()))
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

/// Per-cell table, header `id,x,y,tau,neighbors,unrelated` (empty `tau` when undefined).
pub fn write_tau_cells_csv<W: Write>(res: &TauResult, mut w: W) -> std::io::Result<()> {
    writeln!(w, "id,x,y,tau,neighbors,unrelated")?;
    for c in &res.cells {
        writeln!(w, "{},{},{},{},{},{}", c.id, c.x, c.y, opt(c.tau), c.neighbors, c.unrelated)?;
    }
    Ok(())
}

/// τ̄ versus time, header `time,n_cells,n_defined,tau_mean,tau_sd,r_cut`.
pub fn write_tau_time_csv<W: Write>(rows: &[TauSummary], mut w: W) -> std::io::Result<()> {
    writeln!(w, "time,n_cells,n_defined,tau_mean,tau_sd,r_cut")?;
    for s in rows {
        writeln!(w, "{},{},{},{},{},{}", s.time, s.n_cells, s.n_defined, opt(s.tau_mean), opt(s.tau_sd), s.r_cut)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alleles::splitmix64;
    use crate::lineage::{LineageRecord, MissingParents};

    fn lineage(parents: &[Option<u64>]) -> Lineage {
        let recs = parents.iter().enumerate().map(|(i, &p)| LineageRecord::new(i as u64, p)).collect();
        Lineage::from_records(recs, MissingParents::Error, "test", None).unwrap()
    }

    /// Path keys give the τ of the Euler-tour table for every pair of a random division
    /// forest (three founders, divisions of random cells).
    #[test]
    fn path_keys_agree_with_the_table_on_a_division_forest() {
        let mut parents: Vec<Option<u64>> = vec![None, None, None];
        let mut alive: Vec<u64> = vec![0, 1, 2];
        let mut x = 7u64;
        for _ in 0..120 {
            x = splitmix64(x);
            let k = (x % alive.len() as u64) as usize;
            let mother = alive.swap_remove(k);
            for _ in 0..2 {
                alive.push(parents.len() as u64);
                parents.push(Some(mother));
            }
        }
        let lin = lineage(&parents);
        let ph = Phylo::new(&lin);
        let mut unrelated = 0;
        for a in 0..lin.len() {
            for b in 0..lin.len() {
                let (ka, kb) = (ph.path_key(a).unwrap(), ph.path_key(b).unwrap());
                assert_eq!(ka.tau(kb), ph.tau(a, b), "nodes {a} and {b}");
                unrelated += ph.tau(a, b).is_none() as usize;
            }
        }
        assert!(unrelated > 0);
    }

    #[test]
    fn no_path_keys_beyond_a_division_tree() {
        // three children of one node
        let ph = Phylo::new(&lineage(&[None, Some(0), Some(0), Some(0)]));
        assert_eq!(ph.path_key(1), None);
        // a chain deeper than MAX_PATH_DEPTH
        let chain: Vec<Option<u64>> = (0..70u64).map(|k| k.checked_sub(1)).collect();
        let ph = Phylo::new(&lineage(&chain));
        assert_eq!(ph.path_key(0), None);
        assert_eq!(ph.tau(0, 69), Some(69));
        let chain: Vec<Option<u64>> = (0..=MAX_PATH_DEPTH as u64).map(|k| k.checked_sub(1)).collect();
        let ph = Phylo::new(&lineage(&chain));
        let (a, b) = (ph.path_key(0).unwrap(), ph.path_key(MAX_PATH_DEPTH as usize).unwrap());
        assert_eq!(a.tau(b), Some(MAX_PATH_DEPTH));
    }
}
