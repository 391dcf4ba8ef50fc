//! The nutrient stage's cost on a grown colony (docs/BENCHMARKS.md, "The nutrient stage at 25,000
//! rods"): the last frame of a trajectory (e.g. a 25,000-rod colony grown without the nutrient) is
//! restarted with `[nutrient]`, `warm` steps let the field and the growth factors settle, then the
//! next `steps` steps are timed: the stage split into layout (reservoir, grid), deposit, solve (of
//! which operator/multigrid set-up and preconditioner) and sampling, against the rest of the step;
//! with the solver's Newton and CG iterations per solve.
//!
//!   cargo run --release -p colony-sim --example nutrient_cost -- TRAJECTORY.gsd [key=value ...]
//!
//! keys: warm (default 20), steps (default 40), solve_every (default 1), spacing, tolerance,
//! aspect_ratio (default 10), threads (rayon; default: rayon's).

use colony_sim::initial::{state_from_rods, InitialRod};
use colony_sim::nutrient::config::Nutrient;
use colony_sim::nutrient::stage::{solve_field, StageTimes};
use colony_sim::params::{IntegratorKind, Params};
use colony_sim::Simulation;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().expect("a trajectory.gsd");
    let (mut warm, mut steps) = (20usize, 40usize);
    let mut n = Nutrient::default();
    let mut p = Params { aspect_ratio: 10.0, integrator: IntegratorKind::Implicit, max_time: 1e4, ..Params::default() };
    for kv in &args[1..] {
        let (k, v) = kv.split_once('=').expect("key=value");
        let x = || v.parse::<f64>().expect("a number");
        match k {
            "warm" => warm = x() as usize,
            "steps" => steps = x() as usize,
            "solve_every" => n.solve_every = x() as u64,
            "spacing" => n.spacing = x(),
            "tolerance" => n.tolerance = x(),
            "aspect_ratio" => p.aspect_ratio = x(),
            "threads" => {
                rayon::ThreadPoolBuilder::new().num_threads(x() as usize).build_global().unwrap();
            }
            _ => panic!("unknown key {k}"),
        }
    }
    let reader = colony_format::trajectory::TrajectoryReader::open(std::path::Path::new(path)).unwrap();
    let f = reader.read(reader.frame_count() - 1).unwrap();
    let rods: Vec<InitialRod> =
        (0..f.x.len()).map(|i| InitialRod { x: f.x[i], y: f.y[i], theta: f.theta[i], length: f.length[i] }).collect();
    p.nutrient = Some(n.clone());
    p.max_cells = 10 * rods.len() as u64;
    p.validate().unwrap();
    let mut sim = Simulation::new(p, state_from_rods(&rods, 1));
    println!("# {} rods from {path}, solve_every {}, spacing {}", rods.len(), n.solve_every, n.spacing);
    let wall = Instant::now();
    for _ in 0..warm {
        sim.step(f64::INFINITY).unwrap();
    }
    println!("# warm-up: {warm} steps in {:.1} s", wall.elapsed().as_secs_f64());
    let (parts0, nut0) = (sim.stats.nutrient_parts.clone(), sim.stats.nutrient_seconds);
    let t0 = Instant::now();
    let time0 = sim.state.time;
    for _ in 0..steps {
        sim.step(f64::INFINITY).unwrap();
    }
    let total = t0.elapsed().as_secs_f64();
    let d = |a: f64, b: f64| (a - b) / steps as f64;
    let (q, q0) = (&sim.stats.nutrient_parts, &parts0);
    let nut = sim.stats.nutrient_seconds - nut0;
    // the same solve cold (from c∞ everywhere, as at a run's first step), for the warm start's worth
    let mut cold = sim.state.clone();
    cold.nutrient = None;
    let mut ct = StageTimes::default();
    solve_field(&mut cold, &n, sim.params.diameter(), None, &mut ct).unwrap();
    println!("# cold solve: {:.4} s, Newton {} CG {}", ct.solve, ct.newton_iterations, ct.cg_iterations);
    let fld = sim.state.nutrient.as_ref().unwrap();
    println!(
        "# {steps} steps, dt mean {:.2e}, N {} -> grid {}x{}",
        (sim.state.time - time0) / steps as f64,
        sim.num_cells(),
        fld.nx,
        fld.ny
    );
    println!(
        "# per step: total {:.4} s, nutrient stage {:.4} s, rest {:.4} s",
        total / steps as f64,
        nut / steps as f64,
        (total - nut) / steps as f64
    );
    println!(
        "# nutrient per step: layout {:.4} deposit {:.4} solve {:.4} (setup {:.4}, preconditioner {:.4}) sample {:.4}",
        d(q.layout, q0.layout),
        d(q.deposit, q0.deposit),
        d(q.solve, q0.solve),
        d(q.solve_setup, q0.solve_setup),
        d(q.solve_precondition, q0.solve_precondition),
        d(q.sample, q0.sample)
    );
    let solves = (q.solves - q0.solves).max(1) as f64;
    println!(
        "# solves {} resamples {}, per solve: Newton {:.2} CG {:.1}",
        q.solves - q0.solves,
        q.resamples - q0.resamples,
        (q.newton_iterations - q0.newton_iterations) as f64 / solves,
        (q.cg_iterations - q0.cg_iterations) as f64 / solves
    );
}
