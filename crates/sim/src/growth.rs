//! The growth stage: dl_i/dt = g_i, with g_i = f_s·g·(1/2 + U), U ~ U[0, 1) drawn once per
//! newborn cell and f_s its strain's growth factor (docs/MODEL.md, "Strains").
//!
//! [`grow`] is the one place lengths grow: the simulation calls it after the mechanics
//! step, and the implicit integrator, which relaxes the mechanics against the grown
//! lengths, calls it inside its step instead ([`crate::integrator::Integrator::applies_growth`]).

use crate::colony::Colony;
use crate::rng::{uniform, Purpose};

/// Growth rate of a newborn cell: g·(1/2 + U), U ~ U[0,1), g = 1.
pub fn newborn_growth_rate(seed: u64, id: u64) -> f64 {
    0.5 + uniform(seed, id, Purpose::GrowthRate, 0)
}

/// Growth rate of a newborn cell of a strain with growth factor f: f × the same draw, so
/// f = 1 is [`newborn_growth_rate`] bit for bit (1.0 × x = x exactly).
pub fn strain_growth_rate(seed: u64, id: u64, growth_factor: f64) -> f64 {
    growth_factor * newborn_growth_rate(seed, id)
}

/// Advance every length by g_i·f_i·dt, f_i the growth factor in effect (1 without a nutrient
/// field: g·1 = g exactly, so the lengths are those of l += g·dt bit for bit).
pub fn grow(c: &mut Colony, dt: f64) {
    for ((l, g), f) in c.length.iter_mut().zip(&c.growth_rate).zip(&c.growth_factor) {
        *l += g * f * dt;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn growth_rates_are_uniform_on_half_to_three_halves() {
        let n = 50_000;
        let g: Vec<f64> = (0..n).map(|id| newborn_growth_rate(9, id)).collect();
        assert!(g.iter().all(|&v| (0.5..1.5).contains(&v)));
        let mean = g.iter().sum::<f64>() / n as f64;
        assert!((mean - 1.0).abs() < 4.0 * (1.0f64 / 12.0).sqrt() / (n as f64).sqrt());
    }
}
