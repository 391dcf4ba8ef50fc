//! The contact energy, its gradient and its Gauss–Newton Hessian at one configuration.
//!
//! Energy: U = Σ_c U_c, the pair energies of [`crate::contact_smoothed`] (the Hertz
//! law (2/5)·F0·√d0·h^{5/2}, with the torque blended to a line contact below the
//! angle φ_c). The generalised force −∂U/∂q, q = (x_i, y_i, θ_i), comes with each
//! pair (tested against finite differences there).
//!
//! Hessian: ∇²U_c = Σ_t u''(h_t)·∇h_t∇h_tᵀ + (terms with the curvature of the
//! distance and of the blend weight). The first sum is positive semidefinite and is
//! kept (Gauss–Newton); the distance curvature is indefinite and dropped; the blend
//! curvature enters as a positive bound in the relative rotation. Each pair gives a
//! 6×6 PSD block Σ_t k_t g_t g_tᵀ, stored as its three 3×3 blocks (ii, ij, jj), from
//! which [`super::operator::BlockMatrix`] assembles A = M⁻¹/Δt + H once per Newton
//! iteration. The blocks are computed with every evaluation from the same contact
//! (line-search trials included: most are accepted, and a second contact pass per
//! Newton iteration cost 12 % of the time at 16k rods).
//!
//! Everything is evaluated in the fixed-order two-pass scheme of [`crate::forces`]
//! (pairs in parallel, stored by pair index; then every cell gathers its pairs in
//! increasing pair index), so results are bit-identical for any thread count.

use super::linalg::{det_sum, det_sums, CHUNK, V3};
use crate::colony::Colony;
use crate::contact::{may_touch, ContactLaw, RodGeom};
use crate::contact_smoothed::{smoothed_contact, PairContact};
use crate::neighbor::VerletList;
use crate::walls::{WallTerm, Walls};
use rayon::prelude::*;

/// One pair of the Verlet list at the current configuration.
#[derive(Clone, Copy, Debug, Default)]
pub struct PairTerm {
    /// the generalised force on i (first three) and j (last three)
    pub f: [f64; 6],
    /// the pair energy (0 when not touching)
    pub energy: f64,
    /// |F| of the closest-point contact (0 when not touching)
    pub force: f64,
    /// closest-point overlap h (0 when not touching)
    pub overlap: f64,
}

/// The Gauss–Newton Hessian block of one pair: ii and jj packed symmetric
/// [00, 01, 02, 11, 12, 22], ij row-major.
///
/// In single precision: the blocks only shape the Newton direction (and a hot cell's
/// local step); every step is accepted on the exact double-precision energies, so their
/// rounding at 10⁻⁷ cannot make the solve accept a worse state. They are written with
/// every evaluation and read by every assembly, and in f64 (176 bytes a pair) the
/// evaluations, the Newton matrix and CG's vectors outgrow an 8 MB cache at about 10⁴ rods
/// (an estimate of the working set; the time saved is measured in BENCHMARKS.md).
#[derive(Clone, Copy, Debug, Default)]
pub struct PairBlock {
    pub ii: [f32; 6],
    pub ij: [f32; 9],
    pub jj: [f32; 6],
    pub touching: bool,
}

/// The terms of the pair (a, b) and, when they touch, its Gauss–Newton block: one
/// smoothed contact, skipped when the rods cannot touch. A block left as it was is
/// marked not touching.
#[inline]
pub fn pair_term(a: &RodGeom, b: &RodGeom, law: ContactLaw, block: &mut PairBlock) -> PairTerm {
    if may_touch(a, b, law.d0) {
        let pc = smoothed_contact(a, b, law.f0_sqrt_d0, law.d0, law.phi_c);
        if pc.overlap > 0.0 {
            *block = PairBlock::from_contact(&pc);
            return PairTerm::from_contact(&pc);
        }
    }
    block.touching = false;
    PairTerm::default()
}

impl PairTerm {
    /// The terms of one pair's contact (all zero when not touching).
    pub fn from_contact(pc: &PairContact) -> PairTerm {
        if pc.overlap > 0.0 {
            PairTerm {
                f: pc.f,
                energy: pc.energy,
                force: (pc.f[0] * pc.f[0] + pc.f[1] * pc.f[1]).sqrt(),
                overlap: pc.overlap,
            }
        } else {
            PairTerm::default()
        }
    }
}

impl PairBlock {
    pub fn from_contact(pc: &PairContact) -> PairBlock {
        // summed in f64, stored in f32 (see [`PairBlock`])
        let (mut ii, mut ij, mut jj) = ([0.0f64; 6], [0.0f64; 9], [0.0f64; 6]);
        for t in &pc.terms[..pc.n_terms] {
            let (g, k) = (&t.g, t.k);
            let sym = |o: usize, out: &mut [f64; 6]| {
                out[0] += k * g[o] * g[o];
                out[1] += k * g[o] * g[o + 1];
                out[2] += k * g[o] * g[o + 2];
                out[3] += k * g[o + 1] * g[o + 1];
                out[4] += k * g[o + 1] * g[o + 2];
                out[5] += k * g[o + 2] * g[o + 2];
            };
            sym(0, &mut ii);
            sym(3, &mut jj);
            for r in 0..3 {
                for c in 0..3 {
                    ij[3 * r + c] += k * g[r] * g[3 + c];
                }
            }
        }
        PairBlock {
            ii: ii.map(|v| v as f32),
            ij: ij.map(|v| v as f32),
            jj: jj.map(|v| v as f32),
            touching: pc.n_terms > 0,
        }
    }
}

/// Energy, forces and Gauss–Newton blocks of one configuration.
#[derive(Clone, Debug, Default)]
pub struct Evaluation {
    pub pairs: Vec<PairTerm>,
    /// per pair, its Gauss–Newton block (valid where `touching`)
    pub blocks: Vec<PairBlock>,
    /// contact force and torque on each cell (−∂U/∂q_i)
    pub force: Vec<V3>,
    /// number of touching pairs and their mean force magnitude (fixed-order sum)
    pub contacts: usize,
    pub mean_force: f64,
    /// the total energy and the touching pairs' mean overlap (fixed-order sums, with the forces)
    energy: f64,
    mean_overlap: f64,
    /// the rods as the contact law sees them, at the configuration evaluated
    pub geom: Vec<RodGeom>,
    /// the walls ([`Evaluation::set_walls`]; none by default) and each cell's term from them
    /// (empty without walls): a one-body term per cell, its force in the cell's force, its
    /// energy in U, its Gauss–Newton block on the cell's diagonal block
    pub walls: Walls,
    pub wall_terms: Vec<WallTerm>,
}

impl Evaluation {
    /// The walls every later evaluation includes.
    pub fn set_walls(&mut self, walls: Walls) {
        self.walls = walls;
    }

    fn geometry(&mut self, c: &Colony, law: ContactLaw) {
        let n = c.len();
        self.geom.resize(n, RodGeom::new(0.0, 0.0, 0.0, 0.0, law.d0));
        self.geom
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, g)| *g = RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], law.d0));
        if self.walls.is_empty() {
            self.wall_terms.clear();
        } else {
            let (walls, geom) = (&*self.walls, &self.geom);
            self.wall_terms.resize(n, WallTerm::default());
            self.wall_terms
                .par_iter_mut()
                .with_min_len(CHUNK)
                .enumerate()
                .for_each(|(i, t)| *t = walls.cell_term(&geom[i], law));
        }
    }

    /// Evaluate energies, forces and Gauss–Newton blocks of every pair of `list` on the
    /// configuration held by `c`. (The blocks come with every evaluation, line-search
    /// trials included: most trials are accepted and then need them, and computing them
    /// from the same contact costs less than evaluating the contacts again.)
    pub fn compute(&mut self, c: &Colony, list: &VerletList, law: ContactLaw) {
        self.geometry(c, law);
        self.extend(list, law, 0);
    }

    /// After a list refresh appended pairs (from index `from` on) at the configuration
    /// of the last [`Evaluation::compute`]: evaluate just the new pairs and gather the
    /// forces again. The same terms as a full evaluation (the old pairs keep their index).
    pub fn extend(&mut self, list: &VerletList, law: ContactLaw, from: usize) {
        let geom = &self.geom;
        self.pairs.resize(list.pairs.len(), PairTerm::default());
        self.blocks.resize(list.pairs.len(), PairBlock::default());
        self.pairs[from..]
            .par_iter_mut()
            .with_min_len(CHUNK)
            .zip(self.blocks[from..].par_iter_mut())
            .zip(list.pairs[from..].par_iter())
            .for_each(|((out, blk), p)| {
                *out = pair_term(&geom[p[0] as usize], &geom[p[1] as usize], law, blk);
            });
        self.gather_forces(list);
    }

    /// After the cells `moved` (and only they) changed their configuration in `c` since the
    /// last evaluation (and the list was at most refreshed, appending pairs): recompute
    /// their geometry, the terms of their pairs and of the appended pairs, and gather the
    /// forces again. The same terms as a full evaluation of `c` on the same list.
    pub fn update_cells(&mut self, c: &Colony, list: &VerletList, law: ContactLaw, moved: &[usize]) {
        for &i in moved {
            self.geom[i] = RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], law.d0);
            if !self.walls.is_empty() {
                self.wall_terms[i] = self.walls.cell_term(&self.geom[i], law);
            }
        }
        let listed = self.pairs.len();
        self.pairs.resize(list.pairs.len(), PairTerm::default());
        self.blocks.resize(list.pairs.len(), PairBlock::default());
        for k in listed..list.pairs.len() {
            let [a, b] = list.pairs[k];
            self.pairs[k] = pair_term(&self.geom[a as usize], &self.geom[b as usize], law, &mut self.blocks[k]);
        }
        for &i in moved {
            for &e in list.neighbours(i) {
                let k = (e >> 1) as usize;
                let [a, b] = list.pairs[k];
                self.pairs[k] = pair_term(&self.geom[a as usize], &self.geom[b as usize], law, &mut self.blocks[k]);
            }
        }
        self.gather_forces(list);
    }

    /// The contact force and torque on cell i: its pairs' terms summed in list order.
    pub fn cell_force(&self, list: &VerletList, i: usize) -> V3 {
        let mut s = [0.0; 3];
        for &e in list.neighbours(i) {
            let pt = &self.pairs[(e >> 1) as usize];
            let o = 3 * (e & 1) as usize;
            s[0] += pt.f[o];
            s[1] += pt.f[o + 1];
            s[2] += pt.f[o + 2];
        }
        if let Some(w) = self.wall_terms.get(i) {
            s[0] += w.f[0];
            s[1] += w.f[1];
            s[2] += w.f[2];
        }
        s
    }

    /// Sum every cell's force from the pair terms, and the contact count and mean force.
    pub fn gather_forces(&mut self, list: &VerletList) {
        let n = list.adj_start.len().saturating_sub(1);
        let mut force = std::mem::take(&mut self.force);
        force.resize(n, [0.0; 3]);
        force.par_iter_mut().with_min_len(CHUNK).enumerate().for_each(|(i, out)| *out = self.cell_force(list, i));
        self.force = force;
        let pairs = &self.pairs;
        // one pass for the four sums (each in det_sum's order)
        let [mut contacts, mut total, mut energy, mut overlap] = det_sums(pairs.len(), |k| {
            let t = &pairs[k];
            [if t.force > 0.0 { 1.0 } else { 0.0 }, t.force, t.energy, t.overlap.max(0.0)]
        });
        if !self.wall_terms.is_empty() {
            // the wall contacts count as contacts of the same law (their overlap summed once per cell)
            let w = &self.wall_terms;
            let [c, f, e, h] = det_sums(w.len(), |i| [f64::from(w[i].contacts), w[i].force, w[i].energy, w[i].overlap]);
            (contacts, total, energy, overlap) = (contacts + c, total + f, energy + e, overlap + h);
        }
        self.contacts = contacts as usize;
        self.mean_force = if self.contacts > 0 { total / self.contacts as f64 } else { 0.0 };
        self.energy = energy;
        self.mean_overlap = if self.contacts > 0 { overlap / self.contacts as f64 } else { 0.0 };
    }

    /// Σ_c (E_c(other) − E_c(self)) over the pairs of the same list, in fixed order:
    /// the energy change between two configurations without the cancellation error
    /// of subtracting two large totals.
    pub fn energy_change_to(&self, other: &Evaluation) -> f64 {
        let (a, b) = (&self.pairs, &other.pairs);
        let pairs = det_sum(a.len(), |k| b[k].energy - a[k].energy);
        if self.wall_terms.is_empty() {
            return pairs;
        }
        let (a, b) = (&self.wall_terms, &other.wall_terms);
        pairs + det_sum(a.len(), |i| b[i].energy - a[i].energy)
    }

    /// The largest overlap of any pair.
    pub fn max_pair_overlap(&self) -> f64 {
        super::linalg::det_max(self.pairs.len(), |k| self.pairs[k].overlap)
    }

    /// The largest overlap of any pair or wall contact.
    pub fn max_overlap(&self) -> f64 {
        self.max_pair_overlap().max(self.max_wall_overlap().0)
    }

    /// The deepest wall overlap and its cell and wall (0 and None when no cell touches a wall).
    pub fn max_wall_overlap(&self) -> (f64, Option<(usize, u32)>) {
        let mut best = (0.0, None);
        for (i, w) in self.wall_terms.iter().enumerate() {
            if w.touching() && (best.1.is_none() || w.overlap > best.0) {
                best = (w.overlap, Some((i, w.wall)));
            }
        }
        best
    }

    /// Σ_c E_c, the total contact energy (summed when the forces were gathered).
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// The mean overlap of the touching pairs (summed when the forces were gathered).
    pub fn mean_overlap(&self) -> f64 {
        self.mean_overlap
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair_colony() -> Colony {
        let mut c = Colony::default();
        // a side contact (non-parallel) and a tip-to-side contact, overlaps of a few % of d0
        c.push(0.0, 0.0, 0.02, 0.8, 0.0, 0);
        c.push(0.1, 0.093, -0.03, 0.8, 0.0, 1);
        c.push(0.66, 0.03, 0.3, 0.7, 0.0, 2);
        c
    }

    fn eval(c: &mut Colony, law: ContactLaw) -> (Evaluation, VerletList) {
        let mut vl = VerletList::default();
        vl.rebuild(c, law.d0, 0.05);
        let mut e = Evaluation::default();
        e.compute(c, &vl, law);
        (e, vl)
    }

    /// The force is minus the gradient of the Hertz energy U = Σ (2/5) F0 √d0 h^{5/2}:
    /// central finite differences of the summed pair energies in x, y and θ.
    #[test]
    fn forces_are_minus_the_energy_gradient() {
        let law = ContactLaw { d0: 0.1, f0_sqrt_d0: 2e6 * 0.1f64.sqrt(), phi_c: 0.0 };
        let mut c = pair_colony();
        let (e0, vl) = eval(&mut c, law);
        assert!(e0.contacts >= 2, "{}", e0.contacts);
        let energy_at = |c: &Colony| {
            let mut e = Evaluation::default();
            e.compute(c, &vl, law);
            e.energy()
        };
        let eps = 1e-7;
        for i in 0..c.len() {
            for k in 0..3 {
                let mut cp = c.clone();
                let mut cm = c.clone();
                let (p, m) = match k {
                    0 => (&mut cp.x[i], &mut cm.x[i]),
                    1 => (&mut cp.y[i], &mut cm.y[i]),
                    _ => (&mut cp.theta[i], &mut cm.theta[i]),
                };
                *p += eps;
                *m -= eps;
                let fd = -(energy_at(&cp) - energy_at(&cm)) / (2.0 * eps);
                let f = e0.force[i][k];
                assert!((fd - f).abs() < 1e-5 * f.abs().max(1.0), "cell {i} coord {k}: fd {fd} vs {f}");
            }
        }
    }

    /// With walls, the implicit solver's force is still −∇ of its total energy (pairs and
    /// walls: central finite differences of `energy()`), the energy change between two
    /// configurations includes the walls, and the assembled Newton matrix holds each cell's
    /// wall block on its diagonal (a cell touching only a wall: diagonal = M⁻¹/Δt + block).
    #[test]
    fn walls_enter_the_energy_the_forces_and_the_newton_matrix() {
        use crate::walls::{Wall, WallSet};
        use std::sync::Arc;
        let law = ContactLaw { d0: 0.1, f0_sqrt_d0: 2e6 * 0.1f64.sqrt(), phi_c: 0.02 };
        let walls = Arc::new(WallSet::new(&[
            Wall::Line { point: [0.0, -0.1], direction: [1.0, 0.0] },
            Wall::Circle { center: [0.5, 0.5], radius: 0.2, inside: false },
        ]));
        let mut c = pair_colony();
        // a fourth rod touching only the circle, tilted
        c.push(0.5, 0.74, 0.3, 0.6, 0.0, 3);
        let mut vl = VerletList::default();
        vl.rebuild(&mut c, law.d0, 0.05);
        let eval = |c: &Colony| {
            let mut e = Evaluation::default();
            e.set_walls(walls.clone());
            e.compute(c, &vl, law);
            e
        };
        let e0 = eval(&c);
        assert!(e0.wall_terms.iter().filter(|w| w.touching()).count() >= 2);
        let eps = 1e-7;
        for i in 0..c.len() {
            for k in 0..3 {
                let mut cp = c.clone();
                let mut cm = c.clone();
                let (p, m) = match k {
                    0 => (&mut cp.x[i], &mut cm.x[i]),
                    1 => (&mut cp.y[i], &mut cm.y[i]),
                    _ => (&mut cp.theta[i], &mut cm.theta[i]),
                };
                *p += eps;
                *m -= eps;
                let fd = -(eval(&cp).energy() - eval(&cm).energy()) / (2.0 * eps);
                let f = e0.force[i][k];
                assert!((fd - f).abs() < 1e-5 * f.abs().max(1.0), "cell {i} coord {k}: fd {fd} vs {f}");
                let ec = eval(&cp);
                let change = e0.energy_change_to(&ec);
                assert!((change - (ec.energy() - e0.energy())).abs() < 1e-9 * e0.energy(), "{change}");
            }
        }
        let i = 3;
        let w = &e0.wall_terms[i];
        assert!(w.touching() && vl.neighbours(i).iter().all(|&e| !e0.blocks[(e >> 1) as usize].touching));
        let m = vec![[1.0, 2.0, 3.0]; c.len()];
        let mut a = super::super::operator::BlockMatrix::default();
        a.assemble(&vl, &e0.blocks, &e0.wall_terms, &m);
        let want = [1.0 + w.block[0], w.block[1], w.block[2], 2.0 + w.block[3], w.block[4], 3.0 + w.block[5]];
        for q in 0..6 {
            assert!(
                (f64::from(a.diag[i][q]) - want[q]).abs() <= 1e-6 * want[q].abs().max(1.0),
                "{q}: {:?} vs {want:?}",
                a.diag[i]
            );
        }
    }

    /// 32 rows of 6 parallel rods of length 0.6, `spacing` apart along the row and 0.13 between
    /// rows (192 rods: a refresh handles at most 1/64 of the cells), with their list (skin 0.02).
    fn rows_of_rods(spacing: f64) -> (ContactLaw, Colony, VerletList) {
        let law = ContactLaw { d0: 0.1, f0_sqrt_d0: 2e6 * 0.1f64.sqrt(), phi_c: 0.02 };
        let mut c = Colony::default();
        for i in 0..192u64 {
            c.push((i % 6) as f64 * spacing, (i / 6) as f64 * 0.13, 0.0, 0.6, 0.0, i);
        }
        let mut vl = VerletList::default();
        vl.rebuild(&mut c, law.d0, 0.02);
        (law, c, vl)
    }

    /// Extending an evaluation by the pairs a list refresh appended gives exactly the
    /// evaluation of the refreshed list from scratch (terms and gathered forces).
    #[test]
    fn extending_after_a_refresh_equals_a_fresh_evaluation() {
        let (law, mut c, mut vl) = rows_of_rods(0.65);
        // two rods move sideways into the next row: new contacts the list does not hold
        for k in [13, 40] {
            c.y[k] += 0.035;
        }
        let moved = vl.moved_cells(&c, law.d0);
        assert_eq!(moved.len(), 2);
        let mut e = Evaluation::default();
        e.compute(&c, &vl, law);
        let listed = vl.pairs.len();
        assert!(vl.refresh_cells(&c, law.d0, &moved));
        assert!(vl.pairs.len() > listed);
        e.extend(&vl, law, listed);
        let mut fresh = Evaluation::default();
        fresh.compute(&c, &vl, law);
        assert!(fresh.pairs[listed..].iter().any(|p| p.overlap > 0.0), "the new pairs touch");
        for k in 0..vl.pairs.len() {
            assert_eq!((e.pairs[k].energy, e.pairs[k].f), (fresh.pairs[k].energy, fresh.pairs[k].f));
        }
        assert_eq!(e.force, fresh.force);
        assert_eq!((e.contacts, e.mean_force), (fresh.contacts, fresh.mean_force));
    }

    /// Updating the pairs of a few moved cells (after a list refresh appended pairs)
    /// gives exactly the evaluation from scratch: terms, blocks and gathered forces.
    #[test]
    fn updating_moved_cells_equals_a_fresh_evaluation() {
        // rows of rods touching tip to tip (overlap 0.005)
        let (law, mut c, mut vl) = rows_of_rods(0.595);
        let mut e = Evaluation::default();
        e.compute(&c, &vl, law);
        assert!(e.contacts > 100, "{}", e.contacts);
        // one rod moves sideways into the next row (new contacts, a refresh), one pushes
        // into its row neighbour within its budget
        c.y[13] += 0.035;
        c.x[40] += 0.008;
        let moved = vl.moved_cells(&c, law.d0);
        assert_eq!(moved, vec![13]);
        let listed = vl.pairs.len();
        assert!(vl.refresh_cells(&c, law.d0, &moved));
        assert!(vl.pairs.len() > listed);
        e.update_cells(&c, &vl, law, &[13, 40]);
        let mut fresh = Evaluation::default();
        fresh.compute(&c, &vl, law);
        assert!(fresh.pairs[listed..].iter().any(|p| p.overlap > 0.0), "the new pairs touch");
        for k in 0..vl.pairs.len() {
            assert_eq!((e.pairs[k].energy, e.pairs[k].f), (fresh.pairs[k].energy, fresh.pairs[k].f), "pair {k}");
            // (a block is valid where touching; a pair that stopped touching keeps its old numbers)
            assert_eq!(e.blocks[k].touching, fresh.blocks[k].touching, "pair {k}");
            if fresh.blocks[k].touching {
                assert_eq!(
                    (e.blocks[k].ii, e.blocks[k].ij, e.blocks[k].jj),
                    (fresh.blocks[k].ii, fresh.blocks[k].ij, fresh.blocks[k].jj),
                    "pair {k}"
                );
            }
        }
        assert_eq!(e.force, fresh.force);
        assert_eq!((e.contacts, e.mean_force), (fresh.contacts, fresh.mean_force));
    }
}
