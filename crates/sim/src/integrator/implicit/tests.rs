//! Tests of the backward-Euler step against independent answers.

use super::BackwardEuler;
use crate::colony::{Colony, State};
use crate::contact::ContactLaw;
use crate::forces::Forces;
use crate::integrator::{ExplicitEuler, Integrator, StepContext};
use crate::neighbor::{NeighborStage, VerletList};
use crate::params::{IntegratorKind, Params};
use crate::rng::{uniform, Purpose};

fn setup(d0: f64) -> (Params, ContactLaw) {
    let p = Params {
        aspect_ratio: 1.0 / d0,
        integrator: IntegratorKind::Implicit,
        implicit_tolerance: 1e-4,
        ..Params::default()
    };
    let law = ContactLaw::of(&p);
    (p, law)
}

/// Advance `c` by `t_end` with `integ` in steps of at most `dt` (growth rates must be 0).
fn advance(integ: &mut dyn Integrator, c: &mut Colony, p: &Params, law: ContactLaw, t_end: f64, dt: f64) {
    let mut neighbors = NeighborStage::new(law.d0, p.skin * law.d0, integ.refreshes_list());
    let mut forces = Forces::default();
    let mut t = 0.0;
    let mut scale = 1.0;
    while t < t_end {
        if neighbors.is_stale(c) {
            neighbors.rebuild(c);
        }
        forces.compute(c, neighbors.list(), law);
        let limit = dt.min(t_end - t);
        let ctx = StepContext {
            colony: c,
            neighbors: &mut neighbors,
            forces: &mut forces,
            law,
            params: p,
            step_scale: &mut scale,
        };
        let taken = integ.step(ctx, limit);
        t = if taken >= limit { t + limit } else { t + taken };
    }
}

/// Two parallel rods side by side: the backward-Euler update of the gap δ solves
/// δ1 = δ0 + (2Δt/l)·F0√d0·(d0 − δ1)^{3/2} (each rod moves by F·Δt/l). The root is
/// found by bisection and compared with one implicit step of Δt = 0.01, about 10⁴
/// times the explicit stability limit.
#[test]
fn one_step_matches_the_scalar_backward_euler_root() {
    let d0 = 0.1;
    let (p, law) = setup(d0);
    let (l, gap0, dt) = (0.8, 0.09, 0.01);
    let mut c = Colony::default();
    c.push(0.0, 0.0, 0.0, l, 0.0, 0);
    c.push(0.0, gap0, 0.0, l, 0.0, 1);
    let mut be = BackwardEuler::default();
    advance(&mut be, &mut c, &p, law, dt, dt);
    let f = |g: f64| g - gap0 - 2.0 * dt / l * law.f0_sqrt_d0 * (d0 - g).max(0.0).powf(1.5);
    let (mut lo, mut hi) = (gap0, d0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let want = 0.5 * (lo + hi);
    let (iy0, iy1) = if c.id[0] == 0 { (0, 1) } else { (1, 0) };
    let got = c.y[iy1] - c.y[iy0];
    // the solve stops at a force residual of 1e-4 of the contact force: overlap error ≲ 1e-4 relative
    assert!(((d0 - got) - (d0 - want)).abs() < 2e-3 * (d0 - want), "gap {got} vs {want}");
    assert!((c.y[iy0] + c.y[iy1] - gap0).abs() < 1e-12, "symmetric motion");
    assert!(c.x.iter().chain(&c.theta).all(|v| v.abs() < 1e-12));
    // stored velocity = displacement / Δt
    assert!((c.vy[iy1] - (c.y[iy1] - gap0) / dt).abs() < 1e-9);
}

fn jammed(n: usize, seed: u64) -> Colony {
    let mut c = Colony::default();
    let side = (n as f64).sqrt().ceil() as usize;
    for i in 0..n {
        let u = |k| uniform(seed, i as u64, Purpose::Initial, k);
        let (gx, gy) = ((i % side) as f64, (i / side) as f64);
        c.push(
            gx * 0.75 + 0.05 * u(0),
            gy * 0.095 + 0.005 * u(1),
            0.05 * (u(2) - 0.5),
            0.7 + 0.1 * u(3),
            0.0,
            i as u64,
        );
    }
    c
}

fn by_id(c: &Colony) -> Vec<[f64; 3]> {
    let mut v: Vec<(u64, [f64; 3])> = (0..c.len()).map(|i| (c.id[i], [c.x[i], c.y[i], c.theta[i]])).collect();
    v.sort_by_key(|e| e.0);
    v.into_iter().map(|e| e.1).collect()
}

/// Three rods in crossed contacts (relative angles ≥ 0.3 rad, so no pair reaches the
/// kink at parallel alignment, where forward Euler chatters) relax over t = 1e-4:
/// backward Euler approaches the explicit reference (forward Euler at its stability
/// limit) as Δt shrinks, at first order.
#[test]
fn converges_to_the_explicit_reference_as_the_step_shrinks() {
    let (p, law) = setup(0.1);
    let t_end = 1e-4;
    let crossed = || {
        let mut c = Colony::default();
        c.push(0.0, 0.0, 0.0, 0.9, 0.0, 0);
        c.push(0.2, 0.33, 1.2, 0.7, 0.0, 1);
        c.push(-0.25, -0.30, -0.9, 0.7, 0.0, 2);
        c
    };
    let mut reference = crossed();
    advance(&mut ExplicitEuler, &mut reference, &p, law, t_end, 1.0);
    let r = by_id(&reference);
    let moved = by_id(&crossed()).iter().zip(&r).map(|(a, b)| (a[1] - b[1]).abs()).fold(0.0, f64::max);
    let err = |steps: usize| {
        let mut c = crossed();
        advance(&mut BackwardEuler::default(), &mut c, &p, law, t_end, t_end / steps as f64);
        let e: Vec<[f64; 3]> = by_id(&c)
            .iter()
            .zip(&r)
            .map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs(), (a[2] - b[2]).abs()])
            .collect();
        e.iter().map(|v| v[0].max(v[1]).max(0.4 * v[2])).fold(0.0, f64::max)
    };
    let (e1, e4, e16) = (err(1), err(4), err(16));
    eprintln!("errors {e1:.3e} {e4:.3e} {e16:.3e} moved {moved:.3e}");
    assert!(moved > 1e-4, "the rods must move: {moved}");
    assert!(e4 < 0.7 * e1 && e16 < 0.7 * e4, "errors {e1:.3e} {e4:.3e} {e16:.3e}");
    assert!(e16 < 0.2 * moved, "{e16} vs {moved}");
}

/// The step is bit-identical with 1 and 3 threads (3000 rods: every parallel loop splits).
#[test]
fn same_step_with_one_and_many_threads() {
    let (p, law) = setup(0.1);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            let mut c = jammed(3000, 5);
            let mut be = BackwardEuler::default();
            advance(&mut be, &mut c, &p, law, 2e-3, 1e-3);
            (c, be.stats)
        })
    };
    let (a, sa) = run(1);
    let (b, sb) = run(3);
    assert!(sa.newton_iterations > 0);
    assert_eq!(sa, sb);
    for (u, v) in [(&a.x, &b.x), (&a.y, &b.y), (&a.theta, &b.theta), (&a.vx, &b.vx)] {
        assert!(u.iter().zip(v).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}

/// The step control: fewer Newton iterations than the target lengthen the next step
/// (by at most ×1.25, never beyond the accuracy bound), more shorten it (by at most
/// ×0.5), and each retry halves it.
#[test]
fn step_control_aims_at_the_target_iterations() {
    use super::{next_step_scale, MIN_STEP_SCALE, TARGET_NEWTON};
    assert_eq!(TARGET_NEWTON, 3.5);
    assert_eq!(next_step_scale(0.5, 0, 4), 0.5 * 3.5 / 4.0); // 4 iterations: shorten by 3.5/4
    assert_eq!(next_step_scale(0.5, 0, 3), 0.5 * 3.5 / 3.0); // 3: lengthen by 3.5/3
    assert_eq!(next_step_scale(0.5, 0, 2), 0.625); // at most ×1.25 per step
    assert_eq!(next_step_scale(0.9, 0, 1), 1.0); // never beyond the accuracy bound
    assert_eq!(next_step_scale(0.5, 0, 7), 0.25);
    assert_eq!(next_step_scale(0.5, 0, 100), 0.25); // at most ×0.5 per step
    assert_eq!(next_step_scale(0.5, 2, 7), 0.0625); // and ×0.5 per retry
    assert_eq!(next_step_scale(MIN_STEP_SCALE, 3, 1000), MIN_STEP_SCALE);
}

/// The step control lives in the state: a simulation rebuilt from a copy of the state
/// (what a resume from a checkpoint does) takes the same steps as the one that went on,
/// and would not if the control were reset.
#[test]
fn step_control_is_carried_by_the_state() {
    use crate::initial::initial_state;
    use crate::Simulation;
    let p = Params {
        integrator: IntegratorKind::Implicit,
        aspect_ratio: 5.0,
        max_cells: 1 << 30,
        max_time: 1e9,
        seed: 4,
        ..Params::default()
    };
    let mut a = Simulation::new(p.clone(), initial_state(&p).unwrap());
    while !(a.num_cells() >= 150 && a.state.step_scale < 0.9) {
        assert!(a.num_cells() < 600, "the step control never shortened the step");
        a.step(1.0).unwrap();
    }
    a.rebuild_neighbors();
    let mut b = Simulation::new(p.clone(), a.state.clone());
    b.rebuild_neighbors();
    let mut reset = Simulation::new(p.clone(), State { step_scale: 1.0, ..a.state.clone() });
    reset.rebuild_neighbors();
    for _ in 0..10 {
        a.step(1.0).unwrap();
        b.step(1.0).unwrap();
        reset.step(1.0).unwrap();
    }
    assert!(a.state == b.state, "resumed state differs");
    assert!(a.state.time != reset.state.time, "a reset control should take other steps");
}

/// Regression: with the fixed step and before the trust cap and the predictor check,
/// implicit runs at aspect ratio 10 stopped between 1,000 and 2,000 rods with crossed
/// backbones (overlap h = d0, which has no restoring force). Grow 1 → 2,000 rods with
/// the defaults and check that no step fails and no pair ends deeper than 0.3 d0
/// (the predictor limit until it was raised to 0.45). (With the step control, disabling the trust cap or the predictor check alone
/// does not make this test fail — checked — so it guards the solver as a whole, not
/// either safeguard.)
#[test]
fn grows_two_thousand_rods_without_crossing() {
    use crate::initial::initial_state;
    use crate::Simulation;
    let p = Params {
        integrator: IntegratorKind::Implicit,
        aspect_ratio: 10.0,
        max_cells: 1 << 30,
        max_time: 1e9,
        ..Params::default()
    };
    let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
    let mut deepest: f64 = 0.0;
    while sim.num_cells() < 2000 {
        sim.step(1.0).expect("implicit growth failed");
        deepest = deepest.max(sim.refresh().unwrap().max_overlap);
    }
    assert!(deepest < 0.3 * p.diameter(), "deepest overlap {} d0", deepest / p.diameter());
    // the run exercised the one-at-a-time relaxation of the hottest cells
    let hot = sim.integrator().diagnostics().into_iter().find(|(k, _)| *k == "hot_cells").unwrap().1;
    assert!(hot > 1000, "hot cells relaxed: {hot}");
}

/// The refreshed neighbour list (moved cells, divisions) never misses a contact: while an
/// implicit run grows to 800 rods, after every step every pair whose backbones are closer
/// than d0 (brute force over all pairs) is in the list, and the list was refreshed rather
/// than rebuilt most of the time.
#[test]
fn refreshed_list_holds_every_contact_while_growing() {
    use crate::initial::initial_state;
    use crate::Simulation;
    use colony_geometry::closest_points_segment_segment;
    let p = Params {
        integrator: IntegratorKind::Implicit,
        aspect_ratio: 5.0,
        max_cells: 1 << 30,
        max_time: 1e9,
        seed: 6,
        ..Params::default()
    };
    let d0 = p.diameter();
    let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
    let mut checked = 0;
    while sim.num_cells() < 800 {
        sim.step(1.0).expect("implicit growth failed");
        // what the next step does first (after divisions a declined update leaves the list stale)
        sim.refresh().unwrap();
        let c = &sim.state.colony;
        let list = sim.neighbor_list();
        let mut listed = list.pairs.clone();
        listed.sort_unstable();
        let half = |i: usize| 0.5 * (c.length[i] - d0).max(0.0);
        for i in 0..c.len() {
            for j in i + 1..c.len() {
                let (dx, dy) = (c.x[i] - c.x[j], c.y[i] - c.y[j]);
                let r = half(i) + half(j) + d0;
                if dx * dx + dy * dy >= r * r {
                    continue;
                }
                let cp = closest_points_segment_segment(
                    [c.x[i], c.y[i]],
                    [c.theta[i].cos(), c.theta[i].sin()],
                    half(i),
                    [c.x[j], c.y[j]],
                    [c.theta[j].cos(), c.theta[j].sin()],
                    half(j),
                );
                if cp.dist2 < d0 * d0 {
                    assert!(
                        listed.binary_search(&[i as u32, j as u32]).is_ok(),
                        "step {}: touching pair ({i}, {j}) not in the list",
                        sim.state.step
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 100_000, "{checked}");
    assert!(
        sim.stats.refreshes > 2 * sim.stats.rebuilds,
        "refreshes {} rebuilds {}",
        sim.stats.refreshes,
        sim.stats.rebuilds
    );
}

/// The simulation's failure check on an implicit run reads the integrator's final
/// evaluation (it skips its own force evaluation before every step): with the limit
/// set below the colony's overlaps, the step fails with the deepest pair of the
/// configuration it ended on — the pair and overlap a brute-force search over all
/// pairs of that configuration finds.
#[test]
fn failure_check_reports_the_deepest_pair_of_the_final_configuration() {
    use crate::contact::{hertz_contact, RodGeom};
    use crate::initial::initial_state;
    use crate::{SimError, Simulation};
    let p = Params {
        integrator: IntegratorKind::Implicit,
        aspect_ratio: 5.0,
        max_cells: 1 << 30,
        max_time: 1e9,
        seed: 3,
        ..Params::default()
    };
    let d0 = p.diameter();
    let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
    while sim.num_cells() < 200 {
        sim.step(1.0).expect("implicit growth failed");
    }
    sim.params.max_overlap = 1e-4;
    let Err(SimError::Overlap { a, b, overlap, limit, .. }) = sim.step(1.0) else {
        panic!("the step should fail its overlap check")
    };
    assert_eq!(limit, 1e-4 * d0);
    let c = &sim.state.colony;
    let f0_sqrt_d0 = p.f0() * d0.sqrt();
    let geom: Vec<RodGeom> = (0..c.len()).map(|i| RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], d0)).collect();
    let (mut deepest, mut pair) = (0.0, [0, 0]);
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            let h = hertz_contact(&geom[i], &geom[j], f0_sqrt_d0, d0).overlap;
            if h > deepest {
                (deepest, pair) = (h, [c.id[i], c.id[j]]);
            }
        }
    }
    assert!(deepest > limit);
    assert!((overlap - deepest).abs() <= 1e-12 * d0, "reported {overlap}, brute force {deepest}");
    let mut reported = [a, b];
    reported.sort_unstable();
    pair.sort_unstable();
    assert_eq!(reported, pair);
}

/// An update that carries a rod into a rod it does not yet touch (a contact the
/// Gauss–Newton model does not see) is held back to the fraction at which the new
/// overlap equals the colony's mean overlap: parallel rods, A 0.02 from B and moved
/// 0.05 towards it, B and C touching at h = 0.01, so A keeps 0.6 of its update
/// (0.02 + 0.01 = 0.6 · 0.05); B and C, which enter no new contact, keep theirs.
#[test]
fn an_update_into_an_unseen_contact_is_held_at_the_mean_overlap() {
    let d0 = 0.1;
    let (p, law) = setup(d0);
    let mut c = Colony::default();
    c.push(0.0, 0.12, 0.0, 1.0, 0.0, 0); // A: gap 0.02 above B
    c.push(0.0, 0.0, 0.0, 1.0, 0.0, 1); // B
    c.push(0.0, -0.09, 0.0, 1.0, 0.0, 2); // C: overlap 0.01 with B
    let mut neighbors = NeighborStage::new(d0, p.skin * d0, true);
    neighbors.rebuild(&mut c);
    let mut be = BackwardEuler::default();
    be.cur.compute(&c, neighbors.list(), law);
    assert_eq!(be.cur.contacts, 1);
    super::read_q(&c, &mut be.q);
    let idx = |id: u64| c.id.iter().position(|&x| x == id).unwrap();
    let (a, b, cc) = (idx(0), idx(1), idx(2));
    let ctx = super::SolveContext { colony: &mut c, neighbors: &mut neighbors, law };
    be.p = vec![[0.0; 3]; 3];
    be.p[a] = [0.0, -0.05, 0.0];
    be.p[cc] = [0.003, 0.0, 0.0];
    let held = be.hold_at_new_contacts(&ctx, 1.0);
    assert_eq!(held, 2, "the two cells of the one new pair");
    assert!((be.p[a][1] / -0.05 - 0.6).abs() < 1e-4, "A keeps {} of its update", be.p[a][1] / -0.05);
    assert_eq!(be.p[b], [0.0; 3]);
    assert_eq!(be.p[cc], [0.003, 0.0, 0.0]);
    // an update that enters no new contact is left alone
    be.p[a] = [0.0, -0.01, 0.0];
    assert_eq!(be.hold_at_new_contacts(&ctx, 1.0), 0);
    assert_eq!(be.p[a], [0.0, -0.01, 0.0]);
}

/// A solve that ends with the local finish ([`BackwardEuler::finish_locally`]) meets the
/// tolerance it claims: from a 600-rod colony grown with the defaults, the next 30 steps are
/// taken directly, and after each the backward-Euler residual is recomputed independently —
/// forces and torques from the explicit integrator's force pass ([`Forces::compute`]) on a
/// freshly built list, minus the mobility term (l/Δt)(x − x_n), (l³/12Δt)(θ − θ_n) — and its
/// rms (per-cell measure |r_F| + 2|r_τ|/l) is within tol × the mean contact force, its largest
/// entry within 30× that. The local finish ran in some of the steps.
#[test]
fn a_solve_finished_locally_meets_the_tolerance() {
    use crate::initial::initial_state;
    use crate::Simulation;
    let p = Params {
        integrator: IntegratorKind::Implicit,
        aspect_ratio: 10.0,
        max_cells: 1 << 30,
        max_time: 1e9,
        seed: 4,
        ..Params::default()
    };
    let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
    while sim.num_cells() < 600 {
        sim.step(1.0).expect("implicit growth failed");
    }
    let law = sim.law();
    let mut c = sim.state.colony.clone();
    let mut neighbors = NeighborStage::new(law.d0, p.skin * law.d0, true);
    let (mut forces, mut scale) = (Forces::default(), 1.0);
    let mut be = BackwardEuler::default();
    let mut finished_locally = 0;
    for step in 0..30 {
        neighbors.rebuild(&mut c);
        forces.compute(&c, neighbors.list(), law);
        let before = c.clone();
        let finishes = be.stats.local_finishes;
        let dt = be.step(
            StepContext {
                colony: &mut c,
                neighbors: &mut neighbors,
                forces: &mut forces,
                law,
                params: &p,
                step_scale: &mut scale,
            },
            1.0,
        );
        assert_eq!(be.stats.unconverged, 0);
        // (a rebuild may reorder the cells: match them by id)
        let mut fresh = VerletList::default();
        fresh.rebuild(&mut c, law.d0, p.skin * law.d0);
        let was: std::collections::HashMap<u64, usize> = before.id.iter().enumerate().map(|(k, &id)| (id, k)).collect();
        let mut f = Forces::default();
        f.compute(&c, &fresh, law);
        let (mut sum2, mut max) = (0.0f64, 0.0f64);
        for i in 0..c.len() {
            let (l, k) = (c.length[i], was[&c.id[i]]);
            let rx = f.fx[i] - l / dt * (c.x[i] - before.x[k]);
            let ry = f.fy[i] - l / dt * (c.y[i] - before.y[k]);
            let rt = f.torque[i] - l * l * l / (12.0 * dt) * (c.theta[i] - before.theta[k]);
            let m = (rx * rx + ry * ry).sqrt() + 2.0 * rt.abs() / l;
            sum2 += m * m;
            max = max.max(m);
        }
        let target = p.implicit_tolerance * be.cur.mean_force;
        let rms = (sum2 / c.len() as f64).sqrt();
        assert!(rms <= 1.001 * target, "step {step}: rms residual {rms:.3e} above the target {target:.3e}");
        assert!(max <= 30.0 * 1.001 * target, "step {step}: largest residual {max:.3e}, target {target:.3e}");
        finished_locally += (be.stats.local_finishes > finishes) as u32;
    }
    assert!(finished_locally >= 3, "steps finished locally: {finished_locally}");
}
