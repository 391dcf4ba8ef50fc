//! Division (growth is [`crate::growth`]'s).
//!
//! Division: a cell with l_i ≥ L_s, its strain's division length (l0 without a strain
//! table), is replaced by two daughters of length l_i/2 (= L_s/2 up to the overshoot g_i·Δt
//! of the last step; halving l_i rather than setting L_s/2 conserves total length exactly)
//! centred at r_i ∓ (l_i/4)·e_i, each with its orientation perturbed by a uniform angle in
//! [−η, η]. Daughters inherit the parent's strain, or switch with the probabilities of the
//! mutation matrix ([`crate::mutation`]), and grow at their own strain's rate. Cells divide in
//! increasing id order, so daughter ids are deterministic.

use crate::colony::{LineageRecord, State};
use crate::growth::strain_growth_rate;
use crate::mutation::daughter_strain;
use crate::params::Params;
use crate::rng::{uniform, Purpose};

/// The division length l0 (the unit of length; the division length of the wild type).
pub const L0: f64 = 1.0;

/// Orientation perturbation of a newborn cell: η·(2U − 1).
pub fn newborn_angle_kick(seed: u64, id: u64, noise: f64) -> f64 {
    noise * (2.0 * uniform(seed, id, Purpose::DivisionAngle, 0) - 1.0)
}

/// Divide every cell with l ≥ its strain's division length. Returns the indices of the cells
/// that divided (each now holds its first daughter; the second daughters are appended), in id
/// order.
pub fn divide_ready(state: &mut State, params: &Params) -> Vec<usize> {
    let traits = params.traits();
    let c = &state.colony;
    let mut ready: Vec<usize> =
        (0..c.len()).filter(|&i| c.length[i] >= traits.division_length[c.strain[i] as usize]).collect();
    if ready.is_empty() {
        return ready;
    }
    ready.sort_unstable_by_key(|&i| c.id[i]);
    let time = state.time;
    for &i in &ready {
        let c = &mut state.colony;
        let parent = c.id[i];
        let (x, y, th, l) = (c.x[i], c.y[i], c.theta[i], c.length[i]);
        let (vx, vy, om, g_parent) = (c.vx[i], c.vy[i], c.omega[i], c.growth_rate[i]);
        let mother_strain = c.strain[i];
        let (s, co) = th.sin_cos();
        let generation = state.lineage.get(parent).generation + 1;
        state.lineage.records[parent as usize].division_time = Some(time);
        for (k, sign) in [(0u8, -1.0), (1u8, 1.0)] {
            let id = state.lineage.next_id();
            let strain = daughter_strain(params.seed, id, mother_strain, &params.mutation);
            let g = strain_growth_rate(params.seed, id, traits.growth_factor[strain as usize]);
            let theta = th + newborn_angle_kick(params.seed, id, params.division_noise);
            let (dx, dy) = (sign * 0.25 * l * co, sign * 0.25 * l * s);
            state.lineage.push(LineageRecord {
                id,
                parent: Some(parent),
                birth_time: time,
                division_time: None,
                generation,
                growth_rate: g,
                strain,
                removal: None,
            });
            let c = &mut state.colony;
            // each daughter keeps the velocity the parent's material had at its centre:
            // rigid motion v + ω × r plus the growth stretch, (dl/dt)/4 outwards along the axis
            // (only a predictor for the implicit integrator; the explicit one recomputes velocities)
            let (dvx, dvy) = (vx - om * dy + sign * 0.25 * g_parent * co, vy + om * dx + sign * 0.25 * g_parent * s);
            if k == 0 {
                c.vx[i] = dvx;
                c.vy[i] = dvy;
                c.x[i] = x + dx;
                c.y[i] = y + dy;
                c.theta[i] = theta;
                c.length[i] = 0.5 * l;
                c.growth_rate[i] = g;
                c.id[i] = id;
                c.strain[i] = strain;
                // born awake (`crate::active_set`)
                c.sleep[i] = Default::default();
            } else {
                c.push_of_strain(x + dx, y + dy, theta, 0.5 * l, g, id, strain);
                let j = c.len() - 1;
                c.vx[j] = dvx;
                c.vy[j] = dvy;
                c.omega[j] = om;
            }
        }
    }
    ready
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colony::State;

    fn founder_state(n: usize) -> State {
        let mut s = State::default();
        for i in 0..n as u64 {
            s.lineage.push(LineageRecord {
                id: i,
                parent: None,
                birth_time: 0.0,
                division_time: None,
                generation: 0,
                growth_rate: 1.0,
                strain: 0,
                removal: None,
            });
            s.colony.push(i as f64 * 3.0, 0.0, 0.2 * i as f64, 0.5 + 0.2 * i as f64, 1.0, i);
        }
        s
    }

    #[test]
    fn division_conserves_length_and_places_daughters_on_the_axis() {
        let mut s = founder_state(4);
        s.colony.length[2] = 1.003;
        s.colony.length[3] = 1.1;
        let before = s.colony.total_length();
        let p = Params { division_noise: 0.0, ..Params::default() };
        assert_eq!(divide_ready(&mut s, &p).len(), 2);
        assert_eq!(s.colony.len(), 6);
        assert!((s.colony.total_length() - before).abs() < 1e-15);
        // daughters of cell 2 (ids 4, 5): at ±l/4 along θ = 0.4, halves of 1.003
        let i4 = s.colony.id.iter().position(|&id| id == 4).unwrap();
        let i5 = s.colony.id.iter().position(|&id| id == 5).unwrap();
        let sep = ((s.colony.x[i5] - s.colony.x[i4]).powi(2) + (s.colony.y[i5] - s.colony.y[i4]).powi(2)).sqrt();
        assert!((sep - 1.003 / 2.0).abs() < 1e-12);
        assert!(((s.colony.y[i5] - s.colony.y[i4]).atan2(s.colony.x[i5] - s.colony.x[i4]) - 0.4).abs() < 1e-12);
        assert_eq!(s.colony.length[i4], 0.5015);
        // lineage: parents closed, daughters point at them, generation + 1
        assert_eq!(s.lineage.get(2).division_time, Some(0.0));
        assert_eq!(s.lineage.get(4).parent, Some(2));
        assert_eq!(s.lineage.get(6).parent, Some(3));
        assert_eq!(s.lineage.get(7).generation, 1);
    }

    #[test]
    fn angle_kicks_are_bounded_by_the_noise() {
        let k: Vec<f64> = (0..10_000).map(|id| newborn_angle_kick(1, id, 0.05)).collect();
        assert!(k.iter().all(|v| v.abs() <= 0.05));
        assert!(k.iter().any(|v| *v > 0.045) && k.iter().any(|v| *v < -0.045));
    }
}

#[cfg(test)]
mod growth_law_tests {
    use super::*;
    use crate::colony::State;
    use crate::growth::grow;

    /// Root of the Euler–Lotka equation 2·E[exp(−λT)] = 1 for lifetimes T = (l0/2)/g,
    /// g ~ U[1/2, 3/2]: ∫_{1/2}^{3/2} exp(−λ/(2g)) dg = 1/2 (Simpson, bisection).
    fn euler_lotka_rate() -> f64 {
        let f = |lam: f64| {
            let n = 2000;
            let h = 1.0 / n as f64;
            let g = |k: usize| (-lam / (2.0 * (0.5 + k as f64 * h))).exp();
            let s: f64 = (0..=n)
                .map(|k| {
                    g(k) * if k == 0 || k == n {
                        1.0
                    } else if k % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    }
                })
                .sum();
            s * h / 3.0 - 0.5
        };
        let (mut a, mut b) = (0.1, 5.0);
        for _ in 0..100 {
            let m = 0.5 * (a + b);
            if f(m) > 0.0 {
                a = m
            } else {
                b = m
            }
        }
        0.5 * (a + b)
    }

    #[test]
    fn population_grows_at_the_euler_lotka_rate() {
        let lam = euler_lotka_rate();
        // Jensen: E[e^{−λT}] ≥ e^{−λE[T]} with E[T] = (1/2)·ln 3, so λ ≥ ln 2/E[T];
        // and λ < ln 2/T_min with T_min = 1/3 (every cell at the fastest rate)
        assert!(lam >= 2.0f64.ln() / (0.5 * 3.0f64.ln()) && lam < 2.0f64.ln() * 3.0, "{lam}");
        // Growth and division alone (mechanics does not enter N(t) in this model).
        let p = Params::default();
        let mut s = crate::initial::state_from_rods(
            &[crate::initial::InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.5 }],
            21,
        );
        let p = Params { seed: 21, ..p };
        let dt = 1e-3;
        let mut samples = Vec::new();
        let mut s_state: &mut State = &mut s;
        while s_state.colony.len() < 200_000 {
            grow(&mut s_state.colony, dt);
            s_state.time += dt;
            divide_ready(s_state, &p);
            let n = s_state.colony.len();
            if n > 2_000 {
                samples.push((s_state.time, (n as f64).ln()));
            }
        }
        // least-squares slope of ln N versus t once the age distribution has relaxed
        let m = samples.len() as f64;
        let (st, sy) = samples.iter().fold((0.0, 0.0), |a, s| (a.0 + s.0, a.1 + s.1));
        let (tb, yb) = (st / m, sy / m);
        let (sxy, sxx) =
            samples.iter().fold((0.0, 0.0), |a, s| (a.0 + (s.0 - tb) * (s.1 - yb), a.1 + (s.0 - tb).powi(2)));
        let slope = sxy / sxx;
        // finite-size noise at N ≥ 2000 is ≈ 1/√N per generation: 2 % is several sigma
        assert!((slope - lam).abs() < 0.02 * lam, "measured {slope}, Euler–Lotka {lam}");
        s_state = &mut s;
        assert!(s_state.lineage.records.len() >= 2 * 200_000 - 1);
    }
}
