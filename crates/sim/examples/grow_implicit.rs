//! Grow one colony and print progress and solver counters (development aid).
//! Usage: cargo run --release -p colony-sim --example grow_implicit -- N [explicit|implicit] [aspect] [growth_per_step]
//! (env TOL overrides implicit_tolerance, MAX_OVERLAP the failure check max_overlap)
use colony_sim::initial::initial_state;
use colony_sim::params::IntegratorKind;
use colony_sim::{Params, Simulation};

fn main() {
    // on a worker of the pool, as `colony run` runs (parallel loops too small to split then run inline)
    rayon::scope(|_| run())
}

fn run() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let kind = if a.get(2).map(|s| s.as_str()) == Some("explicit") {
        IntegratorKind::Explicit
    } else {
        IntegratorKind::Implicit
    };
    let aspect: f64 = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(10.0);
    let gps: f64 = a.get(4).map(|s| s.parse().unwrap()).unwrap_or(Params::default().implicit_growth_per_step);
    let p = Params {
        integrator: kind,
        aspect_ratio: aspect,
        implicit_growth_per_step: gps,
        implicit_tolerance: std::env::var("TOL")
            .map(|s| s.parse().unwrap())
            .unwrap_or(Params::default().implicit_tolerance),
        max_cells: n as u64,
        max_time: 1e9,
        max_overlap: std::env::var("MAX_OVERLAP").map(|s| s.parse().unwrap()).unwrap_or(Params::default().max_overlap),
        ..Params::default()
    };
    let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
    let t0 = std::time::Instant::now();
    let mut next = 2;
    while sim.num_cells() < n {
        let before = sim.state.colony.clone();
        if let Err(e) = sim.step(1.0) {
            let c = &sim.state.colony;
            if let colony_sim::SimError::Overlap { a, b, .. } = e {
                for id in [a, b] {
                    let i = c.id.iter().position(|&x| x == id).unwrap();
                    println!("now  id {id}: x {:.5} y {:.5} th {:.5} l {:.5}", c.x[i], c.y[i], c.theta[i], c.length[i]);
                    if let Some(k) = before.id.iter().position(|&x| x == id) {
                        println!(
                            "prev id {id}: x {:.5} y {:.5} th {:.5} l {:.5}",
                            before.x[k], before.y[k], before.theta[k], before.length[k]
                        );
                    }
                }
            }
            panic!("{e}");
        }
        if sim.num_cells() >= next {
            next *= 2;
            let f = sim.refresh().unwrap().clone();
            println!(
                "N {:>6} t {:.3} steps {:>7} wall {:.2}s max_h/d0 {:.4} contacts {} {:?}",
                sim.num_cells(),
                sim.state.time,
                sim.stats.steps,
                t0.elapsed().as_secs_f64(),
                f.max_overlap / p.diameter(),
                f.contacts,
                sim.integrator().diagnostics()
            );
        }
    }
    println!(
        "done N {} t {:.3} steps {} wall {:.2}s",
        sim.num_cells(),
        sim.state.time,
        sim.stats.steps,
        t0.elapsed().as_secs_f64()
    );
}
