//! Strain-resolved heterozygosity: the seed's H0 = C_BY/A_B (section 8 of docs/ANALYSIS.md)
//! for every pair of strains of a frame, and in total.
//!
//! The contact line C_ab between strains a and b, and each strain's area A_a, come from the
//! two-colour raster of [`crate::interface::contact_lines`] (the same points, the same split of
//! the colony at the equidistant line between the nearest backbones), applied to *cuts* of the
//! strain table: a labelling that makes a group G of strains blue and the rest yellow measures
//! the length C(G) of the boundary between G's region and the rest, which is the sum of C_ab
//! over a ∈ G, b ∉ G. So
//!
//! - with two strains the one labelling {0} | {1} gives C_01, A_0 and A_1 directly: it *is* the
//!   allele measurement with strain 0 as blue, to the bit;
//! - with S ≥ 3, the cuts {a} | rest give C_a = Σ_b C_ab and A_a (the blue area), and the cuts
//!   {a, b} | rest give C_a + C_b − 2 C_ab, hence C_ab = (C({a}) + C({b}) − C({a, b}))/2.
//!   Exact in the continuum (the partition by nearest backbone has no other boundary); on the
//!   raster the three cuts resolve a square holding three strains differently, so C_ab carries
//!   an error of O(h) per triple junction; a result below 0 by rounding is set to 0.
//!
//! H0_ab = C_ab/A_a (strain a as the seed's blue), H0_ba = C_ab/A_b, and H0_total =
//! Σ_{a<b} C_ab / Σ_a A_a, the strain boundary per unit colony area (for two strains
//! C_BY/(A_B + A_Y)). The pair form counts touching rod pairs
//! ([`crate::neighbors::touching_pairs`]) by their strains.

use crate::interface::{contact_lines, LABELLINGS_PER_PASS};
use crate::neighbors::touching_pairs;
use crate::snapshot::Snapshot;
use crate::strain_labels::{positive, strain_labels, strain_pairs, StrainSpaceError};
use serde::Serialize;

/// Parameters of [`strain_h0`] (the allele analysis's defaults).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StrainH0Params {
    /// Raster spacing h in units of d0. Default 0.2.
    pub spacing: f64,
    /// Touching tolerance in units of d0 for the pair form. Default 0.1.
    pub touch_tolerance: f64,
}

impl Default for StrainH0Params {
    fn default() -> Self {
        StrainH0Params { spacing: 0.2, touch_tolerance: 0.1 }
    }
}

/// One unordered pair of strains a < b.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PairH0 {
    pub a: usize,
    pub b: usize,
    /// Contact line length C_ab.
    pub contact: f64,
    /// C_ab / A_a; `None` when A_a = 0.
    pub h0_ab: Option<f64>,
    /// C_ab / A_b; `None` when A_b = 0.
    pub h0_ba: Option<f64>,
    /// Touching rod pairs with one rod of each strain.
    pub touching_pairs: usize,
}

/// H0 of every strain pair of one frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StrainH0 {
    /// A_a, in table order.
    pub areas: Vec<f64>,
    /// Every pair a < b, in the order of [`strain_pairs`].
    pub pairs: Vec<PairH0>,
    /// Σ C_ab.
    pub contact_total: f64,
    /// Σ C_ab / Σ A_a; `None` for an empty colony.
    pub h0_total: Option<f64>,
    pub touching_pairs: usize,
    /// Touching pairs whose strains differ.
    pub different_pairs: usize,
    /// different_pairs / touching_pairs; `None` without touching pairs.
    pub h0_pairs: Option<f64>,
}

/// Strain-resolved H0 of a frame whose rods carry strains `0..strains` (see the module docs).
pub fn strain_h0(snap: &Snapshot, strains: usize, p: &StrainH0Params) -> Result<StrainH0, StrainSpaceError> {
    let spacing = positive("spacing", p.spacing)?;
    if !(p.touch_tolerance.is_finite() && p.touch_tolerance >= 0.0) {
        return Err(StrainSpaceError::BadParams(format!("touch_tolerance = {} must be >= 0", p.touch_tolerance)));
    }
    let labels = strain_labels(snap, strains)?;
    let pairs = strain_pairs(strains);
    // The cuts: {a} | rest for every strain (only {0} | {1} with two strains), then {a, b} | rest.
    let singles = if strains == 2 { 1 } else { strains };
    let mut groups: Vec<Vec<usize>> = (0..singles).map(|a| vec![a]).collect();
    if strains > 2 {
        groups.extend(pairs.iter().map(|&(a, b)| vec![a, b]));
    }
    let cuts: Vec<Vec<u32>> =
        groups.iter().map(|g| labels.iter().map(|s| (!g.contains(&(*s as usize))) as u32).collect()).collect();
    let mut contacts = Vec::with_capacity(cuts.len());
    for chunk in cuts.chunks(LABELLINGS_PER_PASS) {
        let refs: Vec<&[u32]> = chunk.iter().map(|c| c.as_slice()).collect();
        contacts.extend(contact_lines(snap, &refs, spacing * snap.diameter)?);
    }
    let (areas, pair_c): (Vec<f64>, Vec<f64>) = match strains {
        0 | 1 => (contacts.first().map(|c| vec![c.a_b]).unwrap_or_else(|| vec![0.0; strains]), vec![]),
        2 => (vec![contacts[0].a_b, contacts[0].a_y], vec![contacts[0].c_by]),
        _ => {
            let areas = contacts[..strains].iter().map(|c| c.a_b).collect();
            let c = pairs
                .iter()
                .zip(&contacts[strains..])
                .map(|(&(a, b), ab)| (0.5 * (contacts[a].c_by + contacts[b].c_by - ab.c_by)).max(0.0))
                .collect();
            (areas, c)
        }
    };
    let touching = touching_pairs(snap, p.touch_tolerance * snap.diameter)?;
    let mut by_pair = vec![0usize; pairs.len()];
    let mut different = 0;
    for &(i, j) in &touching {
        let (si, sj) = (labels[i as usize] as usize, labels[j as usize] as usize);
        if si != sj {
            different += 1;
            let (a, b) = (si.min(sj), si.max(sj));
            by_pair[pairs.iter().position(|&q| q == (a, b)).expect("every pair listed")] += 1;
        }
    }
    let ratio = |c: f64, a: f64| (a > 0.0).then(|| c / a);
    let contact_total: f64 = pair_c.iter().sum();
    let area_total: f64 = areas.iter().sum();
    Ok(StrainH0 {
        pairs: pairs
            .iter()
            .zip(&pair_c)
            .zip(&by_pair)
            .map(|((&(a, b), &c), &n)| PairH0 {
                a,
                b,
                contact: c,
                h0_ab: ratio(c, areas[a]),
                h0_ba: ratio(c, areas[b]),
                touching_pairs: n,
            })
            .collect(),
        h0_total: ratio(contact_total, area_total),
        areas,
        contact_total,
        touching_pairs: touching.len(),
        different_pairs: different,
        h0_pairs: (!touching.is_empty()).then(|| different as f64 / touching.len() as f64),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alleles::{mixing_with_labels, splitmix64, unit_f64, MixingParams};
    use crate::snapshot::Rod;

    fn rod(x: f64, y: f64, theta: f64, len: f64, s: u32) -> Rod {
        Rod { strain: Some(s), ..Rod::new(x, y, theta, len) }
    }

    /// A jammed patch: rods on a jittered lattice with random angles and strains.
    fn patch(strains: u32, seed: u64) -> Snapshot {
        let mut rods = Vec::new();
        let mut k = seed;
        for i in 0..12 {
            for j in 0..30 {
                let mut u = || {
                    k = splitmix64(k);
                    unit_f64(k)
                };
                let (dx, dy, th, s) = (0.1 * u(), 0.02 * u(), 0.3 * (u() - 0.5), (u() * strains as f64) as u32);
                rods.push(rod(0.8 * i as f64 + dx, 0.09 * j as f64 + dy, th, 0.7, s));
            }
        }
        Snapshot::new(rods, 0.1, 0.0)
    }

    /// Two strains are the allele measurement with strain 0 as blue, to the bit.
    #[test]
    fn two_strains_give_the_allele_h0_of_the_same_labelling() {
        let s = patch(2, 5);
        let labels: Vec<u32> = s.rods.iter().map(|r| r.strain.unwrap()).collect();
        let allele = mixing_with_labels(&s, &labels, &MixingParams::default()).unwrap();
        let st = strain_h0(&s, 2, &StrainH0Params::default()).unwrap();
        assert!(allele.c_by > 1.0, "the patch has a real interface");
        assert_eq!(st.pairs[0].contact, allele.c_by);
        assert_eq!(st.areas, vec![allele.a_b, allele.a_y]);
        assert_eq!(st.pairs[0].h0_ab, allele.h0);
        assert_eq!(st.h0_pairs, allele.h0_pairs);
        assert_eq!(st.pairs[0].touching_pairs, allele.different_pairs);
        assert_eq!(st.h0_total, Some(allele.c_by / (allele.a_b + allele.a_y)));
    }

    /// Two parallel rods of length 2, diameter 0.1, centres 0.09 apart: their contact is the
    /// shared midline, 1.9 + √(0.1² − 0.09²) long (the lens where the caps overlap adds the
    /// chord). Three such pairs far apart, one of each strain pair, and one A–B–C stack where
    /// A and C do not touch: each C_ab is known.
    #[test]
    fn pair_contacts_match_the_exact_midline_lengths() {
        let exact = 1.9 + (0.1f64 * 0.1 - 0.09 * 0.09).sqrt();
        let mut rods = Vec::new();
        for (k, (a, b)) in [(0, 1), (1, 2), (0, 2)].into_iter().enumerate() {
            rods.push(rod(10.0 * k as f64, 0.0, 0.0, 2.0, a));
            rods.push(rod(10.0 * k as f64, 0.09, 0.0, 2.0, b));
        }
        for (k, s) in [0, 1, 2].into_iter().enumerate() {
            rods.push(rod(40.0, 0.09 * k as f64, 0.0, 2.0, s));
        }
        let snap = Snapshot::new(rods, 0.1, 0.0);
        let st = strain_h0(&snap, 3, &StrainH0Params { spacing: 0.05, touch_tolerance: 0.1 }).unwrap();
        // (0,1): a pair and the stack's A–B; (0,2): a pair only; (1,2): a pair and the stack's B–C
        let want = [2.0 * exact, exact, 2.0 * exact];
        for (p, w) in st.pairs.iter().zip(&want) {
            assert!((p.contact - w).abs() < 0.01 * w, "pair ({}, {}): {} vs {w}", p.a, p.b, p.contact);
        }
        assert_eq!(st.pairs.iter().map(|p| p.touching_pairs).collect::<Vec<_>>(), vec![2, 1, 2]);
        // the areas add up to the colony's, which one two-colour cut also measures
        let two = crate::interface::contact_line(&snap, &vec![0; snap.rods.len()], 0.005).unwrap();
        let total: f64 = st.areas.iter().sum();
        assert!((total - two.a_b).abs() < 1e-9 * total, "{total} vs {}", two.a_b);
    }

    /// With three random strains the pair contacts from the cuts add up to a strain's whole
    /// boundary: merging strains 1 and 2 into one, the two-strain contact C_0(1∪2), measured
    /// directly, equals C_01 + C_02 from the cuts (up to the raster's treatment of exact ties
    /// and saddles, which swapping the colours of a cut can change).
    #[test]
    fn three_strain_cuts_are_consistent() {
        let s = patch(3, 9);
        let p = StrainH0Params::default();
        let st = strain_h0(&s, 3, &p).unwrap();
        let merged: Vec<Rod> =
            s.rods.iter().map(|r| Rod { strain: Some((r.strain.unwrap() > 0) as u32), ..r.clone() }).collect();
        let two = strain_h0(&Snapshot::new(merged, s.diameter, 0.0), 2, &p).unwrap();
        let c0 = st.pairs[0].contact + st.pairs[1].contact;
        assert!((c0 - two.pairs[0].contact).abs() < 1e-3 * c0, "{c0} vs {}", two.pairs[0].contact);
        assert!(st.pairs.iter().all(|q| q.contact > 1.0));
        assert_eq!(st.different_pairs, st.pairs.iter().map(|q| q.touching_pairs).sum::<usize>());
    }

    #[test]
    fn bad_strains_and_parameters_are_named() {
        let mut s = patch(2, 1);
        assert!(matches!(strain_h0(&s, 1, &StrainH0Params::default()), Err(StrainSpaceError::OutOfTable { .. })));
        let p = StrainH0Params { spacing: 0.0, ..Default::default() };
        assert!(matches!(strain_h0(&s, 2, &p), Err(StrainSpaceError::BadParams(m)) if m.contains("spacing")));
        s.rods[3].strain = None;
        assert_eq!(strain_h0(&s, 2, &StrainH0Params::default()), Err(StrainSpaceError::Missing { rod: 3, time: 0.0 }));
    }
}
