//! Benchmark aid: cost per rod per step and memory at ~10⁶ rods, on K separated copies of one grown colony.
//! Usage: tiled_copies N1 K STEPS   (e.g. `tiled_copies 25000 40 20`)
//!
//! Why copies: one connected colony of 10⁶ rods is outside the seed's model (its centre pressure grows
//! with the colony's area, so the largest overlap, 0.5 d0 at 65k rods, would pass d0 well before 10⁶;
//! docs/BENCHMARKS.md). K copies of an N1-rod colony, far enough apart not to touch, give the solver
//! K·N1 rods with the contact structure of N1: the per-rod cost of the data structures (lists, CSR
//! matrix, vectors, cache and memory traffic) is measured at K·N1 while the conditioning stays that of
//! N1. The same STEPS are run on one copy, then on the K copies, in one process, so the two per-rod
//! costs are compared side by side; the solver counters of both are printed, since the step control is
//! global (the copies divide with different noise, so their steps can differ).
#[path = "common/state_cache.rs"]
mod state_cache;

use colony_sim::colony::{LineageRecord, State};
use colony_sim::params::IntegratorKind;
use colony_sim::{Params, Simulation};
use state_cache::cached_states;

fn main() {
    // on a worker of the pool, as `colony run` runs
    rayon::scope(|_| run())
}

fn run() {
    let a: Vec<String> = std::env::args().collect();
    let n1: usize = a[1].parse().unwrap();
    let k: usize = a[2].parse().unwrap();
    let steps: u64 = a[3].parse().unwrap();
    let p = Params {
        integrator: IntegratorKind::Implicit,
        aspect_ratio: 10.0,
        max_cells: 1 << 40,
        max_time: 1e9,
        ..Params::default()
    };
    let one: State = cached_states(&p, &[n1]).remove(0);
    let (w1, c1) = time_steps(&p, one.clone(), steps);
    let many = copies(&one, k, 4.0); // 4 l0 apart (l0 = 1)
    let bytes = state_bytes(&many);
    let (wk, ck) = time_steps(&p, many, steps);
    let per = |w: f64, n: usize| w / steps as f64 / n as f64 * 1e6;
    println!(
        "one copy: {} rods, {steps} steps, {w1:.2} s, {:.2} µs per rod per step, {c1:?}",
        one.colony.len(),
        per(w1, one.colony.len())
    );
    println!(
        "{k} copies: {} rods, {steps} steps, {wk:.2} s, {:.2} µs per rod per step, {ck:?}",
        k * one.colony.len(),
        per(wk, k * one.colony.len())
    );
    println!(
        "ratio (per rod per step, {k} copies / one): {:.3}",
        per(wk, k * one.colony.len()) / per(w1, one.colony.len())
    );
    println!("state of the {k} copies: {:.1} MB; peak resident {}", bytes as f64 / 1e6, peak_resident());
}

/// Wall time of `steps` steps from `state` (the first step, which builds the lists from nothing, is
/// run before the clock starts) and the solver counters over the timed steps.
fn time_steps(p: &Params, state: State, steps: u64) -> (f64, Vec<(&'static str, u64)>) {
    let mut sim = Simulation::new(p.clone(), state);
    sim.step(1.0).unwrap();
    let before = sim.integrator().diagnostics();
    let t0 = std::time::Instant::now();
    for _ in 0..steps {
        sim.step(1.0).unwrap();
    }
    let w = t0.elapsed().as_secs_f64();
    let after = sim.integrator().diagnostics();
    let keep = ["steps", "newton_iterations", "cg_iterations", "local_finishes", "retries"];
    let d =
        after.iter().zip(&before).filter(|((n, _), _)| keep.contains(n)).map(|((n, x), (_, y))| (*n, x - y)).collect();
    (w, d)
}

/// K copies of `s` on a square grid, `gap` apart beyond the colony's extent; ids (and parent ids) of
/// copy j shifted by j × (lineage length), so ids stay the birth-order indices of one lineage.
fn copies(s: &State, k: usize, gap: f64) -> State {
    let c = &s.colony;
    let span = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min);
    let pitch = span(&c.x).max(span(&c.y)) + gap;
    let cols = (k as f64).sqrt().ceil() as usize;
    let n_ids = s.lineage.records.len() as u64;
    let mut out = State { time: s.time, step: s.step, step_scale: s.step_scale, ..State::default() };
    for j in 0..k {
        let (dx, dy) = ((j % cols) as f64 * pitch, (j / cols) as f64 * pitch);
        let off = j as u64 * n_ids;
        for i in 0..c.len() {
            out.colony.push(c.x[i] + dx, c.y[i] + dy, c.theta[i], c.length[i], c.growth_rate[i], c.id[i] + off);
        }
        for r in &s.lineage.records {
            out.lineage.push(LineageRecord { id: r.id + off, parent: r.parent.map(|q| q + off), ..r.clone() });
        }
    }
    out
}

/// Bytes held by the state's arrays and lineage (lengths, not capacities).
fn state_bytes(s: &State) -> usize {
    9 * 8 * s.colony.len() + s.lineage.records.len() * std::mem::size_of::<LineageRecord>()
}

fn peak_resident() -> String {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM"))
        .map(|l| l.split_whitespace().skip(1).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "n/a".into())
}
