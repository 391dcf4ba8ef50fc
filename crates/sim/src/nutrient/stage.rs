//! The nutrient stage: once per step, before the mechanics, the field is solved quasi-statically
//! for the cells where they are, warm-started from the last solution, and every cell's growth
//! factor is set to its Monod factor (docs/MODEL.md, "Nutrient-limited growth").
//!
//! 1. Reservoir: the circle about the centre of the rods' tips' bounding box, of radius
//!    (farthest tip + d0/2) + margin; every node on or beyond it is held at c∞.
//! 2. Grid: nodes on the lattice of spacing h through the origin, m·2^j + 1 of them along each
//!    axis (m ∈ {3, 4, 5}, so the multigrid coarsens j times), covering the circle with 2h to
//!    spare. When the circle leaves that, a new grid of half-width 1.25·radius + 4h is laid on
//!    the same lattice and the old solution carried over node for node (c∞ where it had none).
//! 3. Deposit: each cell's saturated uptake g_i·p_i/Y (p_i its pressure factor, 1 without one)
//!    spread with the kernel; a node's capacity is its deposit over its control volume.
//! 4. Solve D∇²c = q·c/(K + c) (colony-field: Newton, multigrid-preconditioned CG).
//! 5. Sample: m_i = Σ_k w_ik·f(c_k) with the deposit's weights, f(c) = c/(K + c); the cell
//!    grows at g_i·p_i·m_i and takes up U_i = g_i·p_i·m_i/Y, so Σ_i U_i equals the field's total
//!    uptake Σ_k V_k·q_k·f(c_k) (the same weights, summed in another order).

use super::config::Nutrient;
use super::field::FieldState;
use super::kernel::{self, Lattice};
use crate::colony::{Colony, State};
use colony_field::{Grid, Problem, SolveOptions, Uptake};

/// The field solve did not converge (a numerical failure of the run).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "the nutrient field did not converge (residual {residual:.3e} after {newton} Newton iterations on {nx}×{ny} nodes)"
)]
pub struct FieldFailure {
    pub residual: f64,
    pub newton: usize,
    pub nx: usize,
    pub ny: usize,
}

/// The reservoir circle of a colony: (centre, radius).
pub fn reservoir(c: &Colony, d0: f64, margin: f64) -> ([f64; 2], f64) {
    if c.is_empty() {
        return ([0.0, 0.0], margin);
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let tips = |i: usize| {
        let (s, co) = c.theta[i].sin_cos();
        let b = 0.5 * c.length[i];
        [[c.x[i] + b * co, c.y[i] + b * s], [c.x[i] - b * co, c.y[i] - b * s]]
    };
    for i in 0..c.len() {
        for p in tips(i) {
            for a in 0..2 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
    }
    let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    let mut r2: f64 = 0.0;
    for i in 0..c.len() {
        for p in tips(i) {
            r2 = r2.max((p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2));
        }
    }
    (centre, r2.sqrt() + 0.5 * d0 + margin)
}

/// The smallest m·2^j + 1 ≥ need with m ∈ {3, 4, 5}: a grid the multigrid coarsens j times.
pub fn multigrid_size(need: usize) -> usize {
    let mut best = usize::MAX;
    for m in 3..=5usize {
        let mut n = m;
        while n + 1 < need {
            n *= 2;
        }
        best = best.min(n + 1);
    }
    best
}

/// Whether the field's grid holds the circle with 2h to spare on every side.
fn covers(f: &FieldState, h: f64, centre: [f64; 2], radius: f64) -> bool {
    let o = f.origin(h);
    let pad = radius + 2.0 * h;
    centre[0] - pad >= o[0]
        && centre[1] - pad >= o[1]
        && centre[0] + pad <= o[0] + (f.nx - 1) as f64 * h
        && centre[1] + pad <= o[1] + (f.ny - 1) as f64 * h
}

/// A grid for the circle, carrying `old`'s values where its nodes were (c∞ elsewhere).
fn regrid(old: Option<&FieldState>, n: &Nutrient, centre: [f64; 2], radius: f64) -> FieldState {
    let h = n.spacing;
    let half = 1.25 * radius + 4.0 * h;
    let size = multigrid_size((2.0 * half / h).ceil() as usize + 1);
    let i0 = (centre[0] / h).round() as i64 - (size as i64 - 1) / 2;
    let j0 = (centre[1] / h).round() as i64 - (size as i64 - 1) / 2;
    let mut c = vec![n.c_inf; size * size];
    if let Some(o) = old {
        for (k, v) in c.iter_mut().enumerate() {
            let (gi, gj) = (i0 + (k % size) as i64 - o.i0, j0 + (k / size) as i64 - o.j0);
            if gi >= 0 && gj >= 0 && (gi as usize) < o.nx && (gj as usize) < o.ny {
                *v = o.c[gi as usize + o.nx * gj as usize];
            }
        }
    }
    let mut f = match old {
        Some(o) => FieldState { i0, j0, nx: size, ny: size, c, regrids: o.regrids + 1, ..o.clone() },
        None => FieldState {
            i0,
            j0,
            nx: size,
            ny: size,
            c,
            centre,
            radius,
            uptake_rate: 0.0,
            reservoir_flux: 0.0,
            consumed: 0.0,
            supplied: 0.0,
            solves: 0,
            newton_iterations: 0,
            cg_iterations: 0,
            regrids: 0,
        },
    };
    f.centre = centre;
    f.radius = radius;
    f
}

/// Where the stage's time goes (wall seconds, summed over the calls; diagnostics for benchmarks):
/// laying out the grid and the reservoir, depositing the uptake, the field solve (of which the
/// operator and multigrid set-up and the preconditioner), sampling the Monod factors.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StageTimes {
    pub layout: f64,
    pub deposit: f64,
    pub solve: f64,
    pub solve_setup: f64,
    pub solve_precondition: f64,
    pub sample: f64,
    /// calls that solved, and calls that only re-sampled the last solution (`solve_every` > 1)
    pub solves: u64,
    pub resamples: u64,
    pub newton_iterations: u64,
    pub cg_iterations: u64,
}

/// Solve the field for the colony as it is and set every cell's growth factor to
/// `pressure[i]` (1 without) × its Monod factor. The field's state is created at the first call.
/// With `solve_every` = k > 1 the field is solved only at steps that are multiples of k (and
/// whenever the colony has left the grid); at the others each cell samples the last solution
/// where it is now ([`resample`]).
pub fn solve_field(
    state: &mut State,
    n: &Nutrient,
    d0: f64,
    pressure: Option<&[f64]>,
    times: &mut StageTimes,
) -> Result<(), FieldFailure> {
    let t0 = std::time::Instant::now();
    let h = n.spacing;
    let c = &mut state.colony;
    let (centre, radius) = reservoir(c, d0, n.margin);
    let due = n.solve_every <= 1 || state.step.is_multiple_of(n.solve_every);
    let mut f = match state.nutrient.take() {
        Some(f) if !due && covers(&f, h, centre, radius) => {
            times.layout += t0.elapsed().as_secs_f64();
            state.nutrient = Some(f);
            resample(state, n, pressure, times);
            return Ok(());
        }
        Some(f) if covers(&f, h, centre, radius) => FieldState { centre, radius, ..f },
        old => regrid(old.as_ref(), n, centre, radius),
    };
    let lat = Lattice { nx: f.nx, ny: f.ny, h, origin: f.origin(h) };
    let grid = Grid::new(f.nx, f.ny, h, lat.origin).expect("a grid of ≥ 2 nodes and a positive spacing");
    let r2 = radius * radius;
    let fixed: Vec<Option<f64>> = (0..grid.len())
        .map(|k| {
            let p = f.node(k, h);
            ((p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) >= r2).then_some(n.c_inf)
        })
        .collect();
    let t1 = std::time::Instant::now();
    times.layout += (t1 - t0).as_secs_f64();
    let saturated = |i: usize| c.growth_rate[i] * pressure.map_or(1.0, |p| p[i]) / n.growth_yield;
    let mut capacity = vec![0.0; grid.len()];
    for i in 0..c.len() {
        kernel::deposit(&lat, &mut capacity, saturated(i), c.x[i], c.y[i], c.theta[i], c.length[i]);
    }
    for (k, q) in capacity.iter_mut().enumerate() {
        *q /= grid.volume(k);
    }
    let t2 = std::time::Instant::now();
    times.deposit += (t2 - t1).as_secs_f64();
    let uptake = Uptake::Monod { half_saturation: n.half_saturation };
    let problem = Problem { grid: &grid, diffusion: n.diffusion, fixed: &fixed, capacity: &capacity, uptake };
    let opts = SolveOptions { tolerance: n.tolerance, ..SolveOptions::default() };
    let sol = colony_field::solve(&problem, Some(&f.c), &opts).expect("the stage builds a valid field problem");
    if !sol.converged {
        return Err(FieldFailure { residual: sol.residual, newton: sol.newton_iterations, nx: f.nx, ny: f.ny });
    }
    f.reservoir_flux = sol.reservoir_flux(&problem);
    let t3 = std::time::Instant::now();
    times.solve += (t3 - t2).as_secs_f64();
    times.solve_setup += sol.setup_seconds;
    times.solve_precondition += sol.precondition_seconds;
    times.solves += 1;
    times.newton_iterations += sol.newton_iterations as u64;
    times.cg_iterations += sol.cg_iterations as u64;
    let monod: Vec<f64> = sol.c.iter().map(|&v| uptake.rate(v).0).collect();
    let mut total = 0.0;
    for i in 0..c.len() {
        let m = kernel::sample(&lat, &monod, c.x[i], c.y[i], c.theta[i], c.length[i]);
        total += saturated(i) * m;
        c.growth_factor[i] = pressure.map_or(1.0, |p| p[i]) * m;
    }
    f.uptake_rate = total;
    f.c = sol.c;
    f.solves += 1;
    f.newton_iterations += sol.newton_iterations as u64;
    f.cg_iterations += sol.cg_iterations as u64;
    state.nutrient = Some(f);
    times.sample += t3.elapsed().as_secs_f64();
    Ok(())
}

/// Between solves (`solve_every` > 1): every cell's growth factor from the last solution,
/// sampled with the kernel where the cell is now (so a daughter, or a cell that moved, gets its
/// own), and the cells' uptake rate from the same factors, so that grown length = Y × consumed
/// still holds exactly. The reservoir flux stays the last solve's: consumed − supplied then
/// measures the lag (docs/MODEL.md, "Solving less often").
fn resample(state: &mut State, n: &Nutrient, pressure: Option<&[f64]>, times: &mut StageTimes) {
    let t0 = std::time::Instant::now();
    let h = n.spacing;
    let c = &mut state.colony;
    let f = state.nutrient.as_mut().expect("resample follows a solve");
    let lat = Lattice { nx: f.nx, ny: f.ny, h, origin: f.origin(h) };
    let uptake = Uptake::Monod { half_saturation: n.half_saturation };
    let monod: Vec<f64> = f.c.iter().map(|&v| uptake.rate(v).0).collect();
    let mut total = 0.0;
    for i in 0..c.len() {
        let m = kernel::sample(&lat, &monod, c.x[i], c.y[i], c.theta[i], c.length[i]);
        let p = pressure.map_or(1.0, |p| p[i]);
        total += c.growth_rate[i] * p / n.growth_yield * m;
        c.growth_factor[i] = p * m;
    }
    f.uptake_rate = total;
    times.resamples += 1;
    times.sample += t0.elapsed().as_secs_f64();
}

/// Book a step of `dt` at the last solve's rates: the cells took up uptake_rate·dt, the reservoir
/// gave reservoir_flux·dt.
pub fn account(state: &mut State, dt: f64) {
    if let Some(f) = state.nutrient.as_mut() {
        f.consumed += f.uptake_rate * dt;
        f.supplied += f.reservoir_flux * dt;
    }
}
