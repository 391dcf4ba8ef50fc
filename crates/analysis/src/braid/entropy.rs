//! How much a braid stretches material lines: the finite-time braiding exponent (FTBE) of a
//! braid word, and the topological entropy of a word repeated periodically.
//!
//! Both measure the growth of the generating set of [`LoopCoords::generating_set`] (strands + 1
//! punctures, the last a fixed basepoint) with the length L = intaxis − (n − 1), n strands: its
//! crossings of the real axis less n − 1, the value braidlab's `ftbe` and `entropy` use
//! (Thiffeault & Budišić), so that L = n − 1 before any braiding, one crossing per curve.
//!
//! - FTBE = (1/T) ln(L(β·u)/L(u)) for the braid β of trajectories over a time T (Thiffeault
//!   2010, Chaos 20, 017516; Budišić & Thiffeault 2015, Chaos 25, 087407; used on +½ defects
//!   by Tan et al. 2019, Nat. Phys. 15, 1033).
//! - The entropy of a periodic braid β^k: h = lim ln(L(β^{k}·u)/L(β^{k−1}·u)), the growth per
//!   period, which for a pseudo-Anosov braid is the log of its dilatation (Moussafir 2006; the
//!   iteration of braidlab's `entropy`).

use super::loop_coords::LoopCoords;

/// ln L(β·u) − ln L(u) for the word `word` on `strands` strands (0 with fewer than 2 strands,
/// where there is no braid).
pub fn log_stretch(word: &[i32], strands: usize) -> f64 {
    if strands < 2 {
        return 0.0;
    }
    let discount = (strands - 1) as f64;
    let mut u = LoopCoords::generating_set(strands);
    let start = u.log_length(discount);
    u.apply_word(word);
    u.log_length(discount) - start
}

/// The finite-time braiding exponent of `word` on `strands` strands over a time `duration` > 0:
/// [`log_stretch`] / `duration`.
pub fn ftbe(word: &[i32], strands: usize, duration: f64) -> f64 {
    log_stretch(word, strands) / duration
}

/// The entropy per period of a repeated braid word ([`periodic_entropy`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PeriodicEntropy {
    /// ln L(β^k u) − ln L(β^{k−1} u) at the last period computed.
    pub entropy: f64,
    /// Periods applied.
    pub periods: usize,
    /// True when three successive periods agreed within the tolerance.
    pub converged: bool,
}

/// The topological entropy per period of the braid `word` (on `strands` strands) repeated:
/// the growth of the generating set per period, iterated until three successive periods agree
/// within `tol` or `max_periods` have been applied. Exact 0 for an empty word and for fewer than
/// 3 strands (braids on 2 strands have zero entropy). A braid of zero entropy whose loops grow
/// polynomially (a twist) converges slowly, like 1/k; its estimate after k periods is O(1/k).
pub fn periodic_entropy(word: &[i32], strands: usize, tol: f64, max_periods: usize) -> PeriodicEntropy {
    if word.is_empty() || strands < 3 {
        return PeriodicEntropy { entropy: 0.0, periods: 0, converged: true };
    }
    let discount = (strands - 1) as f64;
    let mut u = LoopCoords::generating_set(strands);
    let mut previous = u.log_length(discount);
    let (mut last, mut agreed) = (f64::NAN, 0);
    for k in 1..=max_periods {
        u.apply_word(word);
        let now = u.log_length(discount);
        let h = now - previous;
        previous = now;
        if (h - last).abs() < tol {
            agreed += 1;
            if agreed >= 3 {
                return PeriodicEntropy { entropy: h, periods: k, converged: true };
            }
        } else {
            agreed = 0;
        }
        last = h;
    }
    PeriodicEntropy { entropy: last, periods: max_periods, converged: false }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_braiding_no_stretch() {
        assert_eq!(log_stretch(&[], 5), 0.0);
        assert_eq!(log_stretch(&[1, -1, 3, 2, -2, -3], 5), 0.0);
        assert_eq!(ftbe(&[], 1, 1.0), 0.0);
    }

    #[test]
    fn one_exchange_adds_two_crossings() {
        // Any single σ_i^{±1} takes L from n − 1 to n + 1: the smallest nonzero log-stretch.
        for n in 3..9usize {
            for i in 1..n as i32 {
                for g in [i, -i] {
                    let want = ((n + 1) as f64 / (n - 1) as f64).ln();
                    assert!((log_stretch(&[g], n) - want).abs() < 1e-12, "σ{g} on {n}");
                }
            }
        }
    }

    #[test]
    fn golden_braid_entropy() {
        // σ1σ2⁻¹: dilatation (3 + √5)/2 = φ² (Thiffeault 2010, §V).
        let h = periodic_entropy(&[1, -2], 3, 1e-12, 1000);
        assert!(h.converged);
        assert!((h.entropy - ((3.0 + 5f64.sqrt()) / 2.0).ln()).abs() < 1e-10, "{h:?}");
        // σ1σ2 is finite order (its cube is the full twist): zero entropy.
        let z = periodic_entropy(&[1, 2], 3, 1e-12, 3000);
        assert!(z.entropy.abs() < 2e-3, "{z:?}");
    }
}
