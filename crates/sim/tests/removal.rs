//! Cell removal (issue 19 death, issue 20 outflow), each checked against an answer known
//! independently: death ages are exponential; isolated lineages with hazard δ grow at λ − δ
//! (Euler–Lotka); a removal leaves the survivors untouched and the solver converging; every
//! cell is removed at the first step end past its death time; an open channel reaches the
//! steady count its length allows; a resume across deaths is bit-identical.

use colony_format::RemovalReason;
use colony_sim::initial::{state_of_strains, InitialRod};
use colony_sim::outflow::Outflow;
use colony_sim::params::{IntegratorKind, Params};
use colony_sim::removal::{self, death_time, unit_exponential};
use colony_sim::rng::{uniform, Purpose};
use colony_sim::strain::Strain;
use colony_sim::{Simulation, State};

mod common;
use common::{euler_lotka_rate, grow_without_mechanics, kill_and_resume, slope, KilledAndResumed};

fn strain(name: &str, death_rate: f64) -> Strain {
    Strain { name: name.into(), growth_factor: 1.0, division_length: 1.0, death_rate }
}

/// The unit exponential of the death clock: mean 1 and tails e^{−1}, e^{−2} (binomial tests at
/// 4 standard deviations; the draws are deterministic, so this always passes or always fails).
#[test]
fn death_ages_are_unit_exponential_scaled_by_the_hazard() {
    let n = 200_000u64;
    let e: Vec<f64> = (0..n).map(|id| unit_exponential(5, id, 0)).collect();
    assert!(e.iter().all(|v| v.is_finite() && *v >= 0.0));
    let mean = e.iter().sum::<f64>() / n as f64;
    assert!((mean - 1.0).abs() < 4.0 / (n as f64).sqrt(), "mean {mean}");
    for x in [1.0f64, 2.0] {
        let p = (-x).exp();
        let frac = e.iter().filter(|&&v| v > x).count() as f64 / n as f64;
        assert!((frac - p).abs() < 4.0 * (p * (1.0 - p) / n as f64).sqrt(), "P(E > {x}) = {frac}, expected {p}");
    }
    // the death time scales as 1/δ from birth, and restarts (a new draw) after an assignment
    let t = death_time(5, 7, 2.0, None, 0.5);
    assert_eq!(t, 2.0 + unit_exponential(5, 7, 0) / 0.5);
    assert_eq!(death_time(5, 7, 2.0, Some(1.0), 0.5), t, "born after the assignment: no restart");
    assert_eq!(death_time(5, 7, 2.0, Some(3.0), 0.25), 3.0 + unit_exponential(5, 7, 1) / 0.25);
    assert_ne!(unit_exponential(5, 7, 0), unit_exponential(5, 7, 1));
}

/// `m` founders of strain 0 with lengths spread over [l0/2, l0) (so that their divisions are
/// not synchronised), positions irrelevant (no mechanics).
fn founders(m: usize, p: &Params) -> State {
    let rods: Vec<InitialRod> = (0..m as u64)
        .map(|k| InitialRod {
            x: 10.0 * k as f64,
            y: 0.0,
            theta: 0.0,
            length: 0.5 + 0.5 * uniform(p.seed, k, Purpose::Initial, 9),
        })
        .collect();
    state_of_strains(&rods, &vec![0; m], &p.traits(), p.seed)
}

/// The growth rate of ln N of isolated lineages with hazard δ, one fit per seed over
/// t ∈ [t0, t1]: (mean, standard error of the mean, the fits).
fn ensemble_rate(delta: f64, seeds: u64, m: usize, t0: f64, t1: f64) -> (f64, f64, Vec<f64>) {
    let fits: Vec<f64> = (1..=seeds)
        .map(|seed| {
            let p = Params { seed, strains: vec![strain("A", delta)], ..Params::default() };
            let mut s = founders(m, &p);
            let mut samples = Vec::new();
            grow_without_mechanics(&mut s, &p, 1e-3, t1, usize::MAX, |s| {
                if s.time >= t0 {
                    samples.push((s.time, (s.colony.len() as f64).ln()));
                }
            });
            slope(&samples)
        })
        .collect();
    let k = fits.len() as f64;
    let mean = fits.iter().sum::<f64>() / k;
    let sd = (fits.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / (k - 1.0)).sqrt();
    (mean, sd / k.sqrt(), fits)
}

/// Death (issue 19's validation): isolated lineages with hazard δ = 0.3 grow at λ − δ exactly,
/// λ = 1.308 the Euler–Lotka rate. 8 seeds × 100 founders, ln N fitted over t ∈ [2, 5]
/// (N ≈ 800 → 16,000); the ensemble mean must lie within 4 standard errors (plus 0.2 % of λ for
/// the step resolution dt = 10⁻³ of divisions and deaths) of λ − δ. The error bar is the
/// ensemble's own, and is checked to be small enough to tell δ from 0.9δ.
#[test]
fn isolated_lineages_grow_at_lambda_minus_delta() {
    let (lam, delta) = (euler_lotka_rate(1.0, 1.0), 0.3);
    assert!((lam - 1.308).abs() < 1e-3, "{lam}");
    let (mean, se, fits) = ensemble_rate(delta, 8, 100, 2.0, 5.0);
    eprintln!("δ = {delta}: λ − δ = {:.4}, measured {mean:.4} ± {se:.4} (fits {fits:.4?})", lam - delta);
    assert!(se < 0.1 * delta / 4.0, "error bar {se} too wide to test the rate");
    assert!((mean - (lam - delta)).abs() < 4.0 * se + 2e-3 * lam, "measured {mean} ± {se}, expected {}", lam - delta);
}

/// The long version (opt-in): δ = 0.3 and 0.8, 32 seeds × 400 founders, t ∈ [2, 6]; its result is
/// in docs/VALIDATION.md ("Death: λ − δ").
#[test]
#[ignore]
fn isolated_lineages_grow_at_lambda_minus_delta_long() {
    let lam = euler_lotka_rate(1.0, 1.0);
    for delta in [0.3, 0.8] {
        let (mean, se, _) = ensemble_rate(delta, 32, 400, 2.0, 6.0);
        eprintln!("δ = {delta}: λ − δ = {:.5}, measured {mean:.5} ± {se:.5} (32 seeds × 400 founders)", lam - delta);
        assert!((mean - (lam - delta)).abs() < 4.0 * se + 2e-3 * lam);
    }
}

/// Every removed cell left at the first step end at or past its death time (so within one step
/// of it), no live cell is past its own, and a removed cell never divided.
fn check_removals_against_death_times(state: &State, p: &Params, max_step: f64) -> usize {
    let delta = p.traits().death_rate;
    let mut deaths = 0;
    for r in &state.lineage.records {
        let d = delta[r.strain as usize];
        let due = (d > 0.0).then(|| death_time(p.seed, r.id, r.birth_time, state.strains_assigned_at, d));
        match r.removal {
            Some(rm) if rm.reason == RemovalReason::Death => {
                let due = due.expect("a death in a strain without hazard");
                assert!(r.division_time.is_none(), "cell {} divided and died", r.id);
                assert!(rm.time >= due && rm.time - due <= max_step, "cell {}: due {due}, removed {}", r.id, rm.time);
                deaths += 1;
            }
            Some(_) => {}
            None if r.division_time.is_none() => {
                assert!(due.is_none_or(|t| t > state.time), "cell {} alive past its death time", r.id);
            }
            None => {}
        }
    }
    deaths
}

/// A removal compacts the colony stably: the survivors' every per-cell value, in their memory
/// order, bit for bit; the removed cells' lineage records get the time and reason.
#[test]
fn removal_is_a_stable_compaction_that_leaves_the_survivors_untouched() {
    let p = Params { aspect_ratio: 5.0, max_cells: 60, seed: 4, ..Params::default() };
    let mut sim = Simulation::new(p.clone(), colony_sim::initial::initial_state(&p).unwrap());
    sim.advance_to(10.0, 60).unwrap();
    let before = sim.state.clone();
    let n = before.colony.len();
    let due: Vec<(usize, RemovalReason)> = [0, 7, 8, n - 1]
        .into_iter()
        .map(|i| (i, if i == 7 { RemovalReason::Outflow } else { RemovalReason::Death }))
        .collect();
    let mut after = before.clone();
    removal::remove(&mut after, &due);
    let keep: Vec<usize> = (0..n).filter(|i| !due.iter().any(|d| d.0 == *i)).collect();
    let (a, b) = (&after.colony, &before.colony);
    assert_eq!(a.len(), keep.len());
    for (k, &i) in keep.iter().enumerate() {
        let row = |c: &colony_sim::Colony, i: usize| {
            (
                c.x[i],
                c.y[i],
                c.theta[i],
                c.length[i],
                c.growth_rate[i],
                c.id[i],
                c.strain[i],
                c.vx[i],
                c.vy[i],
                c.omega[i],
            )
        };
        assert!(row(a, k) == row(b, i), "survivor {i} changed");
    }
    for &(i, reason) in &due {
        let r = after.lineage.get(b.id[i]);
        assert_eq!(r.removal, Some(colony_sim::colony::Removal { time: before.time, reason }));
    }
    // nothing else in the lineage changed
    let changed = (0..after.lineage.records.len()).filter(|&k| after.lineage.records[k] != before.lineage.records[k]);
    assert_eq!(changed.count(), due.len());
    assert_eq!(removal::counts(&after), (3, 1));
}

/// With mechanics: a colony with deaths keeps growing under either integrator; the implicit
/// solve converges at every step; a step that removes cells moves the survivors no faster than
/// the step before it did (no jumps: the fastest survivor's speed, step over step); and every
/// death is on time.
#[test]
fn deaths_in_a_packed_colony_leave_a_state_the_integrators_continue_from() {
    for integrator in [IntegratorKind::Implicit, IntegratorKind::Explicit] {
        let cells = if integrator == IntegratorKind::Implicit { 300 } else { 60 };
        let p = Params {
            aspect_ratio: 5.0,
            seed: 11,
            integrator,
            strains: vec![strain("A", 0.4)],
            max_cells: cells,
            ..Params::default()
        };
        let mut sim = Simulation::new(p.clone(), colony_sim::initial::initial_state(&p).unwrap());
        let (mut max_step, mut worst, mut prev) = (0.0f64, 0.0f64, 0.0f64);
        let (mut removal_steps, mut removed_last, mut baseline) = (0, false, 0.0f64);
        while sim.num_cells() < cells as usize && sim.num_cells() > 0 && sim.state.time < 30.0 {
            let pos: std::collections::HashMap<u64, (f64, f64)> = (0..sim.num_cells())
                .map(|i| (sim.state.colony.id[i], (sim.state.colony.x[i], sim.state.colony.y[i])))
                .collect();
            let removed = sim.stats.removals;
            let dt = sim.step(1e9).unwrap();
            max_step = max_step.max(dt);
            // the fastest cell present before and after the step (a survivor, not a newborn)
            let c = &sim.state.colony;
            let speed = (0..c.len())
                .filter_map(|i| pos.get(&c.id[i]).map(|&(x, y)| ((c.x[i] - x).hypot(c.y[i] - y)) / dt))
                .fold(0.0f64, f64::max);
            // a removal ends a step: the next step is the first to move the survivors without the
            // removed cell; compare it with the step that removed it
            if removed_last && prev > 0.0 && sim.num_cells() >= 20 {
                removal_steps += 1;
                worst = worst.max(speed / prev);
            } else if prev > 0.0 && sim.num_cells() >= 20 {
                baseline = baseline.max(speed / prev);
            }
            removed_last = sim.stats.removals > removed;
            prev = speed;
        }
        let deaths = check_removals_against_death_times(&sim.state, &p, max_step);
        assert_eq!(removal::counts(&sim.state).0 as usize, deaths);
        assert!(deaths >= 10, "{integrator:?}: only {deaths} deaths");
        assert!(sim.num_cells() >= cells as usize, "{integrator:?}: the colony did not grow ({})", sim.num_cells());
        if integrator == IntegratorKind::Implicit {
            let diag = sim.integrator().diagnostics();
            let unconverged = diag.iter().find(|d| d.0 == "unconverged").unwrap().1;
            assert_eq!(unconverged, 0, "the implicit solve failed to converge");
        }
        eprintln!(
            "{integrator:?}: {deaths} deaths, {removal_steps} removal steps, worst speed ratio {worst:.3} \
             (after a step without removal: {baseline:.3})"
        );
        assert!(
            worst <= 2.0,
            "{integrator:?}: a removal step moved the survivors {worst}× faster than the step before"
        );
    }
}

/// An open channel (issue 20, item 3): one file of rods along x (no division noise, so the file
/// stays on the axis) in x ∈ [−L, L] fills it, then loses cells at its ends as fast as they are
/// born. Steady state: the file spans the box, so the total length inside is 2L up to the half
/// rods past each end (± l0) — N·⟨l⟩ = 2L within l0 — and the count stops growing.
#[test]
fn a_file_of_rods_in_an_open_channel_reaches_the_steady_count_2l_over_the_mean_length() {
    let half = 8.0;
    let p = Params {
        aspect_ratio: 10.0,
        seed: 2,
        division_noise: 0.0,
        max_cells: 1000,
        outflow: Some(Outflow { x_min: Some(-half), x_max: Some(half), y_min: None, y_max: None }),
        ..Params::default()
    };
    let mut sim = Simulation::new(p.clone(), colony_sim::initial::initial_state(&p).unwrap());
    sim.advance_to(4.0, 1000).unwrap();
    let (mut n_sum, mut l_sum, mut samples) = (0.0, 0.0, 0.0);
    let (mut n_min, mut n_max) = (usize::MAX, 0);
    let mut halves = [0.0; 2];
    let outflows0 = removal::counts(&sim.state).1;
    let born0 = sim.state.lineage.records.len();
    let n0 = sim.num_cells();
    for k in 1..=100 {
        sim.advance_to(4.0 + 0.1 * k as f64, 1000).unwrap();
        let c = &sim.state.colony;
        assert!(c.y.iter().all(|&y| y == 0.0) && c.theta.iter().all(|&t| t == 0.0), "the file left the axis");
        assert!(c.x.iter().all(|&x| x.abs() <= half), "a centre outside the box");
        n_sum += c.len() as f64;
        halves[(k - 1) / 50] += c.len() as f64 / 50.0;
        l_sum += c.total_length();
        samples += 1.0;
        n_min = n_min.min(c.len());
        n_max = n_max.max(c.len());
    }
    let (n_mean, total_mean) = (n_sum / samples, l_sum / samples);
    let mean_length = total_mean / n_mean;
    let outflows = removal::counts(&sim.state).1 - outflows0;
    // two new records per division: births = removals + change in N
    let divisions = (sim.state.lineage.records.len() - born0) / 2;
    eprintln!(
        "L = {half}: N = {n_mean:.2} (range {n_min}..{n_max}), ⟨l⟩ = {mean_length:.4}, 2L/⟨l⟩ = {:.2}, \
         Σl = {total_mean:.3}; {divisions} divisions, {outflows} outflows over 10 time units; N = {:.2} then {:.2}",
        2.0 * half / mean_length,
        halves[0],
        halves[1]
    );
    assert!((total_mean - 2.0 * half).abs() <= 1.0, "Σl = {total_mean}, expected 2L = {} ± l0", 2.0 * half);
    assert!((n_mean - 2.0 * half / mean_length).abs() <= 1.0 / mean_length);
    assert_eq!(divisions as i64 - outflows as i64, sim.num_cells() as i64 - n0 as i64, "births ≠ removals + ΔN");
    // steady: the mean count over the first and second 5 time units agree within a cell while
    // more than 5 files' worth of cells flow out (N jumps by one at each division and outflow)
    assert!(outflows as f64 > 5.0 * n_mean, "{outflows} outflows");
    assert!((halves[0] - halves[1]).abs() <= 1.0, "N {} then {}", halves[0], halves[1]);
    assert!(n_max - n_min <= n_mean as usize / 2, "N between {n_min} and {n_max}");
    assert_eq!(removal::counts(&sim.state).0, 0);
}

/// A run with deaths and outflow killed mid-way (a panic in its progress callback, after a
/// frame no checkpoint follows) and resumed ends with the trajectory, lineage and removal counts
/// of the uninterrupted run, byte for byte, with deaths and outflows both before and after the
/// checkpoint it resumed from.
#[test]
fn a_resume_across_deaths_and_outflows_is_bit_identical() {
    let params = Params {
        aspect_ratio: 5.0,
        max_cells: 150,
        max_time: 6.0,
        frame_interval: 0.1,
        checkpoint_every: 2,
        seed: 9,
        strains: vec![strain("A", 0.3), strain("B", 0.6)],
        outflow: Some(Outflow { x_min: None, x_max: Some(1.5), y_min: Some(-2.0), y_max: None }),
        ..Params::default()
    };
    let KilledAndResumed { reference, done, checkpoint: ck, resumed, dir: _dir } = kill_and_resume(&params, 25);
    assert_eq!(ck.frames_written, 24);
    let (d_ck, o_ck) = removal::counts(&ck.state);
    let (deaths, outflows) = (done.deaths.unwrap(), done.outflows.unwrap());
    assert_eq!((resumed.deaths, resumed.outflows, resumed.steps), (done.deaths, done.outflows, done.steps));
    assert!(d_ck >= 1 && deaths > d_ck, "deaths: {d_ck} at the checkpoint, {deaths} at the end");
    assert!(o_ck >= 1 && outflows > o_ck, "outflows: {o_ck} at the checkpoint, {outflows} at the end");
    // the lineage file carries the removals, parsed back by colony-format
    let (rows, _) = colony_format::lineage::read_csv(&reference.join("lineage.csv")).unwrap();
    let count = |why| rows.iter().filter(|r| r.removal_reason == Some(why)).count() as u64;
    assert_eq!((count(RemovalReason::Death), count(RemovalReason::Outflow)), (deaths, outflows));
    assert!(rows.iter().all(|r| r.removal_time.is_some() == r.removal_reason.is_some()));
    // and the trajectory's last frame holds exactly the cells alive at the end
    let reader = colony_format::TrajectoryReader::open(&reference.join("trajectory.gsd")).unwrap();
    let last = reader.read(reader.frame_count() - 1).unwrap();
    let alive = rows.iter().filter(|r| r.division_time.is_none() && r.removal_time.is_none()).count();
    assert_eq!(last.len(), alive);
    assert_eq!(done.cells, alive);
}

/// A run whose every cell dies stops with its last frame empty, and says why.
#[test]
fn a_colony_that_dies_out_stops_with_an_empty_frame() {
    use colony_format::lock::RunLock;
    use colony_sim::run;
    let params = Params {
        aspect_ratio: 5.0,
        max_time: 50.0,
        frame_interval: 0.5,
        seed: 3,
        strains: vec![strain("A", 6.0)],
        ..Params::default()
    };
    let tmp = tempfile::tempdir().unwrap();
    let lock = RunLock::acquire(tmp.path()).unwrap();
    let state = colony_sim::initial::initial_state(&params).unwrap();
    let done = run::start(params, state, &lock, &mut |_: &run::Progress| {}).unwrap();
    assert_eq!((done.cells, done.stop_reason.as_str()), (0, "no live cells left"));
    assert!(done.time < 50.0 && done.deaths == Some(1 + done.divisions), "{done:?}");
    let reader = colony_format::TrajectoryReader::open(&tmp.path().join("trajectory.gsd")).unwrap();
    assert_eq!(reader.read(reader.frame_count() - 1).unwrap().len(), 0);
}
