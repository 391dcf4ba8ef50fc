//! Synthetic data for the demos and the timing example (not physics: just plausible shapes).
#![allow(dead_code)]

use colony_render::RodShape;
use std::f64::consts::PI;

/// Small deterministic generator (SplitMix64), so demo pictures are reproducible.
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u = self.uniform().max(1e-300);
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * self.uniform()).cos()
    }
}

/// Director angle of a +1/2 defect at (a, 0) and a −1/2 defect at (−a, 0).
pub fn director(x: f64, y: f64, a: f64) -> f64 {
    0.5 * (y.atan2(x - a)) - 0.5 * (y.atan2(x + a)) + 0.25 * PI
}

/// Distance between segments p1–q1 and p2–q2: zero if they cross, else the minimum of the
/// four end-point-to-segment distances.
fn seg_dist(p1: (f64, f64), q1: (f64, f64), p2: (f64, f64), q2: (f64, f64)) -> f64 {
    fn ps(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 { (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
        (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
    }
    let cross = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    let (d1, d2, d3, d4) = (cross(p2, q2, p1), cross(p2, q2, q1), cross(p1, q1, p2), cross(p1, q1, q2));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    ps(p1, p2, q2).min(ps(q1, p2, q2)).min(ps(p2, p1, q1)).min(ps(q2, p1, q1))
}

/// Random sequential placement of non-overlapping rods (length 1..2, diameter `d`) in a
/// disc of `radius`, oriented along [`director`] with noise; stops after `n` rods or
/// too many rejections in a row.
pub fn colony(n: usize, radius: f64, d: f64, seed: u64) -> Vec<RodShape> {
    let mut rng = Rng(seed);
    let cell = 2.2;
    let m = (2.0 * radius / cell).ceil() as usize + 1;
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); m * m];
    let mut rods: Vec<RodShape> = Vec::with_capacity(n);
    let mut misses = 0;
    while rods.len() < n && misses < 20_000 {
        let r = radius * rng.uniform().sqrt();
        let phi = 2.0 * PI * rng.uniform();
        let (x, y) = (r * phi.cos(), r * phi.sin());
        let theta = director(x, y, 0.3 * radius) + 0.12 * rng.normal();
        let length = 1.0 + rng.uniform();
        let rod = RodShape { x, y, theta, length };
        let (a, b) = rod.axis(d);
        let (ci, cj) = (((x + radius) / cell) as usize, ((y + radius) / cell) as usize);
        let mut ok = true;
        'n: for gi in ci.saturating_sub(1)..(ci + 2).min(m) {
            for gj in cj.saturating_sub(1)..(cj + 2).min(m) {
                for &k in &grid[gi * m + gj] {
                    let (a2, b2) = rods[k].axis(d);
                    if seg_dist((a.x, a.y), (b.x, b.y), (a2.x, a2.y), (b2.x, b2.y)) < 1.05 * d {
                        ok = false;
                        break 'n;
                    }
                }
            }
        }
        if ok {
            grid[ci * m + cj].push(rods.len());
            rods.push(rod);
            misses = 0;
        } else {
            misses += 1;
        }
    }
    rods
}

/// Rods without overlap checks (fast), uniformly in a disc: for timing only.
pub fn random_rods(n: usize, radius: f64, seed: u64) -> Vec<RodShape> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|_| {
            let r = radius * rng.uniform().sqrt();
            let phi = 2.0 * PI * rng.uniform();
            RodShape { x: r * phi.cos(), y: r * phi.sin(), theta: PI * rng.uniform(), length: 1.0 + rng.uniform() }
        })
        .collect()
}
