//! The statistics of one grown colony, from the analysis library's compute
//! functions with their default parameters (the same as `colony analyze`):
//!
//! | column | what | computed by |
//! |---|---|---|
//! | area_quarter/half/final | colony area: (grid points with density ρ ≥ 0.5)·spacing² | `fields::compute_fields(..).mask_area()` |
//! | overlap_* , contacts | h/d0 over touching pairs (h > 0): mean, median, 95th pct, max | `colony_sim::contact::hertz_contact` on centre pairs closer than the longest rod (`neighbors::for_each_pair_within`), quantiles in `stats` |
//! | S | global nematic order √(⟨cos 2θ⟩² + ⟨sin 2θ⟩²) | `order::orientational_order(..).s` |
//! | cos2_near | pair-weighted ⟨cos 2Δθ⟩ over the bins of r < l0/2 | `order::orientational_order(..).cos2`, aggregated by [`near_cos2`] |
//! | correlation_length | first r where ⟨cos 2Δθ⟩(r) < 1/e | `order::orientational_order(..).correlation_length` |
//! | defects_plus/minus | ±1/2 defects of the director field at N | `defects::find_defects` on `fields::compute_fields` |
//! | tau_mean | τ̄ = mean over cells of the mean τ to neighbours within r_cut | `phylo::tau_map(..).summary.tau_mean` |
//! | H0 | C_BY/A_B at N, mean over the 10-member allele ensemble assigned at the first state with N ≥ allele_cells | `alleles::heterozygosity_ensemble` |
//! | t_final | simulated time at which N is reached | the simulation |

use super::grow::Grown;
use super::stats::quantile;
use anyhow::{Context, Result};
use colony_analysis::alleles::{heterozygosity_ensemble, MixingParams};
use colony_analysis::defects::{find_defects, DefectParams};
use colony_analysis::fields::{compute_fields, FieldParams};
use colony_analysis::neighbors::for_each_pair_within;
use colony_analysis::order::{orientational_order, Curve, OrderParams};
use colony_analysis::phylo::{tau_map, Phylo, TauParams};
use colony_analysis::Snapshot;
use colony_sim::contact::{hertz_contact, ContactLaw, RodGeom};
use colony_sim::Colony;

/// Overlaps h/d0 of every touching pair (h = d0 − backbone distance > 0),
/// ascending. Two rods can touch only if their centres are closer than
/// (l_i + l_j)/2 ≤ max l, so pairs of centres within the longest rod's length
/// are tested, each with the engine's own contact law.
pub fn overlaps(c: &Colony, law: ContactLaw) -> Result<Vec<f64>> {
    let max_len = c.length.iter().copied().fold(0.0, f64::max);
    let mut h = Vec::new();
    if c.len() < 2 || max_len <= 0.0 {
        return Ok(h);
    }
    let centres: Vec<(f64, f64)> = c.x.iter().zip(&c.y).map(|(&x, &y)| (x, y)).collect();
    let rod = |i: usize| RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], law.d0);
    for_each_pair_within(&centres, max_len, |i, j, _| {
        let ct = hertz_contact(&rod(i as usize), &rod(j as usize), law.f0_sqrt_d0, law.d0);
        if ct.overlap > 0.0 {
            h.push(ct.overlap / law.d0);
        }
    })?;
    h.sort_by(f64::total_cmp);
    Ok(h)
}

/// Pair-weighted mean of a binned curve over the bins lying wholly below `r`:
/// Σ_k value_k·pairs_k / Σ_k pairs_k (= the mean over all those pairs). `None`
/// without pairs there.
pub fn near_cos2(curve: &Curve, r: f64) -> Option<f64> {
    let (mut sum, mut pairs) = (0.0, 0u64);
    for k in 0..curve.pairs.len() {
        if curve.edges[k + 1] > r * (1.0 + 1e-12) {
            break;
        }
        if let Some(v) = curve.value[k] {
            sum += v * curve.pairs[k] as f64;
            pairs += curve.pairs[k];
        }
    }
    (pairs > 0).then(|| sum / pairs as f64)
}

fn mask_area(s: &Snapshot) -> Result<f64> {
    Ok(compute_fields(s, &FieldParams::default())?.mask_area())
}

/// Every statistic of [`crate::validate_cmd`]'s STATS, in order.
pub fn measure(g: &mut Grown, allele_cells: usize) -> Result<Vec<Option<f64>>> {
    let sim = &mut g.sim;
    sim.refresh().context("final state")?;
    let h = overlaps(&sim.state.colony, sim.law())?;
    let mean = (!h.is_empty()).then(|| h.iter().sum::<f64>() / h.len() as f64);
    let fields = compute_fields(&g.last, &FieldParams::default()).context("fields")?;
    let defects = find_defects(&fields, &DefectParams::default());
    let count = |sign: f64| Some(defects.iter().filter(|d| d.charge * sign > 0.0).count() as f64);
    let order = orientational_order(&g.last, &OrderParams::default()).context("order")?;
    let tau = tau_map(&g.last, &g.lineage, &Phylo::new(&g.lineage), &TauParams::default()).context("tau")?;
    let mixing = MixingParams { n_min: allele_cells, ..MixingParams::default() };
    let frames = [g.assignment.clone(), g.last.clone()];
    let h0 = heterozygosity_ensemble(&frames, &g.lineage, &mixing).context("H0")?;
    let v = vec![
        Some(mask_area(&g.quarter).context("area at N/4")?),
        Some(mask_area(&g.half).context("area at N/2")?),
        Some(fields.mask_area()),
        mean,
        quantile(&h, 0.5),
        quantile(&h, 0.95),
        h.last().copied(),
        Some(h.len() as f64),
        Some(order.s),
        near_cos2(&order.cos2, 0.5),
        order.correlation_length,
        count(1.0),
        count(-1.0),
        tau.summary.tau_mean,
        h0.frames.last().and_then(|f| f.h0_mean),
        Some(g.last.time),
    ];
    debug_assert_eq!(v.len(), super::record::STATS.len());
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlaps_of_a_hand_built_colony() {
        // d0 = 0.1: rods 0 and 1 parallel, 0.09 apart (h = 0.01, h/d0 = 0.1);
        // rod 2 crosses rod 0 end-on with its tip 0.075 from rod 0's backbone end
        // (h = 0.025, h/d0 = 0.25); rod 3 is far away.
        // the engine's own law at aspect ratio 10 (d0 = 0.1), whatever else it carries
        let p = colony_sim::Params { aspect_ratio: 10.0, ..colony_sim::Params::default() };
        let law = colony_sim::Simulation::new(p.clone(), colony_sim::initial::initial_state(&p).unwrap()).law();
        assert_eq!(law.d0, 0.1);
        let mut c = Colony::default();
        c.push(0.0, 0.0, 0.0, 1.0, 1.0, 0);
        c.push(0.0, 0.09, 0.0, 1.0, 1.0, 1);
        // rod 0's backbone ends at x = 0.45; rod 2 along x with its backbone starting at 0.45 + 0.075
        c.push(0.525 + 0.45, 0.0, 0.0, 1.0, 1.0, 2);
        c.push(10.0, 10.0, 0.0, 1.0, 1.0, 3);
        let h = overlaps(&c, law).unwrap();
        assert_eq!(h.len(), 2, "{h:?}");
        assert!((h[0] - 0.1).abs() < 1e-9 && (h[1] - 0.25).abs() < 1e-9, "{h:?}");
    }

    #[test]
    fn near_cos2_is_the_pair_weighted_mean_of_the_bins_below_r() {
        let curve = Curve {
            r: vec![0.125, 0.375, 0.625],
            edges: vec![0.0, 0.25, 0.5, 0.75],
            value: vec![Some(1.0), Some(0.4), Some(-1.0)],
            pairs: vec![1, 3, 7],
        };
        // (1·1 + 0.4·3)/4 = 0.55; the third bin lies beyond r = 0.5
        assert!((near_cos2(&curve, 0.5).unwrap() - 0.55).abs() < 1e-15);
        assert_eq!(near_cos2(&curve, 0.2), None);
    }
}
