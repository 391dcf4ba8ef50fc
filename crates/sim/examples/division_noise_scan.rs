//! Why the default division noise: grow colonies to N rods for several η and seeds and
//! measure the colony's shape anisotropy (√(λ_max/λ_min) of the gyration tensor of the
//! rod centres; a line of rods → ∞, a round colony → 1) and the global nematic order S.
//! Usage: cargo run --release -p colony-sim --example division_noise_scan -- [N] [seeds] [η...]
use colony_sim::initial::initial_state;
use colony_sim::{Params, Simulation};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(100);
    let seeds: u64 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(3);
    let etas: Vec<f64> =
        if a.len() > 3 { a[3..].iter().map(|s| s.parse().unwrap()).collect() } else { vec![0.0, 0.001, 0.01, 0.1] };
    println!("eta      seed  N     t       anisotropy   S");
    for &eta in &etas {
        for seed in 1..=seeds {
            let p = Params { division_noise: eta, seed, max_cells: n as u64, max_time: 12.0, ..Params::default() };
            let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
            sim.advance_to(p.max_time, n).unwrap();
            let c = &sim.state.colony;
            let m = c.len() as f64;
            let (mx, my) = (c.x.iter().sum::<f64>() / m, c.y.iter().sum::<f64>() / m);
            let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
            for i in 0..c.len() {
                let (dx, dy) = (c.x[i] - mx, c.y[i] - my);
                sxx += dx * dx;
                syy += dy * dy;
                sxy += dx * dy;
            }
            let (sxx, syy, sxy) = (sxx / m, syy / m, sxy / m);
            let tr = sxx + syy;
            let disc = ((sxx - syy).powi(2) + 4.0 * sxy * sxy).sqrt();
            let (l1, l2) = (0.5 * (tr + disc), 0.5 * (tr - disc));
            let aniso = if l2 > 1e-12 * l1 { (l1 / l2).sqrt() } else { f64::INFINITY };
            let (c2, s2) = c.theta.iter().fold((0.0, 0.0), |acc, t| (acc.0 + (2.0 * t).cos(), acc.1 + (2.0 * t).sin()));
            let s = (c2 * c2 + s2 * s2).sqrt() / m;
            println!("{eta:<8} {seed:<5} {:<5} {:<7.3} {aniso:<12.3} {s:.3}", c.len(), sim.state.time);
        }
    }
}
