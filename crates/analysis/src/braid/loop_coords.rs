//! Dynnikov (loop) coordinates of a multicurve on the punctured disk, the action of the braid
//! generators σ_i^{±1} on them, and the curve's length (its crossings of the real axis).
//!
//! A simple closed multicurve on a disk with N punctures on the real axis is fixed up to isotopy
//! by 2N − 4 integers (a_1…a_{N−2}, b_1…b_{N−2}) (Dynnikov 2002): with μ_{2i−1}, μ_{2i} the
//! crossings of the vertical arcs above and below puncture i + 1 and ν_i those of the vertical
//! line between punctures i and i + 1, a_i = (μ_{2i} − μ_{2i−1})/2 and b_i = (ν_i − ν_{i+1})/2.
//! A generator acts on them by a piecewise-linear map (the update rules of Thiffeault 2010,
//! "Braids of entangled particle trajectories", Chaos 20, 017516, §IV, after Dynnikov and
//! Hall & Yurttaş 2009, "On the topological entropy of families of braids", Topol. Appl. 156,
//! 1554), positively homogeneous of degree one: f(c·u) = c·f(u) for c > 0.
//!
//! Under a braid with positive entropy the coordinates grow exponentially, so they are kept as
//! u · 2^e with |u| ≤ 2^RESCALE_BITS: rescaling by a power of two is exact in floating point, and
//! homogeneity makes it commute with the update rules — the long-braid result is that of exact
//! arithmetic up to the rounding of the updates themselves, never an overflow.

/// The coordinates are divided by 2^RESCALE_BITS once one exceeds it, checked after every
/// generator (one update makes a coordinate at most 7 times the largest one, far from f64's 2^1023).
const RESCALE_BITS: i32 = 256;

/// x⁺ = max(x, 0).
fn pos(x: f64) -> f64 {
    x.max(0.0)
}

/// x⁻ = min(x, 0).
fn neg(x: f64) -> f64 {
    x.min(0.0)
}

/// A multicurve in Dynnikov coordinates on `punctures()` punctures, stored as `(a, b) · 2^exp2`.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopCoords {
    a: Vec<f64>,
    b: Vec<f64>,
    exp2: i64,
}

impl LoopCoords {
    /// The curve with coordinates `a`, `b` (equal lengths N − 2 ≥ 1; N punctures).
    ///
    /// # Panics
    /// If the lengths differ or are zero (a programming error: callers build them).
    pub fn new(a: Vec<f64>, b: Vec<f64>) -> LoopCoords {
        assert!(a.len() == b.len() && !a.is_empty(), "Dynnikov coordinates: a and b of equal length ≥ 1");
        LoopCoords { a, b, exp2: 0 }
    }

    /// The curve used to measure a braid on `strands` ≥ 2 strands: `strands` + 1 punctures, the
    /// last one a fixed basepoint right of every strand, and a_i = 0, b_i = −1 (i = 1…strands − 1),
    /// 2(strands − 1) crossings of the real axis. This is braidlab's `loop(n, 'BasePoint')`
    /// (Thiffeault & Budišić), a generating set of the fundamental group based at the extra
    /// puncture, whose growth rate under a braid is the braid's entropy (the growth of π₁ under
    /// the action, Fried 1986; Kolev 1989); the basepoint never moves, so the strands' braid acts
    /// as a reducible braid whose entropy is that of the strands' braid alone.
    pub fn generating_set(strands: usize) -> LoopCoords {
        assert!(strands >= 2, "a braid to measure needs at least 2 strands");
        LoopCoords::new(vec![0.0; strands - 1], vec![-1.0; strands - 1])
    }

    /// Number of punctures N.
    pub fn punctures(&self) -> usize {
        self.a.len() + 2
    }

    /// The coordinates (a, b), rescaled back (may overflow to ±inf for very long braids; the
    /// logarithmic quantities below never do).
    pub fn coords(&self) -> (Vec<f64>, Vec<f64>) {
        let s = 2f64.powi(self.exp2 as i32);
        (self.a.iter().map(|x| x * s).collect(), self.b.iter().map(|x| x * s).collect())
    }

    /// Applies σ_i (g = i > 0) or σ_i^{−1} (g = −i < 0), 1 ≤ i ≤ N − 1: the exchange of punctures
    /// i and i + 1, clockwise for σ_i.
    ///
    /// # Panics
    /// If |g| is 0 or ≥ N (words are built for the right number of strands).
    pub fn apply(&mut self, g: i32) {
        let i = g.unsigned_abs() as usize;
        let n = self.punctures();
        assert!(i >= 1 && i < n, "generator σ_{g} on {n} punctures");
        let inverse = g < 0;
        if i == 1 {
            let (a, b) = first(self.a[0], self.b[0], inverse);
            self.a[0] = a;
            self.b[0] = b;
        } else if i == n - 1 {
            let k = n - 3;
            let (a, b) = last(self.a[k], self.b[k], inverse);
            self.a[k] = a;
            self.b[k] = b;
        } else {
            // σ_i with 1 < i < N − 1 mixes coordinates i − 1 and i (1-based), i.e. i − 2, i − 1.
            let (j, k) = (i - 2, i - 1);
            let (a0, b0, a1, b1) = middle(self.a[j], self.b[j], self.a[k], self.b[k], inverse);
            self.a[j] = a0;
            self.b[j] = b0;
            self.a[k] = a1;
            self.b[k] = b1;
        }
        self.rescale();
    }

    /// Applies a word of generators, left to right (the first letter acts first).
    pub fn apply_word(&mut self, word: &[i32]) {
        for &g in word {
            self.apply(g);
        }
    }

    fn rescale(&mut self) {
        let big = 2f64.powi(RESCALE_BITS);
        if self.a.iter().chain(&self.b).any(|x| x.abs() > big) {
            let s = 2f64.powi(-RESCALE_BITS);
            self.a.iter_mut().chain(self.b.iter_mut()).for_each(|x| *x *= s);
            self.exp2 += i64::from(RESCALE_BITS);
        }
    }

    /// Crossings of the curve with the real axis of the stored (rescaled) coordinates
    /// (Thiffeault 2010, eq. 5; Hall & Yurttaş 2009, Lemma 1):
    /// |a_1| + |a_{N−2}| + Σ_{i=1}^{N−3} |a_{i+1} − a_i| + Σ_{i=0}^{N−1} |b_i|, with
    /// b_0 = −max_i (|a_i| + b_i⁺ + Σ_{j<i} b_j) (crossings left of the first puncture) and
    /// b_{N−1} = −b_0 − Σ_{i=1}^{N−2} b_i (right of the last).
    fn scaled_intaxis(&self) -> f64 {
        let (a, b) = (&self.a, &self.b);
        let m = a.len();
        let mut max_term = f64::NEG_INFINITY;
        let mut sum_b = 0.0;
        for i in 0..m {
            max_term = max_term.max(a[i].abs() + pos(b[i]) + sum_b);
            sum_b += b[i];
        }
        let b0 = -max_term;
        let bn = -b0 - sum_b;
        let da: f64 = (1..m).map(|i| (a[i] - a[i - 1]).abs()).sum();
        let sb: f64 = b.iter().map(|x| x.abs()).sum();
        a[0].abs() + a[m - 1].abs() + da + sb + b0.abs() + bn.abs()
    }

    /// The number of crossings of the real axis, [`Self::scaled_intaxis`] times 2^exp2.
    pub fn intaxis(&self) -> f64 {
        self.scaled_intaxis() * 2f64.powi(self.exp2 as i32)
    }

    /// ln(intaxis − discount), without overflow however long the braid; −inf when it is ≤ 0.
    /// `discount` is in the curve's true units (not rescaled).
    pub fn log_length(&self, discount: f64) -> f64 {
        let scaled = self.scaled_intaxis() - discount * 2f64.powi(-(self.exp2 as i32));
        scaled.ln() + self.exp2 as f64 * std::f64::consts::LN_2
    }
}

/// σ_1^{±1}, acting on (a_1, b_1):
/// σ_1: b' = a + b⁺, a' = −b + b'⁺;  σ_1^{−1}: b' = −a + b⁺, a' = b − b'⁺.
fn first(a: f64, b: f64, inverse: bool) -> (f64, f64) {
    if inverse {
        let b1 = -a + pos(b);
        (b - pos(b1), b1)
    } else {
        let b1 = a + pos(b);
        (-b + pos(b1), b1)
    }
}

/// σ_{N−1}^{±1}, acting on (a_{N−2}, b_{N−2}):
/// σ_{N−1}: b' = a + b⁻, a' = −b + b'⁻;  σ_{N−1}^{−1}: b' = −a + b⁻, a' = b − b'⁻.
fn last(a: f64, b: f64, inverse: bool) -> (f64, f64) {
    if inverse {
        let b1 = -a + neg(b);
        (b - neg(b1), b1)
    } else {
        let b1 = a + neg(b);
        (-b + neg(b1), b1)
    }
}

/// σ_i^{±1}, 1 < i < N − 1, acting on (a_{i−1}, b_{i−1}, a_i, b_i) =: (a0, b0, a1, b1):
///
/// σ_i: c = a0 − a1 − b1⁺ + b0⁻,
///   a0' = a0 − b0⁺ − (b1⁺ + c)⁺,  b0' = b1 + c⁻,  a1' = a1 − b1⁻ − (b0⁻ − c)⁻,  b1' = b0 − c⁻;
///
/// σ_i^{−1}: d = a0 − a1 + b1⁺ − b0⁻,
///   a0' = a0 + b0⁺ + (b1⁺ − d)⁺,  b0' = b1 − d⁺,  a1' = a1 + b1⁻ + (b0⁻ + d)⁻,  b1' = b0 + d⁺.
fn middle(a0: f64, b0: f64, a1: f64, b1: f64, inverse: bool) -> (f64, f64, f64, f64) {
    if inverse {
        let d = a0 - a1 + pos(b1) - neg(b0);
        (a0 + pos(b0) + pos(pos(b1) - d), b1 - pos(d), a1 + neg(b1) + neg(neg(b0) + d), b0 + pos(d))
    } else {
        let c = a0 - a1 - pos(b1) + neg(b0);
        (a0 - pos(b0) - pos(pos(b1) + c), b1 + neg(c), a1 - neg(b1) - neg(neg(b0) - c), b0 - neg(c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic integer loops (xorshift), coordinates in −8..=8.
    fn loops(n_punctures: usize, count: usize) -> Vec<LoopCoords> {
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 17) as f64 - 8.0
        };
        (0..count)
            .map(|_| {
                let a = (0..n_punctures - 2).map(|_| next()).collect();
                let b = (0..n_punctures - 2).map(|_| next()).collect();
                LoopCoords::new(a, b)
            })
            .collect()
    }

    fn acted(l: &LoopCoords, word: &[i32]) -> LoopCoords {
        let mut m = l.clone();
        m.apply_word(word);
        m
    }

    #[test]
    fn generator_and_inverse_cancel() {
        for n in 3..=7 {
            for l in loops(n, 40) {
                for i in 1..n as i32 {
                    assert_eq!(acted(&l, &[i, -i]), l, "σ_{i} σ_{i}^-1 on {n} punctures");
                    assert_eq!(acted(&l, &[-i, i]), l);
                }
            }
        }
    }

    /// The braid relations σ_i σ_{i+1} σ_i = σ_{i+1} σ_i σ_{i+1} and σ_i σ_j = σ_j σ_i
    /// (|i − j| ≥ 2) hold for the action: a wrong sign or index in any rule breaks them.
    #[test]
    fn braid_relations_hold() {
        for n in 4..=7 {
            for l in loops(n, 40) {
                for i in 1..(n as i32 - 1) {
                    for s in [1, -1] {
                        let (x, y) = (s * i, s * (i + 1));
                        assert_eq!(acted(&l, &[x, y, x]), acted(&l, &[y, x, y]), "n {n} i {i} s {s}");
                    }
                }
                for i in 1..n as i32 {
                    for j in (i + 2)..n as i32 {
                        assert_eq!(acted(&l, &[i, -j]), acted(&l, &[-j, i]));
                    }
                }
            }
        }
    }

    #[test]
    fn generating_set_crossings() {
        // a = 0, b = −1 on strands + 1 punctures: 2(strands − 1) crossings of the axis.
        for strands in 2..8 {
            let l = LoopCoords::generating_set(strands);
            assert_eq!(l.punctures(), strands + 1);
            assert_eq!(l.intaxis(), 2.0 * (strands - 1) as f64);
        }
    }

    #[test]
    fn rescaling_keeps_the_log_length() {
        // σ1σ2⁻¹ 600 times: ~10^250, past the rescale threshold; the log length is additive.
        let mut l = LoopCoords::generating_set(3);
        let mut m = l.clone();
        for _ in 0..300 {
            l.apply_word(&[1, -2]);
        }
        let half = l.log_length(0.0);
        for _ in 0..600 {
            m.apply_word(&[1, -2]);
        }
        assert!(m.exp2 > 0, "rescaled");
        let h = (3.0 + 5f64.sqrt()) / 2.0;
        assert!((m.log_length(0.0) / 600.0 - h.ln()).abs() < 1e-2);
        assert!(((m.log_length(0.0) - half) / 300.0 - h.ln()).abs() < 1e-12);
    }
}
