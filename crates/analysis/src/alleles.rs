//! Two neutral alleles and the heterozygosity H0.
//!
//! Source: seed paper (Schwarzendahl & Beller 2022), "Genetic mixing": once the
//! colony has N = 100 cells each cell is made blue or yellow at random, both
//! daughters inherit the mother's allele, and H0 = C_BY / A_B, the length of
//! blue–yellow contact line over the blue area, averaged over an ensemble of
//! random assignments (mean ± standard deviation).
//!
//! - C_BY and A_B: [`crate::interface::contact_line`] (raster + marching squares).
//! - Pair form H0_pairs: among touching rod pairs (backbone distance
//!   < d0 + tolerance, [`crate::neighbors::touching_pairs`]), the fraction
//!   whose alleles differ.
//! - Draws are counter-based ([`allele_draw`]): a cell's colour depends only on
//!   (seed, assignment index, cell id), never on iteration order or threads.

use crate::interface::{contact_lines, InterfaceError, LABELLINGS_PER_PASS};
use crate::lineage::Lineage;
use crate::neighbors::{touching_pairs, NeighborError};
use crate::phylo::mean_sd;
use crate::snapshot::Snapshot;
use rayon::prelude::*;
use serde::Serialize;
use std::io::Write;

/// Label of the blue allele (the one whose area is A_B).
pub const BLUE: u32 = 0;
/// Label of the yellow allele.
pub const YELLOW: u32 = 1;

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix,
/// used as a counter-based generator so that random draws depend only on
/// their key, not on the order they are made in.
///
/// # Example
/// ```
/// use colony_analysis::alleles::splitmix64;
/// assert_eq!(splitmix64(0), 0xe220a8397b1dcdaf);
/// ```
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Uniform double in [0, 1) from a 64-bit key (53 high bits).
pub fn unit_f64(key: u64) -> f64 {
    (splitmix64(key) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The allele (BLUE or YELLOW, probability ½ each) of cell `cell_id` in
/// assignment `assignment` of ensemble `seed`: the top bit of
/// splitmix64(splitmix64(splitmix64(seed) + assignment) + cell_id).
pub fn allele_draw(seed: u64, assignment: u64, cell_id: u64) -> u32 {
    let k = splitmix64(splitmix64(splitmix64(seed).wrapping_add(assignment)).wrapping_add(cell_id));
    (k >> 63) as u32
}

/// Alleles of every lineage node, given those of some nodes: a node takes its
/// own given allele, else its nearest labelled ancestor's (inheritance), else
/// `None` (not descended from a labelled cell).
pub fn inherit(lin: &Lineage, given: &[(usize, u32)]) -> Vec<Option<u32>> {
    let mut lab = vec![None; lin.len()];
    for &(k, a) in given {
        lab[k] = Some(a);
    }
    for k in lin.topological_order() {
        if lab[k].is_none() {
            if let Some(p) = lin.parent(k) {
                lab[k] = lab[p];
            }
        }
    }
    lab
}

/// Parameters of the heterozygosity measures.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct MixingParams {
    /// Alleles are assigned at the first frame with at least this many cells. Default 100 (seed).
    pub n_min: usize,
    /// Number of random assignments in the ensemble. Default 10.
    pub ensemble: usize,
    /// Ensemble seed. Default 1.
    pub seed: u64,
    /// Raster spacing h in units of d0. Default 0.2 (h = d0/5).
    pub spacing: f64,
    /// Touching tolerance in units of d0 for the pair form. Default 0.1.
    pub touch_tolerance: f64,
}

impl Default for MixingParams {
    fn default() -> Self {
        MixingParams { n_min: 100, ensemble: 10, seed: 1, spacing: 0.2, touch_tolerance: 0.1 }
    }
}

/// H0 of one labelled frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Mixing {
    /// C_BY / A_B; `None` when there is no blue area.
    #[serde(rename = "H0")]
    pub h0: Option<f64>,
    /// Fraction of touching pairs with different alleles; `None` without touching pairs.
    #[serde(rename = "H0_pairs")]
    pub h0_pairs: Option<f64>,
    #[serde(rename = "C_BY")]
    pub c_by: f64,
    #[serde(rename = "A_B")]
    pub a_b: f64,
    #[serde(rename = "A_Y")]
    pub a_y: f64,
    pub touching_pairs: usize,
    pub different_pairs: usize,
}

/// Why a heterozygosity could not be computed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MixingError {
    #[error("rod {rod} of the frame at time {time} has no allele (the table needs an `allele` column)")]
    NoAllele { rod: usize, time: f64 },
    #[error("rod {rod} of the frame at time {time} has allele {allele}; only 0 (blue) and 1 (yellow) are allowed")]
    BadAllele { rod: usize, time: f64, allele: u32 },
    #[error("rod {rod} of the frame at time {time} has no id, so its allele cannot be inherited")]
    MissingId { rod: usize, time: f64 },
    #[error("rod {rod} of the frame at time {time} has id {id}, which is not in the lineage")]
    UnknownCell { rod: usize, time: f64, id: u64 },
    #[error("no frame has at least n_min = {n_min} cells (largest has {largest})")]
    TooFewCells { n_min: usize, largest: usize },
    #[error("bad parameter: {0}")]
    BadParams(String),
    #[error(transparent)]
    Interface(#[from] InterfaceError),
    #[error(transparent)]
    Neighbors(#[from] NeighborError),
}

/// H0 and H0_pairs of a frame with given labels (`labels[i]` for rod i, 0 or 1).
pub fn mixing_with_labels(snap: &Snapshot, labels: &[u32], p: &MixingParams) -> Result<Mixing, MixingError> {
    Ok(mixing_with_labellings(snap, &[labels], p)?.pop().expect("one labelling, one result"))
}

/// [`mixing_with_labels`] of several labellings of the same frame, in order: the raster
/// ([`contact_lines`]) and the touching pairs are found once for all of them.
pub fn mixing_with_labellings(
    snap: &Snapshot,
    labellings: &[&[u32]],
    p: &MixingParams,
) -> Result<Vec<Mixing>, MixingError> {
    check(p)?;
    let contacts = contact_lines(snap, labellings, p.spacing * snap.diameter)?;
    let pairs = touching_pairs(snap, p.touch_tolerance * snap.diameter)?;
    Ok(labellings
        .iter()
        .zip(contacts)
        .map(|(labels, c)| {
            let diff = pairs.iter().filter(|&&(i, j)| labels[i as usize] != labels[j as usize]).count();
            Mixing {
                h0: (c.a_b > 0.0).then(|| c.c_by / c.a_b),
                h0_pairs: (!pairs.is_empty()).then(|| diff as f64 / pairs.len() as f64),
                c_by: c.c_by,
                a_b: c.a_b,
                a_y: c.a_y,
                touching_pairs: pairs.len(),
                different_pairs: diff,
            }
        })
        .collect())
}

/// H0 of a frame whose rods carry their own `allele` (e.g. a rod table).
///
/// # Example
/// ```
/// use colony_analysis::{Rod, Snapshot, alleles::{mixing_from_alleles, MixingParams}};
/// let rod = |y: f64, a| Rod { allele: Some(a), ..Rod::new(0.0, y, 0.0, 1.0) };
/// let s = Snapshot::new(vec![rod(0.0, 0), rod(0.09, 1), rod(0.18, 1)], 0.1, 0.0);
/// let m = mixing_from_alleles(&s, &MixingParams::default()).unwrap();
/// assert_eq!((m.touching_pairs, m.different_pairs), (2, 1));
/// assert!(m.h0.unwrap() > 0.0);
/// ```
pub fn mixing_from_alleles(snap: &Snapshot, p: &MixingParams) -> Result<Mixing, MixingError> {
    let labels = snap
        .rods
        .iter()
        .enumerate()
        .map(|(rod, r)| match r.allele {
            None => Err(MixingError::NoAllele { rod, time: snap.time }),
            Some(a) if a > 1 => Err(MixingError::BadAllele { rod, time: snap.time, allele: a }),
            Some(a) => Ok(a),
        })
        .collect::<Result<Vec<u32>, _>>()?;
    mixing_with_labels(snap, &labels, p)
}

fn check(p: &MixingParams) -> Result<(), MixingError> {
    let spacing_ok = p.spacing.is_finite() && p.spacing > 0.0;
    let tolerance_ok = p.touch_tolerance.is_finite() && p.touch_tolerance >= 0.0;
    if !(spacing_ok && tolerance_ok) {
        return Err(MixingError::BadParams(format!(
            "spacing {} must be > 0 and touch_tolerance {} >= 0",
            p.spacing, p.touch_tolerance
        )));
    }
    Ok(())
}

/// Ensemble statistics of one frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct MixingFrame {
    pub time: f64,
    pub n_cells: usize,
    /// Cells descending from a cell labelled at the assignment frame (only these are measured).
    pub n_labelled: usize,
    /// Mean and population standard deviation over the assignments with H0 defined.
    #[serde(rename = "H0")]
    pub h0_mean: Option<f64>,
    #[serde(rename = "H0_sd")]
    pub h0_sd: Option<f64>,
    #[serde(rename = "H0_pairs")]
    pub h0_pairs_mean: Option<f64>,
    #[serde(rename = "H0_pairs_sd")]
    pub h0_pairs_sd: Option<f64>,
    /// Mean fraction of labelled cells that are blue.
    pub blue_fraction: f64,
    /// Per assignment, in order.
    pub members: Vec<Mixing>,
}

/// Result of [`heterozygosity_ensemble`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct MixingResult {
    /// Index (into the given frames) and time of the assignment frame.
    pub assignment_frame: usize,
    pub assignment_time: f64,
    /// Cells coloured at the assignment frame.
    pub n_assigned: usize,
    pub params: MixingParams,
    /// The assignment frame and every later one, in order.
    pub frames: Vec<MixingFrame>,
}

/// The seed's ensemble: at the first frame with ≥ n_min cells, colour each
/// cell with [`allele_draw`]`(seed, k, id)` for k = 0..ensemble; colours pass
/// to descendants through `lin`; H0 and H0_pairs are measured at that frame
/// and every later one. Cells not descending from a coloured cell are left out
/// of the measurement (counted in `n_cells − n_labelled`).
pub fn heterozygosity_ensemble(
    frames: &[Snapshot],
    lin: &Lineage,
    p: &MixingParams,
) -> Result<MixingResult, MixingError> {
    check(p)?;
    if p.ensemble == 0 {
        return Err(MixingError::BadParams("ensemble must be >= 1".into()));
    }
    let Some(first) = frames.iter().position(|f| f.rods.len() >= p.n_min.max(1)) else {
        let largest = frames.iter().map(|f| f.rods.len()).max().unwrap_or(0);
        return Err(MixingError::TooFewCells { n_min: p.n_min, largest });
    };
    let nodes: Vec<Vec<usize>> = frames[first..].iter().map(|f| frame_nodes(f, lin)).collect::<Result<_, _>>()?;
    let founders = &nodes[0];
    let founder_ids: Vec<u64> = frames[first].rods.iter().map(|r| r.id.unwrap_or_default()).collect();
    // Inherited labels for each assignment, over all lineage nodes.
    let labels: Vec<Vec<Option<u32>>> = (0..p.ensemble as u64)
        .into_par_iter()
        .map(|k| {
            let given: Vec<(usize, u32)> =
                founders.iter().zip(&founder_ids).map(|(&n, &id)| (n, allele_draw(p.seed, k, id))).collect();
            inherit(lin, &given)
        })
        .collect();
    // Frames in parallel, each measuring every assignment at once; results in frame order,
    // and the first error in frame order, as one frame after the other would give.
    let out = frames[first..]
        .par_iter()
        .zip(&nodes)
        .map(|(f, fnodes)| ensemble_frame(f, fnodes, &labels, p))
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    Ok(MixingResult {
        assignment_frame: first,
        assignment_time: frames[first].time,
        n_assigned: founders.len(),
        params: p.clone(),
        frames: out,
    })
}

/// One frame of [`heterozygosity_ensemble`]: `fnodes[i]` is rod i's lineage node, `labels[k]`
/// assignment k's labels of every node.
fn ensemble_frame(
    f: &Snapshot,
    fnodes: &[usize],
    labels: &[Vec<Option<u32>>],
    p: &MixingParams,
) -> Result<MixingFrame, MixingError> {
    let keep: Vec<usize> = (0..f.rods.len()).filter(|&i| labels[0][fnodes[i]].is_some()).collect();
    let sub = Snapshot::new(keep.iter().map(|&i| f.rods[i].clone()).collect(), f.diameter, f.time);
    // As many assignments at a time as one raster pass measures, so that the rods' labels
    // held at once stay bounded for any ensemble size.
    let (mut members, mut blue_counts) = (Vec::with_capacity(labels.len()), Vec::with_capacity(labels.len()));
    for chunk in labels.chunks(LABELLINGS_PER_PASS) {
        let chunk_labels: Vec<Vec<u32>> =
            chunk.iter().map(|lab| keep.iter().map(|&i| lab[fnodes[i]].unwrap_or(BLUE)).collect()).collect();
        let refs: Vec<&[u32]> = chunk_labels.iter().map(|l| l.as_slice()).collect();
        members.extend(mixing_with_labellings(&sub, &refs, p)?);
        blue_counts.extend(chunk_labels.iter().map(|l| l.iter().filter(|&&a| a == BLUE).count()));
    }
    let h0: Vec<f64> = members.iter().filter_map(|m| m.h0).collect();
    let hp: Vec<f64> = members.iter().filter_map(|m| m.h0_pairs).collect();
    let (h0_mean, h0_sd) = mean_sd(&h0);
    let (h0_pairs_mean, h0_pairs_sd) = mean_sd(&hp);
    let blue = blue_counts.iter().sum::<usize>() as f64 / (members.len() * keep.len().max(1)) as f64;
    Ok(MixingFrame {
        time: f.time,
        n_cells: f.rods.len(),
        n_labelled: keep.len(),
        h0_mean,
        h0_sd,
        h0_pairs_mean,
        h0_pairs_sd,
        blue_fraction: blue,
        members,
    })
}

fn frame_nodes(f: &Snapshot, lin: &Lineage) -> Result<Vec<usize>, MixingError> {
    f.rods
        .iter()
        .enumerate()
        .map(|(rod, r)| {
            let id = r.id.ok_or(MixingError::MissingId { rod, time: f.time })?;
            lin.node(id).ok_or(MixingError::UnknownCell { rod, time: f.time, id })
        })
        .collect()
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

/// H0 of the alleles a run carries (one labelling per frame, no ensemble): rows of
/// (time, cells, mixing), header
/// `time,n_cells,H0,H0_pairs,C_BY,A_B,A_Y,touching_pairs,different_pairs`.
pub fn write_given_mixing_csv<'a, W: Write>(
    rows: impl IntoIterator<Item = (f64, usize, &'a Mixing)>,
    mut w: W,
) -> std::io::Result<()> {
    writeln!(w, "time,n_cells,H0,H0_pairs,C_BY,A_B,A_Y,touching_pairs,different_pairs")?;
    for (time, n_cells, m) in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            time,
            n_cells,
            opt(m.h0),
            opt(m.h0_pairs),
            m.c_by,
            m.a_b,
            m.a_y,
            m.touching_pairs,
            m.different_pairs
        )?;
    }
    Ok(())
}

/// H0 versus time, header
/// `time,n_cells,n_labelled,H0,H0_sd,H0_pairs,H0_pairs_sd,blue_fraction`.
pub fn write_mixing_csv<W: Write>(res: &MixingResult, mut w: W) -> std::io::Result<()> {
    writeln!(w, "time,n_cells,n_labelled,H0,H0_sd,H0_pairs,H0_pairs_sd,blue_fraction")?;
    for f in &res.frames {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{}",
            f.time,
            f.n_cells,
            f.n_labelled,
            opt(f.h0_mean),
            opt(f.h0_sd),
            opt(f.h0_pairs_mean),
            opt(f.h0_pairs_sd),
            f.blue_fraction
        )?;
    }
    Ok(())
}
