//! Nonlinear block Gauss–Seidel on the few cells that hold most of the residual.
//!
//! Why: during a step's Newton solve the residual is not spread over the colony.
//! Measured from a 4,096-rod state, the 1 % of cells with the largest residual hold
//! 80–99 % of its square and the ten largest 60–97 %: rods that the step pushed
//! into a neighbour, nearly parallel pairs whose closest point sits at one tip (a
//! relative rotation of 0.01 rad changes their overlap by a few % of d0), newborn
//! rods. The global Newton step treats all 3N coordinates alike and needs several
//! iterations to bring these few cells down with the rest; relaxing them one at a
//! time is nearly free (a cell touches about five others) and leaves the global
//! iterations to the collective modes.
//!
//! Behaviour: for each listed cell i, in the order given, up to [`LOCAL_ITERATIONS`]
//! times: r_i = F_i(q) − M_i⁻¹(q_i − q_n,i)/Δt; stop when its residual is below the
//! target; otherwise take the Newton step δ = D_i⁻¹·r_i with D_i the cell's own block
//! of the Newton matrix (its mobility term plus the Gauss–Newton blocks of its
//! touching pairs), capped so that no backbone point moves more than `max_move`,
//! and backtrack (halving) until the cell's part of Φ — the energies of its pairs
//! plus its own mobility term, the only terms of Φ that depend on q_i — satisfies
//! the Armijo condition. Every accepted move therefore lowers Φ, as a Newton
//! iteration does. A cell that moved passes its push on: each touching neighbour
//! whose residual is now above `spread` joins the end of the queue (once at a time),
//! until the queue is empty or [`QUEUE_BUDGET`] times as many cells as were given
//! have been relaxed. (If the moves carry a cell out of the neighbour list's
//! displacement budget, the caller rebuilds the list before going on.)
//!
//! In parallel, by bands: the colony is cut into horizontal bands at least as tall
//! as the longest listed pair reaches, so every pair joins cells of one band or of
//! two neighbouring ones. Each band keeps its own queue; the even bands run theirs at
//! the same time, then the odd ones, and so on (up to [`MAX_PHASES`] phases); a push
//! to a cell of another band waits for that band's next phase. Two bands that run at
//! the same time are two apart and share no pair, so each band's moves do not depend
//! on what runs beside it: the result is the same for any thread count. (It differs
//! from one queue over the whole colony only in the order of the moves. Why: the
//! sweep had been the one sequential part of the solve, 15 % of the CPU time and a
//! larger share of the wall time on 2 threads; from a 16,384-rod state to 17,500 rods
//! it took 0.58 s on one thread and 0.38 s on two.)
//!
//! Why the queue: a rod relaxed alone pushes its neighbour, which then holds the
//! residual the rod had. Without passing it on, the neighbour waits for the next global
//! Newton iteration. From a 16,384-rod state to 17,500 rods, the queue took the Newton
//! iterations from 304 to 169 and the steps from 92 to 51 (the step control lengthens
//! the steps when Newton converges sooner), for 3.6× the local moves.

use super::linalg::{dot3, CHUNK, V3};
use super::operator::inverse_sym3;
use super::system::{pair_term, Evaluation, PairBlock, PairTerm};
use crate::contact::{ContactLaw, RodGeom};
use crate::neighbor::VerletList;
use crate::walls::{WallSet, WallTerm};
use rayon::prelude::*;
use std::collections::VecDeque;

/// Local Newton iterations per cell and sweep.
pub const LOCAL_ITERATIONS: usize = 4;
/// A band relaxes at most this many times as many cells as it was given (plus a few),
/// so a push that travels through a jammed region cannot run on without end.
pub const QUEUE_BUDGET: usize = 4;
/// Halvings of a local step before the cell is left as it is.
const LOCAL_BACKTRACKS: usize = 8;
const ARMIJO: f64 = 1e-4;
/// Phases of the band sweep (alternating even and odd bands) before the pushes still
/// pending across band borders are left to the next global iteration.
const MAX_PHASES: usize = 8;
/// Bands are made taller where the colony would otherwise be cut into more than this
/// (taller bands are as safe, and the per-band state stays small).
const MAX_BANDS: usize = 4096;

/// The per-cell arrays of one Newton solve that a local move reads and updates.
pub struct LocalProblem<'a> {
    pub q: &'a mut [V3],
    pub qn: &'a [V3],
    pub m_inv_dt: &'a [V3],
    pub length: &'a [f64],
    /// the cells that must not move (sleeping cells of the active set; empty: none): never
    /// relaxed, never queued
    pub fixed: &'a [bool],
}

/// The per-cell residual measure of the solver: |r_F| + 2|r_τ|/l.
#[inline]
pub fn cell_measure(r: &V3, length: f64) -> f64 {
    (r[0] * r[0] + r[1] * r[1]).sqrt() + 2.0 * r[2].abs() / length
}

/// The arrays a local move changes, shared by the bands relaxed at the same time.
///
/// Safety: a band relaxes only its own cells, so it writes the positions, geometry and
/// queue marks of its own cells and the terms of their pairs, and reads those and the
/// geometry of the cells of the two bands beside it. Bands relaxed at the same time are
/// two bands apart and no pair spans more than one band border (checked in
/// [`relax_cells`]), so no array element is written by one band while another reads or
/// writes it.
struct Shared {
    q: *mut V3,
    geom: *mut RodGeom,
    pairs: *mut PairTerm,
    blocks: *mut PairBlock,
    queued: *mut bool,
    /// each cell's wall term (valid only when `Fixed::walls` holds walls; then one per cell)
    walls: *mut WallTerm,
}

unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

/// What every band reads and nobody writes.
struct Fixed<'a> {
    list: &'a VerletList,
    law: ContactLaw,
    qn: &'a [V3],
    m_inv_dt: &'a [V3],
    length: &'a [f64],
    band: &'a [u32],
    /// the walls, `None` without any (a cell's wall term is a one-body part of its Φ)
    walls: Option<&'a WallSet>,
}

impl Shared {
    /// Residual (−∂Φ/∂q_i) of cell i from its pairs' current terms (the force summed as
    /// [`Evaluation::cell_force`] sums it, read through the shared pointers).
    unsafe fn residual(&self, f: &Fixed<'_>, i: usize) -> V3 {
        let mut s = [0.0; 3];
        for &e in f.list.neighbours(i) {
            let pt = &*self.pairs.add((e >> 1) as usize);
            let o = 3 * (e & 1) as usize;
            s[0] += pt.f[o];
            s[1] += pt.f[o + 1];
            s[2] += pt.f[o + 2];
        }
        if f.walls.is_some() {
            let w = &*self.walls.add(i);
            s[0] += w.f[0];
            s[1] += w.f[1];
            s[2] += w.f[2];
        }
        let (q, qn, m) = (&*self.q.add(i), &f.qn[i], &f.m_inv_dt[i]);
        [s[0] - m[0] * (q[0] - qn[0]), s[1] - m[1] * (q[1] - qn[1]), s[2] - m[2] * (q[2] - qn[2])]
    }

    /// Σ of the energies of cell i's pairs.
    unsafe fn cell_energy(&self, f: &Fixed<'_>, i: usize) -> f64 {
        let pairs: f64 = f.list.neighbours(i).iter().map(|&e| (*self.pairs.add((e >> 1) as usize)).energy).sum();
        if f.walls.is_some() {
            pairs + (*self.walls.add(i)).energy
        } else {
            pairs
        }
    }

    /// Relax cell i (up to LOCAL_ITERATIONS local Newton moves, see the module
    /// documentation); returns the moves accepted.
    unsafe fn relax_one(
        &self,
        f: &Fixed<'_>,
        i: usize,
        target: f64,
        max_move: f64,
        trial: &mut Vec<(usize, PairTerm, PairBlock)>,
    ) -> usize {
        let mut moves = 0;
        let l = f.length[i];
        for _ in 0..LOCAL_ITERATIONS {
            let r = self.residual(f, i);
            if cell_measure(&r, l) <= target {
                break;
            }
            let m = &f.m_inv_dt[i];
            let mut d = [m[0], 0.0, 0.0, m[1], 0.0, m[2]];
            for &e in f.list.neighbours(i) {
                let k = (e >> 1) as usize;
                if (*self.pairs.add(k)).overlap > 0.0 {
                    let blk = &*self.blocks.add(k);
                    let own = if e & 1 == 0 { &blk.ii } else { &blk.jj };
                    for t in 0..6 {
                        d[t] += f64::from(own[t]);
                    }
                }
            }
            if f.walls.is_some() {
                let w = &*self.walls.add(i);
                if w.touching() {
                    for t in 0..6 {
                        d[t] += w.block[t];
                    }
                }
            }
            let inv = inverse_sym3(&d);
            let delta = [
                inv[0] * r[0] + inv[1] * r[1] + inv[2] * r[2],
                inv[1] * r[0] + inv[3] * r[1] + inv[4] * r[2],
                inv[2] * r[0] + inv[4] * r[1] + inv[5] * r[2],
            ];
            let size = (delta[0] * delta[0] + delta[1] * delta[1]).sqrt() + 0.5 * delta[2].abs() * l;
            let slope = dot3(&r, &delta);
            if !(slope > 0.0) || !size.is_finite() {
                break;
            }
            let mut alpha = if size > max_move { max_move / size } else { 1.0 };
            let q0 = *self.q.add(i);
            let inertia = |qi: &V3| 0.5 * (0..3).map(|k| m[k] * (qi[k] - f.qn[i][k]).powi(2)).sum::<f64>();
            let e0 = self.cell_energy(f, i) + inertia(&q0);
            let mut accepted = false;
            for _ in 0..LOCAL_BACKTRACKS {
                let qi = [q0[0] + alpha * delta[0], q0[1] + alpha * delta[1], q0[2] + alpha * delta[2]];
                let g = RodGeom::new(qi[0], qi[1], qi[2], l, f.law.d0);
                trial.clear();
                let mut e1 = inertia(&qi);
                for &e in f.list.neighbours(i) {
                    let k = (e >> 1) as usize;
                    let [a, b] = f.list.pairs[k];
                    let (ga, gb) = if a as usize == i {
                        (&g, &*self.geom.add(b as usize))
                    } else {
                        (&*self.geom.add(a as usize), &g)
                    };
                    let mut blk = PairBlock::default();
                    let t = pair_term(ga, gb, f.law, &mut blk);
                    e1 += t.energy;
                    trial.push((k, t, blk));
                }
                let wall = f.walls.map(|w| w.cell_term(&g, f.law));
                if let Some(w) = &wall {
                    e1 += w.energy;
                }
                let noise = 1e-13 * (e0.abs() + e1.abs());
                if e1 - e0 <= -ARMIJO * alpha * slope + noise {
                    *self.q.add(i) = qi;
                    *self.geom.add(i) = g;
                    for &(k, t, blk) in trial.iter() {
                        *self.pairs.add(k) = t;
                        *self.blocks.add(k) = blk;
                    }
                    if let Some(w) = wall {
                        *self.walls.add(i) = w;
                    }
                    accepted = true;
                    moves += 1;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        moves
    }

    /// Run band b's queue (see [`relax_cells`]): pushes to cells of band b join its queue,
    /// pushes across its borders go to `outbox` for the next phase.
    unsafe fn run_band(&self, f: &Fixed<'_>, b: u32, st: &mut Band, target: f64, spread: f64, max_move: f64) {
        let mut trial = Vec::new();
        while let Some(i) = st.queue.pop_front() {
            *self.queued.add(i) = false;
            if st.budget == 0 {
                for j in st.queue.drain(..) {
                    *self.queued.add(j) = false;
                }
                break;
            }
            st.budget -= 1;
            let moved = self.relax_one(f, i, target, max_move, &mut trial);
            st.moves += moved;
            if moved == 0 {
                continue;
            }
            for &e in f.list.neighbours(i) {
                let k = (e >> 1) as usize;
                if !((*self.pairs.add(k)).overlap > 0.0) {
                    continue;
                }
                let j = f.list.pairs[k][1 - (e & 1) as usize] as usize;
                if f.band[j] != b {
                    st.outbox.push(j);
                } else if !*self.queued.add(j) && cell_measure(&self.residual(f, j), f.length[j]) > spread {
                    *self.queued.add(j) = true;
                    st.queue.push_back(j);
                }
            }
        }
    }
}

/// One band's queue, what it may still relax, its moves, and its pushes across its borders.
#[derive(Default)]
struct Band {
    queue: VecDeque<usize>,
    budget: usize,
    moves: usize,
    outbox: Vec<usize>,
}

/// Relax the cells `hot` one at a time (see the module documentation) until each one's
/// residual measure is below `target`, queueing the touching neighbours of every moved
/// cell whose residual measure then exceeds `spread`. Updates `p.q`, the evaluation's
/// geometry and pair terms; the per-cell forces are left for the caller to gather again.
/// Returns the number of accepted local moves.
///
/// In parallel, and the same for any thread count: the colony is cut into horizontal
/// bands at least as tall as the longest listed pair reaches (so a pair joins cells of
/// one band or of two neighbouring bands), and the even bands are relaxed at the same
/// time, then the odd ones, and so on for up to [`MAX_PHASES`] phases. Each band runs
/// its queue in order; a push to a cell of another band waits for that band's next
/// phase. Bands two apart share no pair, so what each band does does not depend on the
/// others running beside it.
pub fn relax_cells(
    ev: &mut Evaluation,
    list: &VerletList,
    law: ContactLaw,
    p: &mut LocalProblem<'_>,
    hot: &[usize],
    target: f64,
    spread: f64,
    max_move: f64,
) -> usize {
    if hot.is_empty() {
        return 0;
    }
    let n = p.q.len();
    let band = bands(ev, list, n);
    let n_bands = band.iter().copied().max().unwrap_or(0) as usize + 1;
    let mut bands: Vec<Band> = (0..n_bands).map(|_| Band::default()).collect();
    let mut queued = vec![false; n];
    // a fixed cell counts as queued for the whole relaxation, so no push ever queues it
    for (i, _) in p.fixed.iter().enumerate().filter(|f| *f.1) {
        queued[i] = true;
    }
    for &i in hot.iter().filter(|&&i| !p.fixed.get(i).copied().unwrap_or(false)) {
        let st = &mut bands[band[i] as usize];
        st.queue.push_back(i);
        queued[i] = true;
    }
    for st in &mut bands {
        st.budget = QUEUE_BUDGET * st.queue.len() + 16;
    }
    let shared = Shared {
        q: p.q.as_mut_ptr(),
        geom: ev.geom.as_mut_ptr(),
        pairs: ev.pairs.as_mut_ptr(),
        blocks: ev.blocks.as_mut_ptr(),
        queued: queued.as_mut_ptr(),
        walls: ev.wall_terms.as_mut_ptr(),
    };
    let wall_set = (!ev.walls.is_empty()).then_some(&*ev.walls);
    let fixed = Fixed { list, law, qn: p.qn, m_inv_dt: p.m_inv_dt, length: p.length, band: &band, walls: wall_set };
    for phase in 0..MAX_PHASES {
        let parity = phase % 2;
        bands.par_iter_mut().enumerate().filter(|(b, st)| b % 2 == parity && !st.queue.is_empty()).for_each(
            |(b, st)| {
                // SAFETY: see [`Shared`]; bands of one parity are two apart
                unsafe { shared.run_band(&fixed, b as u32, st, target, spread, max_move) }
            },
        );
        // pass the pushes across band borders on, in band order
        let outboxes: Vec<Vec<usize>> = bands.iter_mut().map(|st| std::mem::take(&mut st.outbox)).collect();
        for j in outboxes.into_iter().flatten() {
            // SAFETY: no band is running
            if !queued[j] && cell_measure(&unsafe { shared.residual(&fixed, j) }, p.length[j]) > spread {
                queued[j] = true;
                bands[band[j] as usize].queue.push_back(j);
            }
        }
        if bands.iter().all(|st| st.queue.is_empty()) {
            break;
        }
    }
    bands.iter().map(|st| st.moves).sum()
}

/// Each cell's band: ⌊(y − y_min)/W⌋ with W a little above the largest centre distance of
/// any listed pair, so no pair spans more than one band border, and at least the colony's
/// height over [`MAX_BANDS`]. One band for all where that cannot be checked (no pair, or a
/// non-finite centre).
fn bands(ev: &Evaluation, list: &VerletList, n: usize) -> Vec<u32> {
    let g = &ev.geom;
    let reach = list
        .pairs
        .par_iter()
        .with_min_len(CHUNK)
        .map(|&[a, b]| {
            let (ca, cb) = (g[a as usize].center, g[b as usize].center);
            ((ca[0] - cb[0]).powi(2) + (ca[1] - cb[1]).powi(2)).sqrt()
        })
        .reduce(|| 0.0, f64::max);
    let (y_min, y_max) = g[..n]
        .par_iter()
        .with_min_len(CHUNK)
        .map(|r| (r.center[1], r.center[1]))
        .reduce(|| (f64::INFINITY, f64::NEG_INFINITY), |a, b| (a.0.min(b.0), a.1.max(b.1)));
    if !(reach > 0.0 && reach.is_finite() && y_min.is_finite() && y_max.is_finite()) {
        return vec![0; n];
    }
    let w = (reach * (1.0 + 1e-9) + 1e-12).max((y_max - y_min) / MAX_BANDS as f64);
    let band: Vec<u32> = g[..n]
        .par_iter()
        .with_min_len(CHUNK)
        .map(|r| ((r.center[1] - y_min) / w).min(u32::MAX as f64 / 2.0) as u32)
        .collect();
    let spans =
        list.pairs.par_iter().with_min_len(CHUNK).any(|&[a, b]| band[a as usize].abs_diff(band[b as usize]) > 1);
    if spans {
        vec![0; n]
    } else {
        band
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colony::Colony;

    const D0: f64 = 0.1;

    fn law() -> ContactLaw {
        ContactLaw { d0: D0, f0_sqrt_d0: 2e6 * D0.sqrt(), phi_c: 0.02 }
    }

    /// Three parallel rods; the middle one (id 1) is squeezed between the other two.
    fn sandwich(y_mid: f64) -> (Colony, VerletList, Evaluation) {
        let mut c = Colony::default();
        c.push(0.0, 0.09, 0.0, 1.0, 0.0, 0);
        c.push(0.0, y_mid, 0.0, 1.0, 0.0, 1);
        c.push(0.0, -0.095, 0.0, 1.0, 0.0, 2);
        let mut list = VerletList::default();
        list.rebuild(&mut c, D0, 0.05);
        let mut ev = Evaluation::default();
        ev.compute(&c, &list, law());
        (c, list, ev)
    }

    /// The cell's mobility term of Φ, less its value at q_n,i (½ Σ_k m_k (q_k − q_n,k)²).
    fn inertia(p: &LocalProblem<'_>, i: usize) -> f64 {
        let (q, qn, m) = (&p.q[i], &p.qn[i], &p.m_inv_dt[i]);
        0.5 * (0..3).map(|k| m[k] * (q[k] - qn[k]).powi(2)).sum::<f64>()
    }

    /// Φ restricted to what a move of cell i changes: its pairs' energies and its mobility term.
    fn local_phi(ev: &Evaluation, list: &VerletList, p: &LocalProblem<'_>, i: usize) -> f64 {
        list.neighbours(i).iter().map(|&e| ev.pairs[(e >> 1) as usize].energy).sum::<f64>() + inertia(p, i)
    }

    /// The relaxed middle rod sits where its two Hertz forces and its friction balance:
    /// k·h_b^{3/2} − k·h_t^{3/2} = m·(y − y_n), with h_t = d0 − (0.09 − y) and
    /// h_b = d0 − (y + 0.095), the root found independently by bisection.
    #[test]
    fn a_squeezed_rod_relaxes_to_its_force_balance() {
        let (c, list, mut ev) = sandwich(0.03);
        let i = c.id.iter().position(|&id| id == 1).unwrap();
        let mut q: Vec<V3> = (0..3).map(|k| [c.x[k], c.y[k], c.theta[k]]).collect();
        let qn = q.clone();
        let m = 2.0e3; // friction ζl/Δt per unit length: soft against the contacts
        let m_inv_dt = vec![[m, m, m / 12.0]; 3];
        let mut p = LocalProblem { q: &mut q, qn: &qn, m_inv_dt: &m_inv_dt, length: &c.length, fixed: &[] };
        let phi0 = local_phi(&ev, &list, &p, i);
        let k = law().f0_sqrt_d0;
        let target = 1e-9 * k * (0.01f64).powf(1.5);
        for _ in 0..20 {
            relax_cells(&mut ev, &list, law(), &mut p, &[i], target, f64::INFINITY, 0.25 * D0);
        }
        assert!(local_phi(&ev, &list, &p, i) < phi0);
        let residual = |y: f64| {
            let (ht, hb) = (D0 - (0.09 - y), D0 - (y + 0.095));
            k * hb.max(0.0).powf(1.5) - k * ht.max(0.0).powf(1.5) - m * (y - 0.03)
        };
        let (mut lo, mut hi) = (-0.005, 0.03);
        assert!(residual(lo) > 0.0 && residual(hi) < 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if residual(mid) > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let y = p.q[i][1];
        assert!((y - lo).abs() < 1e-9, "relaxed y {y} vs force balance {lo}");
        assert!(p.q[i][0].abs() < 1e-12 && p.q[i][2].abs() < 1e-12, "{:?}", p.q[i]);
        // the pair terms it left behind are those of a fresh evaluation at the new position
        let mut c2 = c.clone();
        c2.y[i] = y;
        let mut fresh = Evaluation::default();
        fresh.compute(&c2, &list, law());
        for kk in 0..list.pairs.len() {
            assert_eq!(ev.pairs[kk].energy, fresh.pairs[kk].energy);
        }
    }

    /// The queue: relaxing the squeezed middle rod pushes it into the bottom one and lets
    /// the top one go; both are then relaxed too, every move lowering the total Φ. With
    /// nothing passed on (spread = ∞) only the middle rod moves.
    #[test]
    fn a_moved_cell_passes_its_push_to_its_neighbours() {
        let phi = |ev: &Evaluation, p: &LocalProblem<'_>| {
            ev.pairs.iter().map(|t| t.energy).sum::<f64>() + (0..3).map(|i| inertia(p, i)).sum::<f64>()
        };
        let k = law().f0_sqrt_d0;
        let target = 1e-6 * k * (0.01f64).powf(1.5);
        for (spread, others_move) in [(f64::INFINITY, false), (target, true)] {
            let (c, list, mut ev) = sandwich(0.02);
            let i = c.id.iter().position(|&id| id == 1).unwrap();
            let mut q: Vec<V3> = (0..3).map(|k| [c.x[k], c.y[k], c.theta[k]]).collect();
            let (qn, start) = (q.clone(), q.clone());
            let m_inv_dt = vec![[2.0e3, 2.0e3, 2.0e3 / 12.0]; 3];
            let mut p = LocalProblem { q: &mut q, qn: &qn, m_inv_dt: &m_inv_dt, length: &c.length, fixed: &[] };
            let phi0 = phi(&ev, &p);
            let moves = relax_cells(&mut ev, &list, law(), &mut p, &[i], target, spread, 0.25 * D0);
            assert!(moves > 0 && phi(&ev, &p) < phi0);
            let moved: Vec<bool> = (0..3).map(|k| p.q[k] != start[k]).collect();
            assert!(moved[i]);
            for k in (0..3).filter(|&k| k != i) {
                assert_eq!(moved[k], others_move, "cell {k}, spread {spread}: {:?}", p.q);
            }
        }
    }

    /// 24 rows of 8 rods, rows about 0.09 apart (overlapping by about 0.01), each rod
    /// shifted and turned a little at random, with their list and evaluation.
    fn pressed_rows() -> (Colony, VerletList, Evaluation) {
        let mut c = Colony::default();
        for k in 0..192u64 {
            let u = |q| crate::rng::uniform(5, k, crate::rng::Purpose::Initial, q) - 0.5;
            c.push((k % 8) as f64 * 0.65 + 0.02 * u(0), (k / 8) as f64 * 0.09 + 0.01 * u(1), 0.02 * u(2), 0.6, 0.0, k);
        }
        let mut list = VerletList::default();
        list.rebuild(&mut c, D0, 0.02);
        let mut ev = Evaluation::default();
        ev.compute(&c, &list, law());
        (c, list, ev)
    }

    /// The banded sweep: several bands, no pair across more than one band border, Φ
    /// lowered, and the same positions and pair terms bit for bit on one thread and on
    /// four (bands that run at the same time share no pair).
    #[test]
    fn the_banded_sweep_is_the_same_for_any_thread_count() {
        let run = |threads: usize| {
            let (c, list, mut ev) = pressed_rows();
            let band = bands(&ev, &list, c.len());
            let n_bands = band.iter().max().unwrap() + 1;
            assert!(n_bands >= 8, "{n_bands} bands");
            assert!(list.pairs.iter().all(|&[a, b]| band[a as usize].abs_diff(band[b as usize]) <= 1));
            let mut q: Vec<V3> = (0..c.len()).map(|k| [c.x[k], c.y[k], c.theta[k]]).collect();
            let qn = q.clone();
            let m_inv_dt = vec![[2.0e3, 2.0e3, 2.0e3 / 12.0]; c.len()];
            let mut p = LocalProblem { q: &mut q, qn: &qn, m_inv_dt: &m_inv_dt, length: &c.length, fixed: &[] };
            let phi = |ev: &Evaluation, p: &LocalProblem<'_>| {
                ev.pairs.iter().map(|t| t.energy).sum::<f64>() + (0..c.len()).map(|i| inertia(p, i)).sum::<f64>()
            };
            let phi0 = phi(&ev, &p);
            let hot: Vec<usize> = (0..c.len()).collect();
            let target = 1e-6 * law().f0_sqrt_d0 * (0.01f64).powf(1.5);
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let moves = pool.install(|| relax_cells(&mut ev, &list, law(), &mut p, &hot, target, target, 0.25 * D0));
            assert!(moves > 100, "{moves} moves");
            assert!(phi(&ev, &p) < phi0);
            let energies: Vec<f64> = ev.pairs.iter().map(|t| t.energy).collect();
            (q, energies, moves)
        };
        let (one, four) = (run(1), run(4));
        assert_eq!(one.2, four.2);
        assert_eq!(one.0, four.0);
        assert_eq!(one.1, four.1);
    }

    /// Two rods far apart with no listed pair (nothing bounds the bands' height): one band,
    /// and a hot rod is still relaxed.
    #[test]
    fn cells_without_pairs_share_one_band() {
        let mut c = Colony::default();
        c.push(0.0, 0.0, 0.0, 1.0, 0.0, 0);
        c.push(0.0, 50.0, 0.0, 1.0, 0.0, 1);
        let mut list = VerletList::default();
        list.rebuild(&mut c, D0, 0.05);
        assert!(list.pairs.is_empty());
        let mut ev = Evaluation::default();
        ev.compute(&c, &list, law());
        assert_eq!(bands(&ev, &list, 2), vec![0, 0]);
        // rod 0 sits 0.01 from where its friction term pulls it: one local move takes it there
        let mut q: Vec<V3> = (0..2).map(|k| [c.x[k], c.y[k], c.theta[k]]).collect();
        let mut qn = q.clone();
        qn[0][0] += 0.01;
        let m_inv_dt = vec![[1e3, 1e3, 1e2]; 2];
        let mut p = LocalProblem { q: &mut q, qn: &qn, m_inv_dt: &m_inv_dt, length: &c.length, fixed: &[] };
        assert!(relax_cells(&mut ev, &list, law(), &mut p, &[0], 1e-6, 1e-6, 0.25 * D0) > 0);
        assert!((p.q[0][0] - 0.01).abs() < 1e-12, "{:?}", p.q[0]);
    }

    /// A cell already below the target is not moved.
    #[test]
    fn a_balanced_cell_is_left_alone() {
        let (c, list, mut ev) = sandwich(-0.0025);
        let i = c.id.iter().position(|&id| id == 1).unwrap();
        let mut q: Vec<V3> = (0..3).map(|k| [c.x[k], c.y[k], c.theta[k]]).collect();
        let qn = q.clone();
        let m_inv_dt = vec![[1e3, 1e3, 1e2]; 3];
        let before = q[i];
        let mut p = LocalProblem { q: &mut q, qn: &qn, m_inv_dt: &m_inv_dt, length: &c.length, fixed: &[] };
        // symmetric overlaps (0.0075 each side): the residual is zero up to rounding
        let moves = relax_cells(&mut ev, &list, law(), &mut p, &[i], 1e-6, 1e-6, 0.25 * D0);
        assert_eq!(moves, 0);
        assert_eq!(p.q[i], before);
    }
}
