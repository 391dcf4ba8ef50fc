//! Mean-square displacement of trajectories versus lag, and its log-log exponent.
//!
//! MSD(τ) = ⟨|r(t + τ) − r(t)|²⟩ over all trajectories and all pairs of
//! observations on one trajectory that are `lag` frames apart (time-and-
//! ensemble average, as for the seed's Fig. 4e). The exponent α is the slope
//! of the least-squares line through (ln τ, ln MSD): α = 2 for ballistic
//! motion, 1 for diffusion.

use std::io::Write;

use crate::tracking::TrackPoint;

/// Parameters of [`msd`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MsdParams {
    /// Largest lag in frames (`None`: the longest trajectory span).
    pub max_lag: Option<usize>,
    /// Lags with fewer displacement pairs are reported but not fitted. Default 10.
    pub min_pairs: usize,
}

impl Default for MsdParams {
    fn default() -> Self {
        MsdParams { max_lag: None, min_pairs: 10 }
    }
}

/// MSD table and fit.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MsdResult {
    /// Lag in frames.
    pub lag_frames: Vec<usize>,
    /// Mean time difference of the pairs at this lag.
    pub lag_time: Vec<f64>,
    pub msd: Vec<f64>,
    /// Number of displacement pairs averaged.
    pub pairs: Vec<usize>,
    /// Fitted exponent α and prefactor K of MSD ≈ K·τ^α (`None` with fewer than 2 usable lags).
    pub exponent: Option<f64>,
    pub prefactor: Option<f64>,
}

impl MsdResult {
    /// CSV with columns `lag_frames,lag_time,msd,pairs`.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(w, "lag_frames,lag_time,msd,pairs")?;
        for k in 0..self.msd.len() {
            writeln!(w, "{},{},{},{}", self.lag_frames[k], self.lag_time[k], self.msd[k], self.pairs[k])?;
        }
        Ok(())
    }
}

/// MSD of `tracks` (observations in increasing frame order; frames may be
/// missing), with `times[f]` the time of frame f.
///
/// # Example
/// ```
/// use colony_analysis::{msd::{msd, MsdParams}, tracking::TrackPoint};
/// // One ballistic point, x = 2t: MSD = 4τ², exponent 2.
/// let tr: Vec<TrackPoint> = (0..20).map(|f| TrackPoint { frame: f, index: 0, x: 2.0 * f as f64, y: 0.0 }).collect();
/// let times: Vec<f64> = (0..20).map(|f| f as f64).collect();
/// let r = msd(&[tr], &times, &MsdParams { min_pairs: 1, ..Default::default() });
/// assert!((r.exponent.unwrap() - 2.0).abs() < 1e-9);
/// ```
pub fn msd(tracks: &[Vec<TrackPoint>], times: &[f64], params: &MsdParams) -> MsdResult {
    let span = tracks.iter().filter_map(|t| Some(t.last()?.frame - t.first()?.frame)).max().unwrap_or(0);
    let max_lag = params.max_lag.unwrap_or(span).min(span);
    let mut sum = vec![0.0; max_lag + 1];
    let mut tsum = vec![0.0; max_lag + 1];
    let mut cnt = vec![0usize; max_lag + 1];
    for tr in tracks {
        for (a, pa) in tr.iter().enumerate() {
            for pb in &tr[a + 1..] {
                let lag = pb.frame - pa.frame;
                if lag > max_lag {
                    break;
                }
                sum[lag] += (pb.x - pa.x).powi(2) + (pb.y - pa.y).powi(2);
                tsum[lag] += times[pb.frame] - times[pa.frame];
                cnt[lag] += 1;
            }
        }
    }
    let mut r =
        MsdResult { lag_frames: vec![], lag_time: vec![], msd: vec![], pairs: vec![], exponent: None, prefactor: None };
    for lag in 1..=max_lag {
        if cnt[lag] > 0 {
            r.lag_frames.push(lag);
            r.lag_time.push(tsum[lag] / cnt[lag] as f64);
            r.msd.push(sum[lag] / cnt[lag] as f64);
            r.pairs.push(cnt[lag]);
        }
    }
    fit_power_law(&mut r, params.min_pairs);
    r
}

/// Fits MSD ≈ K·τ^α through the lags of `r` with at least `min_pairs` pairs (and positive
/// MSD and lag time): sets `exponent` α and `prefactor` K, or leaves them `None`.
fn fit_power_law(r: &mut MsdResult, min_pairs: usize) {
    let pts: Vec<(f64, f64)> = (0..r.msd.len())
        .filter(|&k| r.pairs[k] >= min_pairs && r.msd[k] > 0.0 && r.lag_time[k] > 0.0)
        .map(|k| (r.lag_time[k].ln(), r.msd[k].ln()))
        .collect();
    if let Some((slope, icept)) = fit_line(&pts) {
        r.exponent = Some(slope);
        r.prefactor = Some(icept.exp());
    }
}

/// Pair-count-weighted average of MSD curves (e.g. of several runs with the same frame
/// interval), lag by lag, and the log–log exponent refitted to the pooled curve (lags with
/// fewer than `params.min_pairs` pooled pairs are not fitted).
pub fn pool_msd(parts: &[&MsdResult], params: &MsdParams) -> MsdResult {
    use std::collections::BTreeMap;
    let mut acc: BTreeMap<usize, (f64, f64, usize)> = BTreeMap::new();
    for m in parts {
        for k in 0..m.lag_frames.len() {
            let e = acc.entry(m.lag_frames[k]).or_insert((0.0, 0.0, 0));
            let w = m.pairs[k] as f64;
            e.0 += m.msd[k] * w;
            e.1 += m.lag_time[k] * w;
            e.2 += m.pairs[k];
        }
    }
    let mut r =
        MsdResult { lag_frames: vec![], lag_time: vec![], msd: vec![], pairs: vec![], exponent: None, prefactor: None };
    for (lag, (sm, st, n)) in acc {
        if n > 0 {
            r.lag_frames.push(lag);
            r.msd.push(sm / n as f64);
            r.lag_time.push(st / n as f64);
            r.pairs.push(n);
        }
    }
    fit_power_law(&mut r, params.min_pairs);
    r
}

/// Least-squares line y = a·x + b through `pts`; `None` if fewer than 2 distinct x.
pub fn fit_line(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return None;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let a = sxy / sxx;
    Some((a, my - a * mx))
}

/// MSD of the defect trajectories of one `charge` (±0.5); see [`msd`].
pub fn defect_msd(
    tracks: &[crate::tracking::DefectTrack],
    times: &[f64],
    charge: f64,
    params: &MsdParams,
) -> MsdResult {
    let sel: Vec<Vec<TrackPoint>> = tracks.iter().filter(|t| t.charge == charge).map(|t| t.points.clone()).collect();
    msd(&sel, times, params)
}

#[cfg(test)]
mod tests {
    use super::{pool_msd, MsdParams, MsdResult};

    fn curve(msd: Vec<f64>, pairs: Vec<usize>) -> MsdResult {
        let n = msd.len();
        MsdResult {
            lag_frames: (1..=n).collect(),
            lag_time: (1..=n).map(|k| 0.05 * k as f64).collect(),
            msd,
            pairs,
            exponent: None,
            prefactor: None,
        }
    }

    #[test]
    fn pooling_weights_by_pairs_and_refits_the_exponent() {
        // ballistic curves MSD = c·t² from two runs with different pair counts
        let a = curve((1..=6).map(|k| 4.0 * (0.05 * k as f64).powi(2)).collect(), vec![40; 6]);
        let b = curve((1..=4).map(|k| 1.0 * (0.05 * k as f64).powi(2)).collect(), vec![10; 4]);
        let p = pool_msd(&[&a, &b], &MsdParams::default());
        assert_eq!(p.lag_frames, vec![1, 2, 3, 4, 5, 6]);
        assert_eq!(p.pairs, vec![50, 50, 50, 50, 40, 40]);
        // lag 1: (4·40 + 1·10)/50 · t² = 3.4 t²
        assert!((p.msd[0] - 3.4 * 0.05f64.powi(2)).abs() < 1e-15);
        assert!((p.msd[5] - a.msd[5]).abs() < 1e-15);
        // pooling one run leaves it unchanged, and ballistic data refit to exponent 2
        let one = pool_msd(&[&a], &MsdParams::default());
        assert_eq!(one.msd, a.msd);
        assert!((one.exponent.unwrap() - 2.0).abs() < 1e-9, "{:?}", one.exponent);
    }
}
