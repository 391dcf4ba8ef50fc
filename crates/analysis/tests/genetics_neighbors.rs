//! Cell-list neighbours against brute force; touching pairs on a hand-counted
//! arrangement. (The segment distance and its test against dense sampling live
//! in colony-geometry: `distance_segment_segment`.)

use colony_analysis::alleles::unit_f64;
use colony_analysis::neighbors::{pairs_within, touching_pairs, NeighborError, NeighborList};
use colony_analysis::{Rod, Snapshot};

fn random_points(n: usize, seed: u64, scale: f64) -> Vec<(f64, f64)> {
    (0..n as u64).map(|i| (scale * unit_f64(seed ^ (2 * i)), scale * unit_f64(seed ^ (2 * i + 1)).powi(3))).collect()
}

fn brute(points: &[(f64, f64)], r: f64) -> Vec<(u32, u32, f64)> {
    let mut out = Vec::new();
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            let d = ((points[i].0 - points[j].0).powi(2) + (points[i].1 - points[j].1).powi(2)).sqrt();
            if d < r {
                out.push((i as u32, j as u32, d));
            }
        }
    }
    out
}

#[test]
fn cell_list_equals_brute_force() {
    // Non-uniform density (y cubed) and a sparse far point exercise enlarged cells.
    for (n, r, seed) in [(0, 1.0, 1), (1, 1.0, 2), (500, 0.7, 3), (2000, 0.3, 4), (300, 50.0, 5)] {
        let mut p = random_points(n, seed, 10.0);
        if n > 10 {
            p.push((1e4, -3e3));
        }
        assert_eq!(pairs_within(&p, r).unwrap(), brute(&p, r), "n={n} r={r}");
    }
}

#[test]
fn neighbor_list_is_symmetric_and_sorted() {
    let p = random_points(400, 9, 5.0);
    let pairs = pairs_within(&p, 0.8).unwrap();
    let nl = NeighborList::from_pairs(p.len(), &pairs);
    for i in 0..p.len() {
        let mut expect: Vec<u32> = brute(&p, 0.8)
            .iter()
            .filter_map(|&(a, b, _)| {
                if a as usize == i {
                    Some(b)
                } else if b as usize == i {
                    Some(a)
                } else {
                    None
                }
            })
            .collect();
        expect.sort();
        assert_eq!(nl.of(i), &expect[..]);
    }
}

#[test]
fn bad_inputs_are_errors() {
    assert_eq!(pairs_within(&[(0.0, 0.0)], 0.0), Err(NeighborError::BadRadius(0.0)));
    assert!(matches!(pairs_within(&[(0.0, f64::NAN)], 1.0), Err(NeighborError::NonFinite { index: 0, .. })));
    let s = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.0, 1.0)], 0.1, 0.0);
    assert_eq!(touching_pairs(&s, -1.0), Err(NeighborError::BadTolerance(-1.0)));
}

#[test]
fn touching_pairs_on_a_grid_of_rods() {
    // Vertical rods, d0 = 0.1, length 4 d0 (backbone 3 d0); column spacing 0.95 d0
    // (sides overlap), row spacing 3.95 d0 (caps overlap by 0.05 d0). Diagonal
    // neighbours are 0.95·√2 d0 ≈ 1.34 d0 apart: not touching.
    let d0 = 0.1;
    let (nc, nr) = (7usize, 5usize);
    let mut rods = Vec::new();
    for c in 0..nc {
        for r in 0..nr {
            rods.push(Rod::new(c as f64 * 0.95 * d0, r as f64 * 3.95 * d0, std::f64::consts::FRAC_PI_2, 4.0 * d0));
        }
    }
    let s = Snapshot::new(rods, d0, 0.0);
    let pairs = touching_pairs(&s, 0.01 * d0).unwrap();
    assert_eq!(pairs.len(), nc * (nr - 1) + (nc - 1) * nr);
    for &(i, j) in &pairs {
        let (ci, ri, cj, rj) = (i as usize / nr, i as usize % nr, j as usize / nr, j as usize % nr);
        assert!((ci == cj && ri.abs_diff(rj) == 1) || (ri == rj && ci.abs_diff(cj) == 1), "{i} {j}");
    }
    // A larger tolerance brings in the diagonals (1.34 d0 < d0 + 0.4 d0).
    assert_eq!(touching_pairs(&s, 0.4 * d0).unwrap().len(), nc * (nr - 1) + (nc - 1) * nr + 2 * (nc - 1) * (nr - 1));
}
