//! The active set (sleeping cells, issue 20 item 4), each checked against an answer known
//! independently: in the seed's model every cell grows, so nothing sleeps and the colony is the
//! one without an active set bit for bit; a step with sleeping cells leaves them exactly in place
//! and the awake cells at the minimum of the whole colony's Φ over their own coordinates (the
//! residual of the full system, evaluated from scratch, vanishes on them); a sleeping cell pushed
//! by an awake one holds its place for that step and then wakes.

use colony_sim::active_set::{ActiveSet, Sleep};
use colony_sim::initial::{initial_state, state_from_rods, InitialRod};
use colony_sim::integrator::implicit::system::Evaluation;
use colony_sim::neighbor::VerletList;
use colony_sim::params::{InitialKind, Params};
use colony_sim::{Colony, Simulation};
use std::collections::HashMap;

const ON: ActiveSet = ActiveSet { speed: 0.01, steps: 10, growth: 0.01 };

fn same_cells(a: &Colony, b: &Colony) -> bool {
    a.id == b.id
        && a.x == b.x
        && a.y == b.y
        && a.theta == b.theta
        && a.length == b.length
        && (&a.vx, &a.vy, &a.omega) == (&b.vx, &b.vy, &b.omega)
}

/// The seed's model (no nutrient): every cell grows at g·f/2 ≥ 1/4 ≫ speed, so no cell is ever at
/// rest and the step is the plain one on the whole colony: the same colony, bit for bit.
#[test]
fn in_the_seeds_model_nothing_sleeps_and_the_colony_is_the_same() {
    let base = Params { aspect_ratio: 5.0, seed: 3, max_cells: 300, ..Params::default() };
    let run = |p: Params| {
        let mut sim =
            Simulation::new(p.clone(), state_from_rods(&[InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.5 }], 3));
        let mut ever_at_rest = false;
        while sim.num_cells() < 300 {
            sim.step(1.0).unwrap();
            ever_at_rest |= sim.state.colony.sleep.iter().any(|s| s.rest > 0);
        }
        (sim, ever_at_rest)
    };
    let (off, _) = run(base.clone());
    let (on, ever_at_rest) = run(Params { active_set: Some(ON), ..base });
    assert!(!ever_at_rest, "a growing cell was counted at rest");
    assert_eq!((off.state.time, off.stats.steps), (on.state.time, on.stats.steps));
    assert!(same_cells(&off.state.colony, &on.state.colony));
    let diag = |s: &Simulation, k: &str| s.integrator().diagnostics().iter().find(|d| d.0 == k).unwrap().1;
    // every cell of every step was solved, awake
    assert_eq!(diag(&on, "awake_cells"), diag(&on, "solved_cells"));
    assert!(diag(&on, "awake_cells") > 300 * 10);
}

/// A dense ±1/2-defect patch (about 450 rods), its cells with x < 0 put to sleep by hand. After one
/// step: every sleeping cell is exactly where it was, at velocity 0; and the awake cells sit at the
/// minimum of Φ over their coordinates with the sleeping ones fixed: the residual
/// r_i = F_i − M_i⁻¹(q_i − q_n,i)/Δt of the whole colony, evaluated from scratch on a fresh list
/// (not the solver's copy), is within the tolerance on them, while at q_n it was not.
#[test]
fn sleeping_cells_hold_still_and_the_awake_ones_balance_against_them() {
    let p = Params {
        aspect_ratio: 5.0,
        initial: InitialKind::PlusHalfDefect,
        defect_radius: 4.5,
        implicit_tolerance: 1e-4,
        active_set: Some(ON),
        ..Params::default()
    };
    let mut state = initial_state(&p).unwrap();
    // squeeze the patch a little so that the cells press on each other (none so long that it
    // divides within the step)
    for i in 0..state.colony.len() {
        state.colony.length[i] = state.colony.length[i].min(0.95);
        state.colony.x[i] *= 0.92;
        state.colony.y[i] *= 0.92;
        if state.colony.x[i] < 0.0 {
            state.colony.sleep[i] = Sleep { rest: ON.steps as u32, length: state.colony.length[i] };
        }
    }
    let n = state.colony.len();
    assert!(n > 300, "{n}");
    let mut sim = Simulation::new(p.clone(), state);
    sim.rebuild_neighbors();
    let before: HashMap<u64, [f64; 3]> = {
        let c = &sim.state.colony;
        (0..n).map(|i| (c.id[i], [c.x[i], c.y[i], c.theta[i]])).collect()
    };
    let asleep: HashMap<u64, bool> = {
        let c = &sim.state.colony;
        (0..n).map(|i| (c.id[i], c.x[i] < 0.0)).collect()
    };
    let dt = sim.step(1.0).unwrap();
    assert_eq!(sim.num_cells(), n, "no division in one step");
    let mut c = sim.state.colony.clone();
    let mut moved = 0;
    for i in 0..n {
        let q0 = before[&c.id[i]];
        if asleep[&c.id[i]] {
            assert_eq!([c.x[i], c.y[i], c.theta[i]], q0, "sleeping cell {} moved", c.id[i]);
            assert_eq!((c.vx[i], c.vy[i], c.omega[i]), (0.0, 0.0, 0.0));
        } else if [c.x[i], c.y[i], c.theta[i]] != q0 {
            moved += 1;
        }
    }
    assert!(moved > 40, "{moved} awake cells moved");
    // the whole colony from scratch
    let law = sim.law();
    let mut list = VerletList::default();
    list.rebuild(&mut c, law.d0, p.skin * law.d0);
    let residual_rms = |c: &Colony| {
        let mut e = Evaluation::default();
        e.compute(c, &list, law);
        let (mut s, mut k, mut boundary) = (0.0, 0, 0);
        for i in 0..c.len() {
            if asleep[&c.id[i]] {
                continue;
            }
            let q0 = before[&c.id[i]];
            let l = c.length[i];
            let m = [l / dt, l / dt, l * l * l / (12.0 * dt)];
            let q = [c.x[i], c.y[i], c.theta[i]];
            let r: Vec<f64> = (0..3).map(|k| e.force[i][k] - m[k] * (q[k] - q0[k])).collect();
            s += ((r[0] * r[0] + r[1] * r[1]).sqrt() + 2.0 * r[2].abs() / l).powi(2);
            k += 1;
            // an awake cell touching a sleeping one
            for &en in list.neighbours(i) {
                let pair = list.pairs[(en >> 1) as usize];
                let j = pair[1 - (en & 1) as usize] as usize;
                if asleep[&c.id[j]] && e.pairs[(en >> 1) as usize].overlap > 0.0 {
                    boundary += 1;
                }
            }
        }
        ((s / k as f64).sqrt(), e.mean_force, boundary)
    };
    let (after, f_ref, boundary) = residual_rms(&c);
    assert!(boundary > 10, "{boundary} contacts across the sleeping border");
    let mut at_qn = c.clone();
    for i in 0..n {
        [at_qn.x[i], at_qn.y[i], at_qn.theta[i]] = before[&c.id[i]];
    }
    let (start, _, _) = residual_rms(&at_qn);
    // the solver's tolerance is relative to the mean contact force of the cells it solved (the
    // awake ones and two layers of sleeping ones): allow a factor 3 for that difference
    assert!(
        after <= 3.0 * p.implicit_tolerance * f_ref,
        "rms {after:e} vs tol·f_ref {:e}",
        p.implicit_tolerance * f_ref
    );
    assert!(start > 100.0 * after, "the step did not have to balance anything: {start:e} vs {after:e}");
}

/// Two rods without growth, the first asleep, the second awake and overlapping it by 0.02 d0:
/// during the step the sleeping rod holds still and the awake one is pushed off it (moving
/// faster than the sleep speed), which wakes the sleeping one (rules (c) and (d)).
#[test]
fn a_sleeping_rod_pushed_by_an_awake_one_holds_then_wakes() {
    let p = Params { aspect_ratio: 5.0, active_set: Some(ON), ..Params::default() };
    let d0 = p.diameter();
    let rods = [
        InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.8 },
        InitialRod { x: 0.0, y: d0 * 0.98, theta: 0.0, length: 0.8 },
    ];
    let mut state = state_from_rods(&rods, 1);
    for i in 0..2 {
        state.colony.growth_rate[i] = 0.0;
    }
    state.colony.sleep[0] = Sleep { rest: ON.steps as u32, length: 0.8 };
    let mut sim = Simulation::new(p, state);
    sim.step(1e-3).unwrap();
    let c = &sim.state.colony;
    let (a, b) = if c.id[0] == 0 { (0, 1) } else { (1, 0) };
    assert_eq!((c.x[a], c.y[a], c.theta[a]), (0.0, 0.0, 0.0), "the sleeping rod moved");
    assert!(c.y[b] > d0 * 0.98 && c.vy[b] > ON.speed, "the awake rod was not pushed off: vy {}", c.vy[b]);
    assert_eq!(c.sleep[a], Sleep::default(), "the pushed rod did not wake");
}
