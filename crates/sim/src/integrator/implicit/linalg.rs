//! Deterministic parallel reductions and the per-cell vector type of the solver.
//!
//! A sum split by rayon's work stealing depends on the thread count; here every
//! sum is cut into blocks of a fixed number of cells ([`BLOCK`]), the blocks are
//! summed in parallel, and the block sums are added in block order. The result is
//! a function of the data alone, bit for bit, whatever the number of threads.

use rayon::prelude::*;

/// One generalised coordinate triple (x, y, θ) or force triple (Fx, Fy, τ) of a cell.
pub type V3 = [f64; 3];

/// Cells per block of a deterministic sum.
pub const BLOCK: usize = 1024;

/// Smallest chunk the solver's parallel loops are split into (cells or pairs). Smaller than
/// [`crate::parallel::MIN_CHUNK`], the explicit integrator's: a Newton iteration is a few dozen
/// passes over the colony, run from a worker of the pool (`rayon::scope`, as `colony run`
/// runs), so a split costs a join and no thread hand-off. From 1 to 4,096 rods on 2 threads,
/// 12.6 / 13.5 s at 1,024 against 17.6 / 16.1 s at 4,096 (alternating runs); from a
/// 16,384-rod state to 17,500, 3.51 / 3.25 s against 3.90 / 3.67 s (BENCHMARKS.md).
pub const CHUNK: usize = 1024;

/// Σ_{i<n} f(i), in a fixed order independent of the thread count.
pub fn det_sum(n: usize, f: impl Fn(usize) -> f64 + Sync) -> f64 {
    let [s] = det_sums(n, |i| [f(i)]);
    s
}

/// K sums Σ_{i<n} f(i)[k] in one pass, each in the same fixed order (so each equals the
/// [`det_sum`] of its component bit for bit).
pub fn det_sums<const K: usize>(n: usize, f: impl Fn(usize) -> [f64; K] + Sync) -> [f64; K] {
    let nb = n.div_ceil(BLOCK);
    let parts: Vec<[f64; K]> = (0..nb)
        .into_par_iter()
        .map(|b| {
            let mut s = [0.0; K];
            for i in b * BLOCK..((b + 1) * BLOCK).min(n) {
                let v = f(i);
                for k in 0..K {
                    s[k] += v[k];
                }
            }
            s
        })
        .collect();
    let mut total = [0.0; K];
    for k in 0..K {
        total[k] = parts.iter().map(|p| p[k]).sum();
    }
    total
}

/// Largest f(i) (max is exact and order independent); 0 for n = 0.
pub fn det_max(n: usize, f: impl Fn(usize) -> f64 + Sync + Send) -> f64 {
    (0..n).into_par_iter().with_min_len(CHUNK).map(f).reduce(|| 0.0, f64::max)
}

/// a · b of one cell's triples.
#[inline]
pub fn dot3(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Σ_i a_i · b_i over cells.
pub fn dot(a: &[V3], b: &[V3]) -> f64 {
    det_sum(a.len(), |i| dot3(&a[i], &b[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn det_sum_is_exact_on_integers_and_thread_independent() {
        let n = 10 * BLOCK + 17;
        let s = det_sum(n, |i| i as f64);
        assert_eq!(s, (n * (n - 1) / 2) as f64);
        let f = |i: usize| ((i as f64) * 0.37).sin() * 1e3;
        let a = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| det_sum(n, f));
        let b = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap().install(|| det_sum(n, f));
        assert_eq!(a.to_bits(), b.to_bits());
    }

    /// Each component equals the sum taken by hand in the documented order: block sums of
    /// BLOCK items in index order, added in block order.
    #[test]
    fn det_sums_follow_the_block_order_per_component() {
        let n = 7 * BLOCK + 5;
        let f = |i: usize| ((i as f64) * 0.37).sin() * 1e3;
        let g = |i: usize| ((i as f64) * 1.1).cos();
        let by_hand = |h: &dyn Fn(usize) -> f64| {
            let mut total = 0.0;
            for b in 0..n.div_ceil(BLOCK) {
                let mut s = 0.0;
                for i in b * BLOCK..((b + 1) * BLOCK).min(n) {
                    s += h(i);
                }
                total += s;
            }
            total
        };
        let [a, b] = det_sums(n, |i| [f(i), g(i)]);
        assert_eq!((a.to_bits(), b.to_bits()), (by_hand(&f).to_bits(), by_hand(&g).to_bits()));
        assert_eq!(det_sum(n, f).to_bits(), a.to_bits());
    }
}
