//! Forward Euler with an adaptive step — the reference integrator.
//!
//! dr_i/dt = F_i/(ζ l_i),  dθ_i/dt = 12 τ_i/(ζ l_i³), and x_{n+1} = x_n + Δt·ẋ_n.
//!
//! The step is the smallest of
//! - `dt_limit` (the next frame time) and `dt_max`;
//! - the stability bound `stability_factor · 2/λ_max`, where λ_max is bounded
//!   (Gershgorin) by max_i Σ_j k_ij (μ_i + μ_j), k_ij = (3/2) F0 √d0 √h_ij the
//!   Hertz contact stiffness and μ = 4/(ζ l) the largest mobility of a point of
//!   a rod (1/(ζl) from translation plus 12/(ζl³)·(l/2)² from rotation);
//! - the displacement bound: no backbone point moves more than
//!   `max_displacement · d0` (this also keeps a new contact, whose stiffness
//!   starts at 0 because k ∝ √h, from being overshot in one step).

use super::step::{Integrator, StepContext};
use crate::parallel::MIN_CHUNK;
use rayon::prelude::*;

/// Forward Euler with the step bounds above.
#[derive(Clone, Copy, Debug, Default)]
pub struct ExplicitEuler;

impl Integrator for ExplicitEuler {
    fn name(&self) -> &'static str {
        "explicit"
    }

    fn step(&mut self, ctx: StepContext<'_>, dt_limit: f64) -> f64 {
        let c = ctx.colony;
        let f = &*ctx.forces;
        let d0 = ctx.law.d0;
        let n = c.len();
        // velocities (ζ = 1)
        c.vx.par_iter_mut()
            .zip(c.vy.par_iter_mut())
            .zip(c.omega.par_iter_mut())
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(i, ((vx, vy), om))| {
                let l = c.length[i];
                *vx = f.fx[i] / l;
                *vy = f.fy[i] / l;
                *om = 12.0 * f.torque[i] / (l * l * l);
            });
        let max_rate = f.relax_rate.par_iter().with_min_len(MIN_CHUNK).cloned().reduce(|| 0.0, f64::max);
        let max_speed = (0..n)
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|i| {
                let b = 0.5 * (c.length[i] - d0).max(0.0);
                (c.vx[i] * c.vx[i] + c.vy[i] * c.vy[i]).sqrt() + c.omega[i].abs() * b
            })
            .reduce(|| 0.0, f64::max);
        let p = ctx.params;
        let mut dt = dt_limit.min(p.dt_max);
        if max_rate > 0.0 {
            dt = dt.min(p.stability_factor * 2.0 / max_rate);
        }
        if max_speed > 0.0 {
            dt = dt.min(p.max_displacement * d0 / max_speed);
        }
        let (vx, vy, om) = (&c.vx, &c.vy, &c.omega);
        c.x.par_iter_mut()
            .zip(c.y.par_iter_mut())
            .zip(c.theta.par_iter_mut())
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(i, ((x, y), t))| {
                *x += vx[i] * dt;
                *y += vy[i] * dt;
                *t += om[i] * dt;
            });
        dt
    }
}
