//! The growth-layer regime of a nutrient-limited colony (docs/VALIDATION.md, "Nutrient-limited
//! growth"): a colony grown from one rod with `[nutrient]`, its radius against time, and at the end
//! the growth layer's width and the front speed against the reaction–diffusion estimates of
//! docs/MODEL.md; with the time per step of the nutrient stage and of the rest, as medians over the
//! `steps` (default 40) steps after the colony first holds each of the `at` sizes.
//!
//!   cargo run --release -p colony-sim --example nutrient_front -- CELLS [key=value ...]
//!
//! keys: aspect_ratio, seed, and the [nutrient] keys diffusion, c_inf, half_saturation, yield,
//! spacing, margin, solve_every; at=5000,25000 (cost windows), steps=40; patch=R (start from a dense
//! ±1/2-defect patch of radius R instead of one rod).

use colony_sim::initial::{state_from_rods, InitialRod};
use colony_sim::nutrient::config::Nutrient;
use colony_sim::params::Params;
use colony_sim::Simulation;
use std::time::Instant;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

/// Colony radius from the centres' second moment (R² = 2⟨r²⟩ for a uniform disk) about the centroid.
fn radius(sim: &Simulation) -> (f64, [f64; 2]) {
    let c = &sim.state.colony;
    let m = c.len() as f64;
    let (cx, cy) = (c.x.iter().sum::<f64>() / m, c.y.iter().sum::<f64>() / m);
    let r2 = (0..c.len()).map(|i| (c.x[i] - cx).powi(2) + (c.y[i] - cy).powi(2)).sum::<f64>() / m;
    ((2.0 * r2).sqrt(), [cx, cy])
}

fn report(sim: &Simulation, n: &Nutrient, series: &[(f64, f64)], wall: f64) {
    let d0 = sim.params.diameter();
    let area = |l: f64| d0 * (l - d0) + std::f64::consts::PI * d0 * d0 / 4.0;
    let (r, centre) = radius(sim);
    let c = &sim.state.colony;
    let f = sim.state.nutrient.as_ref().unwrap();
    let total_area: f64 = c.length.iter().map(|&l| area(l)).sum();
    let grown_area: f64 = (0..c.len()).map(|i| c.growth_factor[i] * area(c.length[i])).sum();
    let phi = total_area / (std::f64::consts::PI * r * r);
    let rho = c.len() as f64 / (std::f64::consts::PI * r * r);
    let g_mean = c.growth_rate.iter().sum::<f64>() / c.len() as f64;
    let mean_area = total_area / c.len() as f64;
    // the layer's width: ∫ m dr from the edge inwards = (growing area)/(perimeter) = (R/2)·⟨m⟩_area
    let ell_measured = 0.5 * r * grown_area / total_area;
    // c at the edge: the field's mean over the nodes within h/2 of the circle of radius R
    let h = n.spacing;
    let (mut ce, mut cnt) = (0.0, 0);
    for k in 0..f.c.len() {
        let q = f.node(k, h);
        let d = ((q[0] - centre[0]).powi(2) + (q[1] - centre[1]).powi(2)).sqrt();
        if (d - r).abs() < 0.5 * h {
            ce += f.c[k];
            cnt += 1;
        }
    }
    ce /= cnt as f64;
    let kk = n.half_saturation;
    let big_f = ce - kk * (1.0 + ce / kk).ln();
    let k_cell = g_mean / n.growth_yield;
    let ell_scale = (n.diffusion * kk / (k_cell * rho)).sqrt();
    let ell_pred = (2.0 * n.diffusion * big_f / (k_cell * rho)).sqrt();
    let v_pred = g_mean * ell_pred * d0 / mean_area;
    // front speed: least-squares slope of R(t) over the last third of the series
    let tail = &series[series.len() * 2 / 3..];
    let m = tail.len() as f64;
    let (st, sr) = (tail.iter().map(|p| p.0).sum::<f64>() / m, tail.iter().map(|p| p.1).sum::<f64>() / m);
    let slope = tail.iter().map(|p| (p.0 - st) * (p.1 - sr)).sum::<f64>()
        / tail.iter().map(|p| (p.0 - st).powi(2)).sum::<f64>();
    // and its outer balance: J = D (c∞ − c_e) / (R ln(R_res/R)) against the uptake per perimeter
    let j_out = n.diffusion * (n.c_inf - ce) / (r * (f.radius / r).ln());
    let j_in = f.uptake_rate / (2.0 * std::f64::consts::PI * r);
    println!(
        "# N {} t {:.3} R {r:.3} phi {phi:.3} rho {rho:.3} <A> {mean_area:.4} g {g_mean:.4} wall {:.0} s",
        c.len(),
        sim.state.time,
        wall
    );
    println!("# c_e {ce:.4} (m_e {:.3}) ell_scale sqrt(DK/(k rho)) {ell_scale:.3} ell_pred sqrt(2 D F(c_e)/(k rho)) {ell_pred:.3} ell_measured {ell_measured:.3}", ce / (kk + ce));
    println!("# front speed: measured dR/dt {slope:.3} (last third, t {:.2}..{:.2}), predicted g ell_pred d0/<A> {v_pred:.3}, from ell_measured {:.3}", tail[0].0, tail[tail.len() - 1].0, g_mean * ell_measured * d0 / mean_area);
    println!("# flux per perimeter: uptake {j_in:.3}, outer Laplace D(c_inf-c_e)/(R ln(R_res/R)) {j_out:.3}; reservoir radius {:.3}; grid {}x{}; solves {} newton {} cg {} regrids {}", f.radius, f.nx, f.ny, f.solves, f.newton_iterations, f.cg_iterations, f.regrids);
    println!(
        "# conservation: grown length {:.6} yield*consumed {:.6} supplied {:.6}",
        c.length.iter().sum::<f64>() - 0.5,
        n.growth_yield * f.consumed,
        f.supplied
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cells: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(5000);
    let mut p = Params { max_cells: cells as u64, max_time: 1e4, ..Params::default() };
    let mut n = Nutrient::default();
    let mut at: Vec<usize> = vec![5000, 25000];
    let mut window = 40;
    for kv in &args[1..] {
        let (k, v) = kv.split_once('=').expect("key=value");
        let x = || v.parse::<f64>().expect("a number");
        match k {
            "aspect_ratio" => p.aspect_ratio = x(),
            "seed" => p.seed = x() as u64,
            "diffusion" => n.diffusion = x(),
            "c_inf" => n.c_inf = x(),
            "half_saturation" => n.half_saturation = x(),
            "yield" => n.growth_yield = x(),
            "spacing" => n.spacing = x(),
            "margin" => n.margin = x(),
            "solve_every" => n.solve_every = x() as u64,
            "at" => at = v.split(',').map(|s| s.parse().unwrap()).collect(),
            "steps" => window = x() as usize,
            // start from a ±1/2-defect patch of this radius (a dense disk of rods) instead of one rod
            "patch" => {
                p.initial = colony_sim::params::InitialKind::PlusHalfDefect;
                p.defect_radius = x();
            }
            _ => panic!("unknown key {k}"),
        }
    }
    p.nutrient = Some(n.clone());
    p.validate().unwrap();
    let rods = [InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.5 }];
    let start = match p.initial {
        colony_sim::params::InitialKind::Single => state_from_rods(&rods, p.seed),
        _ => colony_sim::initial::initial_state(&p).unwrap(),
    };
    println!("# start: {} rods", start.colony.len());
    let mut sim = Simulation::new(p.clone(), start);
    println!("# t N R_rms");
    let mut series = Vec::new();
    let mut next = 0.0;
    let mut windows: Vec<(usize, Vec<f64>, Vec<f64>)> = at.iter().map(|&a| (a, Vec::new(), Vec::new())).collect();
    let wall = Instant::now();
    while sim.num_cells() < cells {
        let t = sim.state.time;
        if t >= next {
            let (r, _) = radius(&sim);
            println!("{t:.3} {} {r:.4}", sim.num_cells());
            series.push((t, r));
            next += 0.25;
        }
        let n0 = sim.num_cells();
        let s0 = sim.stats.nutrient_seconds;
        let t0 = Instant::now();
        sim.step_toward(next).unwrap();
        let total = t0.elapsed().as_secs_f64();
        let nut = sim.stats.nutrient_seconds - s0;
        for (a, nv, rv) in windows.iter_mut() {
            if n0 >= *a && nv.len() < window {
                nv.push(nut);
                rv.push(total - nut);
                if nv.len() == window {
                    report(&sim, &n, &series, wall.elapsed().as_secs_f64());
                    println!(
                        "# cost at {a} cells: median per step nutrient {:.4} s, rest {:.4} s",
                        median(&mut nv.clone()),
                        median(&mut rv.clone())
                    );
                }
            }
        }
    }
    report(&sim, &n, &series, wall.elapsed().as_secs_f64());
    for (a, nv, rv) in windows.iter_mut() {
        println!(
            "# cost at {a} cells: median per step nutrient {:.4} s, rest {:.4} s ({} steps)",
            median(nv),
            median(rv),
            nv.len()
        );
    }
}
