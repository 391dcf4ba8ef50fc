//! The window rule: which trajectories form the strands of a braid, and when they are sampled.
//!
//! A braid needs a fixed set of strands over its whole time, while defects are born and
//! annihilate. The time span of the trajectories is therefore cut into consecutive windows of
//! length T, [t_min + kT, t_min + (k + 1)T], k = 0, 1, … (a last, shorter rest is left out), and
//! the strands of a window are the trajectories alive throughout it: first observed at or
//! before its start and last observed at or after its end. Why: this is the largest set of
//! trajectories that is a braid over the window, and leaving strands out can only lower a
//! braid's entropy (forgetting strands fills punctures; the filled map is in a larger isotopy
//! class), so the FTBE of the alive set is a lower bound for that of all defects. Gaps in a
//! trajectory (frames where the tracker did not see the defect) are bridged by a straight line.
//! Windows do not overlap, so that their FTBEs are separate samples for the mean and spread.
//!
//! A window's sample times are its two ends and every observation time of its strands in
//! between; each strand's position there is interpolated ([`Trajectory::at`]).

use super::trajectory::Trajectory;

/// One window's strands, sampled.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowSamples {
    pub index: usize,
    pub t_start: f64,
    pub t_end: f64,
    /// Indices (into the trajectories) of the strands, in input order.
    pub strands: Vec<usize>,
    /// Sample times, strictly increasing, from `t_start` to `t_end`.
    pub times: Vec<f64>,
    /// `positions[s][k]`: strand s at `times[k]`.
    pub positions: Vec<Vec<[f64; 2]>>,
}

/// The time span of all trajectories (None when there are none).
pub fn span(trajectories: &[Trajectory]) -> Option<(f64, f64)> {
    trajectories.iter().map(Trajectory::span).reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
}

/// The median interval between successive distinct observation times (None with fewer than
/// two distinct times): the input's sampling interval, e.g. the frame interval.
pub fn sampling_interval(trajectories: &[Trajectory]) -> Option<f64> {
    let mut t: Vec<f64> = trajectories.iter().flat_map(|tr| tr.t.iter().copied()).collect();
    t.sort_by(f64::total_cmp);
    t.dedup();
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

/// Times closer than this fraction of the window length count as equal (window boundaries are
/// sums of floats and frame times are printed decimals).
pub const TIME_TOL: f64 = 1e-6;

/// How many whole windows of length `length` > 0 fit in the span of `trajectories` (as a float:
/// a tiny window over a long span is a number to refuse, not to count to).
pub fn window_count(trajectories: &[Trajectory], length: f64) -> f64 {
    span(trajectories).map_or(0.0, |(t_min, t_max)| ((t_max - t_min + TIME_TOL * length) / length).floor().max(0.0))
}

/// The consecutive windows of length `length` > 0 over the span of `trajectories`, each with its
/// strands (the trajectories alive throughout) sampled. The caller bounds [`window_count`].
pub fn windows(trajectories: &[Trajectory], length: f64) -> Vec<WindowSamples> {
    let Some((t_min, _)) = span(trajectories) else { return Vec::new() };
    let tol = TIME_TOL * length;
    let count = window_count(trajectories, length) as usize;
    (0..count)
        .map(|k| {
            let (a, b) = (t_min + k as f64 * length, t_min + (k + 1) as f64 * length);
            let strands: Vec<usize> = (0..trajectories.len())
                .filter(|&s| {
                    let (f, l) = trajectories[s].span();
                    f <= a + tol && l >= b - tol
                })
                .collect();
            let mut times = vec![a];
            let mut inner: Vec<f64> = strands
                .iter()
                .flat_map(|&s| trajectories[s].t.iter().copied())
                .filter(|&t| t > a + tol && t < b - tol)
                .collect();
            inner.sort_by(f64::total_cmp);
            for t in inner {
                if t > times[times.len() - 1] + tol {
                    times.push(t);
                }
            }
            times.push(b);
            let positions = strands
                .iter()
                .map(|&s| times.iter().map(|&t| trajectories[s].at(t, tol).expect("alive throughout")).collect())
                .collect();
            WindowSamples { index: k, t_start: a, t_end: b, strands, times, positions }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tr(id: u64, t: &[f64]) -> Trajectory {
        Trajectory { id, t: t.to_vec(), xy: t.iter().map(|&s| [s, id as f64]).collect() }
    }

    #[test]
    fn strands_are_the_trajectories_alive_throughout() {
        // Span 0…3, windows [0,1], [1,2], [2,3].
        let trs = vec![tr(0, &[0.0, 1.0, 2.0, 3.0]), tr(1, &[0.5, 2.0]), tr(2, &[0.0, 1.0]), tr(3, &[1.0, 1.5, 3.0])];
        let w = windows(&trs, 1.0);
        assert_eq!(w.len(), 3);
        assert_eq!(w[0].strands, vec![0, 2]);
        assert_eq!(w[1].strands, vec![0, 1, 3]);
        assert_eq!(w[2].strands, vec![0, 3]);
        assert_eq!(w[1].times, vec![1.0, 1.5, 2.0]);
        // Strand 1 is interpolated at 1.5 (between its observations 0.5 and 2.0).
        assert_eq!(w[1].positions[1][1], [1.5, 1.0]);
        assert_eq!(sampling_interval(&trs), Some(0.5));
        // A window longer than the span: none.
        assert!(windows(&trs, 3.5).is_empty());
        // Rounding of the boundaries does not drop a strand.
        let trs = vec![tr(0, &[0.1, 0.2, 0.30000000000000004, 0.4]), tr(1, &[0.1, 0.4])];
        assert_eq!(windows(&trs, 0.1).iter().map(|w| w.strands.len()).collect::<Vec<_>>(), vec![2, 2, 2]);
    }
}
