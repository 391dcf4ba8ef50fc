//! Nutrient-limited growth (issue 20), each checked against an answer known independently:
//! a saturating nutrient (c∞/K → ∞) gives the colony without one; over a whole run the length
//! grown is the yield times the nutrient taken up, which is what left the reservoir; the field is
//! created, carried and re-laid as the colony grows.

use colony_sim::initial::{state_from_rods, InitialRod};
use colony_sim::nutrient::config::Nutrient;
use colony_sim::params::{IntegratorKind, Params};
use colony_sim::{Simulation, State};

fn founder(seed: u64) -> State {
    state_from_rods(&[InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.5 }], seed)
}

fn grow_to(params: Params, cells: usize, t_max: f64) -> Simulation {
    let seed = params.seed;
    let mut sim = Simulation::new(params, founder(seed));
    sim.advance_to(t_max, cells).unwrap();
    sim
}

/// c∞/K = 10¹²: every Monod factor is 1 − O(10⁻¹²), so the colony is the one without a nutrient
/// to within that. Explicit integrator: its step is a continuous function of the state, where the
/// implicit one's follows its Newton iteration counts, which a 10⁻¹² change can flip; and a founder
/// of length 0.5037, because from 0.5 the explicit and implicit steps can land the first division
/// exactly on l = 1, where any change decides the step it happens in.
#[test]
fn a_saturating_nutrient_gives_the_colony_without_one() {
    let base = Params { integrator: IntegratorKind::Explicit, aspect_ratio: 5.0, seed: 4, ..Params::default() };
    let saturated = Nutrient { c_inf: 1e12, half_saturation: 1.0, spacing: 0.5, margin: 1.0, ..Nutrient::default() };
    let run = |p: Params| {
        let rods = [InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.5037 }];
        let mut sim = Simulation::new(p, state_from_rods(&rods, 4));
        sim.advance_to(2.0, usize::MAX).unwrap();
        sim
    };
    let off = run(base.clone());
    let on = run(Params { nutrient: Some(saturated), ..base });
    let (a, b) = (&off.state.colony, &on.state.colony);
    assert_eq!((off.state.time, off.stats.steps), (on.state.time, on.stats.steps));
    assert_eq!(a.len(), b.len());
    assert!(a.len() >= 6, "{}", a.len());
    let mut ids: Vec<usize> = (0..a.len()).collect();
    ids.sort_by_key(|&i| a.id[i]);
    let mut jds: Vec<usize> = (0..b.len()).collect();
    jds.sort_by_key(|&i| b.id[i]);
    let mut worst: f64 = 0.0;
    for (&i, &j) in ids.iter().zip(&jds) {
        assert_eq!(a.id[i], b.id[j]);
        for (u, v) in [(a.x[i], b.x[j]), (a.y[i], b.y[j]), (a.theta[i], b.theta[j]), (a.length[i], b.length[j])] {
            worst = worst.max((u - v).abs());
        }
    }
    println!("{} cells, largest difference {worst:e}", a.len());
    assert!(worst < 1e-8, "largest difference {worst:e}");
    // and the factors were applied (not 1 exactly: the test would pass without a coupling otherwise)
    assert!(b.growth_factor.iter().all(|&f| f < 1.0 && f > 1.0 - 1e-9), "{:?}", &b.growth_factor[..4]);
}

/// Over a whole run with a limiting nutrient: Σ l(t) − Σ l(0) = Y × nutrient taken up (the
/// colony's own lengths against the stage's ledger, to rounding), and the nutrient taken up equals
/// what diffused out of the reservoir (the field solution's boundary flux, to solver tolerance).
#[test]
fn grown_length_is_yield_times_nutrient_taken_up_which_left_the_reservoir() {
    let n = Nutrient {
        diffusion: 2.0,
        c_inf: 1.0,
        half_saturation: 0.5,
        growth_yield: 0.7,
        margin: 1.0,
        spacing: 0.2,
        ..Nutrient::default()
    };
    let p = Params { aspect_ratio: 5.0, seed: 2, nutrient: Some(n.clone()), ..Params::default() };
    let l0 = founder(2).colony.total_length();
    let sim = grow_to(p, 150, 20.0);
    let f = sim.state.nutrient.as_ref().unwrap();
    let grown = sim.state.colony.total_length() - l0;
    assert!(grown > 50.0, "{grown}");
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    println!(
        "grown {grown} Y·consumed {} supplied {} consumed {}",
        n.growth_yield * f.consumed,
        f.supplied,
        f.consumed
    );
    assert!(rel(grown, n.growth_yield * f.consumed) < 1e-12, "{grown} vs {}", n.growth_yield * f.consumed);
    assert!(rel(f.supplied, f.consumed) < 1e-6, "supplied {} consumed {}", f.supplied, f.consumed);
    // the nutrient did limit growth: the inner cells grow slower than the outer ones, all below 1
    let c = &sim.state.colony;
    let mean = c.growth_factor.iter().sum::<f64>() / c.len() as f64;
    let min = c.growth_factor.iter().cloned().fold(1.0, f64::min);
    assert!(mean < 0.8 && min < 0.5 * mean, "mean {mean}, min {min}");
    // the grid grew with the colony, keeping the solution
    assert!(f.regrids >= 1 && f.solves == sim.stats.steps + 1, "{} regrids, {} solves", f.regrids, f.solves);
}

/// Bad `[nutrient]` keys and values are errors naming `nutrient.key`.
#[test]
fn bad_nutrient_tables_name_the_key() {
    for (text, needle) in [
        ("[nutrient]\ndifusion = 1.0", "nutrient.difusion"),
        ("[nutrient]\ndiffusion = 0.0", "nutrient.diffusion"),
        ("[nutrient]\ndiffusion = \"fast\"", "nutrient.diffusion"),
        ("[nutrient]\nc_inf = -1", "nutrient.c_inf"),
        ("[nutrient]\nyield = nan", "nutrient.yield"),
        ("[nutrient]\nspacing = 0.001", "nutrient.spacing"),
        ("[nutrient]\nmargin = 0.1", "nutrient.margin"),
        ("[nutrient]\nenabled = 1", "nutrient.enabled"),
        ("[nutrient]\noutput_every = -1", "nutrient.output_every"),
        ("nutrient = 3", "nutrient"),
    ] {
        let e = Params::from_toml_str(text).unwrap_err().to_string();
        assert!(e.contains(&format!("`{needle}`")), "{text}: {e}");
    }
    assert_eq!(Params::from_toml_str("[nutrient]\nenabled = false").unwrap(), Params::default());
    let p = Params::from_toml_str("[nutrient]\nyield = 2\nspacing = 0.5").unwrap();
    assert_eq!(p.nutrient, Some(Nutrient { growth_yield: 2.0, spacing: 0.5, ..Nutrient::default() }));
    // it survives run.json and the checkpoint's bincode
    assert_eq!(serde_json::from_str::<Params>(&serde_json::to_string(&p).unwrap()).unwrap(), p);
    assert_eq!(bincode::deserialize::<Params>(&bincode::serialize(&p).unwrap()).unwrap(), p);
}

/// Pressure-limited growth: a cell grows at g·max(0, 1 − p/p_c) with p = Σ|F|/l, here two rods
/// side by side at 0.8·d0 (one Hertz contact of overlap h = 0.2·d0, |F| = F0·√d0·h^{3/2}) and one
/// far away: with p_c = 2p the pair grows at half its rate and the free rod at its full rate; with
/// p_c = p/2 the pair does not grow.
#[test]
fn pressure_limits_growth_by_the_contact_force() {
    let d0 = 0.1;
    let rods = [
        InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.7 },
        InitialRod { x: 0.05, y: 0.8 * d0, theta: 0.0, length: 0.7 },
        InitialRod { x: 50.0, y: 0.0, theta: 0.3, length: 0.6 },
    ];
    let base = Params { integrator: IntegratorKind::Explicit, aspect_ratio: 1.0 / d0, ..Params::default() };
    let h: f64 = 0.2 * d0;
    let p = base.f0() * d0.sqrt() * h.powf(1.5) / 0.7;
    for (pc, pair_factor) in [(2.0 * p, 0.5), (0.5 * p, 0.0)] {
        let mut sim = Simulation::new(Params { growth_pressure: Some(pc), ..base.clone() }, state_from_rods(&rods, 1));
        let before = sim.state.colony.clone();
        let dt = sim.step(1e-6).unwrap();
        let c = &sim.state.colony;
        for i in 0..3 {
            let k = (0..3).find(|&k| before.id[k] == c.id[i]).unwrap();
            let want = if c.id[i] == 2 { 1.0 } else { pair_factor };
            let grown = c.length[i] - before.length[k];
            assert!(
                (c.growth_factor[i] - want).abs() < 1e-12,
                "cell {}: factor {} want {want}",
                c.id[i],
                c.growth_factor[i]
            );
            assert!((grown - want * before.growth_rate[k] * dt).abs() < 1e-15, "cell {}: grew {grown}", c.id[i]);
        }
    }
    // and p_c must be positive
    let e = Params::from_toml_str("growth_pressure = 0").unwrap_err().to_string();
    assert!(e.contains("`growth_pressure`"), "{e}");
}

/// `solve_every = k`: the field is solved at every k-th step only (and whenever the colony leaves
/// the grid), the cells sample the last solution in between. Against every-step solving on the
/// same colony: the ledger's first law still holds to rounding (each cell takes up what it grows
/// over Y, whatever field it samples), the reservoir's flux now lags the uptake (consumed −
/// supplied is the quasi-static lag, small but no longer at solver tolerance), the solves drop
/// about k-fold, and the colony reaches its size at about the same time.
#[test]
fn solving_every_kth_step_keeps_the_ledger_and_lags_the_reservoir_a_little() {
    let n = Nutrient {
        diffusion: 2.0,
        c_inf: 1.0,
        half_saturation: 0.5,
        growth_yield: 0.7,
        margin: 1.0,
        spacing: 0.2,
        ..Nutrient::default()
    };
    let every = |k: u64| {
        let p = Params {
            aspect_ratio: 5.0,
            seed: 2,
            nutrient: Some(Nutrient { solve_every: k, ..n.clone() }),
            ..Params::default()
        };
        grow_to(p, 150, 20.0)
    };
    let (one, five) = (every(1), every(5));
    let l0 = founder(2).colony.total_length();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    let f = five.state.nutrient.as_ref().unwrap();
    let grown = five.state.colony.total_length() - l0;
    assert!(rel(grown, n.growth_yield * f.consumed) < 1e-12, "{grown} vs {}", n.growth_yield * f.consumed);
    let lag = rel(f.supplied, f.consumed);
    println!("k = 5: lag (consumed − supplied)/consumed {lag:e}; times {} {}", one.state.time, five.state.time);
    assert!(lag > 1e-6 && lag < 0.05, "lag {lag}");
    let parts = &five.stats.nutrient_parts;
    assert!(parts.resamples > 0 && parts.solves + parts.resamples == five.stats.steps, "{parts:?}");
    assert!(f.solves * 3 < five.stats.steps, "{} solves in {} steps", f.solves, five.stats.steps);
    // every-step solving never re-samples
    assert_eq!(one.stats.nutrient_parts.resamples, 0);
    assert!(rel(five.state.time, one.state.time) < 0.05, "{} vs {}", five.state.time, one.state.time);
}

/// `solve_every` is checked and named in errors; it survives run.json and the checkpoint's
/// bincode, and a run.json written before it existed (no key) reads as 1.
#[test]
fn solve_every_is_checked_and_defaults_to_one() {
    for text in ["[nutrient]\nsolve_every = 0", "[nutrient]\nsolve_every = 1001", "[nutrient]\nsolve_every = 2.5"] {
        let e = Params::from_toml_str(text).unwrap_err().to_string();
        assert!(e.contains("`nutrient.solve_every`"), "{text}: {e}");
    }
    let p = Params::from_toml_str("[nutrient]\nsolve_every = 10").unwrap();
    assert_eq!(p.nutrient.as_ref().unwrap().solve_every, 10);
    assert_eq!(serde_json::from_str::<Params>(&serde_json::to_string(&p).unwrap()).unwrap(), p);
    assert_eq!(bincode::deserialize::<Params>(&bincode::serialize(&p).unwrap()).unwrap(), p);
    let d = Params::from_toml_str("[nutrient]\nyield = 2").unwrap();
    let json = serde_json::to_string(&d).unwrap().replace(",\"solve_every\":1", "");
    assert!(!json.contains("solve_every"), "{json}");
    assert_eq!(serde_json::from_str::<Params>(&json).unwrap(), d);
}
