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

/// A dense ±1/2-defect patch (about 390 rods), its cells with x < `x_sleep` put to sleep by hand. After one
/// step: every sleeping cell is exactly where it was, at velocity 0; and the awake cells sit at the
/// minimum of Φ over their coordinates with the sleeping ones fixed: the residual
/// r_i = F_i − M_i⁻¹(q_i − q_n,i)/Δt of the whole colony, evaluated from scratch on a fresh list
/// (not the solver's copy), is within the tolerance on them, while at q_n it was not. Half asleep
/// (x < 0): the whole colony is solved in place with the sleeping cells fixed; most asleep
/// (x < 2.5): on a copy of the awake cells and their shells — each path checked to be the one taken.
#[test]
fn sleeping_cells_hold_still_and_the_awake_ones_balance_against_them() {
    let solved_share = check_a_step_with_cells_asleep(0.0);
    assert!(solved_share > 0.5, "{solved_share}: the whole colony was to be solved");
    let solved_share = check_a_step_with_cells_asleep(2.5);
    assert!(solved_share < 0.5, "{solved_share}: a copy was to be solved");
}

/// One step with the cells at x < `x_sleep` asleep (see above); returns the share of the colony solved.
fn check_a_step_with_cells_asleep(x_sleep: f64) -> f64 {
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
        if state.colony.x[i] < x_sleep {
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
        (0..n).map(|i| (c.id[i], c.sleep[i].asleep(ON.steps))).collect()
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
    assert!(moved > 20, "{moved} awake cells moved");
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
    assert!(boundary > 5, "{boundary} contacts across the sleeping border");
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
    let diag = |k: &str| sim.integrator().diagnostics().iter().find(|d| d.0 == k).unwrap().1;
    diag("solved_cells") as f64 / n as f64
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

/// Colony-scale measures of one nutrient-limited colony at `t_end`: rods, radius (R² = 2⟨r²⟩
/// about the centroid), local nematic order (|⟨e^{2iθ}⟩| in boxes of 1 l0 holding ≥ 5 centres,
/// averaged over the boxes), the deepest overlap (of the whole colony, in d0) and the fraction of
/// cells asleep.
fn measures(p: &Params, t_end: f64) -> [f64; 5] {
    let mut sim = Simulation::new(p.clone(), initial_state(p).unwrap());
    sim.advance_to(t_end, usize::MAX).unwrap();
    let d0 = p.diameter();
    let h = sim.refresh().unwrap().max_overlap / d0;
    let c = &sim.state.colony;
    let m = c.len() as f64;
    let (cx, cy) = (c.x.iter().sum::<f64>() / m, c.y.iter().sum::<f64>() / m);
    let r2 = (0..c.len()).map(|i| (c.x[i] - cx).powi(2) + (c.y[i] - cy).powi(2)).sum::<f64>() / m;
    let mut boxes: std::collections::BTreeMap<(i64, i64), (f64, f64, u32)> = Default::default();
    for i in 0..c.len() {
        let e = boxes.entry((c.x[i].floor() as i64, c.y[i].floor() as i64)).or_default();
        e.0 += (2.0 * c.theta[i]).cos();
        e.1 += (2.0 * c.theta[i]).sin();
        e.2 += 1;
    }
    let full: Vec<f64> =
        boxes.values().filter(|b| b.2 >= 5).map(|b| (b.0 * b.0 + b.1 * b.1).sqrt() / f64::from(b.2)).collect();
    let s = full.iter().sum::<f64>() / full.len() as f64;
    let asleep = p.active_set.map_or(0, |a| c.sleep.iter().filter(|s| s.asleep(a.steps)).count());
    [m, (2.0 * r2).sqrt(), s, h, asleep as f64 / m]
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (m, (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt())
}

/// Seeds `seeds` of a nutrient-limited colony (a +1/2-defect patch of radius `radius` whose
/// interior the field starves) with and without the active set: for rods, radius and local
/// nematic order the difference of the means is within 2 standard errors of the seed-to-seed
/// spread (each set's sample deviation over √seeds, combined); the deepest overlap of each colony
/// is within growth·d0 (rule (b)'s bound: two sleeping cells growing tip to tip, growth·d0/2 each)
/// of its twin without the active set. Cells must have
/// slept (a fifth of the colony at the end) for the comparison to mean anything.
fn compare_with_and_without(radius: f64, t_end: f64, seeds: std::ops::Range<u64>) {
    use colony_sim::nutrient::config::Nutrient;
    let base = Params {
        aspect_ratio: 5.0,
        initial: InitialKind::PlusHalfDefect,
        defect_radius: radius,
        nutrient: Some(Nutrient { diffusion: 4.0, margin: 1.5, ..Nutrient::default() }),
        ..Params::default()
    };
    let (mut off, mut on) = (Vec::new(), Vec::new());
    for seed in seeds.clone() {
        off.push(measures(&Params { seed, ..base.clone() }, t_end));
        on.push(measures(&Params { seed, active_set: Some(ON), ..base.clone() }, t_end));
        // the active set did something
        let asleep = on.last().unwrap()[4];
        assert!(asleep > 0.2, "seed {seed}: a fraction {asleep} asleep");
    }
    let k = off.len() as f64;
    for (q, name) in ["rods", "radius", "nematic order"].iter().enumerate() {
        let (a, b): (Vec<f64>, Vec<f64>) = (off.iter().map(|m| m[q]).collect(), on.iter().map(|m| m[q]).collect());
        let ((ma, sa), (mb, sb)) = (mean_sd(&a), mean_sd(&b));
        let se = ((sa * sa + sb * sb) / k).sqrt();
        eprintln!("{name}: without {ma:.5} ± {sa:.5}, with {mb:.5} ± {sb:.5} (sd over seeds)");
        assert!((ma - mb).abs() <= 2.0 * se, "{name}: {ma} vs {mb}, 2 SE = {}", 2.0 * se);
    }
    for (a, b) in off.iter().zip(&on) {
        eprintln!("deepest overlap: without {:.5} d0, with {:.5} d0", a[3], b[3]);
        assert!(b[3] <= a[3] + ON.growth + 1e-4, "deepest overlap {} vs {}", b[3], a[3]);
    }
}

/// The short version (about 480 rods, four seeds; docs/MODEL.md "Active set (sleeping cells)").
#[test]
fn colony_measures_agree_with_and_without_the_active_set() {
    compare_with_and_without(5.0, 0.6, 1..5);
}

/// The long version: about 2,000 rods to t = 2, eight seeds (`cargo test --release -p colony-sim
/// --test active_set -- --ignored`).
#[test]
#[ignore]
fn colony_measures_agree_with_and_without_the_active_set_long() {
    compare_with_and_without(10.0, 2.0, 1..9);
}

/// A run's progress reports count the cells awake: at the end of a run, the last report's count is
/// the number of cells the final checkpoint holds awake (its sleep states, written by another
/// path), some asleep and some not; without an active set the reports carry no count.
#[test]
fn progress_reports_count_the_cells_awake() {
    use colony_format::lock::RunLock;
    use colony_sim::nutrient::config::Nutrient;
    use colony_sim::run;
    let base = Params {
        aspect_ratio: 5.0,
        initial: InitialKind::PlusHalfDefect,
        defect_radius: 5.0,
        max_time: 0.6,
        frame_interval: 0.3,
        nutrient: Some(Nutrient { diffusion: 4.0, margin: 1.5, output_every: 0, ..Nutrient::default() }),
        ..Params::default()
    };
    for active_set in [Some(ON), None] {
        let params = Params { active_set, ..base.clone() };
        let tmp = tempfile::tempdir().unwrap();
        let lock = RunLock::acquire(tmp.path()).unwrap();
        let mut last = None;
        let state = initial_state(&params).unwrap();
        run::start(params, state, &lock, &mut |p: &run::Progress| last = Some(p.clone())).unwrap();
        let last = last.expect("a report");
        let end = run::checkpoint::load(&tmp.path().join("checkpoint.bin")).unwrap().state.colony;
        assert_eq!(last.cells, end.len());
        match active_set {
            Some(a) => {
                let awake = end.sleep.iter().filter(|s| !s.asleep(a.steps)).count();
                assert_eq!(last.awake, Some(awake));
                assert!(awake > 0 && awake < end.len(), "{awake} of {} awake", end.len());
            }
            None => assert_eq!(last.awake, None),
        }
    }
}
