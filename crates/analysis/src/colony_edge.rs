//! The colony's edge: its outer boundary as a radius per angle, and a point's depth below it
//! (used by the nutrient panels' growth profile and by the strains at the front,
//! [`crate::strain_front`]).

/// The colony's outer boundary as a radius per angle: about `centre` (the centre of the bounding
/// box of the rods' tips, the engine's reservoir centre), the 2π is cut into `radius.len()` equal
/// bins and each bin's edge is the farthest point of any rod in it: points every ≤ d0/2 along
/// every rod's axis (its centre and tips included), each at its distance + d0/2 (the cap).
/// NaN for a bin no rod reaches. Exact for a disk whose rim reaches every bin.
#[derive(Clone, Debug, PartialEq)]
pub struct Edge {
    pub centre: (f64, f64),
    pub radius: Vec<f64>,
}

/// The rods of a frame: (x, y, θ, length) and the diameter d0.
pub struct Rods<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub theta: &'a [f64],
    pub length: &'a [f64],
    pub diameter: f64,
}

impl Rods<'_> {
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Points every ≤ d0/2 along rod i's axis, tips and centre included.
    pub fn points(&self, i: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
        let half = 0.5 * (self.length[i] - self.diameter).max(0.0);
        let pieces = 2 * ((half / (0.5 * self.diameter)).ceil() as usize).max(1);
        let (s, c) = self.theta[i].sin_cos();
        (0..=pieces).map(move |p| {
            let t = -half + 2.0 * half * p as f64 / pieces as f64;
            (self.x[i] + t * c, self.y[i] + t * s)
        })
    }
}

impl Edge {
    /// The edge of `rods` with `bins` angular bins (≥ 1).
    pub fn of(rods: &Rods, bins: usize) -> Edge {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for i in 0..rods.len() {
            let half = 0.5 * (rods.length[i] - rods.diameter).max(0.0);
            let (s, c) = rods.theta[i].sin_cos();
            for sign in [-1.0, 1.0] {
                let p = [rods.x[i] + sign * half * c, rods.y[i] + sign * half * s];
                for a in 0..2 {
                    lo[a] = lo[a].min(p[a]);
                    hi[a] = hi[a].max(p[a]);
                }
            }
        }
        let centre = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
        let mut edge = Edge { centre, radius: vec![f64::NAN; bins.max(1)] };
        for i in 0..rods.len() {
            for (x, y) in rods.points(i) {
                let b = edge.bin(x, y);
                let r = (x - centre.0).hypot(y - centre.1) + 0.5 * rods.diameter;
                if edge.radius[b].is_nan() || edge.radius[b] < r {
                    edge.radius[b] = r;
                }
            }
        }
        edge
    }

    /// The angular bin of (x, y).
    pub fn bin(&self, x: f64, y: f64) -> usize {
        let n = self.radius.len();
        let phi = (y - self.centre.1).atan2(x - self.centre.0).rem_euclid(std::f64::consts::TAU);
        ((phi / std::f64::consts::TAU * n as f64) as usize).min(n - 1)
    }

    /// The depth of (x, y) below the edge: the edge radius of its bin minus its distance from the
    /// centre (NaN in a bin no rod reaches).
    pub fn depth(&self, x: f64, y: f64) -> f64 {
        self.radius[self.bin(x, y)] - (x - self.centre.0).hypot(y - self.centre.1)
    }

    /// The area inside the edge, Σ ½ r_b² Δφ over the bins a rod reaches.
    pub fn area(&self) -> f64 {
        let dphi = std::f64::consts::TAU / self.radius.len() as f64;
        self.radius.iter().filter(|r| r.is_finite()).map(|r| 0.5 * r * r * dphi).sum()
    }

    /// The outline through every reached bin's edge at its central angle, closed.
    pub fn polyline(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.radius.len() as f64;
        let pts: Vec<(f64, f64)> = (0..self.radius.len())
            .filter(|&b| self.radius[b].is_finite())
            .map(|b| {
                let phi = (b as f64 + 0.5) / n * std::f64::consts::TAU;
                (self.centre.0 + self.radius[b] * phi.cos(), self.centre.1 + self.radius[b] * phi.sin())
            })
            .collect();
        let closed = pts.iter().chain(pts.first());
        (closed.clone().map(|p| p.0).collect(), closed.map(|p| p.1).collect())
    }
}

/// Angular bins for a colony whose farthest rod point is at `r_max`: about one per l0 of
/// perimeter (8 to 720), so that every bin holds rods at the rim of a compact colony.
pub fn edge_bins(r_max: f64) -> usize {
    ((std::f64::consts::TAU * r_max).round() as usize).clamp(8, 720)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The edge of a disk of round cells is its radius in every bin; a cell's depth is R − r.
    #[test]
    fn edge_of_a_disk_is_its_radius() {
        let (d0, r) = (0.2, 3.0);
        let (mut x, mut y) = (vec![], vec![]);
        for k in 0..360 {
            let phi = (k as f64 + 0.5) / 360.0 * std::f64::consts::TAU;
            x.push((r - 0.5 * d0) * phi.cos());
            y.push((r - 0.5 * d0) * phi.sin());
        }
        x.push(1.0);
        y.push(0.5);
        let n = x.len();
        let (theta, length) = (vec![0.3; n], vec![d0; n]);
        let rods = Rods { x: &x, y: &y, theta: &theta, length: &length, diameter: d0 };
        let e = Edge::of(&rods, edge_bins(r));
        assert_eq!(e.radius.len(), 19);
        assert!(e.radius.iter().all(|q| (q - r).abs() < 1e-12), "{:?}", e.radius);
        assert!((e.depth(1.0, 0.5) - (r - 1.25f64.sqrt())).abs() < 1e-12);
        assert!((e.area() - std::f64::consts::PI * r * r).abs() < 1e-10);
    }
}
