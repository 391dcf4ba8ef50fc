//! Helpers shared by the fields_* integration tests: a deterministic RNG and
//! synthetic rod configurations.
#![allow(dead_code)]

use colony_analysis::{Rod, Snapshot};

/// SplitMix64, enough for reproducible synthetic data.
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u = self.uniform().max(1e-300);
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// Squared distance between segments p1–q1 and p2–q2 (Ericson, Real-Time Collision Detection §5.1.9).
fn seg_dist2(p1: [f64; 2], q1: [f64; 2], p2: [f64; 2], q2: [f64; 2]) -> f64 {
    let sub = |a: [f64; 2], b: [f64; 2]| [a[0] - b[0], a[1] - b[1]];
    let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    let (d1, d2, r) = (sub(q1, p1), sub(q2, p2), sub(p1, p2));
    let (a, e, f) = (dot(d1, d1), dot(d2, d2), dot(d2, r));
    let c = dot(d1, r);
    let b = dot(d1, d2);
    let denom = a * e - b * b;
    let mut s = if denom > 1e-14 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    let c1 = [p1[0] + d1[0] * s, p1[1] + d1[1] * s];
    let c2 = [p2[0] + d2[0] * t, p2[1] + d2[1] * t];
    let d = sub(c1, c2);
    dot(d, d)
}

/// Non-overlapping rods (spherocylinders of total length `length`, diameter
/// `d0`) in the disk |r − c| < radius, oriented by the director field
/// `theta(x, y)`, placed by random sequential adsorption over several passes
/// of a jittered candidate lattice.
pub fn rsa_disk(
    center: (f64, f64),
    radius: f64,
    length: f64,
    d0: f64,
    theta: impl Fn(f64, f64) -> f64,
    seed: u64,
) -> Vec<Rod> {
    let mut rng = Rng(seed);
    let cell = length + d0;
    let nc = (2.0 * radius / cell).ceil() as i64 + 1;
    let mut buckets: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    let mut rods: Vec<Rod> = Vec::new();
    let seg = |r: &Rod| {
        let (c, s) = r.axis();
        let a = (r.length - d0).max(0.0) / 2.0;
        ([r.x - a * c, r.y - a * s], [r.x + a * c, r.y + a * s])
    };
    let step = d0 * 0.5;
    let n = (2.0 * radius / step) as i64;
    for _pass in 0..4 {
        for iy in 0..n {
            for ix in 0..n {
                let x = center.0 - radius + (ix as f64 + rng.uniform()) * step;
                let y = center.1 - radius + (iy as f64 + rng.uniform()) * step;
                if (x - center.0).hypot(y - center.1) > radius - length / 2.0 {
                    continue;
                }
                let cand = Rod::new(x, y, theta(x - center.0, y - center.1), length);
                let (p, q) = seg(&cand);
                let key = (((x - center.0) / cell).floor() as i64, ((y - center.1) / cell).floor() as i64);
                let mut ok = true;
                'outer: for dx in -1..=1 {
                    for dy in -1..=1 {
                        if let Some(list) = buckets.get(&(key.0 + dx, key.1 + dy)) {
                            for &k in list {
                                let (p2, q2) = seg(&rods[k]);
                                if seg_dist2(p, q, p2, q2) < d0 * d0 {
                                    ok = false;
                                    break 'outer;
                                }
                            }
                        }
                    }
                }
                if ok {
                    buckets.entry(key).or_default().push(rods.len());
                    rods.push(cand);
                }
            }
        }
        let _ = nc;
    }
    rods
}

/// Rods on a brick lattice (rows along x, each row shifted by half a rod),
/// all along `theta0`, filling the disk |r| < radius. Rod length `length`,
/// diameter `d0`, gap `gap` between rod ends.
pub fn aligned_disk(radius: f64, length: f64, d0: f64, gap: f64, theta0: f64) -> Vec<Rod> {
    let (c, s) = (theta0.cos(), theta0.sin());
    let pitch = length + gap;
    let n = (radius / d0).ceil() as i64 + 2;
    let m = (radius / pitch).ceil() as i64 + 2;
    let mut rods = Vec::new();
    for row in -n..=n {
        let shift = if row.rem_euclid(2) == 0 { 0.0 } else { 0.5 * pitch };
        for k in -m..=m {
            let (u, w) = (k as f64 * pitch + shift, row as f64 * d0);
            let (x, y) = (c * u - s * w, s * u + c * w);
            if x.hypot(y) < radius {
                rods.push(Rod::new(x, y, theta0, length));
            }
        }
    }
    rods
}

/// Snapshot helper.
pub fn snap(rods: Vec<Rod>, d0: f64) -> Snapshot {
    Snapshot::new(rods, d0, 0.0)
}
