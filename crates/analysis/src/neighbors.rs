//! Neighbour search over rod centres (cell list, O(N) for bounded density) and
//! the "touching pairs" of spherocylinders.
//!
//! Output is deterministic: pairs come sorted by (i, j) with i < j, whatever
//! the order the cells were visited in.

use crate::snapshot::Snapshot;
use colony_geometry::{distance_segment_segment, Vec2};

/// Why a neighbour query was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum NeighborError {
    #[error("search radius {0} must be finite and > 0")]
    BadRadius(f64),
    #[error("point {index} has a non-finite coordinate ({x}, {y})")]
    NonFinite { index: usize, x: f64, y: f64 },
    #[error("touching tolerance {0} must be finite and >= 0")]
    BadTolerance(f64),
}

/// All pairs (i, j), i < j, of points closer than `radius` (strictly: |r_i − r_j| < radius),
/// with their distance, sorted by (i, j).
///
/// Method: square cells of side ≥ `radius` (enlarged when the bounding box is
/// sparse, so that there are at most ~4N cells); each point is compared with
/// points in its own cell and the 8 surrounding ones. Cost O(N + pairs).
///
/// # Example
/// ```
/// use colony_analysis::neighbors::pairs_within;
/// let p = [(0.0, 0.0), (0.5, 0.0), (3.0, 0.0)];
/// let pairs = pairs_within(&p, 1.0).unwrap();
/// assert_eq!(pairs, vec![(0, 1, 0.5)]);
/// ```
pub fn pairs_within(points: &[(f64, f64)], radius: f64) -> Result<Vec<(u32, u32, f64)>, NeighborError> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut last_i = 0;
    for_each_pair_within(points, radius, |i, j, d2| {
        if i != last_i {
            out[start..].sort_unstable_by_key(|p: &(u32, u32, f64)| p.1);
            start = out.len();
            last_i = i;
        }
        out.push((i, j, d2.sqrt()));
    })?;
    out[start..].sort_unstable_by_key(|p| p.1);
    Ok(out)
}

/// Calls `visit(i, j, |r_i − r_j|²)` once for every pair i < j closer than
/// `radius`, without storing them: i ascending, j in a fixed (cell-scan)
/// order, so sums accumulated by `visit` are reproducible run to run.
pub fn for_each_pair_within(
    points: &[(f64, f64)],
    radius: f64,
    mut visit: impl FnMut(u32, u32, f64),
) -> Result<(), NeighborError> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(NeighborError::BadRadius(radius));
    }
    let grid = Grid::new(points, radius)?;
    let r2 = radius * radius;
    for i in 0..points.len() {
        let (pi, (cx, cy)) = (points[i], grid.cell_of(points[i]));
        for gy in cy.saturating_sub(1)..=cy.saturating_add(1).min(grid.ny - 1) {
            for gx in cx.saturating_sub(1)..=cx.saturating_add(1).min(grid.nx - 1) {
                // Members are ascending: skip those ≤ i at once.
                let cell = grid.members(gx, gy);
                for &j in &cell[cell.partition_point(|&j| (j as usize) <= i)..] {
                    let pj = points[j as usize];
                    let d2 = (pi.0 - pj.0).powi(2) + (pi.1 - pj.1).powi(2);
                    if d2 < r2 {
                        visit(i as u32, j, d2);
                    }
                }
            }
        }
    }
    Ok(())
}

/// Symmetric neighbour lists in compressed form: the neighbours of point i are
/// `neighbors[offsets[i]..offsets[i + 1]]`, ascending.
#[derive(Clone, Debug, PartialEq)]
pub struct NeighborList {
    pub offsets: Vec<usize>,
    pub neighbors: Vec<u32>,
}

impl NeighborList {
    /// Builds the lists from i < j pairs over `n` points.
    pub fn from_pairs(n: usize, pairs: &[(u32, u32, f64)]) -> Self {
        let mut count = vec![0usize; n + 1];
        for &(i, j, _) in pairs {
            count[i as usize + 1] += 1;
            count[j as usize + 1] += 1;
        }
        for k in 0..n {
            count[k + 1] += count[k];
        }
        let offsets = count.clone();
        let mut fill = count;
        let mut neighbors = vec![0u32; 2 * pairs.len()];
        // Pairs are sorted by (i, j): pushing j to i's list and i to j's list in this
        // order leaves every list ascending.
        for &(i, j, _) in pairs {
            neighbors[fill[j as usize]] = i;
            fill[j as usize] += 1;
        }
        for &(i, j, _) in pairs {
            neighbors[fill[i as usize]] = j;
            fill[i as usize] += 1;
        }
        NeighborList { offsets, neighbors }
    }
    /// Neighbours of point `i`.
    pub fn of(&self, i: usize) -> &[u32] {
        &self.neighbors[self.offsets[i]..self.offsets[i + 1]]
    }
}

/// Largest number of dense cells a [`Grid`] allocates beyond ~4 per point; a bounding box
/// that would need more (a far-flung point, a thin line of points) is bucketed sparsely.
const DENSE_CELLS_MIN: usize = 1 << 16;

/// Points bucketed by square cell: a dense array of cells (counting sort, O(N)) when the
/// bounding box is compact, else a hash of the occupied cells of side `radius` only, so
/// memory and work are bounded by the number of points, not by their coordinates.
struct Grid {
    x0: f64,
    y0: f64,
    side: f64,
    nx: usize,
    ny: usize,
    cells: Cells,
}

enum Cells {
    /// Members of cell k are `items[start[k]..start[k + 1]]`, k = cy·nx + cx.
    Dense { start: Vec<usize>, items: Vec<u32> },
    /// Members of each occupied cell (cx, cy), ascending.
    Sparse(std::collections::HashMap<(usize, usize), Vec<u32>>),
}

impl Grid {
    fn new(points: &[(f64, f64)], radius: f64) -> Result<Self, NeighborError> {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for (index, &(x, y)) in points.iter().enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                return Err(NeighborError::NonFinite { index, x, y });
            }
            x0 = x0.min(x);
            y0 = y0.min(y);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
        if points.is_empty() {
            (x0, y0, x1, y1) = (0.0, 0.0, 0.0, 0.0);
        }
        // Keep the cell count O(N): a sparse cloud gets bigger cells (still ≥ radius).
        let area = (x1 - x0).max(radius) * (y1 - y0).max(radius);
        let side = radius.max((area / (4.0 * points.len().max(1) as f64)).sqrt());
        let (nxf, nyf) = ((x1 - x0) / side, (y1 - y0) / side);
        let limit = (16 * points.len()).max(DENSE_CELLS_MIN) as f64;
        if !(nxf.is_finite() && nyf.is_finite() && (nxf + 1.0) * (nyf + 1.0) <= limit) {
            return Ok(Self::sparse(points, radius));
        }
        let (nx, ny) = (nxf as usize + 1, nyf as usize + 1);
        let mut g = Grid { x0, y0, side, nx, ny, cells: Cells::Dense { start: Vec::new(), items: Vec::new() } };
        let mut start = vec![0; nx * ny + 1];
        let mut items = vec![0; points.len()];
        for &p in points {
            let (cx, cy) = g.cell_of(p);
            start[cy * nx + cx + 1] += 1;
        }
        for k in 0..nx * ny {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        for (i, &p) in points.iter().enumerate() {
            let (cx, cy) = g.cell_of(p);
            items[fill[cy * nx + cx]] = i as u32;
            fill[cy * nx + cx] += 1;
        }
        g.cells = Cells::Dense { start, items };
        Ok(g)
    }
    /// Cells of side `radius` at absolute positions (cell k along x holds x in
    /// [k·radius, (k+1)·radius)), only the occupied ones stored: a far point costs one
    /// cell and is compared with nobody near the others. Cell numbers saturate at ±2⁶³,
    /// mapped order-preserving onto usize.
    fn sparse(points: &[(f64, f64)], radius: f64) -> Self {
        let mut g = Grid {
            x0: 0.0,
            y0: 0.0,
            side: radius,
            nx: usize::MAX,
            ny: usize::MAX,
            cells: Cells::Sparse(Default::default()),
        };
        let mut map: std::collections::HashMap<(usize, usize), Vec<u32>> = Default::default();
        for (i, &p) in points.iter().enumerate() {
            map.entry(g.cell_of(p)).or_default().push(i as u32);
        }
        g.cells = Cells::Sparse(map);
        g
    }
    fn cell_of(&self, p: (f64, f64)) -> (usize, usize) {
        if let Cells::Sparse(_) = self.cells {
            // `as i64` saturates; flipping the sign bit keeps the order in usize.
            let k = |v: f64| ((v / self.side).floor() as i64 as u64 ^ (1 << 63)) as usize;
            return (k(p.0).min(self.nx - 1), k(p.1).min(self.ny - 1));
        }
        let cx = (((p.0 - self.x0) / self.side) as usize).min(self.nx - 1);
        let cy = (((p.1 - self.y0) / self.side) as usize).min(self.ny - 1);
        (cx, cy)
    }
    fn members(&self, cx: usize, cy: usize) -> &[u32] {
        match &self.cells {
            Cells::Dense { start, items } => {
                let k = cy * self.nx + cx;
                &items[start[k]..start[k + 1]]
            }
            Cells::Sparse(map) => map.get(&(cx, cy)).map_or(&[], Vec::as_slice),
        }
    }
}

/// Backbone (the segment between the two cap centres) of rod `i`: half-length
/// max(0, (length − d0)/2) along the axis, as its two endpoints.
pub fn backbone(snap: &Snapshot, i: usize) -> (Vec2, Vec2) {
    let r = &snap.rods[i];
    let h = 0.5 * (r.length - snap.diameter).max(0.0);
    let (c, s) = r.axis();
    ([r.x - h * c, r.y - h * s], [r.x + h * c, r.y + h * s])
}

/// The box `(x0, y0, x1, y1)` that holds every end of the backbones `bbs`
/// (from [`backbone`]); `(MAX, MAX, MIN, MIN)` when there are none, so callers test emptiness.
pub(crate) fn backbone_bounds(bbs: impl IntoIterator<Item = (Vec2, Vec2)>) -> (f64, f64, f64, f64) {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for (a, b) in bbs {
        x0 = x0.min(a[0].min(b[0]));
        y0 = y0.min(a[1].min(b[1]));
        x1 = x1.max(a[0].max(b[0]));
        y1 = y1.max(a[1].max(b[1]));
    }
    (x0, y0, x1, y1)
}

/// Pairs of rods in contact: backbone–backbone distance
/// ([`colony_geometry::distance_segment_segment`]) < d0 + `tolerance` (spherocylinders of diameter d0 overlap when that distance is < d0).
/// Sorted (i, j), i < j. Candidates come from [`pairs_within`] on the centres
/// with radius 2·h_max + d0 + tolerance, h_max the largest backbone half-length.
///
/// # Example
/// ```
/// use colony_analysis::{Rod, Snapshot, neighbors::touching_pairs};
/// let s = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.0, 1.0), Rod::new(0.0, 0.095, 0.0, 1.0),
///                            Rod::new(0.0, 0.5, 0.0, 1.0)], 0.1, 0.0);
/// assert_eq!(touching_pairs(&s, 0.0).unwrap(), vec![(0, 1)]);
/// ```
pub fn touching_pairs(snap: &Snapshot, tolerance: f64) -> Result<Vec<(u32, u32)>, NeighborError> {
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(NeighborError::BadTolerance(tolerance));
    }
    let d0 = snap.diameter;
    let hmax = snap.rods.iter().map(|r| 0.5 * (r.length - d0).max(0.0)).fold(0.0, f64::max);
    let centres: Vec<(f64, f64)> = snap.rods.iter().map(|r| (r.x, r.y)).collect();
    let reach = d0 + tolerance;
    let cand = pairs_within(&centres, 2.0 * hmax + reach + 1e-12 * (1.0 + hmax))?;
    let bb: Vec<_> = (0..snap.rods.len()).map(|i| backbone(snap, i)).collect();
    Ok(cand
        .into_iter()
        .filter(|&(i, j, _)| {
            let (a, b) = (bb[i as usize], bb[j as usize]);
            distance_segment_segment(a.0, a.1, b.0, b.1) < reach
        })
        .map(|(i, j, _)| (i, j))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(points: &[(f64, f64)], radius: f64) -> Vec<(u32, u32, f64)> {
        let mut v = Vec::new();
        for i in 0..points.len() {
            for j in i + 1..points.len() {
                let d2 = (points[i].0 - points[j].0).powi(2) + (points[i].1 - points[j].1).powi(2);
                if d2 < radius * radius {
                    v.push((i as u32, j as u32, d2.sqrt()));
                }
            }
        }
        v
    }

    #[test]
    fn far_flung_points_cost_memory_by_points_not_coordinates() {
        // A compact cluster plus points at 1e7, 3e38 and −1.7e308: the dense grid would need
        // ~1e19 cells (the issue-17 panic of `analyze order`); the sparse cells give the same pairs.
        let mut p: Vec<(f64, f64)> = (0..50).map(|k| ((k % 7) as f64 * 0.3, (k / 7) as f64 * 0.3)).collect();
        p.extend([(1e7, 0.0), (1e7 + 0.1, 0.2), (3e38, 1.0), (3e38, 1.5), (-1.7e308, 0.0), (0.0, 1e300)]);
        for radius in [0.5, 5.0] {
            assert_eq!(pairs_within(&p, radius).unwrap(), brute(&p, radius), "radius {radius}");
        }
        // a thin line 1e12 long
        let line: Vec<(f64, f64)> = (0..20).map(|k| (k as f64 * 5e10, 0.0)).chain([(0.5, 0.0)]).collect();
        assert_eq!(pairs_within(&line, 1.0).unwrap(), brute(&line, 1.0));
    }
}
