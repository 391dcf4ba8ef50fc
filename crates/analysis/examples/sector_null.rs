//! The sector count of a random mixture with the same cells: the last frame of a run, its
//! strains shuffled among its rods (positions, lengths and the strains' totals kept), counted
//! by the same estimator (`colony_analysis::sectors`), against the count of the real labels.
//! A front that has not demixed counts what its shuffles count.
//!
//!   cargo run --release -p colony-analysis --example sector_null -- RUN [SHUFFLES]
//!
//! Prints `r,covered,observed,null_mean,null_sd` per ring.

use colony_analysis::run_dir::RunReader;
use colony_analysis::sectors::{sectors_versus_radius, SectorParams};
use colony_analysis::segregation::centre_and_radius;
use std::path::Path;

/// splitmix64: the shuffles' random numbers, fixed by the shuffle's index.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(run) = args.get(1) else {
        eprintln!("usage: sector_null RUN [SHUFFLES]");
        std::process::exit(2);
    };
    let shuffles: usize = args.get(2).map_or(Ok(20), |s| s.parse()).unwrap_or_else(|e| {
        eprintln!("SHUFFLES: {e}");
        std::process::exit(2)
    });
    let reader = RunReader::open(Path::new(run)).unwrap_or_else(|e| {
        eprintln!("{run}: {e}");
        std::process::exit(2)
    });
    let (snap, names) = reader.snapshot_and_strain_names(reader.frame_count() - 1).expect("last frame");
    let strains = names.map_or(2, |n| n.len());
    let (centre, _) = centre_and_radius(&snap);
    let p = SectorParams::default();
    let observed = sectors_versus_radius(&snap, strains, centre, &p).expect("sectors");
    let mut null = vec![Vec::new(); observed.len()];
    let mut labels: Vec<Option<u32>> = snap.rods.iter().map(|r| r.strain).collect();
    for k in 0..shuffles {
        let mut state = k as u64;
        for i in (1..labels.len()).rev() {
            labels.swap(i, (splitmix(&mut state) % (i as u64 + 1)) as usize);
        }
        let mut shuffled = snap.clone();
        for (r, s) in shuffled.rods.iter_mut().zip(&labels) {
            r.strain = *s;
        }
        let rings = sectors_versus_radius(&shuffled, strains, centre, &p).expect("sectors");
        for (n, g) in null.iter_mut().zip(rings) {
            n.push(g.sectors as f64);
        }
    }
    println!("r,covered,observed,null_mean,null_sd");
    for (g, n) in observed.iter().zip(&null) {
        let m = n.iter().sum::<f64>() / n.len() as f64;
        let sd = (n.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n.len() - 1).max(1) as f64).sqrt();
        println!("{},{:.3},{},{:.2},{:.2}", g.r, g.covered, g.sectors, m, sd);
    }
}
