//! Trajectories → braid word: project the points on an axis and record every exchange of
//! neighbours along it as a generator (Thiffeault 2005, PRL 94, 084502; 2010, Chaos 20, 017516).
//!
//! **Convention.** With the axis at angle α (counter-clockwise from x), p = x cos α + y sin α is
//! the coordinate along it and q = −x sin α + y cos α the one across it. The strands are
//! numbered 1…n by increasing p. When the strands at positions i and i + 1 exchange, the
//! generator is σ_i if the one coming from the left (smaller p) passes with the larger q (it goes
//! over the top: a clockwise exchange), σ_i^{−1} if it passes with the smaller q
//! (counter-clockwise) — braidlab's convention (`colorbraiding`).
//!
//! **Crossings.** Between successive sample times each point moves on a straight line, so the
//! p-difference of a pair is linear in time and a pair crosses at most once per interval, at the
//! time where it vanishes; the sign comes from the q-difference interpolated to that time.
//!
//! **Ties, deterministically.** Points are ordered by the key (p, q, strand index). Equal p is an
//! order by q — the order seen along an axis turned by an infinitesimal angle, which keeps the
//! braid of a nearby generic projection. Within one interval the pairs whose order differs
//! between its two ends are exactly the crossings; they are applied one at a time, always the
//! earliest among the pairs that are currently neighbours (ties in time by position), which
//! resolves simultaneous crossings: several points meeting at one p at once give a valid word of
//! neighbour exchanges, and for distinct q every such order gives the same braid (the third
//! Reidemeister move). Two points at the same place at once make the braid undefined there: such
//! a crossing (q-difference exactly 0) is counted in [`Word::collisions`] and given σ_i.

/// A braid word with what it came from.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Word {
    /// Generators in time order: +i is σ_i, −i is σ_i^{−1} (1 ≤ i < strands).
    pub generators: Vec<i32>,
    /// Crossing time of each generator.
    pub times: Vec<f64>,
    /// Crossings at which the two points coincided (sign undefined, σ_i given).
    pub collisions: usize,
    /// The most exchanges any one pair of strands made. At most 1 means the word is a signed
    /// permutation braid — no strand wound around another — whose loop stretch is bounded by a
    /// constant of n alone, however long the time: braiding needs some pair to exchange again.
    pub max_pair_exchanges: usize,
}

/// The braid word of `strands` points sampled at `times` (strictly increasing, ≥ 1 of them):
/// `positions[s][k]` is point s at `times[k]`, projected on the axis at `axis` radians.
///
/// # Panics
/// If a strand has not one position per time (callers sample them so).
pub fn braid_word(times: &[f64], positions: &[Vec<[f64; 2]>], axis: f64) -> Word {
    let n = positions.len();
    let (c, s) = (axis.cos(), axis.sin());
    let pq = |xy: [f64; 2]| [xy[0] * c + xy[1] * s, -xy[0] * s + xy[1] * c];
    let proj: Vec<Vec<[f64; 2]>> = positions
        .iter()
        .map(|p| {
            assert_eq!(p.len(), times.len(), "one position per sample time");
            p.iter().map(|&xy| pq(xy)).collect()
        })
        .collect();
    let mut word = Word { generators: Vec::new(), times: Vec::new(), collisions: 0, max_pair_exchanges: 0 };
    let mut pairs: std::collections::BTreeMap<(usize, usize), usize> = Default::default();
    if n < 2 || times.is_empty() {
        return word;
    }
    let order_at = |k: usize| {
        let mut o: Vec<usize> = (0..n).collect();
        o.sort_by(|&a, &b| {
            let (u, v) = (proj[a][k], proj[b][k]);
            u[0].total_cmp(&v[0]).then(u[1].total_cmp(&v[1])).then(a.cmp(&b))
        });
        o
    };
    let mut current = order_at(0);
    let mut rank = vec![0usize; n];
    for k in 0..times.len() - 1 {
        let target = order_at(k + 1);
        for (r, &s) in target.iter().enumerate() {
            rank[s] = r;
        }
        // Neighbour exchanges, earliest first, until the order is the target's.
        loop {
            let mut best: Option<(f64, usize, f64)> = None;
            for j in 0..n - 1 {
                let (a, b) = (current[j], current[j + 1]);
                if rank[a] < rank[b] {
                    continue;
                }
                let (t, h) = crossing(times[k], times[k + 1], proj[a][k], proj[b][k], proj[a][k + 1], proj[b][k + 1]);
                if best.is_none_or(|(bt, _, _)| t < bt) {
                    best = Some((t, j, h));
                }
            }
            let Some((t, j, h)) = best else { break };
            let count = pairs.entry((current[j].min(current[j + 1]), current[j].max(current[j + 1]))).or_default();
            *count += 1;
            word.max_pair_exchanges = word.max_pair_exchanges.max(*count);
            current.swap(j, j + 1);
            let i = (j + 1) as i32;
            if h == 0.0 {
                word.collisions += 1;
            }
            word.generators.push(if h < 0.0 { -i } else { i });
            word.times.push(t);
        }
    }
    word
}

/// Crossing time and q-difference (left − right) of the pair (a left of b at t0, right of it at
/// t1) moving linearly from (a0, b0) at t0 to (a1, b1) at t1, in (p, q) coordinates.
fn crossing(t0: f64, t1: f64, a0: [f64; 2], b0: [f64; 2], a1: [f64; 2], b1: [f64; 2]) -> (f64, f64) {
    let (dp0, dp1) = (a0[0] - b0[0], a1[0] - b1[0]);
    let (dq0, dq1) = (a0[1] - b0[1], a1[1] - b1[1]);
    // dp goes from ≤ 0 to ≥ 0; where both are 0 the order was by q, which then changed sign.
    let f = if dp0 != dp1 {
        dp0 / (dp0 - dp1)
    } else if dq0 != dq1 {
        dq0 / (dq0 - dq1)
    } else {
        0.5
    };
    let f = f.clamp(0.0, 1.0);
    let h = if dp0 == dp1 { 0.0 } else { (1.0 - f) * dq0 + f * dq1 };
    (t0 + f * (t1 - t0), h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two points exchanging by a half-turn about their midpoint, sampled `m` times.
    fn half_turn(clockwise: bool, m: usize) -> (Vec<f64>, Vec<Vec<[f64; 2]>>) {
        let times: Vec<f64> = (0..=m).map(|k| k as f64 / m as f64).collect();
        let dir = if clockwise { -1.0 } else { 1.0 };
        let pos = |start: f64| {
            times
                .iter()
                .map(|t| {
                    [(start + dir * std::f64::consts::PI * t).cos(), (start + dir * std::f64::consts::PI * t).sin()]
                })
                .collect()
        };
        (times.clone(), vec![pos(std::f64::consts::PI), pos(0.0)])
    }

    #[test]
    fn clockwise_exchange_is_positive() {
        let (t, p) = half_turn(true, 10);
        let w = braid_word(&t, &p, 0.0);
        assert_eq!(w.generators, vec![1]);
        assert!((w.times[0] - 0.5).abs() < 1e-12);
        let (t, p) = half_turn(false, 10);
        assert_eq!(braid_word(&t, &p, 0.0).generators, vec![-1]);
        // Seen along the reversed axis the same motion is clockwise again (both p and q flip).
        let (t, p) = half_turn(true, 10);
        assert_eq!(braid_word(&t, &p, std::f64::consts::PI).generators, vec![1]);
    }

    #[test]
    fn a_triple_crossing_gives_neighbour_exchanges() {
        // Three points on a vertical line at t = 0.5 moving horizontally through each other,
        // at heights 0, 1, 2: reversal of the order, each pair once.
        let times = [0.0, 1.0];
        let p = vec![vec![[-1.0, 0.0], [1.0, 0.0]], vec![[0.0, 1.0], [0.0, 1.0]], vec![[1.0, 2.0], [-1.0, 2.0]]];
        let w = braid_word(&times, &p, 0.0);
        assert_eq!(w.generators.len(), 3);
        // strand 0 (lowest) passes under both, strand 2 (highest) comes from the right: all
        // exchanges have the left point lower → negative, as σ1⁻¹σ2⁻¹σ1⁻¹ = σ2⁻¹σ1⁻¹σ2⁻¹.
        assert!(w.generators.iter().all(|&g| g < 0), "{w:?}");
        assert_eq!((w.collisions, w.max_pair_exchanges), (0, 1));
    }

    #[test]
    fn coincident_points_are_counted() {
        let times = [0.0, 1.0, 2.0];
        let p = vec![vec![[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0]], vec![[1.0, 0.0], [0.0, 0.0], [-1.0, 0.0]]];
        let w = braid_word(&times, &p, 0.0);
        assert_eq!(w.generators, vec![1]);
        assert_eq!(w.collisions, 1);
    }
}
