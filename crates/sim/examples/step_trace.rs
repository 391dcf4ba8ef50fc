//! Per-step trace of the implicit solver (development aid): grow to N0 quietly, then print one
//! line per step up to N1 — dt, step scale, and what each counter of the solver did in that step.
//! Also prints, at N0 and at N1, the touching pairs' mean and largest overlap in d0 and their
//! number per cell (what sets how far a step can move cells before contacts open or close); the
//! neighbour list it rebuilds at N0 reorders the cells, so the trace after it differs in its last
//! bits from one without that rebuild.
//! Usage: cargo run --release -p colony-sim --example step_trace -- ASPECT N0 N1 [SEED [STIFFNESS_RATIO]]
use colony_sim::contact::{hertz_contact, RodGeom};
use colony_sim::initial::initial_state;
use colony_sim::{Params, Simulation};

fn main() {
    rayon::scope(|_| run())
}

fn run() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |k: usize, d: f64| a.get(k).map(|s| s.parse().unwrap()).unwrap_or(d);
    let (aspect, n0, n1, seed) = (arg(1, 1.0), arg(2, 500.0) as usize, arg(3, 520.0) as usize, arg(4, 1.0) as u64);
    let stiffness_ratio = arg(5, Params::default().stiffness_ratio);
    let p = Params {
        aspect_ratio: aspect,
        max_cells: n1 as u64,
        max_time: 1e9,
        seed,
        stiffness_ratio,
        ..Params::default()
    };
    let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
    while sim.num_cells() < n0 {
        sim.step(1.0).unwrap();
    }
    let keep = [
        "newton_iterations",
        "cg_iterations",
        "retries",
        "predictor_rejected",
        "hot_cells",
        "local_moves",
        "backtracks",
        "held_cells",
        "local_finishes",
        "unconverged",
    ];
    let pick = |s: &Simulation| -> Vec<u64> {
        let d = s.integrator().diagnostics();
        keep.iter().map(|k| d.iter().find(|e| e.0 == *k).unwrap().1).collect()
    };
    eprintln!("at {} rods: {}", sim.num_cells(), overlaps(&mut sim));
    println!("N t dt scale {}", keep.join(" "));
    let t0 = std::time::Instant::now();
    let (s0, n_start) = (sim.stats.steps, sim.num_cells());
    let mut last_n = sim.num_cells();
    while sim.num_cells() < n1 {
        let before = pick(&sim);
        let scale = sim.state.step_scale;
        let n = sim.num_cells();
        let pop: f64 = std::env::var("POP").map(|s| s.parse().unwrap()).unwrap_or(0.0);
        let mut dt = 0.0;
        if pop > 0.0 && sim.num_cells() != last_n {
            let bound = sim.params.implicit_growth_per_step * sim.params.diameter() / 1.5;
            dt += sim.step(pop * scale * bound).unwrap();
            sim.state.step_scale = scale;
        }
        last_n = sim.num_cells();
        dt += sim.step(1.0).unwrap();
        let after = pick(&sim);
        let d: Vec<String> = before.iter().zip(&after).map(|(b, a)| (a - b).to_string()).collect();
        println!("{n} {:.5} {dt:.3e} {scale:.3e} {}", sim.state.time, d.join(" "));
    }
    eprintln!("at {} rods: {}", sim.num_cells(), overlaps(&mut sim));
    eprintln!(
        "{} -> {} rods: {} steps, {:.2} s",
        n_start,
        sim.num_cells(),
        sim.stats.steps - s0,
        t0.elapsed().as_secs_f64()
    );
}

/// The touching pairs' mean and largest overlap (in d0) and their number per cell, over the
/// neighbour list rebuilt at the current state.
fn overlaps(sim: &mut Simulation) -> String {
    sim.rebuild_neighbors();
    let law = sim.law();
    let c = &sim.state.colony;
    let geom = |i: usize| RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], law.d0);
    let (mut n, mut sum, mut max) = (0usize, 0.0, 0.0f64);
    for &[i, j] in &sim.neighbor_list().pairs {
        let h = hertz_contact(&geom(i as usize), &geom(j as usize), law.f0_sqrt_d0, law.d0).overlap;
        if h > 0.0 {
            (n, sum, max) = (n + 1, sum + h, max.max(h));
        }
    }
    let mean = if n > 0 { sum / n as f64 } else { 0.0 };
    format!(
        "mean overlap {:.2e} d0, largest {:.2e} d0, {:.2} contacts per cell",
        mean / law.d0,
        max / law.d0,
        2.0 * n as f64 / c.len() as f64
    )
}
