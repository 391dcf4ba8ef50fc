//! The implicit step with an active set (`[active_set]`, [`crate::active_set`]).
//!
//! While no cell sleeps, the step is the plain one on the whole colony (bit for bit), and only
//! the cells' rest counts are kept. Once some sleep, the step is solved on a copy of just
//! the awake cells and the sleeping cells within [`SHELLS`] list neighbours of them (the
//! only sleeping cells an awake cell can reach within a step), with its own neighbour list;
//! the sleeping cells in it are fixed bodies (`BackwardEuler::fixed`): they keep
//! q = q_n, hold no residual, are never relaxed, and their off-diagonal blocks are dropped
//! from the Newton matrix, so Φ is minimised over the awake cells with the sleeping ones as
//! immovable contacts (the Hessian and forces of those contacts stay on the awake cells, as
//! a wall's). Every sleeping cell, in the copy or not, grows as usual. The cost of a step is
//! that of a solve on the copy, plus O(N) copies of flags and lengths. When the copy would hold
//! more than half the colony, the whole colony is solved in place instead, with the same fixed
//! cells (the copy and its list rebuild would cost more than they save).

use super::linalg::det_max;
use super::operator::inverse_sym3;
use super::{permute, BackwardEuler, SolveContext};
use crate::active_set::{self, growth_speed, motion_speed, ActiveSet};
use crate::growth::grow;
use crate::integrator::step::{ContactCheck, StepContext};
use crate::neighbor::NeighborStage;

/// How many list neighbours deep the copy reaches from the awake cells into the sleeping ones.
/// Two: an awake cell that moves past its first sleeping neighbours' list range within one
/// step still meets the next layer as a fixed body (the step after, the list is rebuilt
/// around it).
pub const SHELLS: usize = 2;

impl BackwardEuler {
    pub(super) fn step_with_active_set(&mut self, ctx: StepContext<'_>, dt_limit: f64, a: &ActiveSet) -> f64 {
        let (p, law) = (ctx.params, ctx.law);
        let full = ctx.colony;
        let n = full.len();
        let g_max = det_max(n, |i| full.growth_rate[i]);
        if !active_set::any_asleep(full, a) {
            self.stats.awake_cells += n as u64;
            self.stats.solved_cells += n as u64;
            let mut solve = SolveContext { colony: full, neighbors: ctx.neighbors, law };
            let dt = self.step_on(&mut solve, p, ctx.step_scale, dt_limit, g_max);
            active_set::update(solve.colony, a, law.d0, &[]);
            return dt;
        }
        // the awake cells and SHELLS layers of sleeping list neighbours around them
        let list = ctx.neighbors.list();
        let asleep: Vec<bool> = full.sleep.iter().map(|s| s.asleep(a.steps)).collect();
        let mut in_set: Vec<bool> = asleep.iter().map(|&s| !s).collect();
        let mut frontier: Vec<usize> = (0..n).filter(|&i| in_set[i]).collect();
        for _ in 0..SHELLS {
            let mut next = Vec::new();
            for &i in &frontier {
                for &e in list.neighbours(i) {
                    let j = list.pairs[(e >> 1) as usize][1 - (e & 1) as usize] as usize;
                    if !in_set[j] {
                        in_set[j] = true;
                        next.push(j);
                    }
                }
            }
            frontier = next;
        }
        let idx: Vec<usize> = (0..n).filter(|&i| in_set[i]).collect();
        let awake = idx.iter().filter(|&&i| !asleep[i]).count();
        self.stats.awake_cells += awake as u64;
        self.stats.solved_cells += idx.len() as u64;
        if awake == 0 {
            // nothing moves: the colony only grows
            let dt = dt_limit.min(*ctx.step_scale * super::step_bound(p, law, g_max));
            grow(full, dt);
            self.last_check = ContactCheck::default();
            self.stats.steps += 1;
            active_set::update(full, a, law.d0, &[]);
            return dt;
        }
        if 2 * idx.len() > n {
            // most of the colony is solved anyway: solve the whole colony in place, on its own
            // list, the sleeping cells fixed (the same minimisation without the copy and the
            // rebuild of its list); the wake rules (c) and (d) for the sleeping cells in the shells
            self.fixed = asleep;
            self.shell = in_set;
            let mut solve = SolveContext { colony: full, neighbors: ctx.neighbors, law };
            let dt = self.step_on(&mut solve, p, ctx.step_scale, dt_limit, g_max);
            let woken = self.boundary_wakes(&solve, a, dt, n);
            self.clear_fixed();
            active_set::update(solve.colony, a, law.d0, &woken);
            return dt;
        }
        let mut sub = full.subset(&idx);
        let mut stage = NeighborStage::new(law.d0, p.skin * law.d0, true);
        let perm = stage.rebuild(&mut sub);
        self.fixed = idx.iter().map(|&i| asleep[i]).collect();
        self.origin = idx.iter().map(|&i| i as u32).collect();
        permute(&mut self.fixed, &perm);
        permute(&mut self.origin, &perm);
        self.n_outside = n - idx.len();
        let mut solve = SolveContext { colony: &mut sub, neighbors: &mut stage, law };
        let dt = self.step_on(&mut solve, p, ctx.step_scale, dt_limit, g_max);
        // every cell grows (the same l_n + g·f·Δt the copy grew with); the free cells move
        grow(full, dt);
        let woken = self.boundary_wakes(&solve, a, dt, n);
        let sub = &*solve.colony;
        for k in 0..sub.len() {
            if self.fixed[k] {
                continue;
            }
            let i = self.origin[k] as usize;
            (full.x[i], full.y[i], full.theta[i]) = (sub.x[k], sub.y[k], sub.theta[k]);
            (full.vx[i], full.vy[i], full.omega[i]) = (sub.vx[k], sub.vy[k], sub.omega[k]);
        }
        self.clear_fixed();
        active_set::update(full, a, law.d0, &woken);
        dt
    }

    fn clear_fixed(&mut self) {
        self.fixed.clear();
        self.origin.clear();
        self.shell.clear();
        self.n_fixed = 0;
        self.n_outside = 0;
    }

    /// Wake rules (c) and (d) on the fixed cells just solved that lie in the shells (every one of
    /// a copy; those marked in `shell` when the whole colony was solved), by index in the whole
    /// colony of `n` cells (through `origin` for a copy): (c) the force on it, released alone for one step
    /// (δq = A_ii⁻¹·F_i with A_ii = M_i⁻¹/Δt + its contacts' and walls' Gauss–Newton blocks),
    /// moves it faster than `speed`; (d) it touches a free cell whose motion speed is at least `speed`.
    fn boundary_wakes(&self, ctx: &SolveContext<'_>, a: &ActiveSet, dt: f64, n: usize) -> Vec<bool> {
        let (c, list) = (&*ctx.colony, ctx.list());
        let mut woken = vec![false; n];
        for k in 0..c.len() {
            if !self.fixed[k] || !self.shell.get(k).copied().unwrap_or(true) {
                continue;
            }
            let m = &self.m_inv_dt[k];
            let mut d = [m[0], 0.0, 0.0, m[1], 0.0, m[2]];
            let mut pushed = false;
            for &e in list.neighbours(k) {
                let pair = (e >> 1) as usize;
                let pb = &self.cur.blocks[pair];
                if !pb.touching || self.cur.pairs[pair].overlap <= 0.0 {
                    continue;
                }
                let own = if e & 1 == 0 { &pb.ii } else { &pb.jj };
                for q in 0..6 {
                    d[q] += f64::from(own[q]);
                }
                let j = list.pairs[pair][1 - (e & 1) as usize] as usize;
                if !self.fixed[j] && motion_speed(c.vx[j], c.vy[j], c.omega[j], c.length[j]) >= a.speed {
                    pushed = true;
                }
            }
            if let Some(w) = self.cur.wall_terms.get(k).filter(|w| w.touching()) {
                for q in 0..6 {
                    d[q] += w.block[q];
                }
            }
            let f = &self.cur.force[k];
            let inv = inverse_sym3(&d);
            let dq = [
                inv[0] * f[0] + inv[1] * f[1] + inv[2] * f[2],
                inv[1] * f[0] + inv[3] * f[1] + inv[4] * f[2],
                inv[2] * f[0] + inv[4] * f[1] + inv[5] * f[2],
            ];
            let released = motion_speed(dq[0] / dt, dq[1] / dt, dq[2] / dt, c.length[k]) + growth_speed(c, k);
            if pushed || released >= a.speed {
                woken[self.origin.get(k).map_or(k, |&i| i as usize)] = true;
            }
        }
        woken
    }
}
