//! Strains at the front: which strains still hold the colony's edge, where a nutrient-limited
//! colony grows (docs/ANALYSIS.md, "Strains at the front").
//!
//! Estimator. The edge is [`Edge::of`] the frame's rods, with [`edge_bins`] angular bins (about
//! one per l0 of perimeter). A rod's gap below the edge is the least, over the points along its
//! axis (every ≤ d0/2, tips and centre included), of the edge of the point's bin minus the
//! point's distance from the centre plus d0/2: zero for a rod whose cap sets the edge of some
//! bin, whatever its orientation (unlike the depth of its centre, which is l/2 for a rod
//! pointing outwards). A rod is **at the front** when its gap is ≤ `depth`. Per strain: its rods
//! at the front, and its **share of the front's angle**, the fraction of the bins reached by a
//! rod whose edge is set by one of the strain's rods (a tie to the lower rod index).

use crate::colony_edge::{edge_bins, Edge, Rods};
use crate::snapshot::Snapshot;
use crate::strain_labels::{positive, strain_labels, StrainSpaceError};
use serde::Serialize;

/// Parameters of [`strain_front`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct FrontParams {
    /// A rod is at the front when its gap below the edge is at most this, in l0. Default 1
    /// (one cell length: the outermost layer of cells).
    pub depth: f64,
}

impl Default for FrontParams {
    fn default() -> Self {
        FrontParams { depth: 1.0 }
    }
}

/// The strains at the front of one frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StrainFront {
    /// The angular bins of the edge, and how many of them a rod reaches.
    pub bins: usize,
    pub reached_bins: usize,
    /// Mean edge radius over the reached bins (l0), about the centre of the rods' bounding box.
    pub edge_radius: f64,
    /// Rods at the front, all strains together.
    pub front_cells: usize,
    /// Per strain, in table order: its rods at the front.
    pub counts: Vec<usize>,
    /// Per strain: its share of the front's angle (0 when no bin is reached).
    pub arc_share: Vec<f64>,
}

/// Each rod's gap below `edge` (≥ 0) and, per bin, the index of the rod that sets its edge.
pub fn gaps_and_owners(rods: &Rods, edge: &Edge) -> (Vec<f64>, Vec<Option<usize>>) {
    let mut owner = vec![None; edge.radius.len()];
    let gaps = (0..rods.len())
        .map(|i| {
            let mut gap = f64::INFINITY;
            for (x, y) in rods.points(i) {
                let b = edge.bin(x, y);
                // computed as Edge::of computes it, so the rod that set the edge matches exactly
                let r = (x - edge.centre.0).hypot(y - edge.centre.1) + 0.5 * rods.diameter;
                if r == edge.radius[b] && owner[b].is_none() {
                    owner[b] = Some(i);
                }
                gap = gap.min(edge.radius[b] - r);
            }
            gap.max(0.0)
        })
        .collect();
    (gaps, owner)
}

/// The strains at the front of `snap`, whose rods carry strains `0..strains`.
pub fn strain_front(snap: &Snapshot, strains: usize, p: &FrontParams) -> Result<StrainFront, StrainSpaceError> {
    positive("depth", p.depth)?;
    let labels = strain_labels(snap, strains)?;
    let (mut x, mut y, mut theta, mut length) = (vec![], vec![], vec![], vec![]);
    for r in &snap.rods {
        x.push(r.x);
        y.push(r.y);
        theta.push(r.theta);
        length.push(r.length);
    }
    let rods = Rods { x: &x, y: &y, theta: &theta, length: &length, diameter: snap.diameter };
    let mut counts = vec![0; strains];
    let mut arc = vec![0usize; strains];
    if rods.is_empty() {
        return Ok(StrainFront {
            bins: 0,
            reached_bins: 0,
            edge_radius: 0.0,
            front_cells: 0,
            counts,
            arc_share: vec![0.0; strains],
        });
    }
    let probe = Edge::of(&rods, 1);
    let edge = Edge::of(&rods, edge_bins(probe.radius[0]));
    let (gaps, owners) = gaps_and_owners(&rods, &edge);
    for (gap, &s) in gaps.iter().zip(&labels) {
        if *gap <= p.depth {
            counts[s as usize] += 1;
        }
    }
    let reached: Vec<f64> = edge.radius.iter().copied().filter(|r| r.is_finite()).collect();
    for i in owners.iter().flatten() {
        arc[labels[*i] as usize] += 1;
    }
    let n = reached.len();
    Ok(StrainFront {
        bins: edge.radius.len(),
        reached_bins: n,
        edge_radius: reached.iter().sum::<f64>() / n as f64,
        front_cells: counts.iter().sum(),
        counts,
        arc_share: arc.iter().map(|&k| k as f64 / n as f64).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::Rod;

    fn rod(x: f64, y: f64, theta: f64, length: f64, strain: u32) -> Rod {
        Rod { strain: Some(strain), ..Rod::new(x, y, theta, length) }
    }

    fn snap(rods: Vec<Rod>, d0: f64) -> Snapshot {
        Snapshot::new(rods, d0, 0.0)
    }

    /// A ring of 720 round cells at radius R, its first quarter (φ < π/2) strain 1, around a
    /// filled interior of strain 0 more than one l0 inside: the front is exactly the ring, and
    /// strain 1's share of the angle lies within one bin of 1/4.
    #[test]
    fn a_quarter_of_the_rim_is_a_quarter_of_the_front() {
        let (d0, r) = (0.2, 5.0);
        let mut rods = Vec::new();
        for k in 0..720 {
            let phi = (k as f64 + 0.5) / 720.0 * std::f64::consts::TAU;
            let s = u32::from(phi < std::f64::consts::FRAC_PI_2);
            rods.push(rod((r - 0.5 * d0) * phi.cos(), (r - 0.5 * d0) * phi.sin(), 0.0, d0, s));
        }
        // interior: a square lattice of rods of length 0.5 within radius r − 1.5
        let mut inner = 0;
        for i in -20..=20 {
            for j in -20..=20 {
                let (x, y) = (0.25 * i as f64, 0.25 * j as f64);
                if x.hypot(y) < r - 1.5 {
                    rods.push(rod(x, y, 0.7, 0.5, 0));
                    inner += 1;
                }
            }
        }
        assert!(inner > 100);
        let f = strain_front(&snap(rods, d0), 2, &FrontParams::default()).unwrap();
        assert_eq!(f.bins, edge_bins(r));
        assert_eq!(f.reached_bins, f.bins);
        assert!((f.edge_radius - r).abs() < 1e-9, "{}", f.edge_radius);
        assert_eq!(f.counts, vec![540, 180]);
        assert_eq!(f.front_cells, 720);
        let bin = 1.0 / f.bins as f64;
        assert!((f.arc_share[1] - 0.25).abs() <= bin, "{:?}", f.arc_share);
        assert!((f.arc_share[0] + f.arc_share[1] - 1.0).abs() < 1e-12);
        // every cell counts when the depth reaches the centre
        let all = strain_front(&snap(f_rods(d0, r), d0), 2, &FrontParams { depth: 2.0 * r }).unwrap();
        assert_eq!(all.front_cells, 720 + 1);
    }

    fn f_rods(d0: f64, r: f64) -> Vec<Rod> {
        let mut rods: Vec<Rod> = (0..720)
            .map(|k| {
                let phi = (k as f64 + 0.5) / 720.0 * std::f64::consts::TAU;
                rod((r - 0.5 * d0) * phi.cos(), (r - 0.5 * d0) * phi.sin(), 0.0, d0, 0)
            })
            .collect();
        rods.push(rod(0.0, 0.0, 0.0, 1.0, 1));
        rods
    }

    /// A rod pointing outwards at the rim has gap 0 (its centre lies l/2 deep); a rod lying
    /// tangentially with its centre 2 l0 inside the edge has the gap of its tips (the points
    /// nearest the rim), R − √((R − 2)² + (l/2 − d0/2)²) − d0/2, and is not at the front at depth 1, but is at depth 2.
    #[test]
    fn the_gap_is_the_outermost_point_not_the_centre() {
        let d0 = 0.1;
        let r = 4.0;
        let mut rods: Vec<Rod> = (0..400)
            .map(|k| {
                let phi = (k as f64 + 0.5) / 400.0 * std::f64::consts::TAU;
                rod((r - 0.5 * d0) * phi.cos(), (r - 0.5 * d0) * phi.sin(), 0.0, d0, 0)
            })
            .collect();
        // radial rod of length 1 at φ = 0 reaching exactly the rim
        rods.push(rod(r - 0.5, 0.0, 0.0, 1.0, 1));
        // tangential rod of length 0.6 at φ = π, its axis at radius r − 2
        rods.push(rod(-(r - 2.0), 0.0, std::f64::consts::FRAC_PI_2, 0.6, 1));
        let s = snap(rods, d0);
        let (x, y, t, l): (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) = (
            s.rods.iter().map(|r| r.x).collect(),
            s.rods.iter().map(|r| r.y).collect(),
            s.rods.iter().map(|r| r.theta).collect(),
            s.rods.iter().map(|r| r.length).collect(),
        );
        let rods = Rods { x: &x, y: &y, theta: &t, length: &l, diameter: d0 };
        let edge = Edge::of(&rods, edge_bins(r));
        let (gaps, owners) = gaps_and_owners(&rods, &edge);
        // (the edge's centre, that of the tips' bounding box, is off the origin by ~1e-6 here)
        assert!(gaps[400] < 1e-5, "{}", gaps[400]);
        let tip = (r - 2.0f64).hypot(0.5 * (0.6 - d0));
        assert!((gaps[401] - (r - tip - 0.5 * d0)).abs() < 1e-5, "{}", gaps[401]);
        assert!(gaps.iter().all(|g| *g >= 0.0));
        // every reached bin has an owner whose gap is 0
        for o in &owners {
            assert!(gaps[o.expect("every bin is reached")] < 1e-12);
        }
        assert_eq!(strain_front(&s, 2, &FrontParams { depth: 1.0 }).unwrap().counts[1], 1);
        assert_eq!(strain_front(&s, 2, &FrontParams { depth: 2.0 }).unwrap().counts[1], 2);
    }

    #[test]
    fn bad_depth_and_empty_frames() {
        let s = snap(vec![rod(0.0, 0.0, 0.0, 1.0, 0)], 0.2);
        assert!(strain_front(&s, 1, &FrontParams { depth: 0.0 }).is_err());
        assert!(strain_front(&s, 1, &FrontParams { depth: f64::NAN }).is_err());
        let e = strain_front(&snap(vec![], 0.2), 2, &FrontParams::default()).unwrap();
        assert_eq!((e.front_cells, e.arc_share.clone()), (0, vec![0.0, 0.0]));
        let one = strain_front(&s, 1, &FrontParams::default()).unwrap();
        assert_eq!((one.front_cells, one.arc_share.clone()), (1, vec![1.0]));
    }
}
