//! A nutrient-limited colony grown from one rod with or without the active set (docs/MODEL.md,
//! "Active set (sleeping cells)"; docs/BENCHMARKS.md, "Active set"): at every sample time the
//! rods, the radius, the local nematic order, the deepest overlap (of the whole colony), the
//! fraction of cells awake, and the cost so far (wall time of the whole step and of the nutrient
//! stage, Newton and CG iterations).
//!
//!   cargo run --release -p colony-sim --example active_set_colony -- CELLS [key=value ...]
//!
//! keys: seed (1), aspect_ratio (10), pressure=P (`growth_pressure` p_c; default off), speed (0 = no active set; else `[active_set] speed`), steps (10), growth
//! (0.01), every (0.25: sample interval in l0/g), nutrient (1; 0 = the seed's model, no field),
//! diffusion (the `[nutrient]` D; default 100), patch=R (start from a +1/2-defect patch of radius R),
//! max_time (stop there too), pregrow=N (first grow N rods in the seed's model, then switch the
//! nutrient on; max_time counts from there), lattice=R (start from a disk of radius R of aligned
//! rods in staggered rows, lengths spread evenly over [l0/2, l0): a state of any size in no time,
//! for the cost per step of a large starving colony), solve_every and spacing (the `[nutrient]`
//! keys), growth_per_step (`implicit_growth_per_step`, the accuracy bound on the step; 0.05),
//! tolerance (`implicit_tolerance`; 3e-2), profile (1: at the end, the cells' motion by depth below
//! the edge and the interior's rigid motion, [`depth_profile`]).

use colony_sim::active_set::ActiveSet;
use colony_sim::initial::{state_from_rods, InitialRod};
use colony_sim::nutrient::config::Nutrient;
use colony_sim::params::Params;
use colony_sim::Simulation;
use std::time::Instant;

fn main() {
    // on a worker of the pool, as `colony run` runs
    rayon::scope(|_| run())
}

fn diag(sim: &Simulation, name: &str) -> u64 {
    sim.integrator().diagnostics().iter().find(|d| d.0 == name).map(|d| d.1).unwrap_or(0)
}

fn run() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cells: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(2000);
    let mut p = Params { max_cells: cells as u64, max_time: 1e4, ..Params::default() };
    let mut a = ActiveSet::default();
    let (mut speed, mut every, mut nutrient) = (0.0, 0.25, true);
    let mut field = Nutrient::default();
    let mut pregrow = 0;
    let mut lattice = 0.0;
    let mut profile = false;
    for kv in &args[1..] {
        let (k, v) = kv.split_once('=').expect("key=value");
        let x = || v.parse::<f64>().expect("a number");
        match k {
            "seed" => p.seed = x() as u64,
            "pressure" => p.growth_pressure = Some(x()),
            "aspect_ratio" => p.aspect_ratio = x(),
            "speed" => speed = x(),
            "steps" => a.steps = x() as u64,
            "growth" => a.growth = x(),
            "every" => every = x(),
            "nutrient" => nutrient = x() != 0.0,
            "diffusion" => field.diffusion = x(),
            // start from a +1/2-defect patch of this radius (a dense disk of rods) instead of one rod
            "patch" => {
                p.initial = colony_sim::params::InitialKind::PlusHalfDefect;
                p.defect_radius = x();
            }
            "lattice" => lattice = x(),
            "solve_every" => field.solve_every = x() as u64,
            "spacing" => field.spacing = x(),
            "max_time" => p.max_time = x(),
            "pregrow" => pregrow = x() as usize,
            "growth_per_step" => p.implicit_growth_per_step = x(),
            "tolerance" => p.implicit_tolerance = x(),
            "profile" => profile = x() != 0.0,
            _ => panic!("unknown key {k}"),
        }
    }
    if speed > 0.0 {
        a.speed = speed;
        p.active_set = Some(a);
    }
    if nutrient {
        p.nutrient = Some(field);
    }
    p.validate().unwrap();
    let rods = [InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.5 }];
    let start = match p.initial {
        _ if lattice > 0.0 => state_from_rods(&lattice_disk(lattice, p.diameter()), p.seed),
        colony_sim::params::InitialKind::Single => state_from_rods(&rods, p.seed),
        _ => colony_sim::initial::initial_state(&p).unwrap(),
    };
    let mut start = start;
    if pregrow > 0 {
        // a jammed colony: grown in the seed's model (no nutrient, no active set) to `pregrow` rods,
        // then the nutrient switched on (the run's max_time counts from there)
        let seed_model = Params { nutrient: None, active_set: None, max_cells: pregrow as u64, ..p.clone() };
        let mut pre = Simulation::new(seed_model, start);
        pre.advance_to(1e9, pregrow).unwrap();
        println!("# pregrown to {} rods at t {:.4} ({} steps)", pre.num_cells(), pre.state.time, pre.stats.steps);
        p.max_time += pre.state.time;
        start = pre.state;
    }
    let mut sim = Simulation::new(p.clone(), start);
    println!("# {:?}", p.active_set);
    println!("# t N R S max_h/d0 awake_frac steps wall_s nutrient_s newton cg awake_cell_steps solved_cell_steps p50 p90 p_max (contact pressure, F0/l0)");
    let d0 = p.diameter();
    let wall = Instant::now();
    let mut next = sim.state.time;
    loop {
        let done = sim.num_cells() >= cells || sim.state.time >= p.max_time;
        if sim.state.time >= next || done {
            let c = &sim.state.colony;
            let m = c.len() as f64;
            let (cx, cy) = (c.x.iter().sum::<f64>() / m, c.y.iter().sum::<f64>() / m);
            let r2 = (0..c.len()).map(|i| (c.x[i] - cx).powi(2) + (c.y[i] - cy).powi(2)).sum::<f64>() / m;
            let s = local_order(c, 2.0);
            let awake = match &p.active_set {
                Some(a) => colony_sim::active_set::awake_count(c, a) as f64 / m,
                None => 1.0,
            };
            let (t, n) = (sim.state.time, c.len());
            let forces = sim.refresh().unwrap().clone();
            let h = forces.max_overlap / d0;
            let mut pr = forces.pressure(&sim.state.colony, sim.neighbor_list());
            pr.sort_by(f64::total_cmp);
            let q = |f: f64| pr[((pr.len() - 1) as f64 * f) as usize];
            println!(
                "{t:.3} {n} {:.4} {s:.4} {h:.4} {awake:.4} {} {:.2} {:.2} {} {} {} {} {:.4e} {:.4e} {:.4e}",
                (2.0 * r2).sqrt(),
                sim.stats.steps,
                wall.elapsed().as_secs_f64(),
                sim.stats.nutrient_seconds,
                diag(&sim, "newton_iterations"),
                diag(&sim, "cg_iterations"),
                diag(&sim, "awake_cells"),
                diag(&sim, "solved_cells"),
                q(0.5),
                q(0.9),
                q(1.0),
            );
            next += every;
        }
        if done {
            println!("# {:?}", sim.integrator().diagnostics());
            println!("# nutrient stage: {:?}", sim.stats.nutrient_parts);
            if profile {
                depth_profile(&sim.state.colony);
            }
            break;
        }
        sim.step_toward(next).unwrap();
    }
}

/// Where the cells move, from the velocities of the last step: in bins of 2 l0 of depth below the
/// outermost centre (distance from the centroid), the cells, their backbone speed (p50, p90, as
/// the sleep rule measures it), radial velocity (p50) and growth rate g·f (p50); then, for the
/// interior deeper than 8 l0, its rigid motion (mean velocity, and the rotation Ω about its own
/// centroid by least squares, Ω = Σ r × (v − ⟨v⟩) / Σ r²) and the speed left after subtracting it.
/// A radial flow from growth inside r is v_r = (1/r)∫ g·f r′ dr′; what is neither radial nor rigid
/// is the packing's own rearrangement.
fn depth_profile(c: &colony_sim::Colony) {
    use colony_sim::active_set::motion_speed;
    let n = c.len() as f64;
    let (cx, cy) = (c.x.iter().sum::<f64>() / n, c.y.iter().sum::<f64>() / n);
    let r: Vec<f64> = (0..c.len()).map(|i| (c.x[i] - cx).hypot(c.y[i] - cy)).collect();
    let edge = r.iter().copied().fold(0.0, f64::max);
    let quantile = |mut v: Vec<f64>, q: f64| {
        v.sort_by(f64::total_cmp);
        v.get(((v.len().max(1) - 1) as f64 * q) as usize).copied().unwrap_or(f64::NAN)
    };
    let speed = |i: usize| motion_speed(c.vx[i], c.vy[i], c.omega[i], c.length[i]);
    let mut bins: Vec<Vec<usize>> = vec![Vec::new(); (edge / 2.0) as usize + 1];
    for i in 0..c.len() {
        bins[((edge - r[i]) / 2.0) as usize].push(i);
    }
    println!("# depth (l0) cells speed_p50 speed_p90 v_r_p50 growth_p50");
    for (k, b) in bins.iter().enumerate() {
        let v_r = b.iter().map(|&i| (c.vx[i] * (c.x[i] - cx) + c.vy[i] * (c.y[i] - cy)) / r[i].max(1e-12));
        let speeds: Vec<f64> = b.iter().map(|&i| speed(i)).collect();
        println!(
            "# {} {} {:.4} {:.4} {:.4} {:.4}",
            2 * k,
            b.len(),
            quantile(speeds.clone(), 0.5),
            quantile(speeds, 0.9),
            quantile(v_r.collect(), 0.5),
            quantile(b.iter().map(|&i| c.growth_rate[i] * c.growth_factor[i]).collect(), 0.5),
        );
    }
    let inner: Vec<usize> = (0..c.len()).filter(|&i| edge - r[i] > 8.0).collect();
    if inner.is_empty() {
        return;
    }
    let k = inner.len() as f64;
    let mean = |f: &dyn Fn(usize) -> f64| inner.iter().map(|&i| f(i)).sum::<f64>() / k;
    let (ux, uy, ix, iy) = (mean(&|i| c.vx[i]), mean(&|i| c.vy[i]), mean(&|i| c.x[i]), mean(&|i| c.y[i]));
    let moment = mean(&|i| (c.x[i] - ix) * (c.vy[i] - uy) - (c.y[i] - iy) * (c.vx[i] - ux));
    let w = moment / mean(&|i| (c.x[i] - ix).powi(2) + (c.y[i] - iy).powi(2));
    let left: Vec<f64> = inner
        .iter()
        .map(|&i| {
            let (dx, dy) = (c.x[i] - ix, c.y[i] - iy);
            motion_speed(c.vx[i] - ux + w * dy, c.vy[i] - uy - w * dx, c.omega[i] - w, c.length[i])
        })
        .collect();
    println!(
        "# interior (deeper than 8 l0): {} cells, mean velocity ({ux:.4}, {uy:.4}), rotation {w:.5}; speed without them p50 {:.4} p90 {:.4}",
        inner.len(),
        quantile(left.clone(), 0.5),
        quantile(left, 0.9),
    );
}

/// Rods along x in rows d0·1.02 apart, centres 1.02 l0 apart along a row (every other row shifted
/// by half of that), whole inside the disk of radius `r`; rod k has length l0·(1/2 + frac(k·φ)/2)
/// (φ the golden ratio), so that no two neighbours divide together and none overlap.
fn lattice_disk(r: f64, d0: f64) -> Vec<InitialRod> {
    let (dx, dy) = (1.02, 1.02 * d0);
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    let mut rods = Vec::new();
    let rows = (r / dy).floor() as i64;
    for j in -rows..=rows {
        let y = j as f64 * dy;
        let shift = if j.rem_euclid(2) == 1 { 0.5 * dx } else { 0.0 };
        let cols = (r / dx).ceil() as i64 + 1;
        for i in -cols..=cols {
            let x = i as f64 * dx + shift;
            if x.hypot(y) + 0.5 + d0 < r {
                let k = rods.len() as f64;
                rods.push(InitialRod { x, y, theta: 0.0, length: 0.5 + 0.5 * (k * golden).fract() });
            }
        }
    }
    rods
}

/// The mean over boxes of side `side` (l0) holding at least 5 centres of |⟨e^{2iθ}⟩| there.
fn local_order(c: &colony_sim::Colony, side: f64) -> f64 {
    let mut boxes: std::collections::BTreeMap<(i64, i64), (f64, f64, u32)> = Default::default();
    for i in 0..c.len() {
        let e = boxes.entry(((c.x[i] / side).floor() as i64, (c.y[i] / side).floor() as i64)).or_default();
        e.0 += (2.0 * c.theta[i]).cos();
        e.1 += (2.0 * c.theta[i]).sin();
        e.2 += 1;
    }
    let (mut s, mut k) = (0.0, 0);
    for (cs, sn, n) in boxes.values().filter(|b| b.2 >= 5) {
        s += (cs * cs + sn * sn).sqrt() / f64::from(*n);
        k += 1;
    }
    if k > 0 {
        s / k as f64
    } else {
        0.0
    }
}
