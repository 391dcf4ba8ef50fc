//! The Newton matrix A = M⁻¹/Δt + H as compressed rows of 3×3 blocks, and the
//! preconditioned conjugate-gradient solve on it.
//!
//! Why a separate assembled form: CG applies A ten or more times per Newton
//! iteration. The pair blocks of [`super::system`] are stored per pair of the Verlet
//! list, touching or not; applying A from them reads every list entry of every cell.
//! Here each row holds only its touching neighbours, with the block already
//! oriented for that row, and the diagonal blocks are inverted once per assembly,
//! so one CG iteration is three passes over the cells (product with its dot
//! product; update with the preconditioner and both dot products; new direction).
//!
//! Every reduction is summed in blocks of [`BLOCK`] cells added in block order, so
//! the solve is bit-identical for any thread count.
//!
//! The blocks are stored in single precision (the products and sums are in double).
//! A is exactly symmetric still (row j holds the transpose of row i's rounded block),
//! and it only shapes the Newton direction, which the line search accepts on the exact
//! energies. Why: one CG iteration streams the whole matrix, and in double precision
//! (diagonal, inverse and off-diagonal blocks ≈ 450 bytes a cell) the matrix and CG's
//! vectors outgrow this machine's 8 MB cache at about 10⁴ rods (an estimate of the
//! working set); measured from a 16,384-rod state to 17,500 rods, the whole run took
//! 3.89 s instead of 4.54 s (medians of three, BENCHMARKS.md).

use super::linalg::{dot3, BLOCK, V3};
use super::system::PairBlock;
use crate::neighbor::VerletList;
use crate::walls::WallTerm;
use rayon::prelude::*;

/// A in block-CSR form. Row i: diagonal block `diag[i]` (packed symmetric
/// [00, 01, 02, 11, 12, 22]) and the off-diagonal blocks `blocks[k]` (row-major,
/// A_ij for column `col[k]`) for k in `row_start[i]..row_start[i+1]`.
#[derive(Clone, Debug, Default)]
pub struct BlockMatrix {
    pub diag: Vec<[f32; 6]>,
    /// the inverse of each diagonal block (packed symmetric): the block-Jacobi preconditioner
    pub inv_diag: Vec<[f32; 6]>,
    pub row_start: Vec<u32>,
    pub col: Vec<u32>,
    pub blocks: Vec<[f32; 9]>,
}

/// The inverse of a symmetric 3×3 matrix, packed [00, 01, 02, 11, 12, 22] (adjugate / determinant).
#[inline]
pub fn inverse_sym3(m: &[f64; 6]) -> [f64; 6] {
    let (a, b, c, d, e, f) = (m[0], m[1], m[2], m[3], m[4], m[5]);
    // cofactors of [[a b c] [b d e] [c e f]]
    let c00 = d * f - e * e;
    let c01 = c * e - b * f;
    let c02 = b * e - c * d;
    let c11 = a * f - c * c;
    let c12 = b * c - a * e;
    let c22 = a * d - b * b;
    let inv_det = 1.0 / (a * c00 + b * c01 + c * c02);
    [c00 * inv_det, c01 * inv_det, c02 * inv_det, c11 * inv_det, c12 * inv_det, c22 * inv_det]
}

#[inline]
fn sym_mul(m: &[f64; 6], x: &V3) -> V3 {
    [
        m[0] * x[0] + m[1] * x[1] + m[2] * x[2],
        m[1] * x[0] + m[3] * x[1] + m[4] * x[2],
        m[2] * x[0] + m[4] * x[1] + m[5] * x[2],
    ]
}

/// Sum of per-block partial results in block order.
fn ordered_sum<const K: usize>(parts: Vec<[f64; K]>) -> [f64; K] {
    let mut s = [0.0; K];
    for p in parts {
        for k in 0..K {
            s[k] += p[k];
        }
    }
    s
}

impl BlockMatrix {
    /// Assemble A from the pair blocks of the touching pairs of `list`, the cells' wall blocks
    /// `walls` (one-body terms, on the diagonal; empty without walls) and the diagonal
    /// friction `m_inv_dt` (M⁻¹/Δt per coordinate), reusing this matrix's storage.
    ///
    /// Two passes over the rows, both in parallel: count each row's touching pairs (their
    /// prefix sums are the row starts), then fill every row in place. (Filling per-chunk
    /// vectors and concatenating them cost a sequential copy of every block.)
    pub fn assemble(&mut self, list: &VerletList, pairs: &[PairBlock], walls: &[WallTerm], m_inv_dt: &[V3]) {
        let n = m_inv_dt.len();
        let entries = |i: usize| list.adj[list.adj_start[i] as usize..list.adj_start[i + 1] as usize].iter();
        self.row_start.resize(n + 1, 0);
        self.row_start[0] = 0;
        self.row_start[1..]
            .par_iter_mut()
            .with_min_len(BLOCK)
            .enumerate()
            .for_each(|(i, len)| *len = entries(i).filter(|&&e| pairs[(e >> 1) as usize].touching).count() as u32);
        for i in 0..n {
            self.row_start[i + 1] += self.row_start[i];
        }
        let nnz = self.row_start[n] as usize;
        self.col.resize(nnz, 0);
        self.blocks.resize(nnz, [0.0; 9]);
        self.diag.resize(n, [0.0; 6]);
        self.inv_diag.resize(n, [0.0; 6]);
        // split the entry arrays at the row starts of every BLOCK-th row, one piece per chunk of rows
        let starts = &self.row_start;
        let mut pieces = Vec::with_capacity(n.div_ceil(BLOCK));
        let (mut col, mut blocks): (&mut [u32], &mut [[f32; 9]]) = (&mut self.col, &mut self.blocks);
        for (b, (diag, inv)) in self.diag.chunks_mut(BLOCK).zip(self.inv_diag.chunks_mut(BLOCK)).enumerate() {
            let len = (starts[((b + 1) * BLOCK).min(n)] - starts[b * BLOCK]) as usize;
            let (c, rest_c) = std::mem::take(&mut col).split_at_mut(len);
            let (k, rest_k) = std::mem::take(&mut blocks).split_at_mut(len);
            (col, blocks) = (rest_c, rest_k);
            pieces.push((b * BLOCK, diag, inv, c, k));
        }
        pieces.into_par_iter().for_each(|(first, diag, inv, col, blk)| {
            let mut at = 0;
            for (r, (d_out, inv_out)) in diag.iter_mut().zip(inv.iter_mut()).enumerate() {
                let i = first + r;
                let m = &m_inv_dt[i];
                let mut d = [m[0], 0.0, 0.0, m[1], 0.0, m[2]];
                for &e in entries(i) {
                    let k = (e >> 1) as usize;
                    let pb = &pairs[k];
                    if !pb.touching {
                        continue;
                    }
                    let t = &pb.ij;
                    let own = if e & 1 == 0 {
                        (col[at], blk[at]) = (list.pairs[k][1], *t);
                        &pb.ii
                    } else {
                        (col[at], blk[at]) = (list.pairs[k][0], [t[0], t[3], t[6], t[1], t[4], t[7], t[2], t[5], t[8]]);
                        &pb.jj
                    };
                    for q in 0..6 {
                        d[q] += f64::from(own[q]);
                    }
                    at += 1;
                }
                if let Some(w) = walls.get(i).filter(|w| w.touching()) {
                    for q in 0..6 {
                        d[q] += w.block[q];
                    }
                }
                *d_out = d.map(|v| v as f32);
                *inv_out = inverse_sym3(&d).map(|v| v as f32);
            }
        });
    }

    /// Make the cells `fixed` (the active set's sleeping cells) fixed bodies: zero every
    /// off-diagonal block in a fixed cell's row or column, so A is block diagonal between the
    /// free and the fixed cells, its free part exactly A_ff (each free cell's diagonal block
    /// keeps the stiffness of its contacts with fixed cells, as a wall's). With b zero on the
    /// fixed cells, CG then keeps x, the residual and every direction exactly zero there.
    pub fn decouple(&mut self, fixed: &[bool]) {
        let (row_start, col) = (&self.row_start, &self.col);
        let mut rows: Vec<(usize, &mut [[f32; 9]])> = Vec::with_capacity(fixed.len());
        let mut rest: &mut [[f32; 9]] = &mut self.blocks;
        for i in 0..fixed.len() {
            let len = (row_start[i + 1] - row_start[i]) as usize;
            let (row, tail) = std::mem::take(&mut rest).split_at_mut(len);
            rest = tail;
            rows.push((i, row));
        }
        rows.into_par_iter().with_min_len(BLOCK).for_each(|(i, row)| {
            let first = row_start[i] as usize;
            for (k, b) in row.iter_mut().enumerate() {
                if fixed[i] || fixed[col[first + k] as usize] {
                    *b = [0.0; 9];
                }
            }
        });
    }

    /// (A·v)_i for one row.
    #[inline]
    fn row_product(&self, i: usize, v: &[V3]) -> V3 {
        let mut s = sym_mul(&self.diag[i].map(f64::from), &v[i]);
        for k in self.row_start[i] as usize..self.row_start[i + 1] as usize {
            let (m, y) = (self.blocks[k].map(f64::from), &v[self.col[k] as usize]);
            s[0] += m[0] * y[0] + m[1] * y[1] + m[2] * y[2];
            s[1] += m[3] * y[0] + m[4] * y[1] + m[5] * y[2];
            s[2] += m[6] * y[0] + m[7] * y[1] + m[8] * y[2];
        }
        s
    }

    /// z = P·res for row i (the inverted diagonal block), adding res·res and res·z to `s`.
    #[inline]
    fn precondition_row(&self, i: usize, res: &V3, z: &mut V3, s: &mut [f64; 2]) {
        *z = sym_mul(&self.inv_diag[i].map(f64::from), res);
        s[0] += dot3(res, res);
        s[1] += dot3(res, z);
    }

    /// out = A·v.
    pub fn apply(&self, v: &[V3], out: &mut [V3]) {
        out.par_iter_mut().with_min_len(BLOCK).enumerate().for_each(|(i, o)| *o = self.row_product(i, v));
    }

    /// Preconditioned CG for A·x = b from x = 0, stopped when ‖residual‖ ≤ `relative`·‖b‖,
    /// after `max_iterations`, or at a direction of non-positive curvature (rounding only,
    /// for a positive definite A). `work` holds the four scratch vectors. Returns the iterations.
    pub fn solve(
        &self,
        b: &[V3],
        x: &mut Vec<V3>,
        relative: f64,
        max_iterations: usize,
        work: &mut [Vec<V3>; 4],
    ) -> usize {
        let n = b.len();
        x.clear();
        x.resize(n, [0.0; 3]);
        let [res, z, d, ad] = work;
        for v in [&mut *res, &mut *z, &mut *d, &mut *ad] {
            v.resize(n, [0.0; 3]);
        }
        // res = b, z = P·res, d = z; ‖b‖² and res·z
        let [bb, mut rz] = ordered_sum(
            res.par_chunks_mut(BLOCK)
                .zip(z.par_chunks_mut(BLOCK))
                .zip(d.par_chunks_mut(BLOCK))
                .enumerate()
                .map(|(c, ((res, z), d))| {
                    let mut s = [0.0; 2];
                    for k in 0..res.len() {
                        let i = c * BLOCK + k;
                        res[k] = b[i];
                        self.precondition_row(i, &res[k], &mut z[k], &mut s);
                        d[k] = z[k];
                    }
                    s
                })
                .collect(),
        );
        let stop = relative * relative * bb;
        let mut it = 0;
        while it < max_iterations {
            it += 1;
            // ad = A·d and d·ad
            let dv: &[V3] = d;
            let [dad] = ordered_sum(
                ad.par_chunks_mut(BLOCK)
                    .enumerate()
                    .map(|(c, ad)| {
                        let mut s = 0.0;
                        for k in 0..ad.len() {
                            let i = c * BLOCK + k;
                            ad[k] = self.row_product(i, dv);
                            s += dot3(&dv[i], &ad[k]);
                        }
                        [s]
                    })
                    .collect(),
            );
            if dad.is_nan() || dad <= 0.0 {
                break;
            }
            let alpha = rz / dad;
            // x += α·d, res −= α·ad, z = P·res; res·res and res·z
            let (dv, adv): (&[V3], &[V3]) = (d, ad);
            let [rr, rz_new] = ordered_sum(
                x.par_chunks_mut(BLOCK)
                    .zip(res.par_chunks_mut(BLOCK))
                    .zip(z.par_chunks_mut(BLOCK))
                    .enumerate()
                    .map(|(c, ((x, res), z))| {
                        let mut s = [0.0; 2];
                        for k in 0..x.len() {
                            let i = c * BLOCK + k;
                            for q in 0..3 {
                                x[k][q] += alpha * dv[i][q];
                                res[k][q] -= alpha * adv[i][q];
                            }
                            self.precondition_row(i, &res[k], &mut z[k], &mut s);
                        }
                        s
                    })
                    .collect(),
            );
            if rr <= stop {
                break;
            }
            let beta = rz_new / rz;
            rz = rz_new;
            let zv: &[V3] = z;
            d.par_iter_mut().with_min_len(BLOCK).enumerate().for_each(|(i, d)| {
                for q in 0..3 {
                    d[q] = zv[i][q] + beta * d[q];
                }
            });
        }
        it
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colony::Colony;
    use crate::contact::{ContactLaw, RodGeom};
    use crate::contact_smoothed::smoothed_contact;
    use crate::integrator::implicit::system::Evaluation;

    fn eval(c: &mut Colony, law: ContactLaw) -> (Evaluation, VerletList) {
        let mut vl = VerletList::default();
        vl.rebuild(c, law.d0, 0.05);
        let mut e = Evaluation::default();
        e.compute(c, &vl, law);
        (e, vl)
    }

    #[test]
    fn inverse_of_a_symmetric_block() {
        let m = [4.0, 1.0, 0.5, 3.0, -0.2, 2.0];
        let inv = inverse_sym3(&m);
        for (k, e) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].iter().enumerate() {
            let y = sym_mul(&m, &sym_mul(&inv, e));
            for q in 0..3 {
                assert!((y[q] - if q == k { 1.0 } else { 0.0 }).abs() < 1e-14, "{y:?}");
            }
        }
    }

    /// Along the contact normal the curvature term vanishes, so the Gauss–Newton
    /// Hessian equals the true one there: compare H·v with the change of the force
    /// under a small displacement v along the normal (two rods, one contact).
    #[test]
    fn gauss_newton_hessian_matches_the_normal_stiffness() {
        let law = ContactLaw { d0: 0.1, f0_sqrt_d0: 2e6 * 0.1f64.sqrt(), phi_c: 0.0 };
        let mut c = Colony::default();
        c.push(0.0, 0.0, 0.0, 1.0, 0.0, 0);
        c.push(0.0, 0.092, 0.0, 1.0, 0.0, 1);
        let (e0, vl) = eval(&mut c, law);
        assert_eq!(e0.contacts, 1);
        // move rod 1 along +y (the normal): v = (0,0,0, 0,eps,0)
        let eps = 1e-9;
        let v = vec![[0.0; 3], [0.0, eps, 0.0]];
        let zero = vec![[0.0; 3]; 2];
        let mut hv = vec![[0.0; 3]; 2];
        let mut a = BlockMatrix::default();
        a.assemble(&vl, &e0.blocks, &[], &zero);
        a.apply(&v, &mut hv);
        let mut c2 = c.clone();
        c2.y[1] += eps;
        let mut e1 = Evaluation::default();
        e1.compute(&c2, &vl, law);
        for i in 0..2 {
            for k in 0..3 {
                let df = -(e1.force[i][k] - e0.force[i][k]);
                assert!((df - hv[i][k]).abs() < 1e-4 * hv[1][1].abs() + 1e-12, "{i} {k}: {df} vs {}", hv[i][k]);
            }
        }
        // and the value is the Hertz stiffness (3/2) F0 √d0 √h times the displacement
        let h: f64 = 0.1 - 0.092;
        // (to the blocks' single precision)
        assert!((hv[1][1] - 1.5 * law.f0_sqrt_d0 * h.sqrt() * eps).abs() < 1e-6 * hv[1][1].abs());
    }

    /// A·v cell by cell from the packed blocks equals the dense sum over pairs and
    /// Hessian terms Σ_t k_t g_t (g_t·v_pair) plus the mass term (a jammed patch of
    /// rods, nearly parallel so the blended terms are exercised).
    #[test]
    fn block_apply_equals_the_dense_sum_of_rank_one_terms() {
        use crate::rng::{uniform, Purpose};
        let law = ContactLaw { d0: 0.1, f0_sqrt_d0: 2e6 * 0.1f64.sqrt(), phi_c: 0.05 };
        let mut c = Colony::default();
        for i in 0..60u64 {
            let u = |k| uniform(3, i, Purpose::Initial, k);
            c.push(
                (i % 6) as f64 * 0.6 + 0.05 * u(0),
                (i / 6) as f64 * 0.093 + 0.004 * u(1),
                0.06 * (u(2) - 0.5),
                0.6 + 0.2 * u(3),
                0.0,
                i,
            );
        }
        let (e, vl) = eval(&mut c, law);
        assert!(e.contacts > 60, "{}", e.contacts);
        let n = c.len();
        let m: Vec<V3> = (0..n).map(|i| [1.0 + i as f64, 2.0, 0.5]).collect();
        let v: Vec<V3> =
            (0..n).map(|i| [(i as f64 * 0.7).sin(), (i as f64 * 1.3).cos(), (i as f64 * 0.4).sin() * 3.0]).collect();
        let mut a = BlockMatrix::default();
        a.assemble(&vl, &e.blocks, &[], &m);
        let mut got = vec![[0.0; 3]; n];
        a.apply(&v, &mut got);
        let mut want: Vec<V3> = (0..n).map(|i| [m[i][0] * v[i][0], m[i][1] * v[i][1], m[i][2] * v[i][2]]).collect();
        let mut blended = 0;
        for p in &vl.pairs {
            let (i, j) = (p[0] as usize, p[1] as usize);
            let ga = RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], law.d0);
            let gb = RodGeom::new(c.x[j], c.y[j], c.theta[j], c.length[j], law.d0);
            let pc = smoothed_contact(&ga, &gb, law.f0_sqrt_d0, law.d0, law.phi_c);
            blended += (pc.n_terms > 1) as usize;
            let vp = [v[i][0], v[i][1], v[i][2], v[j][0], v[j][1], v[j][2]];
            for t in &pc.terms[..pc.n_terms] {
                let s = t.k * (0..6).map(|k| t.g[k] * vp[k]).sum::<f64>();
                for k in 0..3 {
                    want[i][k] += s * t.g[k];
                    want[j][k] += s * t.g[3 + k];
                }
            }
        }
        assert!(blended > 20, "{blended}");
        // to the single precision the blocks are stored in (a term missing or misplaced is off by
        // far more than that)
        let scale = want.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
        for i in 0..n {
            for k in 0..3 {
                assert!((got[i][k] - want[i][k]).abs() < 1e-6 * scale, "{i} {k}: {} vs {}", got[i][k], want[i][k]);
            }
        }
    }
}
