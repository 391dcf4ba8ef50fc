//! Lineage validation, τ on a hand-built tree, LCA against a naive parent walk,
//! τ_i on a hand-placed frame, and the 25,000-cell timing.

use colony_analysis::alleles::splitmix64;
use colony_analysis::lineage::{parse_lineage_csv, Lineage, LineageError, LineageRecord, MissingParents};
use colony_analysis::phylo::{tau_map, tau_versus_time, write_tau_cells_csv, Phylo, PhyloError, TauParams};
use colony_analysis::{Rod, Snapshot};
use proptest::prelude::*;
use std::f64::consts::PI;

const HEADER: &str = "cell_id,parent_id,birth_time,division_time,generation,growth_rate";

/// 0 → {1, 2}; 1 → {3, 4}; 2 → {5, 6}; 3 → {7, 8}; second founder 10 → {11, 12}.
/// Rows deliberately not in parent-first order.
fn hand_tree() -> Lineage {
    let rows = [
        "7,3,2.0,,3,1.0",
        "8,3,2.0,,3,1.0",
        "3,1,1.0,2.0,2,1.0",
        "0,,0.0,0.5,0,1.0",
        "1,0,0.5,1.0,1,1.0",
        "2,0,0.5,1.1,1,1.0",
        "4,1,1.0,,2,1.0",
        "5,2,1.1,,2,1.0",
        "6,2,1.1,,2,1.0",
        "10,,0.0,0.7,0,1.0",
        "11,10,0.7,,1,1.0",
        "12,10,0.7,,1,1.0",
    ];
    parse_lineage_csv(&format!("{HEADER}\r\n{}\r\n", rows.join("\r\n")), "hand.csv").unwrap()
}

#[test]
fn hand_built_tau() {
    let lin = hand_tree();
    let ph = Phylo::new(&lin);
    let n = |id| lin.node(id).unwrap();
    let tau = |a, b| ph.tau(n(a), n(b));
    assert_eq!(tau(7, 8), Some(2)); // sisters
    assert_eq!(tau(3, 4), Some(2)); // sisters
    assert_eq!(tau(7, 4), Some(3)); // niece – aunt: 2 up to 1, 1 down
    assert_eq!(tau(7, 5), Some(5)); // 3 up to 0, 2 down
    assert_eq!(tau(4, 5), Some(4)); // first cousins: twice the 2 generations to 0
    assert_eq!(tau(3, 0), Some(2)); // grandmother
    assert_eq!(tau(7, 7), Some(0));
    assert_eq!(tau(11, 12), Some(2));
    assert_eq!(tau(7, 11), None); // different founders
    assert_eq!(ph.lca(n(8), n(4)), Some(n(1)));
    assert_eq!(lin.depth(n(7)), 3);
    let r = lin.record(n(3));
    assert_eq!((r.parent_id, r.division_time, r.generation, r.birth_time), (Some(1), Some(2.0), Some(2), Some(1.0)));
    assert_eq!(lin.record(n(7)).division_time, None);
    let order = lin.topological_order();
    let pos = |id| order.iter().position(|&k| k == n(id)).unwrap();
    assert!(pos(0) < pos(1) && pos(1) < pos(3) && pos(3) < pos(7));
}

#[test]
fn tau_map_on_hand_placed_cells() {
    let lin = hand_tree();
    let ph = Phylo::new(&lin);
    // λ = 10π with d0 = 0.1 gives r_cut = 1.
    let p = TauParams { lambda: 10.0 * PI, l0: 1.0 };
    assert!((p.r_cut(0.1) - 1.0).abs() < 1e-12);
    let place = [(7, 0.0), (8, 0.5), (4, 1.2), (5, 5.0), (6, 5.5), (11, 5.9)];
    let rods = place.iter().map(|&(id, x)| Rod { id: Some(id), ..Rod::new(x, 0.0, 0.0, 0.5) }).collect();
    let res = tau_map(&Snapshot::new(rods, 0.1, 4.0), &lin, &ph, &p).unwrap();
    // Pairs within 1: (7,8) τ2, (8,4) τ3, (5,6) τ2, (6,11) and (5,11) unrelated.
    let taus: Vec<Option<f64>> = res.cells.iter().map(|c| c.tau).collect();
    assert_eq!(taus, vec![Some(2.0), Some(2.5), Some(3.0), Some(2.0), Some(2.0), None]);
    let unrel: Vec<u32> = res.cells.iter().map(|c| c.unrelated).collect();
    assert_eq!(unrel, vec![0, 0, 0, 1, 1, 2]);
    let s = &res.summary;
    assert_eq!((s.n_cells, s.n_defined, s.time), (6, 5, 4.0));
    assert!((s.tau_mean.unwrap() - 2.3).abs() < 1e-12);
    assert!((s.tau_sd.unwrap() - 0.4).abs() < 1e-12);
    let mut csv = Vec::new();
    write_tau_cells_csv(&res, &mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    assert!(csv.starts_with("id,x,y,tau,neighbors,unrelated\n7,0,0,2,1,0\n8,0.5,0,2.5,2,0\n"), "{csv}");
    assert!(csv.ends_with("11,5.9,0,,0,2\n"));
    let series = tau_versus_time(&[Snapshot::new(vec![], 0.1, 0.0)], &lin, &ph, &p).unwrap();
    assert_eq!((series[0].n_cells, series[0].tau_mean), (0, None));
}

#[test]
fn tau_map_errors() {
    let lin = hand_tree();
    let ph = Phylo::new(&lin);
    let p = TauParams::default();
    let s = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.0, 1.0)], 0.1, 0.0);
    assert_eq!(tau_map(&s, &lin, &ph, &p), Err(PhyloError::MissingId { rod: 0, time: 0.0 }));
    let s = Snapshot::new(vec![Rod { id: Some(99), ..Rod::new(0.0, 0.0, 0.0, 1.0) }], 0.1, 0.0);
    assert_eq!(tau_map(&s, &lin, &ph, &p), Err(PhyloError::UnknownCell { rod: 0, time: 0.0, id: 99 }));
    assert!(matches!(tau_map(&s, &lin, &ph, &TauParams { lambda: -1.0, l0: 1.0 }), Err(PhyloError::BadParams { .. })));
}

#[test]
fn invalid_lineages_are_clear_errors() {
    let e = parse_lineage_csv(&format!("{HEADER}\n0,,0,,0,1\n1,0,0,,1,1\n1,0,0,,1,1\n"), "l.csv").unwrap_err();
    assert!(matches!(e, LineageError::DuplicateId { line: Some(4), id: 1, .. }), "{e}");
    let e = parse_lineage_csv(&format!("{HEADER}\n0,,0,,0,1\n\n5,3,0,,1,1\n"), "l.csv").unwrap_err();
    assert!(matches!(e, LineageError::MissingParent { line: Some(4), id: 5, parent: 3, .. }), "{e}");
    assert!(e.to_string().contains("l.csv: line 4"), "{e}");
    let e =
        parse_lineage_csv(&format!("{HEADER}\n0,,0,,0,1\n1,2,0,,1,1\n2,3,0,,1,1\n3,1,0,,1,1\n"), "l.csv").unwrap_err();
    match e {
        LineageError::Cycle { ids, .. } => {
            let mut ids = ids;
            ids.sort();
            assert_eq!(ids, vec![1, 2, 3]);
        }
        e => panic!("{e}"),
    }
    let e = parse_lineage_csv(&format!("{HEADER}\n4,4,0,,0,1\n"), "l.csv").unwrap_err();
    assert!(matches!(e, LineageError::Cycle { ref ids, .. } if ids == &vec![4]));
    let e = parse_lineage_csv("cell_id,birth_time\n0,0\n", "l.csv").unwrap_err();
    assert!(e.to_string().contains("parent_id"), "{e}");
    let e = parse_lineage_csv(&format!("{HEADER}\n0,,zero,,0,1\n"), "l.csv").unwrap_err();
    assert!(e.to_string().contains("line 2") && e.to_string().contains("birth_time"), "{e}");
    assert!(parse_lineage_csv(&format!("{HEADER}\n"), "l.csv").unwrap().is_empty());
}

#[test]
fn lineage_from_rod_tables() {
    let rod = |id, parent| Rod { id: Some(id), parent, ..Rod::new(0.0, 0.0, 0.0, 1.0) };
    // Cells 1 and 2 are sisters whose mother 0 divided before the first frame.
    let f0 = Snapshot::new(vec![rod(1, Some(0)), rod(2, Some(0))], 0.1, 0.0);
    let f1 = Snapshot::new(vec![rod(2, Some(0)), rod(3, Some(1)), rod(4, Some(1))], 0.1, 1.0);
    assert!(matches!(
        Lineage::from_snapshots(&[f0.clone(), f1.clone()], MissingParents::Error),
        Err(LineageError::MissingParent { parent: 0, .. })
    ));
    let lin = Lineage::from_snapshots(&[f0.clone(), f1], MissingParents::AddFounders).unwrap();
    assert_eq!(lin.len(), 5);
    let ph = Phylo::new(&lin);
    assert_eq!(ph.tau(lin.node(1).unwrap(), lin.node(2).unwrap()), Some(2));
    assert_eq!(ph.tau(lin.node(3).unwrap(), lin.node(2).unwrap()), Some(3));
    let bad = Snapshot::new(vec![rod(1, Some(7))], 0.1, 1.0);
    assert!(matches!(
        Lineage::from_snapshots(&[f0.clone(), bad], MissingParents::AddFounders),
        Err(LineageError::InconsistentParent { id: 1, .. })
    ));
    let anon = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.0, 1.0)], 0.1, 2.0);
    assert!(matches!(
        Lineage::from_snapshots(&[anon], MissingParents::AddFounders),
        Err(LineageError::MissingId { rod: 0, .. })
    ));
}

/// Random forest: node k's parent is a random earlier node (or none), with a
/// `chain` bias towards k − 1 to get deep trees; records shuffled and ids
/// scrambled so that input order tells nothing.
fn random_forest(n: usize, seed: u64, chain: bool) -> (Vec<LineageRecord>, Vec<Option<usize>>) {
    let parent: Vec<Option<usize>> = (0..n)
        .map(|k| {
            let r = splitmix64(seed ^ (k as u64) << 1);
            if k == 0 || r.is_multiple_of(23) {
                None
            } else if chain {
                Some(k - 1 - (r >> 8) as usize % k.min(3))
            } else {
                Some((r >> 8) as usize % k)
            }
        })
        .collect();
    let id = |k: usize| splitmix64(seed.wrapping_add(1000 + k as u64)) >> 4;
    let mut recs: Vec<LineageRecord> = (0..n).map(|k| LineageRecord::new(id(k), parent[k].map(id))).collect();
    recs.sort_by_key(|r| splitmix64(r.cell_id ^ seed));
    (recs, parent)
}

fn naive_tau(parent: &[Option<usize>], a: usize, b: usize) -> Option<u32> {
    let up = |mut k: usize| {
        let mut path = vec![k];
        while let Some(p) = parent[k] {
            path.push(p);
            k = p;
        }
        path
    };
    let (pa, pb) = (up(a), up(b));
    let i = pa.iter().position(|k| pb.contains(k))?;
    let j = pb.iter().position(|&k| k == pa[i]).unwrap();
    Some((i + j) as u32)
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::with_cases(64) })]
    #[test]
    fn lca_matches_naive_parent_walk(n in 1usize..400, seed in any::<u64>(), chain in any::<bool>()) {
        let (recs, parent) = random_forest(n, seed, chain);
        let ids: Vec<u64> = (0..n).map(|k| splitmix64(seed.wrapping_add(1000 + k as u64)) >> 4).collect();
        let lin = Lineage::from_records(recs, MissingParents::Error, "random", None).unwrap();
        let ph = Phylo::new(&lin);
        for q in 0..300u64 {
            let r = splitmix64(seed ^ 0x5555 ^ q);
            let (a, b) = ((r % n as u64) as usize, ((r >> 32) % n as u64) as usize);
            let (na, nb) = (lin.node(ids[a]).unwrap(), lin.node(ids[b]).unwrap());
            prop_assert_eq!(ph.tau(na, nb), naive_tau(&parent, a, b), "a={} b={}", a, b);
            prop_assert_eq!(lin.depth(na), naive_tau(&parent, a, parent_root(&parent, a)).unwrap());
        }
    }
}

fn parent_root(parent: &[Option<usize>], mut k: usize) -> usize {
    while let Some(p) = parent[k] {
        k = p;
    }
    k
}

/// A colony-like frame: a binary tree of `g` generations whose leaves split
/// space recursively (daughters side by side), so relatives are neighbours.
fn grown_colony(g: u32) -> (Lineage, Snapshot) {
    let mut recs = vec![LineageRecord::new(0, None)];
    let mut leaves = vec![(0u64, 0.0f64, 0.0f64, 0.0f64, 0.0f64)]; // id, x0, y0, x1, y1 of its region
    let side = ((1u64 << g) as f64 / 13.0).sqrt(); // ~13 cells per unit area
    leaves[0] = (0, 0.0, 0.0, side, side);
    let mut next = 1;
    for _ in 0..g {
        let mut new = Vec::with_capacity(2 * leaves.len());
        for &(id, x0, y0, x1, y1) in &leaves {
            let (a, b) = (next, next + 1);
            next += 2;
            recs.push(LineageRecord::new(a, Some(id)));
            recs.push(LineageRecord::new(b, Some(id)));
            if x1 - x0 >= y1 - y0 {
                let xm = 0.5 * (x0 + x1);
                new.push((a, x0, y0, xm, y1));
                new.push((b, xm, y0, x1, y1));
            } else {
                let ym = 0.5 * (y0 + y1);
                new.push((a, x0, y0, x1, ym));
                new.push((b, x0, ym, x1, y1));
            }
        }
        leaves = new;
    }
    let rods = leaves
        .iter()
        .map(|&(id, x0, y0, x1, y1)| Rod { id: Some(id), ..Rod::new(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0, 0.7) })
        .collect();
    (Lineage::from_records(recs, MissingParents::Error, "grown", None).unwrap(), Snapshot::new(rods, 0.1, 0.0))
}

#[test]
fn tau_map_equals_brute_force_with_naive_tau() {
    let (lin, snap) = grown_colony(9);
    let ph = Phylo::new(&lin);
    let p = TauParams { lambda: 60.0, l0: 1.0 };
    let res = tau_map(&snap, &lin, &ph, &p).unwrap();
    let parent: Vec<Option<usize>> = (0..lin.len()).map(|k| lin.parent(k)).collect();
    let node: Vec<usize> = snap.rods.iter().map(|r| lin.node(r.id.unwrap()).unwrap()).collect();
    let rc = p.r_cut(snap.diameter);
    let mut taus = Vec::new();
    for i in 0..snap.rods.len() {
        let (mut sum, mut cnt) = (0u32, 0u32);
        for j in 0..snap.rods.len() {
            let (a, b) = (&snap.rods[i], &snap.rods[j]);
            if i != j && ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt() < rc {
                sum += naive_tau(&parent, node[i], node[j]).unwrap();
                cnt += 1;
            }
        }
        assert_eq!(res.cells[i].neighbors, cnt);
        let t = sum as f64 / cnt as f64;
        assert!((res.cells[i].tau.unwrap() - t).abs() < 1e-12);
        taus.push(t);
    }
    let mean = taus.iter().sum::<f64>() / taus.len() as f64;
    assert!((res.summary.tau_mean.unwrap() - mean).abs() < 1e-12);
    // Neighbours in a recursively split square are close relatives: well below the 2g = 18 of strangers.
    assert!(mean > 2.0 && mean < 14.0, "{mean}");
}

/// Timing for the report: `cargo test --release -p colony-analysis --test genetics_lineage -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing_25k_cells() {
    let (lin, mut snap) = grown_colony(15); // 32,768 leaves
    snap.rods.truncate(25_000);
    let t = std::time::Instant::now();
    let ph = Phylo::new(&lin);
    let t_build = t.elapsed();
    let t = std::time::Instant::now();
    let res = tau_map(&snap, &lin, &ph, &TauParams::default()).unwrap();
    let t_map = t.elapsed();
    let pairs: u64 = res.cells.iter().map(|c| c.neighbors as u64).sum::<u64>() / 2;
    eprintln!(
        "lineage nodes {}, cells {}, neighbour pairs {pairs}, Phylo::new {:?}, tau_map {:?}, tau_mean {:?}",
        lin.len(),
        snap.rods.len(),
        t_build,
        t_map,
        res.summary.tau_mean
    );
    assert!(t_map.as_secs_f64() < 1.0);
}
