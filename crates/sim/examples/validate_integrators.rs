//! Explicit vs implicit on the same colonies: prints the docs/VALIDATION.md table.
//!
//! Usage: cargo run --release -p colony-sim --example validate_integrators -- N SEEDS ASPECT... [--gps G]
//! Each (aspect, seed) colony is grown from one rod to N cells with both integrators
//! (same parameters otherwise); the statistics are mean ± standard error over seeds.
use colony_sim::initial::initial_state;
use colony_sim::params::IntegratorKind;
use colony_sim::{Params, Simulation};

/// Statistics of one grown colony.
fn stats(sim: &mut Simulation) -> [f64; 5] {
    let d0 = sim.params.diameter();
    let f = sim.refresh().expect("state is valid").clone();
    let c = &sim.state.colony;
    let n = c.len() as f64;
    let (mx, my) = (c.x.iter().sum::<f64>() / n, c.y.iter().sum::<f64>() / n);
    // radius of gyration of the centres (a size measure; area ∝ Rg²)
    let rg = (c.x.iter().zip(&c.y).map(|(x, y)| (x - mx).powi(2) + (y - my).powi(2)).sum::<f64>() / n).sqrt();
    // global nematic order S = |⟨exp(2iθ)⟩|
    let (cs, sn) = c.theta.iter().fold((0.0, 0.0), |(a, b), t| (a + (2.0 * t).cos(), b + (2.0 * t).sin()));
    let s = (cs * cs + sn * sn).sqrt() / n;
    // local order: ⟨cos 2(θ_i − θ_j)⟩ over cells within 0.5 l0 (centres)
    let (mut acc, mut cnt) = (0.0f64, 0.0f64);
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            if (c.x[i] - c.x[j]).powi(2) + (c.y[i] - c.y[j]).powi(2) < 0.25 {
                acc += (2.0 * (c.theta[i] - c.theta[j])).cos();
                cnt += 1.0;
            }
        }
    }
    [rg, f.max_overlap / d0, mean_overlap(sim) / d0, s, acc / cnt.max(1.0)]
}

/// Mean overlap over touching pairs (from the forces: h = (F/(F0√d0))^{2/3}).
fn mean_overlap(sim: &mut Simulation) -> f64 {
    let law = sim.law();
    let c = sim.state.colony.clone();
    let mut h = Vec::new();
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            let a = colony_sim::contact::RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], law.d0);
            let b = colony_sim::contact::RodGeom::new(c.x[j], c.y[j], c.theta[j], c.length[j], law.d0);
            let ct = colony_sim::contact::hertz_contact(&a, &b, law.f0_sqrt_d0, law.d0);
            if ct.overlap > 0.0 {
                h.push(ct.overlap);
            }
        }
    }
    h.iter().sum::<f64>() / (h.len().max(1) as f64)
}

fn grow(p: &Params) -> (Simulation, f64) {
    let mut sim = Simulation::new(p.clone(), initial_state(p).unwrap());
    let t0 = std::time::Instant::now();
    while sim.num_cells() < p.max_cells as usize {
        sim.step(1.0).expect("no numerical failure");
    }
    (sim, t0.elapsed().as_secs_f64())
}

fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 { v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
    (m, (var / n).sqrt())
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: u64 = a[1].parse().unwrap();
    let seeds: u64 = a[2].parse().unwrap();
    let gps = a.iter().position(|s| s == "--gps").map(|k| a[k + 1].parse().unwrap()).unwrap_or(0.1);
    let aspects: Vec<f64> = a[3..].iter().take_while(|s| *s != "--gps").map(|s| s.parse().unwrap()).collect();
    let names = ["R_g (l0)", "max h/d0", "mean h/d0", "S (global)", "⟨cos 2Δθ⟩ (r < l0/2)"];
    println!("| aspect | statistic | explicit | implicit (growth/step {gps} d0) | difference / SE |");
    println!("|---|---|---|---|---|");
    for &asp in &aspects {
        let (mut ex, mut im, mut wall) = (Vec::new(), Vec::new(), [0.0, 0.0]);
        for seed in 1..=seeds {
            let base = Params { aspect_ratio: asp, seed, max_cells: n, max_time: 1e9, implicit_growth_per_step: gps, ..Params::default() };
            for (k, kind) in [IntegratorKind::Explicit, IntegratorKind::Implicit].into_iter().enumerate() {
                let (mut sim, w) = grow(&Params { integrator: kind, ..base.clone() });
                wall[k] += w;
                let s = stats(&mut sim);
                if k == 0 { ex.push(s) } else { im.push(s) }
            }
        }
        for (q, name) in names.iter().enumerate() {
            let (me, se) = mean_se(&ex.iter().map(|s| s[q]).collect::<Vec<_>>());
            let (mi, si) = mean_se(&im.iter().map(|s| s[q]).collect::<Vec<_>>());
            let comb = (se * se + si * si).sqrt();
            println!("| {asp} | {name} | {me:.4} ± {se:.4} | {mi:.4} ± {si:.4} | {:.2} |", (mi - me) / comb.max(1e-300));
        }
        println!("| {asp} | wall time, all seeds (s) | {:.1} | {:.1} | |", wall[0], wall[1]);
    }
}
