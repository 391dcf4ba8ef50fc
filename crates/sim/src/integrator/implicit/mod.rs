//! Backward Euler for the overdamped mechanics — the large-step (L-stable) integrator.
//!
//! The equations of motion q̇ = M·F(q), with q = (x_i, y_i, θ_i), F = −∇U the Hertz
//! contact forces and torques and M = diag(1/(ζl), 1/(ζl), 12/(ζl³)), discretised as
//!
//! q_{n+1} = q_n + Δt·M·F(q_{n+1}),
//!
//! which is the stationarity condition of
//!
//! Φ(q) = U(q) + (1/2Δt)·(q − q_n)ᵀ M⁻¹ (q − q_n).
//!
//! Each step minimises Φ by Newton's method with the Gauss–Newton Hessian
//! A = M⁻¹/Δt + Σ_c k_c g_c g_cᵀ (see [`system`]), applied matrix-free and inverted
//! by conjugate gradients with a block-Jacobi (3×3 per cell) preconditioner; an
//! Armijo backtracking line search on Φ keeps every iteration a descent step. The
//! start is the explicit predictor q_n + Δt·v_{n−1} (warm start from the last step's
//! velocities). Converged when the rms of the per-cell residual force
//! |r_F| + 2|r_τ|/l (r = −∇Φ) is below `implicit_tolerance` times the mean contact
//! force and no cell's is above 30× that. Each Newton update is capped so that no
//! backbone point moves more than 0.25·d0 (no rod can pass through another), and
//! extended (doubled while Φ keeps falling) when Φ drops by more than its quadratic
//! model predicts (soft, buckling modes the Gauss–Newton matrix sees as stiff).
//! The cells of a predicted pair deeper than 0.45·d0 start from q_n instead. Before
//! each Newton iteration the few cells that hold most of the residual are relaxed
//! one at a time ([`relax`]), so the global iterations are left the collective modes;
//! before each line search the cells the update would carry into contacts the
//! Gauss–Newton matrix does not see are held back at the colony's mean overlap.
//!
//! Growth is applied at the start of the step (l_{n+1} = l_n + g·Δt, by the growth
//! stage's own [`crate::growth::grow`]) so that the configuration after the step is
//! relaxed against the lengths it is reported with; divisions stay explicit, after the
//! step (the simulation does them).
//!
//! The neighbour list is the neighbour stage's ([`NeighborStage`]): wherever an iterate
//! may have left it, the solver asks the stage to bring it up to date and carries the
//! permutation of a rebuild to its per-cell buffers (`BackwardEuler::take_update`).
//! Everything a solve works on travels in one `SolveContext`.
//!
//! Step size: Δt = s·`implicit_growth_per_step`·d0 / max_i g_i, the accuracy bound
//! (no cell grows more than that fraction of a diameter in one step) times a fraction
//! s ∈ [10⁻³, 1] adapted so that Newton converges in about 3.5 iterations
//! ([`next_step_scale`]); halved and retried when Newton does not converge within
//! `implicit_max_iterations`. s lives in the state (`State::step_scale`, checkpointed),
//! so the step depends only on the state and a resumed run continues bit for bit.

pub mod active;
pub mod linalg;
pub mod operator;
pub mod relax;
pub mod system;

use super::step::{ContactCheck, Integrator, StepContext};
use crate::colony::Colony;
use crate::contact::{ContactLaw, RodGeom};
use crate::growth::grow;
use crate::neighbor::{ListUpdate, NeighborStage, VerletList};
use colony_geometry::closest_points_segment_segment;
use linalg::{det_max, dot, CHUNK, V3};
use operator::BlockMatrix;
use rayon::prelude::*;
use system::Evaluation;

/// How often a step may be halved before its last result is accepted.
const MAX_RETRIES: usize = 3;
/// Armijo sufficient-decrease constant.
const ARMIJO: f64 = 1e-4;
/// CG stops when ‖residual‖ < CG_RELATIVE·‖r‖ (inexact Newton) or after CG_MAX iterations.
/// 0.1 rather than 10⁻²: to 2,000 rods it halves the CG iterations for 19 % more Newton
/// iterations. 0.3 rather than 0.1 since the relaxation queue ([`relax`]): from a
/// 16,384-rod state to 17,500, CG iterations 3,240 / 1,726 / 1,123 at 0.1 / 0.3 / 0.5
/// for Newton iterations 151 / 157 / 173 (the local and nonlinear error, not the linear
/// solve, decides how many Newton iterations a step needs).
const CG_RELATIVE: f64 = 0.3;
const CG_MAX: usize = 200;
/// The largest single-cell residual allowed, in units of the rms tolerance. 30 rather
/// than 10: the largest of N residuals grows with N, and at 10 this bound decided the
/// solve more and more often as the colony grew (from a 4,096-rod state to 4,800 rods:
/// 1,310 Newton iterations at 10, 818 at 30, 783 without a bound; at 2,048 rods the
/// bound cost 24 %, at 4,096 40 %). 30× still catches a rod left far from balance.
const MAX_FACTOR: f64 = 30.0;
/// The cells of a predicted pair with an overlap above this (in d0) start from their last
/// position instead. 0.45 rather than 0.3: converged states of large colonies reach
/// 0.2 d0 (0.43 at 65k rods), and at 16k rods 0.3 rejected 56 of 81 predictors; 0.45
/// stays below the simulation's 0.5 d0 failure check.
const PREDICTOR_OVERLAP: f64 = 0.45;
/// Rounds of putting cells back before the whole predictor is replaced by q_n. Cell by
/// cell rather than the whole colony: from a 16,384-rod state to 17,500 rods, CG
/// iterations 4,978 → 3,240 and Newton iterations 169 → 151 (thresholds 0.25–0.45 d0
/// gave the same within 10 %).
const PREDICTOR_ROUNDS: usize = 3;
/// Cells whose residual exceeds this many times the rms target are relaxed one at a
/// time before each Newton iteration ([`relax`]). From a 16,384-rod state to 17,500:
/// 604 Newton iterations without, 281 with a factor 10 (and the predictor limit 0.45);
/// a factor 3 gave about the same (264) at 4× the local work.
const HOT_FACTOR: f64 = 10.0;
/// A hot cell is relaxed until its residual is below this many times the rms target (the
/// global iterations take it the rest of the way). 4 rather than 1: from the 16,384-rod state to
/// 17,500, local moves 349k → 247k, Newton iterations 129 → 121, evaluations 170 → 158; from 4,096
/// and 2,048 rods a quarter fewer local moves for the same Newton iterations (6 and 8: more Newton).
/// Over a whole growth 1 → 16,000 rods: 22 % fewer local moves, 2.6 % more Newton iterations.
const RELAX_TO: f64 = 4.0;
/// When the tolerance is missed only through the cells above FINISH_FACTOR × the rms target
/// (the rest would meet it with those cells at the target), and those are at most
/// FINISH_MAX_SHARE of the cells, they are relaxed one at a time down to the target instead
/// of running another Newton iteration ([`BackwardEuler::finish_locally`]); the step control
/// counts such a finish as one iteration. Measured (docs/MODEL.md, "The local finish"):
/// 1 → 25,000 rods, one thread, side by side, 66.2 s against 78.3–82.0 s without; factor
/// 1.5: 6.6× the local moves at 4,096 rods (slower than 2); 2.5, 3, 5: fewer Newton iterations saved.
const FINISH_FACTOR: f64 = 2.0;
/// Above this share of hot cells a finish costs more than the Newton iteration it saves
/// (1 → 25,000 rods: 66.2 s at 0.2 against 67.8 s at 0.1, 69.9 s at 0.3; with no limit
/// the relaxation spends 4× the local moves above 16,000 rods).
const FINISH_MAX_SHARE: f64 = 0.2;
/// Largest displacement of a backbone point in one Newton iteration, in d0.
const MAX_MOVE: f64 = 0.25;
/// A step whose Φ decrease exceeds EXPAND·α·slope (the quadratic model predicts 0.5) is extended.
const EXPAND: f64 = 0.75;
const MAX_EXPANSIONS: usize = 4;
/// Newton iterations per step the step control aims at (see [`next_step_scale`]).
/// 3.5 rather than 8 since the hot-cell relaxation: the Newton iterations per unit of
/// simulated time stay the same for shorter steps, the CG iterations per Newton fall
/// (from a 16,384-rod state to 17,500: Newton 290 / 293 / 288 / 342, CG 8.8k / 6.0k /
/// 4.8k / 4.2k at targets 8 / 5 / 3.5 / 2.5; from 4,096 to 4,800 Newton 480 / 478 /
/// 503 / 576 and CG 10.4k / 7.8k / 6.5k / 6.3k).
const TARGET_NEWTON: f64 = 3.5;
/// The step never falls below this fraction of its accuracy bound.
const MIN_STEP_SCALE: f64 = 1e-3;
/// Reference-force floor: the Hertz force at overlap 1e-4·d0 (used when nothing touches).
const FORCE_FLOOR_OVERLAP: f64 = 1e-4;

/// Work counters (cumulative).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolverStats {
    pub steps: u64,
    pub newton_iterations: u64,
    pub cg_iterations: u64,
    pub evaluations: u64,
    /// evaluations of the pairs of a few cells only ([`Evaluation::update_cells`])
    pub partial_evaluations: u64,
    pub backtracks: u64,
    pub retries: u64,
    pub rebuilds: u64,
    /// list updates for a few moved cells instead of a rebuild ([`VerletList::refresh_cells`])
    pub refreshes: u64,
    /// steps accepted without meeting the tolerance (after MAX_RETRIES halvings)
    pub unconverged: u64,
    /// solves ended because the update fell below the tolerance
    pub stalled: u64,
    /// line-search steps extended beyond the Newton step
    pub expansions: u64,
    /// steps whose explicit predictor was replaced by the last configuration
    pub predictor_rejected: u64,
    /// cells relaxed one at a time ([`relax`]) and the local moves accepted
    pub hot_cells: u64,
    pub local_moves: u64,
    /// cells held back at a contact the Newton model did not see ([`BackwardEuler::hold_at_new_contacts`])
    pub held_cells: u64,
    /// convergence checks that finished with a local relaxation instead of another Newton iteration
    pub local_finishes: u64,
    /// with `[active_set]`: the awake cells and the cells solved (awake plus the sleeping ones
    /// next to them), summed over the steps (0 without an active set)
    pub awake_cells: u64,
    pub solved_cells: u64,
}

/// Backward Euler with a Newton–CG solve; see the module documentation.
#[derive(Default)]
pub struct BackwardEuler {
    pub stats: SolverStats,
    qn: Vec<V3>,
    ln: Vec<f64>,
    v0: Vec<V3>,
    q: Vec<V3>,
    qt: Vec<V3>,
    p: Vec<V3>,
    /// the Newton update before [`BackwardEuler::hold_at_new_contacts`] changed it
    newton_p: Vec<V3>,
    r: Vec<V3>,
    m_inv_dt: Vec<V3>,
    cur: Evaluation,
    trial: Evaluation,
    /// the contacts of the configuration the last step ended on ([`Integrator::final_contacts`])
    last_check: ContactCheck,
    matrix: BlockMatrix,
    work: [Vec<V3>; 4],
    /// the active set's fixed (sleeping) cells of the colony being solved, and each one's index
    /// in the whole colony ([`active`]); both empty when every cell is free
    fixed: Vec<bool>,
    origin: Vec<u32>,
    /// when the whole colony is solved with fixed cells: the cells within the shells of the awake
    /// ones (the sleeping cells the wake rules (c) and (d) look at); empty otherwise
    shell: Vec<bool>,
    n_fixed: usize,
    /// the sleeping cells of the whole colony left out of the copy being solved (0 without one)
    n_outside: usize,
}

fn read_q(c: &Colony, q: &mut Vec<V3>) {
    q.resize(c.len(), [0.0; 3]);
    q.par_iter_mut().with_min_len(CHUNK).enumerate().for_each(|(i, v)| *v = [c.x[i], c.y[i], c.theta[i]]);
}

fn write_q(c: &mut Colony, q: &[V3]) {
    c.x.par_iter_mut().zip(c.y.par_iter_mut()).zip(c.theta.par_iter_mut()).with_min_len(CHUNK).enumerate().for_each(
        |(i, ((x, y), t))| {
            *x = q[i][0];
            *y = q[i][1];
            *t = q[i][2];
        },
    );
}

/// What a solve works on: the colony (which holds the current iterate), the neighbour
/// stage (asked to bring the list up to date wherever an iterate may have left it) and
/// the contact law.
struct SolveContext<'a> {
    colony: &'a mut Colony,
    neighbors: &'a mut NeighborStage,
    law: ContactLaw,
}

impl SolveContext<'_> {
    fn list(&self) -> &VerletList {
        self.neighbors.list()
    }
}

/// Apply a permutation (new k holds old perm[k]) to a per-cell array.
fn permute<T: Copy>(v: &mut Vec<T>, perm: &[u32]) {
    if v.len() == perm.len() {
        *v = perm.iter().map(|&k| v[k as usize]).collect();
    }
}

impl BackwardEuler {
    /// The permutation a rebuild applied, carried to every per-cell buffer of the step.
    fn permute_all(&mut self, perm: &[u32]) {
        permute(&mut self.qn, perm);
        permute(&mut self.ln, perm);
        permute(&mut self.v0, perm);
        permute(&mut self.q, perm);
        permute(&mut self.p, perm);
        permute(&mut self.m_inv_dt, perm);
        permute(&mut self.fixed, perm);
        permute(&mut self.origin, perm);
        permute(&mut self.shell, perm);
    }

    /// The number of cells the convergence test averages over: the whole colony, each sleeping
    /// cell (fixed in the copy, or left out of it) counted at residual 0 — the measure of the
    /// solve without an active set, with the cells at rest at rest.
    fn n_counted(&self) -> usize {
        self.r.len() + self.n_outside
    }

    /// r = F(q) − M⁻¹(q − q_n)/Δt = −∇Φ(q).
    fn residual(&mut self) {
        let (f, q, qn, m) = (&self.cur.force, &self.q, &self.qn, &self.m_inv_dt);
        self.r.resize(q.len(), [0.0; 3]);
        self.r.par_iter_mut().with_min_len(CHUNK).enumerate().for_each(|(i, r)| {
            for k in 0..3 {
                r[k] = f[i][k] - m[i][k] * (q[i][k] - qn[i][k]);
            }
        });
        if self.n_fixed > 0 {
            // a fixed cell is not a variable of Φ: no residual, so no move
            let fixed = &self.fixed;
            self.r.par_iter_mut().with_min_len(CHUNK).enumerate().filter(|(i, _)| fixed[*i]).for_each(|(_, r)| {
                *r = [0.0; 3];
            });
        }
    }

    /// Preconditioned CG for A·p = r (A assembled here from the current evaluation's
    /// blocks, see [`operator`]); returns the iterations used.
    fn solve_direction(&mut self, list: &VerletList) -> usize {
        self.matrix.assemble(list, &self.cur.blocks, &self.cur.wall_terms, &self.m_inv_dt);
        if self.n_fixed > 0 {
            self.matrix.decouple(&self.fixed);
        }
        self.matrix.solve(&self.r, &mut self.p, CG_RELATIVE, CG_MAX, &mut self.work)
    }

    /// Largest per-cell residual |r_F| + 2|r_τ|/l (the torque as a force at the rod's tip).
    fn residual_norm(&self, c: &Colony) -> f64 {
        det_max(self.r.len(), |i| self.cell_residual(c, i))
    }

    /// Root-mean-square of the same per-cell residual.
    fn residual_rms(&self, c: &Colony) -> f64 {
        let n = self.n_counted().max(1) as f64;
        (linalg::det_sum(self.r.len(), |i| self.cell_residual(c, i).powi(2)) / n).sqrt()
    }

    #[inline]
    fn cell_residual(&self, c: &Colony, i: usize) -> f64 {
        relax::cell_measure(&self.r[i], c.length[i])
    }

    /// Count what the neighbour stage did and carry a rebuild's permutation to the solver's
    /// buffers. Returns whether the cells kept their order and every listed pair its index
    /// (the list was current or refreshed), so the evaluation's terms stay valid.
    fn take_update(&mut self, update: ListUpdate) -> bool {
        match update {
            ListUpdate::Current => true,
            ListUpdate::Refreshed => {
                self.stats.refreshes += 1;
                true
            }
            ListUpdate::Rebuilt { perm } => {
                self.permute_all(&perm);
                self.stats.rebuilds += 1;
                false
            }
        }
    }

    /// Evaluate at the configuration held by the colony (updating the list first if it has expired).
    fn evaluate_here(&mut self, ctx: &mut SolveContext<'_>) {
        let update = ctx.neighbors.update(ctx.colony);
        self.take_update(update);
        read_q(ctx.colony, &mut self.q);
        self.cur.compute(ctx.colony, ctx.list(), ctx.law);
        self.stats.evaluations += 1;
    }

    /// Converged: rms residual ≤ tol·f_ref and no cell's residual above MAX_FACTOR·tol·f_ref.
    /// (A max-norm test alone lets one rod in a slow buckling mode hold the whole colony's
    /// solve: Newton iterations per step then grow with N.)
    fn converged(&self, c: &Colony, tol: f64, f_ref: f64) -> bool {
        self.residual_norm(c) <= MAX_FACTOR * tol * f_ref && self.residual_rms(c) <= tol * f_ref
    }

    /// Φ(q + α·p) − Φ(q) with the trial evaluation left in `self.trial` and the trial
    /// configuration in the colony and `self.qt`; Err(the cells that left their budget) when
    /// the trial leaves the neighbour list.
    fn trial(&mut self, ctx: &mut SolveContext<'_>, alpha: f64) -> Result<f64, Vec<usize>> {
        let (q, p) = (&self.q, &self.p);
        self.qt.resize(q.len(), [0.0; 3]);
        self.qt
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, t)| *t = [q[i][0] + alpha * p[i][0], q[i][1] + alpha * p[i][1], q[i][2] + alpha * p[i][2]]);
        write_q(ctx.colony, &self.qt);
        if ctx.neighbors.is_stale(ctx.colony) {
            return Err(ctx.neighbors.moved_cells(ctx.colony));
        }
        self.trial.compute(ctx.colony, ctx.list(), ctx.law);
        self.stats.evaluations += 1;
        // ΔΦ = ΔU + (1/2Δt)[2α pᵀM⁻¹(q − q_n) + α² pᵀM⁻¹p], summed pair by pair / cell by cell
        let (q, qn, m, p) = (&self.q, &self.qn, &self.m_inv_dt, &self.p);
        let d_inertia = linalg::det_sum(q.len(), |i| {
            let mut s = 0.0;
            for k in 0..3 {
                s += m[i][k] * p[i][k] * (2.0 * alpha * (q[i][k] - qn[i][k]) + alpha * alpha * p[i][k]);
            }
            0.5 * s
        });
        Ok(self.cur.energy_change_to(&self.trial) + d_inertia)
    }

    /// Make the trial the current iterate.
    fn accept(&mut self) {
        std::mem::swap(&mut self.cur, &mut self.trial);
        std::mem::swap(&mut self.q, &mut self.qt);
        self.residual();
    }

    /// Update the list at the current iterate for the cells `moved` ([`NeighborStage::update_for`])
    /// and re-evaluate there.
    fn relist_here(&mut self, ctx: &mut SolveContext<'_>, moved: &[usize]) {
        write_q(ctx.colony, &self.q);
        let listed = ctx.list().pairs.len();
        let update = ctx.neighbors.update_for(ctx.colony, moved);
        if self.take_update(update) {
            // same configuration, more pairs: evaluate only the new ones
            self.cur.extend(ctx.list(), ctx.law, listed);
        } else {
            read_q(ctx.colony, &mut self.q);
            self.cur.compute(ctx.colony, ctx.list(), ctx.law);
            self.stats.evaluations += 1;
        }
        self.residual();
    }

    /// Relax, one at a time ([`relax`]), the cells whose residual is above HOT_FACTOR × `target`
    /// (the rms target tol·f_ref), each down to RELAX_TO × `target`; then gather the forces and the residual again.
    fn relax_hot_cells(&mut self, ctx: &mut SolveContext<'_>, target: f64) {
        let hot = self.cells_above(ctx.colony, HOT_FACTOR * target);
        self.relax_cells(ctx, &hot, RELAX_TO * target, HOT_FACTOR * target);
    }

    /// The cells whose residual is above `limit`, in index order.
    fn cells_above(&self, c: &Colony, limit: f64) -> Vec<usize> {
        (0..self.r.len()).into_par_iter().with_min_len(CHUNK).filter(|&i| self.cell_residual(c, i) > limit).collect()
    }

    /// The last part of a solve, done locally: when the rms residual misses the target
    /// `target` (= tol·f_ref) only because of the cells above FINISH_FACTOR × `target` — the
    /// rms with each of them counted at `target` is within it — and those are at most
    /// FINISH_MAX_SHARE of the cells, relax them down to `target` ([`relax`]) instead of
    /// running another global Newton iteration, which spends a whole CG solve and line
    /// search on a residual held by a few hundred cells. The convergence test that follows
    /// is unchanged, so the solution meets the same tolerance. Returns whether it ran.
    fn finish_locally(&mut self, ctx: &mut SolveContext<'_>, target: f64) -> bool {
        let limit = FINISH_FACTOR * target;
        // with an active set, every sleeping cell counts at residual 0 (`n_counted`)
        let n = self.n_counted();
        let c = &*ctx.colony;
        let [bulk, n_hot] = linalg::det_sums(self.r.len(), |i| {
            let m = self.cell_residual(c, i);
            if m > limit {
                [0.0, 1.0]
            } else {
                [m * m, 0.0]
            }
        });
        if n == 0
            || n_hot == 0.0
            || n_hot > FINISH_MAX_SHARE * n as f64
            || bulk + n_hot * target * target > n as f64 * target * target
        {
            return false;
        }
        let hot = self.cells_above(c, limit);
        self.stats.local_finishes += 1;
        self.relax_cells(ctx, &hot, target, limit);
        true
    }

    /// Relax the cells `hot` one at a time ([`relax::relax_cells`]) until each residual is below
    /// `to` (pushing on the neighbours whose residual rises above `spread`); then gather the
    /// forces and the residual again.
    fn relax_cells(&mut self, ctx: &mut SolveContext<'_>, hot: &[usize], to: f64, spread: f64) {
        if hot.is_empty() {
            return;
        }
        let (list, law) = (ctx.neighbors.list(), ctx.law);
        let mut lp = relax::LocalProblem {
            q: &mut self.q,
            qn: &self.qn,
            m_inv_dt: &self.m_inv_dt,
            length: &ctx.colony.length,
            fixed: &self.fixed,
        };
        self.stats.local_moves +=
            relax::relax_cells(&mut self.cur, list, law, &mut lp, hot, to, spread, MAX_MOVE * law.d0) as u64;
        self.stats.hot_cells += hot.len() as u64;
        self.cur.gather_forces(list);
        write_q(ctx.colony, &self.q);
        if ctx.neighbors.is_stale(ctx.colony) {
            let moved = ctx.neighbors.moved_cells(ctx.colony);
            self.relist_here(ctx, &moved);
        } else {
            self.residual();
        }
    }

    /// The failure check's view of the current evaluation (at the iterate in `self.q`).
    fn contact_check(&self, ctx: &SolveContext<'_>) -> ContactCheck {
        let (c, list) = (&*ctx.colony, ctx.list());
        let (ev, q) = (&self.cur, &self.q);
        let bad = |i: usize| !(q[i].iter().chain(ev.force[i].iter()).all(|v| v.is_finite()));
        let non_finite = (0..q.len()).into_par_iter().with_min_len(CHUNK).find_first(|&i| bad(i)).map(|i| c.id[i]);
        let max_overlap = ev.max_pair_overlap();
        let deepest = (0..ev.pairs.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .find_first(|&k| ev.pairs[k].overlap > 0.0 && ev.pairs[k].overlap == max_overlap);
        let pair = deepest.map(|k| list.pairs[k].map(|i| c.id[i as usize]));
        let (wall_overlap, wall) = ev.max_wall_overlap();
        let wall = wall.map(|(i, w)| (c.id[i], w));
        ContactCheck { max_overlap, pair, non_finite, wall_overlap, wall }
    }

    /// Before the line search along α·p: the listed pairs that do not touch now but would
    /// at the full trial (contacts the Gauss–Newton model does not see, which made most
    /// failed trials: their energy alone exceeded the trial's whole ΔΦ) hold their two cells
    /// back along the update, each to the fraction s of it at which the pair's overlap
    /// reaches the colony's mean overlap (or its trial overlap, if less): p_i ← s_i·p_i.
    /// Returns the number of cells held back.
    fn hold_at_new_contacts(&mut self, ctx: &SolveContext<'_>, alpha: f64) -> usize {
        let cur = &self.cur.pairs;
        let new: Vec<(usize, f64)> = (0..cur.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .filter(|&k| cur[k].overlap <= 0.0)
            .filter_map(|k| {
                let h = self.overlap_along(ctx, k, alpha);
                (h > 0.0).then_some((k, h))
            })
            .collect();
        if new.is_empty() {
            return 0;
        }
        let h_mean = self.cur.mean_overlap();
        let targets: Vec<(usize, f64)> = new.into_iter().map(|(k, h)| (k, h_mean.min(h))).collect();
        self.hold_pairs(ctx, alpha, &targets)
    }

    /// The overlap of pair k at the fraction s of the update α·p (its two cells moved, lengths as in the colony).
    fn overlap_along(&self, ctx: &SolveContext<'_>, k: usize, s: f64) -> f64 {
        let (c, list, law) = (&*ctx.colony, ctx.list(), ctx.law);
        let (q, p) = (&self.q, &self.p);
        let at = |i: usize| {
            RodGeom::new(q[i][0] + s * p[i][0], q[i][1] + s * p[i][1], q[i][2] + s * p[i][2], c.length[i], law.d0)
        };
        let [i, j] = list.pairs[k].map(|v| v as usize);
        let (gi, gj) = (at(i), at(j));
        law.d0
            - closest_points_segment_segment(gi.center, gi.axis, gi.half_backbone, gj.center, gj.axis, gj.half_backbone)
                .dist2
                .sqrt()
    }

    /// Scale the update of the two cells of every pair (k, target) to the fraction of α·p at
    /// which the pair's overlap reaches its target (bisection; a cell in several pairs takes
    /// the smallest). The update before is kept in `newton_p`. Returns the cells scaled.
    fn hold_pairs(&mut self, ctx: &SolveContext<'_>, alpha: f64, targets: &[(usize, f64)]) -> usize {
        let mut scale: Vec<(usize, f64)> = Vec::with_capacity(2 * targets.len());
        for &(k, target) in targets {
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..16 {
                let mid = 0.5 * (lo + hi);
                if self.overlap_along(ctx, k, mid * alpha) < target {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            let [i, j] = ctx.list().pairs[k].map(|v| v as usize);
            scale.push((i, hi));
            scale.push((j, hi));
        }
        scale.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        scale.dedup_by_key(|e| e.0);
        self.newton_p.clone_from(&self.p);
        for &(i, s) in &scale {
            for v in self.p[i].iter_mut() {
                *v *= s;
            }
        }
        scale.len()
    }

    /// Minimise Φ from the configuration in the colony; returns (converged, iterations used: Newton
    /// iterations plus local finishes, which the step control counts alike)
    /// (see the module documentation). On return the colony holds the last accepted iterate.
    fn solve(&mut self, ctx: &mut SolveContext<'_>, tol: f64, max_it: u64) -> (bool, u64) {
        let law = ctx.law;
        self.evaluate_here(ctx);
        // the explicit predictor pushed rods deep into each other (a rod that moved fast
        // in the last step, often one a local relaxation moved): put the cells of those
        // pairs back where they were, since a deep enough overlap (crossed backbones) has
        // no force left to undo it; after PREDICTOR_ROUNDS, all of them
        let limit = PREDICTOR_OVERLAP * law.d0;
        for round in 0..=PREDICTOR_ROUNDS {
            if self.cur.max_overlap() <= limit {
                break;
            }
            self.stats.predictor_rejected += 1;
            if round == PREDICTOR_ROUNDS {
                write_q(ctx.colony, &self.qn);
                self.evaluate_here(ctx);
                continue;
            }
            let list = ctx.list();
            let deep: Vec<[u32; 2]> = (0..list.pairs.len())
                .into_par_iter()
                .with_min_len(CHUNK)
                .filter(|&k| self.cur.pairs[k].overlap > limit)
                .map(|k| list.pairs[k])
                .collect();
            let mut back: Vec<usize> = deep.into_iter().flatten().map(|i| i as usize).collect();
            let walls = &self.cur.wall_terms;
            back.extend((0..walls.len()).filter(|&i| walls[i].touching() && walls[i].overlap > limit));
            back.sort_unstable();
            back.dedup();
            let c = &mut *ctx.colony;
            for &i in &back {
                (c.x[i], c.y[i], c.theta[i]) = (self.qn[i][0], self.qn[i][1], self.qn[i][2]);
                self.q[i] = self.qn[i];
            }
            // only these cells changed: re-evaluate just their pairs, unless the list had to be rebuilt
            let update = ctx.neighbors.update(ctx.colony);
            if self.take_update(update) {
                self.cur.update_cells(ctx.colony, ctx.list(), law, &back);
                self.stats.partial_evaluations += 1;
            } else {
                read_q(ctx.colony, &mut self.q);
                self.cur.compute(ctx.colony, ctx.list(), law);
                self.stats.evaluations += 1;
            }
        }
        self.residual();
        let floor = law.f0_sqrt_d0 * (FORCE_FLOOR_OVERLAP * law.d0).powf(1.5);
        let max_move = MAX_MOVE * law.d0;
        let mut finishes = 0;
        for it in 0..max_it {
            self.relax_hot_cells(ctx, tol * self.cur.mean_force.max(floor));
            let f_ref = self.cur.mean_force.max(floor);
            let mut done = self.converged(ctx.colony, tol, f_ref);
            if !done && self.finish_locally(ctx, tol * f_ref) {
                finishes += 1;
                done = self.converged(ctx.colony, tol, f_ref);
            }
            if done {
                write_q(ctx.colony, &self.q);
                return (true, it + finishes);
            }
            // update tolerance: tol times the overlap that carries the reference force
            let x_tol = tol * (f_ref / law.f0_sqrt_d0).powf(2.0 / 3.0);
            self.stats.newton_iterations += 1;
            self.stats.cg_iterations += self.solve_direction(ctx.neighbors.list()) as u64;
            let size = step_size(ctx.colony, &self.p);
            // a trust region in displacement: no backbone point moves more than MAX_MOVE·d0
            // per iteration (a longer step could carry a rod through another)
            let mut alpha = if size > max_move { max_move / size } else { 1.0 };
            // hold back the cells that the update would carry into contacts the Newton model
            // does not see (kept only while the update stays a descent direction)
            let held = self.hold_at_new_contacts(ctx, alpha);
            if held > 0 {
                if dot(&self.r, &self.p) > 0.0 {
                    self.stats.held_cells += held as u64;
                } else {
                    self.p.clone_from(&self.newton_p);
                }
            }
            let mut rebuilt = false;
            let mut accepted = None;
            while alpha * size > x_tol {
                let slope = dot(&self.r, &self.p);
                let d_phi = match self.trial(ctx, alpha) {
                    Ok(d_phi) => d_phi,
                    Err(moved) if !rebuilt => {
                        // update the list at the accepted iterate, so the energy change compares the same pair set
                        self.relist_here(ctx, &moved);
                        rebuilt = true;
                        continue;
                    }
                    Err(_) => {
                        alpha *= 0.5;
                        self.stats.backtracks += 1;
                        continue;
                    }
                };
                // allowance for rounding in the sums (relative 1e-13 of the energy scale)
                let noise = 1e-13 * (self.cur.energy() + self.trial.energy());
                if d_phi <= -ARMIJO * alpha * slope + noise {
                    self.accept();
                    accepted = Some((alpha, d_phi <= -EXPAND * alpha * slope));
                    break;
                }
                // quadratic backtracking: the minimiser of the parabola through Φ(0), Φ'(0) = −slope
                // and Φ(α), kept within [α/10, α/2] (Nocedal & Wright, §3.5)
                let a_q = slope * alpha * alpha / (2.0 * (d_phi + slope * alpha));
                alpha = if a_q.is_finite() { a_q.clamp(0.1 * alpha, 0.5 * alpha) } else { 0.5 * alpha };
                self.stats.backtracks += 1;
            }
            let Some((mut total, better_than_model)) = accepted else {
                // the iterates have stopped moving (a minimum within the update tolerance)
                write_q(ctx.colony, &self.q);
                self.stats.stalled += 1;
                return (true, it + 1 + finishes);
            };
            if better_than_model {
                // Φ fell by much more than its quadratic model predicted: the Hessian
                // overestimates the curvature along p (a soft or buckling mode), so keep
                // going along p, doubling the step while Φ keeps falling
                for _ in 0..MAX_EXPANSIONS {
                    let slope = dot(&self.r, &self.p);
                    if slope <= 0.0 || 2.0 * total * size > max_move {
                        break;
                    }
                    match self.trial(ctx, total) {
                        Ok(d_phi) if d_phi <= -ARMIJO * total * slope => {
                            self.accept();
                            self.stats.expansions += 1;
                            total *= 2.0;
                        }
                        _ => break,
                    }
                }
            }
            write_q(ctx.colony, &self.q);
        }
        let f_ref = self.cur.mean_force.max(floor);
        (self.converged(ctx.colony, tol, f_ref), max_it + finishes)
    }
}

/// The next step's fraction of the accuracy bound: aim at TARGET_NEWTON iterations.
///
/// Why: the Newton iterations needed per unit of simulated time are nearly the same
/// for any step (measured from 2,048 rods: 908, 826 and 929 iterations over the same
/// 0.12 l0/g at growth per step 0.0125, 0.025 and 0.05 d0), while the CG iterations,
/// evaluations and list rebuilds per unit time grow with the step, and a step that
/// fails wastes a whole solve. So the step is as long as accuracy allows only while
/// Newton converges in about TARGET_NEWTON iterations; beyond that it shrinks
/// (at most ×0.5 per step, ×0.5 per retry) and grows back by at most ×1.25 per step.
fn next_step_scale(scale: f64, retried: u32, newton: u64) -> f64 {
    let base = scale * 0.5f64.powi(retried as i32);
    let factor = (TARGET_NEWTON / newton.max(1) as f64).clamp(0.5, 1.25);
    (base * factor).clamp(MIN_STEP_SCALE, 1.0)
}

/// Largest displacement of any backbone point under the update `p`: |p_r| + |p_θ|·l/2.
fn step_size(c: &Colony, p: &[V3]) -> f64 {
    det_max(p.len(), |i| (p[i][0] * p[i][0] + p[i][1] * p[i][1]).sqrt() + 0.5 * p[i][2].abs() * c.length[i])
}

impl Integrator for BackwardEuler {
    fn name(&self) -> &'static str {
        "implicit"
    }

    fn applies_growth(&self) -> bool {
        true
    }

    fn refreshes_list(&self) -> bool {
        true
    }

    fn final_contacts(&self) -> Option<ContactCheck> {
        Some(self.last_check)
    }

    fn set_walls(&mut self, walls: crate::walls::Walls) {
        self.cur.set_walls(walls.clone());
        self.trial.set_walls(walls);
    }

    fn diagnostics(&self) -> Vec<(&'static str, u64)> {
        let s = &self.stats;
        vec![
            ("steps", s.steps),
            ("newton_iterations", s.newton_iterations),
            ("cg_iterations", s.cg_iterations),
            ("evaluations", s.evaluations),
            ("partial_evaluations", s.partial_evaluations),
            ("backtracks", s.backtracks),
            ("retries", s.retries),
            ("rebuilds", s.rebuilds),
            ("refreshes", s.refreshes),
            ("unconverged", s.unconverged),
            ("stalled", s.stalled),
            ("expansions", s.expansions),
            ("predictor_rejected", s.predictor_rejected),
            ("hot_cells", s.hot_cells),
            ("local_moves", s.local_moves),
            ("held_cells", s.held_cells),
            ("local_finishes", s.local_finishes),
            ("awake_cells", s.awake_cells),
            ("solved_cells", s.solved_cells),
        ]
    }

    fn step(&mut self, ctx: StepContext<'_>, dt_limit: f64) -> f64 {
        let Some(a) = ctx.params.active_set else {
            let mut solve = SolveContext { colony: ctx.colony, neighbors: ctx.neighbors, law: ctx.law };
            let g_max = det_max(solve.colony.len(), |i| solve.colony.growth_rate[i]);
            return self.step_on(&mut solve, ctx.params, ctx.step_scale, dt_limit, g_max);
        };
        self.step_with_active_set(ctx, dt_limit, &a)
    }
}

impl BackwardEuler {
    /// One step of every cell of `ctx.colony` but the `fixed` ones (all, when `fixed` is empty),
    /// with the accuracy bound from the largest growth rate `g_max`; returns the step taken.
    fn step_on(
        &mut self,
        ctx: &mut SolveContext<'_>,
        p: &crate::params::Params,
        step_scale: &mut f64,
        dt_limit: f64,
        g_max: f64,
    ) -> f64 {
        let c = &*ctx.colony;
        let n = c.len();
        let bound = step_bound(p, ctx.law, g_max);
        let scale = *step_scale;
        let mut dt = dt_limit.min(scale * bound);
        self.n_fixed = self.fixed.iter().filter(|&&f| f).count();
        read_q(c, &mut self.qn);
        self.ln.clone_from(&c.length);
        self.v0.resize(n, [0.0; 3]);
        self.v0.par_iter_mut().with_min_len(CHUNK).enumerate().for_each(|(i, v)| *v = [c.vx[i], c.vy[i], c.omega[i]]);
        self.stats.steps += 1;
        let mut newton = 0;
        let mut retried = 0;
        for attempt in 0..=MAX_RETRIES {
            // growth from the lengths at the start of the step (the growth stage's own
            // function), then mobility and predictor
            ctx.colony.length.clone_from(&self.ln);
            grow(ctx.colony, dt);
            let (qn, v0, length) = (&self.qn, &self.v0, &ctx.colony.length);
            self.m_inv_dt.resize(n, [0.0; 3]);
            self.m_inv_dt.par_iter_mut().with_min_len(CHUNK).enumerate().for_each(|(i, m)| {
                let l = length[i];
                *m = [l / dt, l / dt, l * l * l / (12.0 * dt)];
            });
            let fixed = &self.fixed;
            let pred: Vec<V3> = (0..n)
                .into_par_iter()
                .with_min_len(CHUNK)
                .map(|i| {
                    if fixed.get(i).copied().unwrap_or(false) {
                        qn[i]
                    } else {
                        [qn[i][0] + dt * v0[i][0], qn[i][1] + dt * v0[i][1], qn[i][2] + dt * v0[i][2]]
                    }
                })
                .collect();
            write_q(ctx.colony, &pred);
            let (ok, its) = self.solve(ctx, p.implicit_tolerance, p.implicit_max_iterations);
            newton = its;
            if ok || attempt == MAX_RETRIES {
                if !ok {
                    self.stats.unconverged += 1;
                }
                break;
            }
            self.stats.retries += 1;
            retried += 1;
            write_q(ctx.colony, &self.qn);
            dt *= 0.5;
        }
        *step_scale = next_step_scale(scale, retried, newton);
        self.last_check = self.contact_check(ctx);
        // velocities of this step: (q_{n+1} − q_n)/Δt = M·F(q_{n+1}) at convergence
        let (q, qn) = (&self.q, &self.qn);
        let c = &mut *ctx.colony;
        c.vx.par_iter_mut()
            .zip(c.vy.par_iter_mut())
            .zip(c.omega.par_iter_mut())
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, ((vx, vy), om))| {
                *vx = (q[i][0] - qn[i][0]) / dt;
                *vy = (q[i][1] - qn[i][1]) / dt;
                *om = (q[i][2] - qn[i][2]) / dt;
            });
        dt
    }
}

/// The accuracy bound on the step: the fastest-growing cell grows `implicit_growth_per_step`·d0.
fn step_bound(p: &crate::params::Params, law: ContactLaw, g_max: f64) -> f64 {
    if g_max > 0.0 {
        p.implicit_growth_per_step * law.d0 / g_max
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests;
