//! `colony bench`: the engine's speed, measured side by side in one run.
//!
//! - contact evaluations per second on static colonies (a dense disordered
//!   packing compressed to 80 % of its linear size, area fraction ≈ 0.86), 1 and 2 threads;
//! - wall time to grow 1 → N rods at the seed's parameters with each integrator
//!   of `--integrators` (explicit, implicit), 1 and 2 threads, side by side.
//!
//! Results go to stdout as a table and, with --json, as JSON.

use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches, Command};
use colony_sim::forces::Forces;
use colony_sim::initial::{defect_patch, initial_state, state_from_rods};
use colony_sim::params::{IntegratorKind, Params};
use colony_sim::Simulation;
use std::time::Instant;

pub fn command() -> Command {
    Command::new("bench")
        .about("Benchmarks: contact evaluations per second on static colonies, and wall time to grow colonies with each integrator")
        .arg(Arg::new("static").long("static").value_name("N,...").default_value("1000,10000,25000").help("sizes of the static colonies"))
        .arg(Arg::new("grow").long("grow").value_name("N,...").default_value("1000").help("grow 1 → N rods for each N (0 or empty: skip)"))
        .arg(Arg::new("integrators").long("integrators").value_name("NAME,...").default_value("explicit").help("integrators to grow with: explicit, implicit (comma list; grown one after the other in this run)"))
        .arg(Arg::new("threads-list").long("threads-list").value_name("T,...").default_value("1,2").help("thread counts to compare"))
        .arg(Arg::new("aspect-ratio").long("aspect-ratio").value_name("A").default_value("10").value_parser(clap::value_parser!(f64)))
        .arg(Arg::new("repeats").long("repeats").value_name("K").default_value("20").value_parser(clap::value_parser!(usize)).help("force evaluations per static measurement (the median is reported)"))
        .arg(Arg::new("json").long("json").action(ArgAction::SetTrue).help("also print the results as JSON"))
}

fn list(m: &ArgMatches, name: &str) -> Result<Vec<usize>> {
    let s: &String = m.get_one(name).unwrap();
    s.split(',')
        .filter(|t| !t.trim().is_empty())
        .map(|t| {
            t.trim()
                .parse::<usize>()
                .map_err(|_| crate::UsageError(format!("--{name}: `{t}` is not a non-negative integer")).into())
        })
        .filter(|r: &Result<usize>| !matches!(r, Ok(0)))
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

/// A static colony of about `n` rods: a dense disordered packing, compressed to 80 % of its size (area fraction ≈ 0.86, like a grown colony).
fn static_colony(n: usize, p: &Params) -> colony_sim::State {
    let d0 = p.diameter();
    // packing fraction ≈ 0.55, mean rod area ≈ (0.75 − d0)·d0 + π d0²/4
    let area = (0.75 - d0) * d0 + std::f64::consts::PI * d0 * d0 / 4.0;
    let radius = (n as f64 * area / 0.55 / std::f64::consts::PI).sqrt();
    let q = Params { defect_radius: radius, ..p.clone() };
    let mut rods = defect_patch(&q, 0.5);
    rods.truncate(n);
    for r in &mut rods {
        r.x *= 0.8;
        r.y *= 0.8;
    }
    state_from_rods(&rods, p.seed)
}

struct StaticRow {
    n: usize,
    threads: usize,
    pairs: usize,
    contacts: usize,
    force_s: f64,
    rebuild_s: f64,
}

struct GrowRow {
    integrator: &'static str,
    n: usize,
    threads: usize,
    wall_s: f64,
    steps: u64,
    sim_time: f64,
    final_dt: f64,
    pair_evaluations: u64,
}

pub fn execute(m: &ArgMatches) -> Result<()> {
    let a: f64 = *m.get_one("aspect-ratio").unwrap();
    let repeats: usize = (*m.get_one::<usize>("repeats").unwrap()).max(1);
    let threads = list(m, "threads-list")?;
    let p = Params { aspect_ratio: a, ..Params::default() };
    p.validate().map_err(|e| crate::UsageError(e.to_string()))?;
    println!(
        "colony bench — {} — aspect ratio {a}, stiffness ratio {:e}",
        colony_format::run_json::rfc3339(std::time::SystemTime::now()),
        p.stiffness_ratio
    );
    let mut srows = Vec::new();
    for n in list(m, "static")? {
        let base = static_colony(n, &p);
        for &t in &threads {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build()?;
            let row = pool.install(|| {
                let mut sim = Simulation::new(p.clone(), base.clone());
                let t0 = Instant::now();
                sim.rebuild_neighbors();
                let rebuild_s = t0.elapsed().as_secs_f64();
                let mut f = Forces::default();
                let c = &sim.state.colony;
                let list = sim.neighbor_list();
                let mut times = Vec::new();
                for _ in 0..repeats {
                    let t0 = Instant::now();
                    f.compute(c, list, sim.law());
                    times.push(t0.elapsed().as_secs_f64());
                }
                StaticRow {
                    n: c.len(),
                    threads: t,
                    pairs: list.pairs.len(),
                    contacts: f.contacts,
                    force_s: median(times),
                    rebuild_s,
                }
            });
            println!(
                "static  N = {:>6}  threads {}  pairs {:>7}  touching {:>7}  force pass {:>8.3} ms  → {:>6.1} M pair evaluations/s  ({:.1} ns per rod)  rebuild {:.1} ms",
                row.n, row.threads, row.pairs, row.contacts, row.force_s * 1e3, row.pairs as f64 / row.force_s / 1e6, row.force_s / row.n as f64 * 1e9, row.rebuild_s * 1e3
            );
            srows.push(row);
        }
    }
    let mut kinds = Vec::new();
    for name in m.get_one::<String>("integrators").unwrap().split(',').map(str::trim).filter(|s| !s.is_empty()) {
        kinds.push(match name {
            "explicit" => IntegratorKind::Explicit,
            "implicit" => IntegratorKind::Implicit,
            _ => return Err(crate::UsageError(format!("--integrators: `{name}` is not explicit or implicit")).into()),
        });
    }
    let mut grows = Vec::new();
    let (sizes, threads) = (list(m, "grow")?, &threads);
    let runs: Vec<(usize, IntegratorKind, usize)> =
        sizes.iter().flat_map(|&n| kinds.iter().flat_map(move |&k| threads.iter().map(move |&t| (n, k, t)))).collect();
    for (n, kind, t) in runs {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build()?;
        let q = Params { max_cells: n as u64, integrator: kind, ..p.clone() };
        let row = pool.install(|| -> Result<GrowRow> {
            let mut sim = Simulation::new(q.clone(), initial_state(&q)?);
            let t0 = Instant::now();
            sim.advance_to(q.max_time, n)?;
            Ok(GrowRow {
                integrator: sim.integrator().name(),
                n,
                threads: t,
                wall_s: t0.elapsed().as_secs_f64(),
                steps: sim.stats.steps,
                sim_time: sim.state.time,
                final_dt: sim.stats.last_dt,
                pair_evaluations: sim.stats.pair_evaluations,
            })
        })?;
        println!(
            "grow    {:<8}  1 → {:>6}  threads {}  wall {:>8.1} s  steps {:>9}  t = {:.3} l0/g  final dt {:.2e}  {:.0} steps/s  {:.1} M pair evaluations/s",
            row.integrator, row.n, row.threads, row.wall_s, row.steps, row.sim_time, row.final_dt, row.steps as f64 / row.wall_s, row.pair_evaluations as f64 / row.wall_s / 1e6
        );
        grows.push(row);
    }
    if m.get_flag("json") {
        let s: Vec<_> = srows.iter().map(|r| serde_json::json!({"n": r.n, "threads": r.threads, "pairs": r.pairs, "touching": r.contacts, "force_pass_s": r.force_s, "rebuild_s": r.rebuild_s, "pair_evaluations_per_s": r.pairs as f64 / r.force_s})).collect();
        let g: Vec<_> = grows.iter().map(|r| serde_json::json!({"integrator": r.integrator, "n": r.n, "threads": r.threads, "wall_s": r.wall_s, "steps": r.steps, "sim_time": r.sim_time, "final_dt": r.final_dt, "pair_evaluations": r.pair_evaluations})).collect();
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"static": s, "grow": g}))?);
    }
    Ok(())
}
