//! Orientational order: the pair correlation g_N(r), ⟨cos 2Δθ⟩(r), the global
//! nematic order S and a correlation length.
//!
//! Source: seed paper (Schwarzendahl & Beller 2022), "g_N(r) = ⟨P2(e_i·e_j)⟩",
//! after Greschek & Schmid; P2(x) = (3x² − 1)/2, r = |r_i − r_j| over pairs of
//! rod centres.
//!
//! In 2D, with Δθ = θ_i − θ_j, P2(cos Δθ) = 1/4 + (3/4)·cos 2Δθ exactly, so
//! uncorrelated rods give g_N = 1/4 (not 0 as in 3D); ⟨cos 2Δθ⟩ has baseline 0
//! and is reported beside it.

use crate::neighbors::{for_each_pair_within, NeighborError};
use crate::snapshot::Snapshot;
use serde::Serialize;
use std::io::Write;

/// Parameters of [`orientational_order`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct OrderParams {
    /// Bin width in r (length units). Default 0.05 (half a default rod diameter).
    pub bin_width: f64,
    /// Largest r considered; pairs with r ≥ r_max are ignored. Default 5 (5 l0).
    pub r_max: f64,
}

impl Default for OrderParams {
    fn default() -> Self {
        OrderParams { bin_width: 0.05, r_max: 5.0 }
    }
}

/// A function of r tabulated on bins [edges[k], edges[k+1]).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Curve {
    /// Bin centres.
    pub r: Vec<f64>,
    /// Bin edges (len = r.len() + 1).
    pub edges: Vec<f64>,
    /// Mean over the pairs in each bin; `None` (JSON null) for an empty bin.
    pub value: Vec<Option<f64>>,
    /// Number of pairs in each bin.
    pub pairs: Vec<u64>,
}

/// Result of [`orientational_order`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct OrderResult {
    /// g_N(r) = ⟨P2(e_i·e_j)⟩ over pairs at distance r.
    #[serde(rename = "g_N")]
    pub g_n: Curve,
    /// ⟨cos 2(θ_i − θ_j)⟩ over pairs at distance r.
    pub cos2: Curve,
    /// Global 2D nematic order S ∈ [0, 1] (see [`nematic_order`]).
    #[serde(rename = "S")]
    pub s: f64,
    /// Director angle of the whole frame, radians in (−π/2, π/2].
    pub director: f64,
    /// r where ⟨cos 2Δθ⟩ first falls below 1/e (see [`correlation_length`]);
    /// `None` (JSON null) if it never does within r_max.
    pub correlation_length: Option<f64>,
    /// Number of rods.
    pub n: usize,
}

/// Why [`orientational_order`] refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum OrderError {
    #[error("bin_width {bin_width} and r_max {r_max} must be finite with 0 < bin_width <= r_max")]
    BadBins { bin_width: f64, r_max: f64 },
    #[error("rod {0} has a non-finite orientation")]
    NonFiniteAngle(usize),
    #[error(transparent)]
    Neighbors(#[from] NeighborError),
}

/// Global 2D nematic order. With the traceless tensor
/// Q = ⟨2 e e − I⟩ = [[c, s], [s, −c]], c = ⟨cos 2θ⟩, s = ⟨sin 2θ⟩ (unweighted
/// mean over rods), S is its largest eigenvalue √(c² + s²) ∈ [0, 1] and the
/// director angle is ½ atan2(s, c). S = 1 for aligned rods; for N random
/// orientations S ~ 1/√N.
///
/// (freud's `Nematic` on the same unit vectors embedded in 3D reports the
/// largest eigenvalue of (3/2)⟨u u⟩ − I/2, which equals (1 + 3S)/4.)
///
/// Returns (S, director); (0, 0) for an empty frame.
///
/// # Example
/// ```
/// use colony_analysis::{Rod, Snapshot, order::nematic_order};
/// let s = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.3, 1.0), Rod::new(1.0, 0.0, 0.3 + std::f64::consts::PI, 1.0)], 0.1, 0.0);
/// let (order, dir) = nematic_order(&s);
/// assert!((order - 1.0).abs() < 1e-12 && (dir - 0.3).abs() < 1e-12);
/// ```
pub fn nematic_order(snap: &Snapshot) -> (f64, f64) {
    let n = snap.rods.len();
    if n == 0 {
        return (0.0, 0.0);
    }
    let (mut c, mut s) = (0.0, 0.0);
    for r in &snap.rods {
        c += (2.0 * r.theta).cos();
        s += (2.0 * r.theta).sin();
    }
    let (c, s) = (c / n as f64, s / n as f64);
    ((c * c + s * s).sqrt(), 0.5 * s.atan2(c))
}

/// g_N(r), ⟨cos 2Δθ⟩(r), S and the correlation length of one frame.
///
/// Pairs i < j of rod centres with |r_i − r_j| < r_max are found with a cell
/// list (O(N·neighbours)) and binned in bins of `bin_width` from 0; the last
/// bin is cut at r_max. Per pair, P2(e_i·e_j) = (3cos²Δθ − 1)/2.
pub fn orientational_order(snap: &Snapshot, p: &OrderParams) -> Result<OrderResult, OrderError> {
    let edges = bin_edges(p)?;
    if let Some(i) = snap.rods.iter().position(|r| !r.theta.is_finite()) {
        return Err(OrderError::NonFiniteAngle(i));
    }
    let nb = edges.len() - 1;
    let (mut sum_p2, mut sum_c2, mut cnt) = (vec![0.0; nb], vec![0.0; nb], vec![0u64; nb]);
    let centres: Vec<(f64, f64)> = snap.rods.iter().map(|r| (r.x, r.y)).collect();
    // cos 2(θi − θj) = c_i c_j + s_i s_j with (c, s) = (cos 2θ, sin 2θ), and in 2D
    // P2(cos Δθ) = 1/4 + (3/4) cos 2Δθ exactly; the O(N²) reference
    // [`pair_sums_brute_force`] evaluates P2 directly from e_i·e_j.
    let cs: Vec<(f64, f64)> = snap.rods.iter().map(|r| ((2.0 * r.theta).cos(), (2.0 * r.theta).sin())).collect();
    let inv_w = 1.0 / p.bin_width;
    if centres.len() >= 2 {
        for_each_pair_within(&centres, p.r_max, |i, j, d2| {
            // r·inv_w ≥ 0: through i64 (one instruction) it is the same bin as through usize,
            // values beyond either range ending in the last bin alike.
            let k = ((d2.sqrt() * inv_w) as i64 as usize).min(nb - 1);
            let (a, b) = (cs[i as usize], cs[j as usize]);
            let c2 = a.0 * b.0 + a.1 * b.1;
            sum_p2[k] += 0.25 + 0.75 * c2;
            sum_c2[k] += c2;
            cnt[k] += 1;
        })?;
    }
    let (g_n, cos2) = (curve(&edges, &sum_p2, &cnt), curve(&edges, &sum_c2, &cnt));
    let (s, director) = nematic_order(snap);
    let correlation_length = correlation_length(&cos2);
    Ok(OrderResult { g_n, cos2, s, director, correlation_length, n: snap.rods.len() })
}

/// Per bin: (Σ P2, Σ cos 2Δθ, number of pairs).
pub type PairSums = (Vec<f64>, Vec<f64>, Vec<u64>);

/// O(N²) reference for the binned sums: (Σ P2, Σ cos 2Δθ, count) per bin.
/// Used by tests to check [`orientational_order`]; not for production sizes.
pub fn pair_sums_brute_force(snap: &Snapshot, p: &OrderParams) -> Result<PairSums, OrderError> {
    let edges = bin_edges(p)?;
    let nb = edges.len() - 1;
    let (mut a, mut b, mut c) = (vec![0.0; nb], vec![0.0; nb], vec![0u64; nb]);
    for i in 0..snap.rods.len() {
        for j in i + 1..snap.rods.len() {
            let (ri, rj) = (&snap.rods[i], &snap.rods[j]);
            let d = ((ri.x - rj.x).powi(2) + (ri.y - rj.y).powi(2)).sqrt();
            if d >= p.r_max {
                continue;
            }
            let k = ((d / p.bin_width) as usize).min(nb - 1);
            let (ei, ej) = (ri.axis(), rj.axis());
            let dot = ei.0 * ej.0 + ei.1 * ej.1;
            a[k] += 0.5 * (3.0 * dot * dot - 1.0);
            b[k] += (2.0 * (ri.theta - rj.theta)).cos();
            c[k] += 1;
        }
    }
    Ok((a, b, c))
}

/// The correlation length ξ: the first r at which ⟨cos 2Δθ⟩(r) falls below 1/e,
/// linearly interpolated between bin centres. The curve starts from the point
/// (r = 0, 1) (a rod is perfectly aligned with itself), so ξ is defined even if
/// the first bin is already below 1/e. Empty bins are skipped. `None` if the
/// curve never falls below 1/e.
///
/// Equivalently, in terms of g_N: the r where (g_N − 1/4)/(3/4) crosses 1/e.
/// For an exponential decay cos2(r) = exp(−r/ξ) this returns ξ up to the
/// interpolation error.
pub fn correlation_length(cos2: &Curve) -> Option<f64> {
    let threshold = (-1.0f64).exp();
    let (mut r0, mut v0) = (0.0, 1.0);
    for (&r, v) in cos2.r.iter().zip(&cos2.value) {
        let Some(v) = *v else { continue };
        if v < threshold {
            return Some(r0 + (r - r0) * (v0 - threshold) / (v0 - v));
        }
        (r0, v0) = (r, v);
    }
    None
}

fn bin_edges(p: &OrderParams) -> Result<Vec<f64>, OrderError> {
    let ok = p.bin_width.is_finite() && p.r_max.is_finite() && p.bin_width > 0.0 && p.bin_width <= p.r_max;
    if !ok {
        return Err(OrderError::BadBins { bin_width: p.bin_width, r_max: p.r_max });
    }
    let nb = ((p.r_max / p.bin_width) - 1e-9).ceil().max(1.0) as usize;
    Ok((0..=nb).map(|k| (k as f64 * p.bin_width).min(p.r_max)).collect())
}

fn curve(edges: &[f64], sums: &[f64], cnt: &[u64]) -> Curve {
    Curve {
        r: edges.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect(),
        edges: edges.to_vec(),
        value: sums.iter().zip(cnt).map(|(&s, &c)| (c > 0).then(|| s / c as f64)).collect(),
        pairs: cnt.to_vec(),
    }
}

/// Writes the binned curves as CSV with header `r_lo,r_hi,r,pairs,g_N,cos2`
/// (empty fields for empty bins).
pub fn write_order_csv<W: Write>(res: &OrderResult, mut w: W) -> std::io::Result<()> {
    writeln!(w, "r_lo,r_hi,r,pairs,g_N,cos2")?;
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for k in 0..res.g_n.r.len() {
        writeln!(
            w,
            "{},{},{},{},{},{}",
            res.g_n.edges[k],
            res.g_n.edges[k + 1],
            res.g_n.r[k],
            res.g_n.pairs[k],
            opt(res.g_n.value[k]),
            opt(res.cos2.value[k])
        )?;
    }
    Ok(())
}
