//! Benchmark aid: the explicit integrator's cost per unit of simulated time at several colony sizes, and
//! from it the wall time of a whole explicit growth (docs/BENCHMARKS.md, "Explicit 1 → 25,000 rods from
//! measured rates").
//! Usage: explicit_rate N1,N2,... WARM STEPS [CHECK]   (e.g. `explicit_rate 256,512,1024,2048,4096,5000,8192,16384,25000 2000 10000`)
//!
//! One colony (aspect ratio 10, the defaults) is grown with the implicit integrator through the sizes,
//! its state cached in /tmp at each. From each state the explicit integrator runs WARM steps (untimed:
//! the contacts relax to the explicit law, a few thousand of its steps being far longer than that
//! relaxation) and then STEPS timed ones, giving wall per step and the mean step Δt, so the wall per
//! unit of simulated time W(N) = wall / (STEPS·Δt). The whole growth then costs ∫ W dt over the
//! implicit run's N(t), integrated between the sizes with log W linear in t. Explicit and implicit
//! colonies grow on the same clock (the time to reach N agrees within 0.1 SE, docs/VALIDATION.md).
//! With CHECK = k the explicit integrator then grows the colony in full from N1 to the k-th size (0-based),
//! timed, to test the estimate against a real run in the same process.
#[path = "common/state_cache.rs"]
mod state_cache;

use colony_sim::params::IntegratorKind;
use colony_sim::{Params, Simulation};
use state_cache::cached_states;

fn main() {
    // on a worker of the pool, as `colony run` runs
    rayon::scope(|_| run())
}

fn run() {
    let a: Vec<String> = std::env::args().collect();
    let sizes: Vec<usize> = a[1].split(',').map(|s| s.parse().unwrap()).collect();
    let warm: u64 = a[2].parse().unwrap();
    let steps: u64 = a[3].parse().unwrap();
    let base = Params { aspect_ratio: 10.0, max_cells: 1 << 40, max_time: 1e9, ..Params::default() };
    let implicit = Params { integrator: IntegratorKind::Implicit, ..base.clone() };
    let explicit = Params { integrator: IntegratorKind::Explicit, ..base };
    let states = cached_states(&implicit, &sizes);
    let first = states[0].clone();
    println!("N,t_state,wall_per_step_s,mean_dt,wall_per_unit_time_s,wall_per_rod_per_step_ns");
    let mut rows = Vec::new();
    for s in states {
        let (n, t) = (s.colony.len(), s.time);
        let mut sim = Simulation::new(explicit.clone(), s);
        for _ in 0..warm {
            sim.step(1.0).unwrap();
        }
        let (t0, clock) = (sim.state.time, std::time::Instant::now());
        for _ in 0..steps {
            sim.step(1.0).unwrap();
        }
        let wall = clock.elapsed().as_secs_f64();
        let dt = (sim.state.time - t0) / steps as f64;
        let w = wall / (steps as f64 * dt);
        println!("{n},{t:.4},{:.3e},{dt:.3e},{w:.1},{:.1}", wall / steps as f64, wall / steps as f64 / n as f64 * 1e9);
        rows.push((n, t, w));
    }
    let mut total = 0.0;
    for p in rows.windows(2) {
        let ((n1, t1, w1), (n2, t2, w2)) = (p[0], p[1]);
        let seg = integral(t1, w1, t2, w2);
        total += seg;
        println!("segment {n1} -> {n2}: {seg:.0} s, cumulative {total:.0} s");
    }
    // the method's check: grow explicitly, in full, from the first size to the CHECK-th, against the integral
    if let Some(k) = a.get(4).map(|s| s.parse::<usize>().unwrap()) {
        let mut sim = Simulation::new(explicit.clone(), first);
        let clock = std::time::Instant::now();
        let s0 = sim.state.step;
        while sim.num_cells() < sizes[k] {
            sim.step(1.0).unwrap();
        }
        let wall = clock.elapsed().as_secs_f64();
        let est: f64 = rows[..=k].windows(2).map(|p| integral(p[0].1, p[0].2, p[1].1, p[1].2)).sum();
        println!("check: explicit growth {} -> {} rods in full: {wall:.1} s, {} steps, t {:.4}; the integral gives {est:.1} s", rows[0].0, sim.num_cells(), sim.state.step - s0, sim.state.time);
    }
}

/// ∫ W dt from t1 to t2 with log W linear in t: (t2 − t1)(W2 − W1)/ln(W2/W1).
fn integral(t1: f64, w1: f64, t2: f64, w2: f64) -> f64 {
    if (w2 / w1 - 1.0).abs() < 1e-9 {
        (t2 - t1) * w1
    } else {
        (t2 - t1) * (w2 - w1) / (w2 / w1).ln()
    }
}
