//! Development aid: grow to N1 once (state cached in /tmp), then continue to N2 and print counters.
//! Usage: implicit_from_state N1 N2 [gps]
#[path = "common/state_cache.rs"]
mod state_cache;

use colony_sim::params::IntegratorKind;
use colony_sim::{Params, Simulation};
use state_cache::cached_states;

fn main() {
    // on a worker of the pool, as `colony run` runs (parallel loops too small to split then run inline)
    rayon::scope(|_| run())
}

fn run() {
    let a: Vec<String> = std::env::args().collect();
    let n1: usize = a[1].parse().unwrap();
    let n2: usize = a[2].parse().unwrap();
    let gps: f64 = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(Params::default().implicit_growth_per_step);
    let base = Params {
        integrator: IntegratorKind::Implicit,
        aspect_ratio: 10.0,
        max_cells: 1 << 40,
        max_time: 1e9,
        ..Params::default()
    };
    let state = cached_states(&base, &[n1]).remove(0);
    let p = Params {
        implicit_growth_per_step: gps,
        skin: std::env::var("SKIN").ok().map(|s| s.parse().unwrap()).unwrap_or(base.skin),
        implicit_tolerance: std::env::var("TOL").ok().map(|s| s.parse().unwrap()).unwrap_or(base.implicit_tolerance),
        implicit_max_iterations: std::env::var("MAXIT")
            .ok()
            .map(|s| s.parse().unwrap())
            .unwrap_or(base.implicit_max_iterations),
        contact_blend_angle: std::env::var("BLEND").ok().map(|s| s.parse().unwrap()),
        ..base
    };
    let mut sim = Simulation::new(p.clone(), state);
    let t0 = std::time::Instant::now();
    let (s0, tt0) = (sim.state.step, sim.state.time);
    while sim.num_cells() < n2 {
        sim.step(1.0).unwrap();
    }
    let f = sim.refresh().unwrap().clone();
    println!(
        "N {} -> {} simtime {:.4} steps {} wall {:.2}s max_h/d0 {:.4} sim_rebuilds {} {:?}",
        n1,
        sim.num_cells(),
        sim.state.time - tt0,
        sim.state.step - s0,
        t0.elapsed().as_secs_f64(),
        f.max_overlap / p.diameter(),
        sim.stats.rebuilds,
        sim.integrator().diagnostics()
    );
}
