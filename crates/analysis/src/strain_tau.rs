//! The phylogenetic distance τ (section 7 of docs/ANALYSIS.md) of neighbouring cells, split by
//! whether the two cells are of the same strain or of different strains, and per strain pair.
//!
//! The neighbours are those of τ_i: rod centres closer than r_cut = √(λ d0 l0/π)
//! ([`crate::phylo::TauParams`]). For every such pair with a common ancestor, τ(i, j) (the
//! divisions on the tree path between them) is added to the pair's class: "same" when
//! strain_i = strain_j, "different" otherwise, and to the strain pair (min, max) (a = b for
//! within one strain). The means are over pairs, not over cells (τ_i averages per cell): a
//! strain's pairs weigh by how many there are. Pairs without a common ancestor (different
//! founders) are counted in `unrelated` and left out.

use crate::lineage::Lineage;
use crate::neighbors::for_each_pair_within;
use crate::phylo::{Phylo, TauParams};
use crate::snapshot::Snapshot;
use crate::strain_labels::{positive, strain_labels, StrainSpaceError};
use serde::Serialize;

/// The τ of one class of neighbour pairs.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct TauClass {
    /// Related neighbour pairs in the class.
    pub pairs: u64,
    /// Mean τ over them; `None` without any.
    pub tau_mean: Option<f64>,
    #[serde(skip)]
    sum: u64,
}

impl TauClass {
    fn add(&mut self, t: u32) {
        self.pairs += 1;
        self.sum += t as u64;
    }
    fn finish(&mut self) {
        self.tau_mean = (self.pairs > 0).then(|| self.sum as f64 / self.pairs as f64);
    }
}

/// τ of one strain pair a ≤ b.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PairTau {
    pub a: usize,
    pub b: usize,
    #[serde(flatten)]
    pub class: TauClass,
}

/// τ within and across strains of one frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StrainTau {
    pub r_cut: f64,
    /// Neighbour pairs of one strain.
    pub same: TauClass,
    /// Neighbour pairs of two strains.
    pub different: TauClass,
    /// Every pair a ≤ b: (0,0), (0,1), …, (1,1), …
    pub pairs: Vec<PairTau>,
    /// Neighbour pairs without a common ancestor (left out).
    pub unrelated: u64,
}

/// τ of neighbouring pairs by strain (see the module docs).
pub fn strain_tau(
    snap: &Snapshot,
    strains: usize,
    lin: &Lineage,
    ph: &Phylo,
    p: &TauParams,
) -> Result<StrainTau, StrainSpaceError> {
    positive("lambda", p.lambda)?;
    positive("l0", p.l0)?;
    let labels = strain_labels(snap, strains)?;
    let nodes = snap
        .rods
        .iter()
        .enumerate()
        .map(|(rod, r)| {
            let id = r.id.ok_or(StrainSpaceError::MissingId { rod, time: snap.time })?;
            lin.node(id).ok_or(StrainSpaceError::UnknownCell { rod, time: snap.time, id })
        })
        .collect::<Result<Vec<usize>, _>>()?;
    let r_cut = p.r_cut(snap.diameter);
    let index = |a: usize, b: usize| a * strains - a * (a + 1) / 2 + b; // a ≤ b, row-major upper triangle
    let mut pairs: Vec<PairTau> =
        (0..strains).flat_map(|a| (a..strains).map(move |b| PairTau { a, b, class: TauClass::default() })).collect();
    let (mut same, mut different, mut unrelated) = (TauClass::default(), TauClass::default(), 0u64);
    let centres: Vec<(f64, f64)> = snap.rods.iter().map(|r| (r.x, r.y)).collect();
    if centres.len() >= 2 {
        for_each_pair_within(&centres, r_cut, |i, j, _| {
            let (i, j) = (i as usize, j as usize);
            let Some(t) = ph.tau(nodes[i], nodes[j]) else {
                unrelated += 1;
                return;
            };
            let (si, sj) = (labels[i] as usize, labels[j] as usize);
            if si == sj { &mut same } else { &mut different }.add(t);
            pairs[index(si.min(sj), si.max(sj))].class.add(t);
        })?;
    }
    same.finish();
    different.finish();
    pairs.iter_mut().for_each(|q| q.class.finish());
    Ok(StrainTau { r_cut, same, different, pairs, unrelated })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alleles::{splitmix64, unit_f64};
    use crate::lineage::{LineageRecord, MissingParents};
    use crate::snapshot::Rod;

    fn lineage(parents: &[Option<u64>]) -> Lineage {
        let recs = parents.iter().enumerate().map(|(i, &p)| LineageRecord::new(i as u64, p)).collect();
        Lineage::from_records(recs, MissingParents::Error, "test", None).unwrap()
    }

    fn cell(id: u64, x: f64, y: f64, s: u32) -> Rod {
        Rod { id: Some(id), strain: Some(s), ..Rod::new(x, y, 0.0, 0.5) }
    }

    /// 0 → {1, 2}, 1 → {3, 4}, 2 → {5, 6}; cells 3, 4 of strain 0, 5, 6 of strain 1, all
    /// within r_cut: sisters (τ = 2) within each strain, cousins (τ = 4) across.
    #[test]
    fn sisters_within_and_cousins_across() {
        let lin = lineage(&[None, Some(0), Some(0), Some(1), Some(1), Some(2), Some(2)]);
        let ph = Phylo::new(&lin);
        let rods = vec![cell(3, 0.0, 0.0, 0), cell(4, 0.1, 0.0, 0), cell(5, 0.0, 0.1, 1), cell(6, 0.1, 0.1, 1)];
        let t = strain_tau(&Snapshot::new(rods, 0.1, 0.0), 2, &lin, &ph, &TauParams::default()).unwrap();
        assert_eq!((t.same.pairs, t.same.tau_mean), (2, Some(2.0)));
        assert_eq!((t.different.pairs, t.different.tau_mean), (4, Some(4.0)));
        let by: Vec<_> = t.pairs.iter().map(|q| (q.a, q.b, q.class.pairs, q.class.tau_mean)).collect();
        assert_eq!(by, vec![(0, 0, 1, Some(2.0)), (0, 1, 4, Some(4.0)), (1, 1, 1, Some(2.0))]);
    }

    /// On a random division forest scattered over a patch wider than r_cut, the classes equal
    /// an O(n²) loop over all pairs with the table's τ.
    #[test]
    fn classes_match_brute_force() {
        let (mut parents, mut alive) = (vec![None, None], vec![0u64, 1]);
        let mut k = 3u64;
        for _ in 0..150 {
            k = splitmix64(k);
            let m = alive.swap_remove((k % alive.len() as u64) as usize);
            for _ in 0..2 {
                alive.push(parents.len() as u64);
                parents.push(Some(m));
            }
        }
        let lin = lineage(&parents);
        let ph = Phylo::new(&lin);
        let rods: Vec<Rod> = alive
            .iter()
            .map(|&id| {
                k = splitmix64(k);
                let (x, y) = (8.0 * unit_f64(k), 8.0 * unit_f64(k ^ 1));
                cell(id, x, y, (unit_f64(k ^ 2) * 3.0) as u32)
            })
            .collect();
        let snap = Snapshot::new(rods, 0.1, 0.0);
        let p = TauParams::default();
        let t = strain_tau(&snap, 3, &lin, &ph, &p).unwrap();
        let r = p.r_cut(0.1);
        let (mut same, mut diff, mut unrel) = ((0u64, 0u64), (0u64, 0u64), 0u64);
        for i in 0..snap.rods.len() {
            for j in i + 1..snap.rods.len() {
                let (a, b) = (&snap.rods[i], &snap.rods[j]);
                if (a.x - b.x).hypot(a.y - b.y) >= r {
                    continue;
                }
                match ph.tau(lin.node(a.id.unwrap()).unwrap(), lin.node(b.id.unwrap()).unwrap()) {
                    None => unrel += 1,
                    Some(tau) if a.strain == b.strain => (same.0 += 1, same.1 += tau as u64).1,
                    Some(tau) => (diff.0 += 1, diff.1 += tau as u64).1,
                }
            }
        }
        assert!(same.0 > 50 && diff.0 > 50 && unrel > 50, "{same:?} {diff:?} {unrel}");
        assert_eq!((t.same.pairs, t.different.pairs, t.unrelated), (same.0, diff.0, unrel));
        assert_eq!(t.same.tau_mean, Some(same.1 as f64 / same.0 as f64));
        assert_eq!(t.different.tau_mean, Some(diff.1 as f64 / diff.0 as f64));
        assert_eq!(t.pairs.iter().map(|q| q.class.pairs).sum::<u64>(), same.0 + diff.0);
    }

    #[test]
    fn a_cell_outside_the_lineage_is_named() {
        let lin = lineage(&[None]);
        let ph = Phylo::new(&lin);
        let s = Snapshot::new(vec![cell(0, 0.0, 0.0, 0), cell(9, 0.1, 0.0, 0)], 0.1, 2.0);
        let e = strain_tau(&s, 1, &lin, &ph, &TauParams::default()).unwrap_err();
        assert_eq!(e, StrainSpaceError::UnknownCell { rod: 1, time: 2.0, id: 9 });
    }
}
