//! Strains in the engine (issue 19), each checked against an answer known independently:
//! neutral labels change nothing, selection without mechanics follows Euler–Lotka, every
//! division happens at the strain's own length, and the checkpoint carries the strains so
//! that a resume is bit-identical.

use colony_sim::division::divide_ready;
use colony_sim::growth::grow;
use colony_sim::initial::{defect_patch, state_of_strains, InitialRod};
use colony_sim::params::{IntegratorKind, Params};
use colony_sim::strain::{Strain, Traits};
use colony_sim::{Simulation, State};

mod common;
use common::{euler_lotka_rate, grow_without_mechanics, kill_and_resume, slope, KilledAndResumed};

fn strain(name: &str, growth_factor: f64, division_length: f64) -> Strain {
    Strain { name: name.into(), growth_factor, division_length, death_rate: 0.0 }
}

/// Founders far apart along x (no contacts), of the given strains.
fn isolated_founders(strains: &[u32], traits: &Traits, seed: u64) -> State {
    let rods: Vec<InitialRod> = strains
        .iter()
        .enumerate()
        .map(|(k, &s)| InitialRod {
            x: 100.0 * k as f64,
            y: 0.0,
            theta: 0.0,
            length: 0.5 * traits.division_length[s as usize],
        })
        .collect();
    state_of_strains(&rods, strains, traits, seed)
}

/// Strain counts (A = 0, B = 1) of the live cells.
fn counts(state: &State) -> [usize; 2] {
    let b = state.colony.strain.iter().filter(|&&s| s == 1).count();
    [state.colony.len() - b, b]
}

/// Selection without mechanics: ln(N_B/N_A) grows with slope λ_B − λ_A, each the Euler–Lotka
/// rate of its strain (λ·(f_B − f_A) for a growth-factor difference, with λ = 1.308 the wild
/// type's; λ·(1/L_B − 1/L_A) for a division-length difference). 32 A founders against one B
/// founder keep both counts in the thousands over the fitted window.
#[test]
fn selection_without_mechanics_follows_euler_lotka() {
    let lam = euler_lotka_rate(1.0, 1.0);
    assert!((lam - 1.308).abs() < 1e-3, "wild-type Euler–Lotka rate {lam}");
    for (b, seed) in [(strain("B", 1.5, 1.0), 5u64), (strain("B", 1.0, 0.5), 6)] {
        let params = Params { seed, strains: vec![strain("A", 1.0, 1.0), b.clone()], ..Params::default() };
        let traits = params.traits();
        let mut founders = vec![0u32; 32];
        founders.push(1);
        let mut state = isolated_founders(&founders, &traits, seed);
        let mut samples = Vec::new();
        let dt = 1e-3;
        grow_without_mechanics(&mut state, &params, dt, f64::INFINITY, 400_000, |s| {
            let [na, nb] = counts(s);
            if na >= 2000 && nb >= 2000 {
                samples.push((s.time, (nb as f64 / na as f64).ln()));
            }
        });
        let measured = slope(&samples);
        let expected = euler_lotka_rate(b.growth_factor, b.division_length) - lam;
        let window = samples.last().unwrap().0 - samples[0].0;
        // The fitted window is ≈ 2 l0/g long with both counts ≥ 2000. Seeds 1–8 gave −0.80 % …
        // +0.73 % for both cases (standard deviation 0.45 %, 2026-12-23): 2.5 % is over 5 of them.
        eprintln!(
            "f_B = {}, L_B = {}: slope {measured:.4} over {window:.2} l0/g, Euler–Lotka {expected:.4} ({:+.2} %)",
            b.growth_factor,
            b.division_length,
            100.0 * (measured / expected - 1.0)
        );
        assert!(window > 1.5, "window {window}");
        assert!((measured - expected).abs() < 0.025 * expected, "slope {measured}, Euler–Lotka {expected}");
    }
    // the two cases are λ·Δf = 0.5·λ and λ·(1/L_B − 1/L_A) = λ exactly: the rate scales with f/L
    assert!((euler_lotka_rate(1.5, 1.0) - 1.5 * lam).abs() < 1e-9);
    assert!((euler_lotka_rate(1.0, 0.5) - 2.0 * lam).abs() < 1e-9);
}

/// Every division of a strain happens at its own division length (within one step's growth),
/// both daughters are half the mother, inherit her strain, and draw f × U[1/2, 3/2).
#[test]
fn each_strain_divides_at_its_own_length_and_daughters_inherit_it() {
    let params = Params {
        seed: 3,
        strains: vec![strain("A", 1.0, 1.0), strain("B", 1.5, 0.75), strain("C", 0.8, 2.0)],
        ..Params::default()
    };
    let traits = params.traits();
    // Euler–Lotka rates 1.31, 2.62 and 0.52: more founders of the slow strains, so that each
    // strain divides a few hundred times before the fast one fills the colony
    let founders: Vec<u32> = [vec![1], vec![0; 8], vec![2; 64]].concat();
    let mut state = isolated_founders(&founders, &traits, 3);
    let dt = 1e-3;
    let mut divisions = [0usize; 3];
    while divisions.iter().any(|&d| d < 200) {
        assert!(state.colony.len() < 100_000, "{divisions:?}");
        grow(&mut state.colony, dt);
        state.time += dt;
        let before: std::collections::HashMap<u64, (f64, f64, u32)> = (0..state.colony.len())
            .map(|i| {
                (state.colony.id[i], (state.colony.length[i], state.colony.growth_rate[i], state.colony.strain[i]))
            })
            .collect();
        for i in divide_ready(&mut state, &params) {
            let c = &state.colony;
            let daughter = c.id[i];
            let mother = state.lineage.get(daughter).parent.unwrap();
            let (l, g, s) = before[&mother];
            let length = traits.division_length[s as usize];
            assert!(l >= length && l < length + g * dt + 1e-12, "strain {s} divided at {l}, not at {length}");
            assert_eq!(c.length[i], 0.5 * l);
            let sister = daughter + 1;
            let j = c.id.iter().position(|&id| id == sister).unwrap();
            assert_eq!(c.length[j], 0.5 * l);
            for (k, id) in [(i, daughter), (j, sister)] {
                assert_eq!(c.strain[k], s);
                assert_eq!(state.lineage.get(id).strain, s);
                let f = traits.growth_factor[s as usize];
                assert!(c.growth_rate[k] >= 0.5 * f && c.growth_rate[k] < 1.5 * f, "{}", c.growth_rate[k]);
            }
            divisions[s as usize] += 1;
        }
        for i in 0..state.colony.len() {
            assert!(state.colony.length[i] < traits.division_length[state.colony.strain[i] as usize]);
        }
    }
    assert!(divisions.iter().all(|&d| d >= 200), "{divisions:?}");
}

/// A patch of touching rods, strains alternating.
fn patch(params: &Params) -> State {
    let rods = defect_patch(&Params { defect_radius: 1.0, ..params.clone() }, 0.5);
    let strains: Vec<u32> = (0..rods.len() as u32).map(|k| k % params.traits().len() as u32).collect();
    state_of_strains(&rods, &strains, &params.traits(), params.seed)
}

/// Neutral labels do nothing: two strains with the wild type's traits, assigned alternately to
/// a patch of touching rods, give the positions of the run without a strain table bit for bit
/// (with both integrators, through divisions and neighbour-list rebuilds).
#[test]
fn two_strains_with_identical_traits_are_the_one_strain_run_bit_for_bit() {
    for integrator in [IntegratorKind::Implicit, IntegratorKind::Explicit] {
        let one = Params { integrator, aspect_ratio: 5.0, seed: 4, ..Params::default() };
        let two = Params { strains: vec![strain("A", 1.0, 1.0), strain("B", 1.0, 1.0)], ..one.clone() };
        let (mut a, mut b) = (Simulation::new(one.clone(), patch(&one)), Simulation::new(two.clone(), patch(&two)));
        assert_eq!(a.state.colony.strain.iter().max(), Some(&0));
        assert_eq!(b.state.colony.strain.iter().max(), Some(&1));
        let n0 = a.num_cells();
        let t_end = if integrator == IntegratorKind::Implicit { 1.5 } else { 1.0 };
        a.advance_to(t_end, 10 * n0).unwrap();
        b.advance_to(t_end, 10 * n0).unwrap();
        eprintln!("{integrator:?}: {n0} → {} cells", a.num_cells());
        assert!(a.num_cells() > 2 * n0, "{integrator:?}: only {} divisions", a.num_cells() - n0);
        let (ca, cb) = (&a.state.colony, &b.state.colony);
        assert_eq!(ca.id, cb.id, "{integrator:?}");
        for (u, v) in [(&ca.x, &cb.x), (&ca.y, &cb.y), (&ca.theta, &cb.theta), (&ca.length, &cb.length)] {
            assert!(u.iter().zip(v).all(|(p, q)| p.to_bits() == q.to_bits()), "{integrator:?}");
        }
        assert_eq!(a.state.time.to_bits(), b.state.time.to_bits());
        // and the labels followed the cells: each cell has its founder's strain
        for (i, &id) in cb.id.iter().enumerate() {
            let mut f = id;
            while let Some(p) = b.state.lineage.get(f).parent {
                f = p;
            }
            assert_eq!(cb.strain[i] as u64, f % 2);
        }
    }
}

/// A run with strains killed mid-way (a panic in its progress callback, after a frame that no
/// checkpoint follows) and resumed ends with the trajectory and lineage of the uninterrupted
/// run byte for byte; the checkpoint carries each cell's strain. Also across an assignment of
/// strains at N0 that happens after the resume.
#[test]
fn a_resumed_run_with_strains_is_bit_identical_and_the_checkpoint_carries_them() {
    use colony_sim::assignment::{AssignMode, Assignment, MutantPlace};
    let plain = Params {
        aspect_ratio: 5.0,
        max_cells: 120,
        frame_interval: 0.1,
        checkpoint_every: 2,
        seed: 9,
        strains: vec![strain("A", 1.0, 1.0), strain("B", 1.5, 0.75)],
        ..Params::default()
    };
    let at_n0 = Assignment {
        at_cells: 40,
        mode: AssignMode::Fractions,
        fractions: vec![0.5, 0.5],
        mutant: 0,
        place: MutantPlace::Random,
    };
    let assigned = Params { assign_strains: Some(at_n0), ..plain.clone() };
    for params in [plain, assigned] {
        resume_is_bit_identical(&params);
    }
}

fn resume_is_bit_identical(params: &Params) {
    // killed with 11 frames written, the last checkpoint taken after the 10th
    let KilledAndResumed { reference, checkpoint: ck, dir: _dir, .. } = kill_and_resume(params, 11);
    assert_eq!(ck.frames_written, 10);
    let c = &ck.state.colony;
    assert!(c.strain.contains(&0) && c.strain.contains(&1), "{:?}", c.strain);
    for (i, &id) in c.id.iter().enumerate() {
        assert_eq!(c.strain[i], ck.state.lineage.get(id).strain);
    }
    // an assignment at N0 was still ahead of the killed run, and is behind the finished one
    let done = colony_sim::run::checkpoint::load(&reference.join("checkpoint.bin")).unwrap();
    if params.assign_strains.is_some() {
        assert_eq!(ck.state.strains_assigned_at, None);
        assert!(done.state.strains_assigned_at.is_some());
    }
    // what was written carries the strains: the lineage's column and the GSD's types
    let lineage = std::fs::read_to_string(reference.join("lineage.csv")).unwrap();
    assert!(lineage.starts_with("cell_id,parent_id,birth_time,division_time,generation,growth_rate,strain\n"));
    let reader = colony_format::TrajectoryReader::open(&reference.join("trajectory.gsd")).unwrap();
    let frame = reader.read(reader.frame_count() - 1).unwrap();
    assert_eq!(frame.strain_names, Some(vec!["A".to_string(), "B".to_string()]));
    assert_eq!(frame.strain.as_ref().map(|s| s.len()), Some(frame.len()));
}

/// Mutation: over many divisions the fraction of daughters of strain-i mothers born of strain j
/// matches M[i][j] (a binomial test at 4 standard deviations: the draws are deterministic, so
/// this either always passes or always fails); a zero entry never fires, and a mutant grows at
/// its new strain's rate from birth.
#[test]
fn mutant_daughters_follow_the_mutation_matrix() {
    let m = vec![vec![0.0, 0.1, 0.05], vec![0.2, 0.0, 0.0], vec![0.0, 0.0, 0.0]];
    let params = Params {
        seed: 11,
        strains: vec![strain("A", 1.0, 1.0), strain("B", 1.0, 1.0), strain("C", 0.5, 1.0)],
        mutation: m.clone(),
        ..Params::default()
    };
    params.validate().unwrap();
    let traits = params.traits();
    let mut state = isolated_founders(&[0, 0, 1, 2], &traits, 11);
    grow_without_mechanics(&mut state, &params, 1e-3, f64::INFINITY, 60_000, |_| {});
    let mut born = [[0u64; 3]; 3];
    for r in &state.lineage.records {
        if let Some(p) = r.parent {
            born[state.lineage.get(p).strain as usize][r.strain as usize] += 1;
            let g = colony_sim::growth::newborn_growth_rate(params.seed, r.id);
            assert_eq!(r.growth_rate, traits.growth_factor[r.strain as usize] * g, "cell {}", r.id);
        }
    }
    for i in 0..3 {
        let n: u64 = born[i].iter().sum();
        assert!(n > 2_000, "{born:?}");
        for j in 0..3 {
            let p = if i == j { 1.0 - m[i].iter().sum::<f64>() } else { m[i][j] };
            let (k, mean) = (born[i][j] as f64, n as f64 * p);
            let sd = (n as f64 * p * (1.0 - p)).sqrt();
            eprintln!("{i} → {j}: {k} of {n} daughters, expected {mean:.1} ± {sd:.1}");
            if p == 0.0 {
                assert_eq!(k, 0.0, "{i} → {j} has probability 0");
            } else {
                assert!((k - mean).abs() < 4.0 * sd.max(1.0), "{i} → {j}: {k} of {n}, expected {mean} ± {sd}");
            }
        }
    }
    // every live cell is of its lineage record's strain
    for (i, &id) in state.colony.id.iter().enumerate() {
        assert_eq!(state.colony.strain[i], state.lineage.get(id).strain);
    }
}

/// Neutral labels with mutation: two strains of the wild type's traits that mutate into each
/// other (so the labels change throughout the run) give the one-strain run's positions bit for
/// bit.
#[test]
fn neutral_mutation_changes_nothing_but_the_labels() {
    let one = Params { aspect_ratio: 5.0, seed: 4, ..Params::default() };
    let two = Params {
        strains: vec![strain("A", 1.0, 1.0), strain("B", 1.0, 1.0)],
        mutation: vec![vec![0.0, 0.3], vec![0.2, 0.0]],
        ..one.clone()
    };
    two.validate().unwrap();
    let (mut a, mut b) = (Simulation::new(one.clone(), patch(&one)), Simulation::new(two.clone(), patch(&two)));
    a.advance_to(1.5, 1000).unwrap();
    b.advance_to(1.5, 1000).unwrap();
    let (ca, cb) = (&a.state.colony, &b.state.colony);
    assert_eq!(ca.id, cb.id);
    for (u, v) in [(&ca.x, &cb.x), (&ca.y, &cb.y), (&ca.theta, &cb.theta), (&ca.length, &cb.length)] {
        assert!(u.iter().zip(v).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
    let mutants = b
        .state
        .lineage
        .records
        .iter()
        .filter(|r| r.parent.is_some_and(|p| b.state.lineage.get(p).strain != r.strain))
        .count();
    assert!(mutants > 10, "{mutants} mutants");
}

/// Selection with mechanics on (opt-in, ≈ 1 min): the same Euler–Lotka slope from isolated
/// colonies grown by the full engine (implicit integrator, contacts within each colony), since
/// growth does not depend on pressure. `cargo test --release -p colony-sim --test strains --
/// --ignored`; result in docs/MODEL.md, "Strains".
#[test]
#[ignore]
fn selection_with_mechanics_follows_euler_lotka() {
    let seed = 12;
    let params = Params {
        aspect_ratio: 5.0,
        seed,
        strains: vec![strain("A", 1.0, 1.0), strain("B", 1.5, 1.0)],
        ..Params::default()
    };
    let mut founders = vec![0u32; 16];
    founders.push(1);
    let mut sim = Simulation::new(params.clone(), isolated_founders(&founders, &params.traits(), seed));
    let mut samples = Vec::new();
    while sim.num_cells() < 12_000 {
        sim.step(0.01).unwrap();
        let [na, nb] = counts(&sim.state);
        if na >= 500 && nb >= 500 {
            samples.push((sim.state.time, (nb as f64 / na as f64).ln()));
        }
    }
    let measured = slope(&samples);
    let expected = euler_lotka_rate(1.5, 1.0) - euler_lotka_rate(1.0, 1.0);
    let window = samples.last().unwrap().0 - samples[0].0;
    eprintln!(
        "with mechanics: slope {measured:.4} over {window:.2} l0/g, Euler–Lotka {expected:.4} ({:+.2} %)",
        100.0 * (measured / expected - 1.0)
    );
    assert!((measured - expected).abs() < 0.05 * expected, "slope {measured}, Euler–Lotka {expected}");
}

/// A daughter that mutates to a strain shorter than herself divides again at the next division
/// stages, until her descendants are shorter than their division length; total length is
/// conserved.
#[test]
fn a_mutant_longer_than_its_division_length_divides_until_shorter() {
    let params = Params {
        strains: vec![strain("long", 1.0, 2.0), strain("short", 1.0, 0.5)],
        mutation: vec![vec![0.0, 1.0], vec![0.0, 0.0]],
        ..Params::default()
    };
    params.validate().unwrap();
    let rods = [InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 2.0 }];
    let mut state = state_of_strains(&rods, &[0], &params.traits(), 1);
    let mut sizes = Vec::new();
    for _ in 0..4 {
        divide_ready(&mut state, &params);
        sizes.push(state.colony.len());
        assert_eq!(state.colony.total_length(), 2.0);
    }
    // 2.0 → two mutants of 1.0 → four of 0.5 (≥ 0.5: again) → eight of 0.25, then no more
    assert_eq!(sizes, vec![2, 4, 8, 8]);
    assert!(state.colony.strain.iter().all(|&s| s == 1));
    assert!(state.colony.length.iter().all(|&l| l == 0.25));
}
