//! Strain assignment at N0 (issue 19): once the colony first holds N0 cells its live cells get
//! strains at random with given fractions, in angular sectors, or as one mutant at the rim, the
//! centre or a random cell. Each checked against what it means geometrically or statistically.

use colony_sim::assignment::{assign_once, AssignMode, Assignment, MutantPlace};
use colony_sim::division::divide_ready;
use colony_sim::growth::{grow, newborn_growth_rate};
use colony_sim::initial::{state_of_strains, InitialRod};
use colony_sim::params::Params;
use colony_sim::strain::Strain;
use colony_sim::{Simulation, State};

fn two_strains(assign: Assignment) -> Params {
    let strain =
        |name: &str, f: f64| Strain { name: name.into(), growth_factor: f, division_length: 1.0, death_rate: 0.0 };
    let p = Params {
        aspect_ratio: 5.0,
        max_cells: 10_000,
        seed: 7,
        strains: vec![strain("A", 1.0), strain("B", 1.25)],
        assign_strains: Some(assign),
        ..Params::default()
    };
    p.validate().unwrap();
    p
}

fn assignment(at_cells: u64, mode: AssignMode, fractions: &[f64], place: MutantPlace) -> Assignment {
    Assignment { at_cells, mode, fractions: fractions.to_vec(), mutant: 1, place }
}

fn founder(p: &Params) -> State {
    state_of_strains(&[InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: 0.5 }], &[0], &p.traits(), p.seed)
}

/// A colony with mechanics grown until the strains are assigned.
fn grown_to_assignment(p: &Params) -> Simulation {
    let mut sim = Simulation::new(p.clone(), founder(p));
    while sim.state.strains_assigned_at.is_none() {
        sim.step(1.0).unwrap();
    }
    sim
}

fn centroid(s: &State) -> (f64, f64) {
    let n = s.colony.len() as f64;
    (s.colony.x.iter().sum::<f64>() / n, s.colony.y.iter().sum::<f64>() / n)
}

/// Fractions: each live cell is of strain k with probability f_k (binomial test at 4 standard
/// deviations over 4,000 cells), takes the new strain's growth rate (f × its own draw), and its
/// lineage row says so; it happens once, and newborns after it inherit.
#[test]
fn fractions_assign_each_cell_at_random_once() {
    let p = two_strains(assignment(4000, AssignMode::Fractions, &[0.3, 0.7], MutantPlace::Random));
    let mut s = founder(&p);
    // growth and division alone (mechanics does not enter the assignment by fractions)
    while s.strains_assigned_at.is_none() {
        grow(&mut s.colony, 1e-3);
        s.time += 1e-3;
        divide_ready(&mut s, &p);
        assert_eq!(s.colony.strain.iter().max(), Some(&0), "assigned before N0");
        assign_once(&mut s, p.assign_strains.as_ref().unwrap(), &p.traits(), p.seed);
    }
    let n = s.colony.len() as f64;
    assert!(n >= 4000.0);
    let b = s.colony.strain.iter().filter(|&&k| k == 1).count() as f64;
    let sd = (n * 0.7 * 0.3).sqrt();
    assert!((b - 0.7 * n).abs() < 4.0 * sd, "{b} of {n} of strain B, expected {} ± {sd}", 0.7 * n);
    for (i, &id) in s.colony.id.iter().enumerate() {
        let k = s.colony.strain[i];
        let g = p.traits().growth_factor[k as usize] * newborn_growth_rate(p.seed, id);
        assert_eq!(s.colony.growth_rate[i], g);
        assert_eq!((s.lineage.get(id).strain, s.lineage.get(id).growth_rate), (k, g));
    }
    let before: Vec<u32> = s.colony.strain.clone();
    assert!(!assign_once(&mut s, p.assign_strains.as_ref().unwrap(), &p.traits(), p.seed), "assigned twice");
    assert_eq!(s.colony.strain, before);
}

/// Sectors of 1/2 and 1/2: strain A is exactly the cells whose centres lie above the centroid
/// (angle in [0, π)), strain B those below, in a colony grown with mechanics.
#[test]
fn half_sectors_split_the_colony_along_its_centroid() {
    let p = two_strains(assignment(150, AssignMode::Sectors, &[0.5, 0.5], MutantPlace::Random));
    let sim = grown_to_assignment(&p);
    let s = &sim.state;
    let (_, cy) = centroid(s);
    let mut counts = [0; 2];
    for i in 0..s.colony.len() {
        let above = s.colony.y[i] >= cy;
        assert_eq!(
            s.colony.strain[i],
            if above { 0 } else { 1 },
            "cell {} at y − cy = {}",
            s.colony.id[i],
            s.colony.y[i] - cy
        );
        counts[s.colony.strain[i] as usize] += 1;
    }
    assert!(counts.iter().all(|&c| c > 30), "{counts:?}");
}

/// One mutant: exactly one cell changes, farthest from the centroid (rim) or nearest (centre);
/// at random, different seeds pick different cells.
#[test]
fn a_single_mutant_sits_where_it_was_asked() {
    for place in [MutantPlace::Rim, MutantPlace::Centre] {
        let p = two_strains(assignment(100, AssignMode::Mutant, &[], place));
        let sim = grown_to_assignment(&p);
        let s = &sim.state;
        let mutants: Vec<usize> = (0..s.colony.len()).filter(|&i| s.colony.strain[i] == 1).collect();
        assert_eq!(mutants.len(), 1, "{place:?}");
        let (cx, cy) = centroid(s);
        let r = |i: usize| ((s.colony.x[i] - cx).powi(2) + (s.colony.y[i] - cy).powi(2)).sqrt();
        let rs: Vec<f64> = (0..s.colony.len()).map(r).collect();
        let m = r(mutants[0]);
        match place {
            MutantPlace::Rim => assert!(rs.iter().all(|&x| x <= m), "rim mutant at r = {m}"),
            _ => assert!(rs.iter().all(|&x| x >= m), "centre mutant at r = {m}"),
        }
    }
    let picked: std::collections::BTreeSet<u64> = (1..=6u64)
        .map(|seed| {
            let p = Params { seed, ..two_strains(assignment(20, AssignMode::Mutant, &[], MutantPlace::Random)) };
            let sim = grown_to_assignment(&p);
            let c = &sim.state.colony;
            assert_eq!(c.strain.iter().filter(|&&k| k == 1).count(), 1);
            c.id[c.strain.iter().position(|&k| k == 1).unwrap()] - c.id.iter().min().unwrap()
        })
        .collect();
    assert!(picked.len() >= 3, "random mutants at offsets {picked:?}");
}

/// Bad `[assign_strains]` tables are errors naming the key.
#[test]
fn each_invalid_assignment_key_is_named() {
    let strains = "[[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\n";
    for (table, field, needle) in [
        (
            "[assign_strains]\nmode = \"fractions\"\nfractions = [0.5, 0.5]\n",
            "`assign_strains`",
            "at least two strains",
        ),
        ("[assign_strains]\nmode = \"stripes\"\n", "`assign_strains.mode`", "fractions, sectors or mutant"),
        ("[assign_strains]\nfractions = [0.5, 0.5]\n", "`assign_strains.mode`", "fractions"),
        ("[assign_strains]\nmode = \"fractions\"\nfractions = [0.5]\n", "`assign_strains.fractions`", "2 numbers"),
        ("[assign_strains]\nmode = \"sectors\"\nfractions = [0.5, 0.6]\n", "`assign_strains.fractions`", "a sum of 1"),
        ("[assign_strains]\nmode = \"sectors\"\nfractions = [1.5, -0.5]\n", "`assign_strains.fractions`", "≥ 0"),
        ("[assign_strains]\nmode = \"mutant\"\n", "`assign_strains.mutant`", "mode = mutant"),
        ("[assign_strains]\nmode = \"mutant\"\nmutant = \"C\"\n", "`assign_strains.mutant`", "A, B"),
        ("[assign_strains]\nmode = \"mutant\"\nmutant = \"B\"\nplace = \"edge\"\n", "`assign_strains.place`", "rim"),
        ("[assign_strains]\nmode = \"mutant\"\nmutant = \"B\"\nat_cells = 0\n", "`assign_strains.at_cells`", "≥ 1"),
        (
            "max_cells = 50\n[assign_strains]\nmode = \"mutant\"\nmutant = \"B\"\n",
            "`assign_strains.at_cells`",
            "max_cells = 50",
        ),
        (
            "[assign_strains]\nmode = \"mutant\"\nmutant = \"B\"\nwhen = 3\n",
            "`assign_strains.when`",
            "one of: at_cells",
        ),
    ] {
        let text = if field == "`assign_strains`" { table.to_string() } else { format!("{table}{strains}") };
        let e = Params::from_toml_str(&text).unwrap_err().to_string();
        assert!(e.contains(field) && e.contains(needle), "{text}: {e}");
    }
    let p = Params::from_toml_str(&format!(
        "[assign_strains]\nmode = \"mutant\"\nmutant = \"B\"\nplace = \"rim\"\n{strains}"
    ))
    .unwrap();
    assert_eq!(
        p.assign_strains,
        Some(Assignment {
            at_cells: 100,
            mode: AssignMode::Mutant,
            fractions: vec![],
            mutant: 1,
            place: MutantPlace::Rim
        })
    );
}
