//! The few statistics this command computes itself: order statistics of the
//! overlaps, and mean ± standard error over seeds with the normalised difference.

/// The q-quantile (0 ≤ q ≤ 1) of `sorted` (ascending), linearly interpolated
/// between order statistics: position q·(n − 1), Hyndman & Fan (1996) type 7,
/// the default of R and numpy. `None` for an empty slice.
///
/// Example: the median of 1, 2, 3, 4 is 2.5; the 95th percentile sits at
/// position 2.85, i.e. 3 + 0.85·(4 − 3) = 3.85.
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let pos = q.clamp(0.0, 1.0) * (n - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    Some(sorted[lo] + (pos - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// Mean and standard error of the mean, SE = s/√n with s the sample standard
/// deviation (n − 1 in the denominator). SE is `None` for fewer than two values,
/// the mean `None` for none.
pub fn mean_se(v: &[f64]) -> (Option<f64>, Option<f64>) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (None, None);
    }
    let m = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (Some(m), None);
    }
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (Some(m), Some((var / n).sqrt()))
}

/// (b − a)/√(SE_a² + SE_b²): the difference of two independent means in units
/// of its standard error. `None` when either SE is unknown, or when the combined
/// SE is zero and the means differ; 0 when both are exact and equal.
pub fn normalised_difference(a: (Option<f64>, Option<f64>), b: (Option<f64>, Option<f64>)) -> Option<f64> {
    let (ma, sa, mb, sb) = (a.0?, a.1?, b.0?, b.1?);
    let se = (sa * sa + sb * sb).sqrt();
    if se > 0.0 {
        Some((mb - ma) / se)
    } else if mb == ma {
        Some(0.0)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_by_hand() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), Some(2.5));
        assert!((quantile(&v, 0.95).unwrap() - 3.85).abs() < 1e-12);
        assert_eq!(quantile(&v, 1.0), Some(4.0));
        assert_eq!(quantile(&v, 0.0), Some(1.0));
        // odd count: the median is the middle value
        assert_eq!(quantile(&[0.1, 0.2, 0.7], 0.5), Some(0.2));
        assert_eq!(quantile(&[5.0], 0.95), Some(5.0));
        assert_eq!(quantile(&[], 0.5), None);
    }

    #[test]
    fn mean_and_standard_error_by_hand() {
        // 1, 2, 3, 4: mean 2.5, s² = (2.25 + 0.25 + 0.25 + 2.25)/3 = 5/3, SE = √(5/3/4)
        let (m, se) = mean_se(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, Some(2.5));
        assert!((se.unwrap() - (5.0f64 / 12.0).sqrt()).abs() < 1e-15);
        assert_eq!(mean_se(&[3.0]), (Some(3.0), None));
        assert_eq!(mean_se(&[]), (None, None));
    }

    #[test]
    fn normalised_difference_by_hand() {
        // (5 − 2)/√(3² + 4²) = 3/5
        let z = normalised_difference((Some(2.0), Some(3.0)), (Some(5.0), Some(4.0))).unwrap();
        assert!((z - 0.6).abs() < 1e-15);
        assert_eq!(normalised_difference((Some(1.0), Some(0.0)), (Some(1.0), Some(0.0))), Some(0.0));
        assert_eq!(normalised_difference((Some(1.0), Some(0.0)), (Some(2.0), Some(0.0))), None);
        assert_eq!(normalised_difference((Some(1.0), None), (Some(2.0), Some(1.0))), None);
    }
}
