//! What the strain and removal tests share: the Euler–Lotka rate they are checked against, a
//! least-squares slope, growth without mechanics, two founders side by side, and a run killed
//! mid-way and resumed.
#![allow(dead_code)]

use colony_format::lock::RunLock;
use colony_sim::division::divide_ready;
use colony_sim::growth::grow;
use colony_sim::initial::{state_of_strains, InitialRod};
use colony_sim::params::Params;
use colony_sim::removal;
use colony_sim::run::{self, checkpoint::Checkpoint, RunSummary};
use colony_sim::State;
use std::path::PathBuf;

/// The Euler–Lotka rate of a lineage whose cells live T = (L/2)/(f·g), g ~ U[1/2, 3/2]: the
/// root λ of 2·E[exp(−λT)] = 1, i.e. ∫_{1/2}^{3/2} exp(−λL/(2fg)) dg = 1/2 (Simpson's rule,
/// bisection). Solved for each strain on its own, not by scaling the wild type's root. With an
/// independent exponential death age of rate δ a cell divides with probability exp(−δT), so the
/// rate with death solves 2·E[exp(−(λ' + δ)T)] = 1: λ' = λ − δ.
pub fn euler_lotka_rate(growth_factor: f64, division_length: f64) -> f64 {
    let excess = |lam: f64| {
        let n = 2000;
        let h = 1.0 / n as f64;
        let term = |k: usize| (-lam * division_length / (2.0 * growth_factor * (0.5 + k as f64 * h))).exp();
        let weight = |k: usize| {
            if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            }
        };
        (0..=n).map(|k| term(k) * weight(k)).sum::<f64>() * h / 3.0 - 0.5
    };
    let (mut a, mut b) = (1e-3, 100.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if excess(m) > 0.0 {
            a = m
        } else {
            b = m
        }
    }
    0.5 * (a + b)
}

/// Least-squares slope of y against t.
pub fn slope(samples: &[(f64, f64)]) -> f64 {
    let m = samples.len() as f64;
    let tb = samples.iter().map(|s| s.0).sum::<f64>() / m;
    let yb = samples.iter().map(|s| s.1).sum::<f64>() / m;
    let sxy: f64 = samples.iter().map(|s| (s.0 - tb) * (s.1 - yb)).sum();
    let sxx: f64 = samples.iter().map(|s| (s.0 - tb).powi(2)).sum();
    sxy / sxx
}

/// Grow, divide, remove (the simulation's order, no mechanics: it does not enter N(t) in this
/// model) with step `dt` until `t_end`, the colony holds `max_cells` or none is left; `each`
/// sees the state after every step.
pub fn grow_without_mechanics(
    state: &mut State,
    p: &Params,
    dt: f64,
    t_end: f64,
    max_cells: usize,
    mut each: impl FnMut(&State),
) {
    while state.time < t_end && state.colony.len() < max_cells && !state.colony.is_empty() {
        grow(&mut state.colony, dt);
        state.time += dt;
        divide_ready(state, p);
        let due = removal::due(state, p);
        removal::remove(state, &due);
        each(state);
    }
}

/// Two founders side by side (soon in contact), one of strain 0 and one of strain 1.
pub fn two_founders(params: &Params) -> State {
    let rods = [
        InitialRod { x: 0.0, y: -0.15, theta: 0.0, length: 0.5 },
        InitialRod { x: 0.05, y: 0.15, theta: 0.1, length: 0.375 },
    ];
    state_of_strains(&rods, &[0, 1], &params.traits(), params.seed)
}

/// A run from [`two_founders`] grown uninterrupted, and again killed (a panic in its progress
/// callback) once `kill_at` frames are written — after a frame that no checkpoint follows —
/// then resumed.
pub struct KilledAndResumed {
    pub dir: tempfile::TempDir,
    pub reference: PathBuf,
    /// the uninterrupted run's summary
    pub done: RunSummary,
    /// the checkpoint the killed run left, read before the resume
    pub checkpoint: Checkpoint,
    pub resumed: RunSummary,
}

/// Runs [`KilledAndResumed`] and checks that the resumed run's trajectory and lineage are the
/// uninterrupted run's byte for byte.
pub fn kill_and_resume(params: &Params, kill_at: u64) -> KilledAndResumed {
    params.validate().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (reference, killed) = (dir.path().join("ref"), dir.path().join("killed"));
    for d in [&reference, &killed] {
        std::fs::create_dir(d).unwrap();
    }
    let lock = RunLock::acquire(&reference).unwrap();
    let done = run::start(params.clone(), two_founders(params), &lock, &mut |_: &run::Progress| {}).unwrap();
    drop(lock);
    let lock = RunLock::acquire(&killed).unwrap();
    let died = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut kill = |p: &run::Progress| assert!(p.frames < kill_at, "killed");
        run::start(params.clone(), two_founders(params), &lock, &mut kill)
    }));
    assert!(died.is_err(), "the run ended before it was killed");
    drop(lock);
    let checkpoint = run::checkpoint::load(&killed.join("checkpoint.bin")).unwrap();
    let resumed = run::resume(&killed, &mut |_: &run::Progress| {}).unwrap();
    for f in ["trajectory.gsd", "lineage.csv"] {
        let (a, b) = (std::fs::read(reference.join(f)).unwrap(), std::fs::read(killed.join(f)).unwrap());
        assert!(a == b, "{f} differs after the resume");
    }
    KilledAndResumed { dir, reference, done, checkpoint, resumed }
}
