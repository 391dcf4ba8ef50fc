use crate::error::{check, FieldError};
use crate::grid::Grid;
use crate::multigrid::Multigrid;
use crate::uptake::Uptake;

/// One field problem: D∇²c = q(x)·f(c) on the free nodes, c given on the reservoir nodes, no flux through the
/// grid's edges.
#[derive(Clone, Copy, Debug)]
pub struct Problem<'a> {
    pub grid: &'a Grid,
    /// diffusion constant D (length²/time)
    pub diffusion: f64,
    /// per node: `Some(c)` for a reservoir node held at c, `None` for a free node
    pub fixed: &'a [Option<f64>],
    /// per node: the uptake capacity q ≥ 0 (uptake per area and time at f(c) = 1)
    pub capacity: &'a [f64],
    pub uptake: Uptake,
}

#[derive(Clone, Copy, Debug)]
pub struct SolveOptions {
    /// converged when every free node's flux imbalance is below tolerance × D × (largest reservoir value)
    pub tolerance: f64,
    pub max_newton: usize,
    pub max_cg: usize,
    /// precondition CG with a multigrid V-cycle where the grid coarsens (else, and when false: Jacobi)
    pub multigrid: bool,
}

impl Default for SolveOptions {
    fn default() -> SolveOptions {
        SolveOptions { tolerance: 1e-10, max_newton: 50, max_cg: 100_000, multigrid: true }
    }
}

#[derive(Clone, Debug)]
pub struct Solution {
    /// the field at every node (reservoir nodes at their value)
    pub c: Vec<f64>,
    pub newton_iterations: usize,
    pub cg_iterations: usize,
    /// the largest flux imbalance of a free node at the end, in units of D × (largest reservoir value)
    pub residual: f64,
    pub converged: bool,
    /// wall seconds of this solve spent building the operator and the multigrid hierarchy, and in
    /// the preconditioner (V-cycles or Jacobi) — diagnostics for benchmarks, not part of the answer
    pub setup_seconds: f64,
    pub precondition_seconds: f64,
}

struct System<'a> {
    p: &'a Problem<'a>,
    /// links with their conductance D·w
    links: Vec<(usize, usize, f64)>,
    volume: Vec<f64>,
}

impl System<'_> {
    fn free(&self, k: usize) -> bool {
        self.p.fixed[k].is_none()
    }

    /// F = net diffusive inflow − uptake at every free node (0 on reservoir nodes), and the diagonal of its
    /// Jacobian's negative J = L + diag(V·q·f'(c)).
    fn residual(&self, c: &[f64], f: &mut [f64], diag: &mut [f64]) {
        for k in 0..c.len() {
            let (u, du) = self.p.uptake.rate(c[k]);
            f[k] = -self.volume[k] * self.p.capacity[k] * u;
            diag[k] = self.volume[k] * self.p.capacity[k] * du;
        }
        for &(a, b, g) in &self.links {
            let flux = g * (c[b] - c[a]);
            f[a] += flux;
            f[b] -= flux;
            diag[a] += g;
            diag[b] += g;
        }
        for k in 0..c.len() {
            if !self.free(k) {
                f[k] = 0.0;
                diag[k] = 1.0;
            }
        }
    }

    /// y = J·x over the free nodes (x is 0 on reservoir nodes).
    fn apply(&self, x: &[f64], diag_uptake: &[f64], y: &mut [f64]) {
        for k in 0..x.len() {
            y[k] = diag_uptake[k] * x[k];
        }
        for &(a, b, g) in &self.links {
            let d = g * (x[a] - x[b]);
            y[a] += d;
            y[b] -= d;
        }
        for k in 0..x.len() {
            if !self.free(k) {
                y[k] = 0.0;
            }
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solve the problem from `start` (the last solution, for a warm start; `None`: the reservoir's largest value
/// everywhere). Newton's method on the uptake law, each step's linear system (symmetric positive definite: the
/// Laplacian with the reservoir eliminated plus the uptake's non-negative derivative) solved by conjugate gradients
/// with a Jacobi preconditioner to a relative residual of 10⁻⁶.
pub fn solve(p: &Problem<'_>, start: Option<&[f64]>, opts: &SolveOptions) -> Result<Solution, FieldError> {
    let n = p.grid.len();
    let len = |field: &'static str, got: usize| {
        if got == n {
            Ok(())
        } else {
            Err(FieldError::Length { field, expected: n, got })
        }
    };
    len("fixed", p.fixed.len())?;
    len("capacity", p.capacity.len())?;
    if let Some(s) = start {
        len("start", s.len())?;
    }
    check(p.diffusion.is_finite() && p.diffusion > 0.0, "diffusion", "a positive number", p.diffusion)?;
    if let Some(q) = p.capacity.iter().find(|q| !(q.is_finite() && **q >= 0.0)) {
        return Err(FieldError::Invalid { field: "capacity", expected: "finite values ≥ 0", got: q.to_string() });
    }
    if let Some(v) = p.fixed.iter().flatten().find(|v| !(v.is_finite() && **v >= 0.0)) {
        return Err(FieldError::Invalid {
            field: "fixed", expected: "finite concentrations ≥ 0", got: v.to_string()
        });
    }
    if let Uptake::Monod { half_saturation: k } = p.uptake {
        check(k.is_finite() && k > 0.0, "half_saturation", "a positive concentration", k)?;
    }
    let c_max = p.fixed.iter().flatten().fold(None, |m: Option<f64>, &v| Some(m.map_or(v, |m| m.max(v))));
    let c_max = c_max.ok_or(FieldError::NoReservoir)?;
    let setup = std::time::Instant::now();
    let sys = System {
        p,
        links: p.grid.links().into_iter().map(|(a, b, w)| (a, b, p.diffusion * w)).collect(),
        volume: (0..n).map(|k| p.grid.volume(k)).collect(),
    };
    let mut c: Vec<f64> = match start {
        Some(s) => s.iter().map(|v| v.max(0.0)).collect(),
        None => vec![c_max; n],
    };
    for (k, v) in p.fixed.iter().enumerate() {
        if let Some(v) = v {
            c[k] = *v;
        }
    }
    let scale = p.diffusion * c_max.max(f64::MIN_POSITIVE);
    let (mut f, mut diag) = (vec![0.0; n], vec![0.0; n]);
    let mut uptake_diag = vec![0.0; n];
    let (mut x, mut r, mut z, mut d, mut q) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let fixed_mask: Vec<bool> = p.fixed.iter().map(|v| v.is_some()).collect();
    let mut mg = if opts.multigrid { Multigrid::new(p.grid.nx, p.grid.ny, p.diffusion, &fixed_mask) } else { None };
    let setup_seconds = setup.elapsed().as_secs_f64();
    let mut precondition_seconds = 0.0;
    let (mut newton, mut cg) = (0, 0);
    loop {
        sys.residual(&c, &mut f, &mut diag);
        let res = f.iter().fold(0.0f64, |m, v| m.max(v.abs())) / scale;
        if res <= opts.tolerance || newton == opts.max_newton {
            return Ok(Solution {
                c,
                newton_iterations: newton,
                cg_iterations: cg,
                residual: res,
                converged: res <= opts.tolerance,
                setup_seconds,
                precondition_seconds,
            });
        }
        newton += 1;
        for k in 0..n {
            let (_, du) = p.uptake.rate(c[k]);
            uptake_diag[k] = sys.volume[k] * p.capacity[k] * du;
        }
        if let Some(mg) = mg.as_mut() {
            mg.set_uptake(&uptake_diag);
        }
        let precondition = |r: &[f64], z: &mut [f64], mg: &mut Option<Multigrid>, secs: &mut f64| {
            let t = std::time::Instant::now();
            match mg {
                Some(mg) => mg.precondition(r, z),
                None => (0..n).for_each(|k| z[k] = r[k] / diag[k]),
            }
            *secs += t.elapsed().as_secs_f64();
        };
        // CG for J·x = f, from x = 0
        x.iter_mut().for_each(|v| *v = 0.0);
        r.copy_from_slice(&f);
        precondition(&r, &mut z, &mut mg, &mut precondition_seconds);
        d.copy_from_slice(&z);
        let mut rz = dot(&r, &z);
        let stop = 1e-6 * dot(&r, &r).sqrt();
        for _ in 0..opts.max_cg {
            if dot(&r, &r).sqrt() <= stop {
                break;
            }
            cg += 1;
            sys.apply(&d, &uptake_diag, &mut q);
            let alpha = rz / dot(&d, &q);
            for k in 0..n {
                x[k] += alpha * d[k];
                r[k] -= alpha * q[k];
            }
            precondition(&r, &mut z, &mut mg, &mut precondition_seconds);
            let rz_new = dot(&r, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            for k in 0..n {
                d[k] = z[k] + beta * d[k];
            }
        }
        for k in 0..n {
            if sys.free(k) {
                c[k] = (c[k] + x[k]).max(0.0);
            }
        }
    }
}

impl Solution {
    /// Σ V_k q_k f(c_k): the nutrient taken up per unit time over the free nodes.
    pub fn total_uptake(&self, p: &Problem<'_>) -> f64 {
        (0..self.c.len())
            .filter(|&k| p.fixed[k].is_none())
            .map(|k| p.grid.volume(k) * p.capacity[k] * p.uptake.rate(self.c[k]).0)
            .sum()
    }

    /// The diffusive flux from the reservoir nodes into the free ones per unit time; equal to
    /// [`Solution::total_uptake`] at the discrete solution (the finite-volume balance summed over the free nodes).
    pub fn reservoir_flux(&self, p: &Problem<'_>) -> f64 {
        p.grid
            .links()
            .into_iter()
            .map(|(a, b, w)| match (p.fixed[a], p.fixed[b]) {
                (Some(_), None) => p.diffusion * w * (self.c[a] - self.c[b]),
                (None, Some(_)) => p.diffusion * w * (self.c[b] - self.c[a]),
                _ => 0.0,
            })
            .sum()
    }
}
