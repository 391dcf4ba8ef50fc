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
//! displacement budget, the caller rebuilds the list before going on.) The sweep is
//! sequential, so its result does not depend on the thread count.
//!
//! Why the queue: a rod relaxed alone pushes its neighbour, which then holds the
//! residual the rod had. Without passing it on, the neighbour waits for the next global
//! Newton iteration. From a 16,384-rod state to 17,500 rods, the queue took the Newton
//! iterations from 304 to 169 and the steps from 92 to 51 (the step control lengthens
//! the steps when Newton converges sooner), for 3.6× the local moves.

use super::linalg::{dot3, V3};
use super::operator::inverse_sym3;
use super::system::{pair_term, Evaluation, PairBlock, PairTerm};
use crate::contact::RodGeom;
use crate::forces::ContactLaw;
use crate::neighbor::VerletList;

/// Local Newton iterations per cell and sweep.
pub const LOCAL_ITERATIONS: usize = 4;
/// A sweep relaxes at most this many times as many cells as it was given (plus a few),
/// so a push that travels through a jammed region cannot run on without end.
pub const QUEUE_BUDGET: usize = 4;
/// Halvings of a local step before the cell is left as it is.
const LOCAL_BACKTRACKS: usize = 8;
const ARMIJO: f64 = 1e-4;

/// The per-cell arrays of one Newton solve that a local move reads and updates.
pub struct LocalProblem<'a> {
    pub q: &'a mut [V3],
    pub qn: &'a [V3],
    pub m_inv_dt: &'a [V3],
    pub length: &'a [f64],
}

impl LocalProblem<'_> {
    /// Residual (−∂Φ/∂q_i) of cell i from its pairs' current terms.
    fn residual(&self, ev: &Evaluation, list: &VerletList, i: usize) -> V3 {
        let f = ev.cell_force(list, i);
        let (q, qn, m) = (&self.q[i], &self.qn[i], &self.m_inv_dt[i]);
        [f[0] - m[0] * (q[0] - qn[0]), f[1] - m[1] * (q[1] - qn[1]), f[2] - m[2] * (q[2] - qn[2])]
    }

    /// The cell's mobility term of Φ at q_i, less its value at q_n,i (½ Σ_k m_k (q_k − q_n,k)²).
    fn inertia(&self, i: usize, qi: &V3) -> f64 {
        let (qn, m) = (&self.qn[i], &self.m_inv_dt[i]);
        0.5 * (0..3).map(|k| m[k] * (qi[k] - qn[k]).powi(2)).sum::<f64>()
    }
}

/// The per-cell residual measure of the solver: |r_F| + 2|r_τ|/l.
#[inline]
pub fn cell_measure(r: &V3, length: f64) -> f64 {
    (r[0] * r[0] + r[1] * r[1]).sqrt() + 2.0 * r[2].abs() / length
}

/// Relax the cells `hot` one after another (see the module documentation) until each
/// one's residual measure is below `target`, queueing the touching neighbours of every
/// moved cell whose residual measure then exceeds `spread`. Updates `p.q`, the
/// evaluation's geometry and pair terms; the per-cell forces are left for the caller to
/// gather again. Returns the number of accepted local moves.
pub fn relax_cells(ev: &mut Evaluation, list: &VerletList, law: ContactLaw, p: &mut LocalProblem<'_>, hot: &[usize], target: f64, spread: f64, max_move: f64) -> usize {
    let mut moves = 0;
    let mut trial: Vec<(usize, PairTerm, PairBlock)> = Vec::new();
    let mut queue: std::collections::VecDeque<usize> = hot.iter().copied().collect();
    let mut queued = vec![false; p.q.len()];
    for &i in hot {
        queued[i] = true;
    }
    let budget = QUEUE_BUDGET * hot.len() + 16;
    let mut relaxed = 0;
    while let Some(i) = queue.pop_front() {
        queued[i] = false;
        relaxed += 1;
        if relaxed > budget {
            break;
        }
        let moves_before = moves;
        let l = p.length[i];
        for _ in 0..LOCAL_ITERATIONS {
            let r = p.residual(ev, list, i);
            if cell_measure(&r, l) <= target {
                break;
            }
            let m = &p.m_inv_dt[i];
            let mut d = [m[0], 0.0, 0.0, m[1], 0.0, m[2]];
            for (k, own_first) in ev.touching_pairs(list, i) {
                let blk = &ev.blocks[k];
                let own = if own_first { &blk.ii } else { &blk.jj };
                for t in 0..6 {
                    d[t] += own[t];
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
            let q0 = p.q[i];
            let e0 = ev.cell_energy(list, i) + p.inertia(i, &q0);
            let mut accepted = false;
            for _ in 0..LOCAL_BACKTRACKS {
                let qi = [q0[0] + alpha * delta[0], q0[1] + alpha * delta[1], q0[2] + alpha * delta[2]];
                let g = RodGeom::new(qi[0], qi[1], qi[2], l, law.d0);
                trial.clear();
                let mut e1 = p.inertia(i, &qi);
                for &e in list.neighbours(i) {
                    let k = (e >> 1) as usize;
                    let [a, b] = list.pairs[k];
                    let (ga, gb) = if a as usize == i { (&g, &ev.geom[b as usize]) } else { (&ev.geom[a as usize], &g) };
                    let mut blk = PairBlock::default();
                    let t = pair_term(ga, gb, law, &mut blk);
                    e1 += t.energy;
                    trial.push((k, t, blk));
                }
                let noise = 1e-13 * (e0.abs() + e1.abs());
                if e1 - e0 <= -ARMIJO * alpha * slope + noise {
                    p.q[i] = qi;
                    ev.geom[i] = g;
                    for &(k, t, blk) in &trial {
                        ev.pairs[k] = t;
                        ev.blocks[k] = blk;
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
        if moves > moves_before {
            for (k, own_first) in ev.touching_pairs(list, i) {
                let j = list.pairs[k][own_first as usize] as usize;
                if !queued[j] && cell_measure(&p.residual(ev, list, j), p.length[j]) > spread {
                    queued[j] = true;
                    queue.push_back(j);
                }
            }
        }
    }
    moves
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

    /// Φ restricted to what a move of cell i changes: its pairs' energies and its mobility term.
    fn local_phi(ev: &Evaluation, list: &VerletList, p: &LocalProblem<'_>, i: usize) -> f64 {
        ev.cell_energy(list, i) + p.inertia(i, &p.q[i])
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
        let mut p = LocalProblem { q: &mut q, qn: &qn, m_inv_dt: &m_inv_dt, length: &c.length };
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
            if residual(mid) > 0.0 { lo = mid } else { hi = mid }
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
        let phi = |ev: &Evaluation, p: &LocalProblem<'_>| ev.pairs.iter().map(|t| t.energy).sum::<f64>() + (0..3).map(|i| p.inertia(i, &p.q[i])).sum::<f64>();
        let k = law().f0_sqrt_d0;
        let target = 1e-6 * k * (0.01f64).powf(1.5);
        for (spread, others_move) in [(f64::INFINITY, false), (target, true)] {
            let (c, list, mut ev) = sandwich(0.02);
            let i = c.id.iter().position(|&id| id == 1).unwrap();
            let mut q: Vec<V3> = (0..3).map(|k| [c.x[k], c.y[k], c.theta[k]]).collect();
            let (qn, start) = (q.clone(), q.clone());
            let m_inv_dt = vec![[2.0e3, 2.0e3, 2.0e3 / 12.0]; 3];
            let mut p = LocalProblem { q: &mut q, qn: &qn, m_inv_dt: &m_inv_dt, length: &c.length };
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

    /// A cell already below the target is not moved.
    #[test]
    fn a_balanced_cell_is_left_alone() {
        let (c, list, mut ev) = sandwich(-0.0025);
        let i = c.id.iter().position(|&id| id == 1).unwrap();
        let mut q: Vec<V3> = (0..3).map(|k| [c.x[k], c.y[k], c.theta[k]]).collect();
        let qn = q.clone();
        let m_inv_dt = vec![[1e3, 1e3, 1e2]; 3];
        let before = q[i];
        let mut p = LocalProblem { q: &mut q, qn: &qn, m_inv_dt: &m_inv_dt, length: &c.length };
        // symmetric overlaps (0.0075 each side): the residual is zero up to rounding
        let moves = relax_cells(&mut ev, &list, law(), &mut p, &[i], 1e-6, 1e-6, 0.25 * D0);
        assert_eq!(moves, 0);
        assert_eq!(p.q[i], before);
    }
}
