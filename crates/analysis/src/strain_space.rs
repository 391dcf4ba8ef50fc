//! The spatial strain measures of one frame together — strain-resolved H0 ([`crate::strain_h0`]),
//! τ within and across strains ([`crate::strain_tau`]), sectors versus radius
//! ([`crate::sectors`]), heterozygosity on rings ([`crate::ring_heterozygosity`]), each strain's clone shape ([`crate::clone_shape`]) and radial
//! segregation ([`crate::segregation`]) — and their tables (`colony analyze strains --spatial`,
//! docs/ANALYSIS.md "Strains in space", docs/OUTPUT.md).
//!
//! One centre for all: the area-weighted centroid of the rods ([`centre_and_radius`]), so that
//! the rings of the sectors, the clones' radial extent and the radial bins share an origin.

use crate::clone_shape::{clone_shape, CloneParams, CloneShape};
use crate::lineage::Lineage;
use crate::phylo::{Phylo, TauParams};
use crate::ring_heterozygosity::{heterozygosity_versus_radius, HeterozygosityParams, HeterozygosityRing};
use crate::sectors::{sectors_versus_radius, Ring, SectorParams};
use crate::segregation::{centre_and_radius, radial_segregation, Segregation, SegregationParams};
use crate::snapshot::Snapshot;
use crate::strain_front::{strain_front, FrontParams, StrainFront};
use crate::strain_h0::{strain_h0, StrainH0, StrainH0Params};
use crate::strain_labels::StrainSpaceError;
use crate::strain_tau::{strain_tau, StrainTau};
use serde::Serialize;
use std::io::Write;

/// Parameters of every measure (each module's defaults).
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct StrainSpaceParams {
    pub h0: StrainH0Params,
    pub tau: TauParams,
    pub sectors: SectorParams,
    pub heterozygosity: HeterozygosityParams,
    pub clone: CloneParams,
    pub segregation: SegregationParams,
    pub front: FrontParams,
}

/// Every spatial strain measure of one frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StrainSpaceFrame {
    /// Index of the frame in the source.
    pub frame: usize,
    pub time: f64,
    pub n_cells: usize,
    pub segregation: Segregation,
    pub h0: StrainH0,
    /// `None` without a lineage.
    pub tau: Option<StrainTau>,
    pub sectors: Vec<Ring>,
    pub heterozygosity: Vec<HeterozygosityRing>,
    /// One per strain, in table order.
    pub clones: Vec<CloneShape>,
    pub front: StrainFront,
}

/// The measures of frame `frame` (`snap`), with strains `0..strains`; τ only with a lineage.
pub fn strain_space(
    snap: &Snapshot,
    frame: usize,
    strains: usize,
    lineage: Option<(&Lineage, &Phylo)>,
    p: &StrainSpaceParams,
) -> Result<StrainSpaceFrame, StrainSpaceError> {
    let segregation = radial_segregation(snap, strains, &p.segregation)?;
    let (centre, _) = centre_and_radius(snap);
    let tau = match lineage {
        Some((lin, ph)) => Some(strain_tau(snap, strains, lin, ph, &p.tau)?),
        None => None,
    };
    Ok(StrainSpaceFrame {
        frame,
        time: snap.time,
        n_cells: snap.rods.len(),
        h0: strain_h0(snap, strains, &p.h0)?,
        tau,
        sectors: sectors_versus_radius(snap, strains, centre, &p.sectors)?,
        heterozygosity: heterozygosity_versus_radius(snap, strains, centre, &p.heterozygosity)?,
        clones: (0..strains).map(|k| clone_shape(snap, strains, k, centre, &p.clone)).collect::<Result<_, _>>()?,
        front: strain_front(snap, strains, &p.front)?,
        segregation,
    })
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

/// `strain_space.csv`: one row per frame, `frame,time,n_cells,R,mean_r_NAME…,segregation_index,
/// H0_total,H0_pairs,tau_same,tau_different`.
pub fn write_space_csv(names: &[String], frames: &[StrainSpaceFrame], w: &mut dyn Write) -> std::io::Result<()> {
    write!(w, "frame,time,n_cells,R")?;
    for n in names {
        write!(w, ",mean_r_{n}")?;
    }
    writeln!(w, ",segregation_index,H0_total,H0_pairs,tau_same,tau_different")?;
    for f in frames {
        write!(w, "{},{},{},{}", f.frame, f.time, f.n_cells, f.segregation.radius)?;
        for m in &f.segregation.mean_r {
            write!(w, ",{}", opt(*m))?;
        }
        let (same, diff) = f.tau.as_ref().map_or((None, None), |t| (t.same.tau_mean, t.different.tau_mean));
        writeln!(
            w,
            ",{},{},{},{},{}",
            opt(f.segregation.index),
            opt(f.h0.h0_total),
            opt(f.h0.h0_pairs),
            opt(same),
            opt(diff)
        )?;
    }
    Ok(())
}

/// `strain_front.csv`: one row per frame, `frame,time,n_cells,depth,edge_bins,reached_bins,
/// edge_radius,front_cells,front_NAME…,arc_NAME…` (rods at the front per strain, then each
/// strain's share of the front's angle).
pub fn write_front_csv(
    names: &[String],
    frames: &[StrainSpaceFrame],
    depth: f64,
    w: &mut dyn Write,
) -> std::io::Result<()> {
    write!(w, "frame,time,n_cells,depth,edge_bins,reached_bins,edge_radius,front_cells")?;
    for n in names {
        write!(w, ",front_{n}")?;
    }
    for n in names {
        write!(w, ",arc_{n}")?;
    }
    writeln!(w)?;
    for f in frames {
        let q = &f.front;
        write!(
            w,
            "{},{},{},{depth},{},{},{},{}",
            f.frame, f.time, f.n_cells, q.bins, q.reached_bins, q.edge_radius, q.front_cells
        )?;
        for c in &q.counts {
            write!(w, ",{c}")?;
        }
        for a in &q.arc_share {
            write!(w, ",{a}")?;
        }
        writeln!(w)?;
    }
    Ok(())
}

/// `strain_pairs.csv`: per frame one row per strain pair a ≤ b, `frame,time,a,b,contact,area_a,
/// area_b,H0_ab,H0_ba,touching_pairs,tau_pairs,tau_mean` (the H0 columns empty for a = b, the τ
/// columns empty without a lineage).
pub fn write_pairs_csv(names: &[String], frames: &[StrainSpaceFrame], w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "frame,time,a,b,contact,area_a,area_b,H0_ab,H0_ba,touching_pairs,tau_pairs,tau_mean")?;
    for f in frames {
        for a in 0..names.len() {
            for b in a..names.len() {
                let h = f.h0.pairs.iter().find(|q| (q.a, q.b) == (a, b));
                let t = f.tau.as_ref().and_then(|t| t.pairs.iter().find(|q| (q.a, q.b) == (a, b)));
                let (area_a, area_b) = (f.h0.areas[a], f.h0.areas[b]);
                write!(w, "{},{},{},{},", f.frame, f.time, names[a], names[b])?;
                match h {
                    Some(h) => write!(
                        w,
                        "{},{area_a},{area_b},{},{},{}",
                        h.contact,
                        opt(h.h0_ab),
                        opt(h.h0_ba),
                        h.touching_pairs
                    )?,
                    None => write!(w, ",{area_a},{area_b},,,")?,
                }
                writeln!(
                    w,
                    ",{},{}",
                    t.map(|t| t.class.pairs.to_string()).unwrap_or_default(),
                    opt(t.and_then(|t| t.class.tau_mean))
                )?;
            }
        }
    }
    Ok(())
}

/// `strain_radial.csv`: per frame one row per bin of r/R, `frame,time,lo,hi,cells,count_NAME…,
/// fraction_NAME…,area_fraction_NAME…` (`hi` empty for the last, open bin).
pub fn write_radial_csv(names: &[String], frames: &[StrainSpaceFrame], w: &mut dyn Write) -> std::io::Result<()> {
    write!(w, "frame,time,lo,hi,cells")?;
    for prefix in ["count", "fraction", "area_fraction"] {
        for n in names {
            write!(w, ",{prefix}_{n}")?;
        }
    }
    writeln!(w)?;
    for f in frames {
        for b in &f.segregation.bins {
            write!(w, "{},{},{},{},{}", f.frame, f.time, b.lo, opt(b.hi), b.cells)?;
            for c in &b.counts {
                write!(w, ",{c}")?;
            }
            for v in b.fractions.iter().chain(&b.area_fractions) {
                write!(w, ",{}", opt(*v))?;
            }
            writeln!(w)?;
        }
    }
    Ok(())
}

/// `strain_sectors.csv`: per frame one row per ring, `frame,time,r,r_over_R,points,covered,
/// raw_changes,changes,sectors`.
pub fn write_sectors_csv(frames: &[StrainSpaceFrame], w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "frame,time,r,r_over_R,points,covered,raw_changes,changes,sectors")?;
    for f in frames {
        let big_r = f.segregation.radius;
        for g in &f.sectors {
            let rel = (big_r > 0.0).then(|| g.r / big_r);
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{}",
                f.frame,
                f.time,
                g.r,
                opt(rel),
                g.points,
                g.covered,
                g.raw_changes,
                g.changes,
                g.sectors
            )?;
        }
    }
    Ok(())
}

/// `strain_heterozygosity.csv`: per frame one row per ring and lag, `frame,time,r,r_over_R,
/// points,covered,h_mixed,lag,lag_points,arc,pairs,h`.
pub fn write_heterozygosity_csv(frames: &[StrainSpaceFrame], w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "frame,time,r,r_over_R,points,covered,h_mixed,lag,lag_points,arc,pairs,h")?;
    for f in frames {
        let big_r = f.segregation.radius;
        for g in &f.heterozygosity {
            let rel = (big_r > 0.0).then(|| g.r / big_r);
            for h in &g.lags {
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{},{},{},{},{}",
                    f.frame,
                    f.time,
                    g.r,
                    opt(rel),
                    g.points,
                    g.covered,
                    opt(g.h_mixed),
                    h.lag,
                    h.lag_points,
                    h.arc,
                    h.pairs,
                    opt(h.h)
                )?;
            }
        }
    }
    Ok(())
}

/// `strain_clones.csv`: per frame one row per strain, `frame,time,strain,cells,area,perimeter,
/// r_min,r_max,compactness`.
pub fn write_clones_csv(names: &[String], frames: &[StrainSpaceFrame], w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "frame,time,strain,cells,area,perimeter,r_min,r_max,compactness")?;
    for f in frames {
        for c in &f.clones {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{}",
                f.frame,
                f.time,
                names[c.strain],
                c.cells,
                c.area,
                c.perimeter,
                opt(c.r_min),
                opt(c.r_max),
                opt(c.compactness)
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::Rod;

    /// Half a rod-filled disk of each strain (above and below y = 0), no lineage: two sectors
    /// on every inner ring, no radial segregation, the two clones alike; the tables have one
    /// row per frame (bin, ring, pair, strain) with the header's number of fields.
    #[test]
    fn halves_of_a_disk() {
        let mut rods = Vec::new();
        for i in -12..=12 {
            for j in -60..=60 {
                let (x, y) = (0.45 * i as f64, 0.09 * j as f64 + 0.045);
                if x.hypot(y) <= 5.0 {
                    rods.push(Rod { strain: Some((y > 0.0) as u32), ..Rod::new(x, y, 0.0, 0.45) });
                }
            }
        }
        let snap = Snapshot::new(rods, 0.1, 3.0);
        let f = strain_space(&snap, 7, 2, None, &StrainSpaceParams::default()).unwrap();
        assert!(f.sectors.iter().filter(|g| g.r <= 4.0).all(|g| g.sectors == 2), "{:?}", f.sectors);
        assert!(f.segregation.index.unwrap().abs() < 0.01);
        let (a, b) = (&f.clones[0], &f.clones[1]);
        assert!((a.area - b.area).abs() < 0.02 * a.area && (a.perimeter - b.perimeter).abs() < 0.02 * a.perimeter);
        // the contact between the halves runs along the diameter (10 long), broken where the
        // rods' round ends meet (the hollows between four caps are outside the colony)
        let c = f.h0.pairs[0].contact;
        assert!(c > 8.0 && c < 10.0, "{c}");
        let names = vec!["A".to_string(), "B".to_string()];
        let frames = [f];
        let mut outs: Vec<Vec<u8>> = vec![Vec::new(); 6];
        write_space_csv(&names, &frames, &mut outs[0]).unwrap();
        write_pairs_csv(&names, &frames, &mut outs[1]).unwrap();
        write_radial_csv(&names, &frames, &mut outs[2]).unwrap();
        write_sectors_csv(&frames, &mut outs[3]).unwrap();
        write_clones_csv(&names, &frames, &mut outs[4]).unwrap();
        write_heterozygosity_csv(&frames, &mut outs[5]).unwrap();
        let lags = StrainSpaceParams::default().heterozygosity.lags.len();
        let rows = [1, 3, 10, frames[0].sectors.len(), 2, frames[0].heterozygosity.len() * lags];
        for (out, rows) in outs.iter().zip(rows) {
            let text = String::from_utf8(out.clone()).unwrap();
            let lines: Vec<&str> = text.lines().collect();
            assert_eq!(lines.len(), rows + 1, "{text}");
            let fields = lines[0].split(',').count();
            assert!(lines.iter().all(|l| l.split(',').count() == fields), "{text}");
        }
    }
}
