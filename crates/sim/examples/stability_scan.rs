//! Scan the explicit step's safety factor: where does forward Euler stop being stable?
//! Usage: cargo run --release -p colony-sim --example stability_scan -- [N] [factors...]
use colony_sim::initial::initial_state;
use colony_sim::{Params, Simulation};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(200);
    let factors: Vec<f64> = if args.len() > 2 {
        args[2..].iter().map(|s| s.parse().unwrap()).collect()
    } else {
        vec![0.25, 0.5, 1.0, 2.0, 4.0]
    };
    println!("factor  steps  t_end  max_h/d0  mean_h/d0  rms_omega  wall_s");
    for f in factors {
        let p = Params { stability_factor: f, max_overlap: 1.0, max_cells: n as u64, ..Params::default() };
        let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
        let t0 = std::time::Instant::now();
        let mut max_h: f64 = 0.0;
        let mut failed = None;
        while sim.num_cells() < n {
            match sim.step(1.0) {
                Ok(_) => {}
                Err(e) => {
                    failed = Some(e.to_string());
                    break;
                }
            }
            if sim.stats.steps.is_multiple_of(1000) {
                max_h = max_h.max(sim.refresh().map(|f| f.max_overlap).unwrap_or(f64::NAN));
            }
        }
        let d0 = p.diameter();
        let c = &sim.state.colony;
        let rms_om = (c.omega.iter().map(|w| w * w).sum::<f64>() / c.len() as f64).sqrt();
        let fr = sim.refresh().map(|f| (f.max_overlap, f.contacts)).unwrap_or((f64::NAN, 0));
        println!(
            "{f:6.2}  {:>8}  {:.4}  {:.4}  {:.4}  {:.3}  {:.1}  {}",
            sim.stats.steps,
            sim.state.time,
            max_h / d0,
            fr.0 / d0,
            rms_om,
            t0.elapsed().as_secs_f64(),
            failed.unwrap_or_default()
        );
    }
}
