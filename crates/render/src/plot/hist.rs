//! Histogram binning and simple statistics for histogram panels.

use crate::RenderError;

/// Counts of `values` in `bins` equal-width bins over [lo, hi].
///
/// Behaviour (as numpy.histogram): bin k holds lo + k·w ≤ v < lo + (k+1)·w with
/// w = (hi − lo)/bins, except that the last bin also holds v = hi; values outside
/// [lo, hi] and non-finite values are ignored. Returns (edges of length bins + 1, counts).
///
/// # Example
/// ```
/// let (edges, counts) = colony_render::plot::histogram(&[0.0, 0.5, 1.0, 2.0], 2, (0.0, 2.0)).unwrap();
/// assert_eq!(edges, vec![0.0, 1.0, 2.0]);
/// assert_eq!(counts, vec![2.0, 2.0]);
/// ```
pub fn histogram(values: &[f64], bins: usize, range: (f64, f64)) -> Result<(Vec<f64>, Vec<f64>), RenderError> {
    let (lo, hi) = range;
    if bins == 0 {
        return Err(RenderError::InvalidArgument { what: "histogram bins", why: "must be at least 1".into() });
    }
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Err(RenderError::InvalidArgument {
            what: "histogram range",
            why: format!("[{lo}, {hi}] is empty or not finite"),
        });
    }
    let w = (hi - lo) / bins as f64;
    let edges: Vec<f64> = (0..=bins).map(|k| if k == bins { hi } else { lo + k as f64 * w }).collect();
    let mut counts = vec![0.0; bins];
    for &v in values {
        if !(v >= lo && v <= hi) {
            continue;
        }
        let k = (((v - lo) / w).floor() as usize).min(bins - 1);
        counts[k] += 1.0;
    }
    Ok((edges, counts))
}

/// Counts divided by (total · bin width), so the bars integrate to one (a density).
pub fn density(edges: &[f64], counts: &[f64]) -> Vec<f64> {
    let total: f64 = counts.iter().sum();
    counts
        .iter()
        .zip(edges.windows(2))
        .map(|(c, e)| if total > 0.0 { c / (total * (e[1] - e[0])) } else { 0.0 })
        .collect()
}

/// Arithmetic mean of the finite values (None if there are none).
pub fn mean(values: &[f64]) -> Option<f64> {
    let (s, n) = values.iter().filter(|v| v.is_finite()).fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| s / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_numpy_convention() {
        // numpy.histogram([0, 0.1, 0.25, 0.5, 0.99, 1.0, 1.5, nan], bins=4, range=(0, 1))
        // → counts [2, 1, 1, 2]
        let v = [0.0, 0.1, 0.25, 0.5, 0.99, 1.0, 1.5, f64::NAN];
        let (e, c) = histogram(&v, 4, (0.0, 1.0)).unwrap();
        assert_eq!(e, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(c, vec![2.0, 1.0, 1.0, 2.0]);
        let dens = density(&e, &c);
        let integral: f64 = dens.iter().zip(e.windows(2)).map(|(d, w)| d * (w[1] - w[0])).sum();
        assert!((integral - 1.0).abs() < 1e-12);
        assert_eq!(mean(&[1.0, 2.0, f64::NAN, 6.0]), Some(3.0));
        assert!(histogram(&v, 0, (0.0, 1.0)).is_err());
        assert!(histogram(&v, 3, (1.0, 1.0)).is_err());
    }
}
