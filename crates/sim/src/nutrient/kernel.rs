//! The one interpolation kernel of the coupling: it samples the field for a cell and deposits
//! the cell's uptake, with the same weights, so the coupling neither creates nor loses nutrient.
//!
//! A rod of length l is represented by n = ⌈l/h⌉ points at the midpoints of n equal pieces of
//! its axis (tip to tip), each carrying 1/n of the cell; each point spreads its share over the
//! four nodes of its grid square with cloud-in-cell (bilinear) weights. The weights of a cell sum
//! to 1 (to rounding), and bilinear interpolation reproduces a field linear in x and y exactly.

/// Where the kernel works: node (i, j) at (origin + i·h, origin + j·h), index i + nx·j.
#[derive(Clone, Copy, Debug)]
pub struct Lattice {
    pub nx: usize,
    pub ny: usize,
    pub h: f64,
    pub origin: [f64; 2],
}

/// The points of a rod: at most this many (a rod is at most a few l0, h ≥ d0/4).
pub const MAX_POINTS: usize = 64;

/// Call `visit(node, weight)` for every (node, weight) of the rod at (x, y), angle θ, length l.
/// A point outside the lattice's interior squares is a caller's error (the grid covers the colony
/// with a margin): it panics in debug builds and is clamped otherwise.
#[inline]
pub fn for_each_weight(lat: &Lattice, x: f64, y: f64, theta: f64, length: f64, mut visit: impl FnMut(usize, f64)) {
    let n = ((length / lat.h).ceil() as usize).clamp(1, MAX_POINTS);
    let share = 1.0 / n as f64;
    let (s, c) = theta.sin_cos();
    for p in 0..n {
        let t = length * ((p as f64 + 0.5) * share - 0.5);
        let fx = (x + t * c - lat.origin[0]) / lat.h;
        let fy = (y + t * s - lat.origin[1]) / lat.h;
        debug_assert!(fx >= 0.0 && fy >= 0.0 && fx < (lat.nx - 1) as f64 && fy < (lat.ny - 1) as f64);
        let i = (fx.floor().max(0.0) as usize).min(lat.nx - 2);
        let j = (fy.floor().max(0.0) as usize).min(lat.ny - 2);
        let (tx, ty) = (fx - i as f64, fy - j as f64);
        let k = i + lat.nx * j;
        visit(k, share * (1.0 - tx) * (1.0 - ty));
        visit(k + 1, share * tx * (1.0 - ty));
        visit(k + lat.nx, share * (1.0 - tx) * ty);
        visit(k + lat.nx + 1, share * tx * ty);
    }
}

/// The kernel's average of a nodal field over the rod: Σ w·v.
pub fn sample(lat: &Lattice, v: &[f64], x: f64, y: f64, theta: f64, length: f64) -> f64 {
    let mut s = 0.0;
    for_each_weight(lat, x, y, theta, length, |k, w| s += w * v[k]);
    s
}

/// Add amount·w to every node of the rod's kernel.
pub fn deposit(lat: &Lattice, into: &mut [f64], amount: f64, x: f64, y: f64, theta: f64, length: f64) {
    for_each_weight(lat, x, y, theta, length, |k, w| into[k] += amount * w);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lattice() -> Lattice {
        Lattice { nx: 41, ny: 33, h: 0.25, origin: [-5.0, -4.0] }
    }

    /// A single cell's deposit sums to its uptake (the weights sum to 1), at any position,
    /// angle and length, including lengths below one spacing (one point).
    #[test]
    fn a_cell_deposits_exactly_its_uptake() {
        let lat = lattice();
        for (x, y, th, l) in
            [(0.0, 0.0, 0.0, 1.0), (0.37, -1.19, 0.7, 0.55), (2.1, 1.3, 2.9, 0.1), (-3.3, 2.2, -1.2, 2.7)]
        {
            let mut field = vec![0.0; lat.nx * lat.ny];
            deposit(&lat, &mut field, 3.5, x, y, th, l);
            let total: f64 = field.iter().sum();
            assert!((total - 3.5).abs() < 1e-14, "{total}");
            assert!(field.iter().all(|&v| v >= 0.0));
            // and its weights' centroid is the rod's centre (the points are symmetric about it)
            let (mut cx, mut cy) = (0.0, 0.0);
            for (k, v) in field.iter().enumerate() {
                cx += v / 3.5 * (lat.origin[0] + (k % lat.nx) as f64 * lat.h);
                cy += v / 3.5 * (lat.origin[1] + (k / lat.nx) as f64 * lat.h);
            }
            assert!((cx - x).abs() < 1e-12 && (cy - y).abs() < 1e-12, "{cx} {cy}");
        }
    }

    /// Sampling a linear field gives its value at the rod's centre exactly (bilinear weights
    /// reproduce linear functions; the points are symmetric about the centre).
    #[test]
    fn sampling_a_linear_field_is_exact() {
        let lat = lattice();
        let f = |x: f64, y: f64| 2.0 + 0.3 * x - 1.7 * y;
        let v: Vec<f64> = (0..lat.nx * lat.ny)
            .map(|k| f(lat.origin[0] + (k % lat.nx) as f64 * lat.h, lat.origin[1] + (k / lat.nx) as f64 * lat.h))
            .collect();
        for (x, y, th, l) in
            [(0.0, 0.0, 0.0, 1.0), (0.37, -1.19, 0.7, 0.55), (2.1, 1.3, 2.9, 0.1), (-3.3, 2.2, -1.2, 2.7)]
        {
            let s = sample(&lat, &v, x, y, th, l);
            assert!((s - f(x, y)).abs() < 1e-12, "{s} vs {}", f(x, y));
        }
    }

    /// Sampling and depositing are adjoint: Σ_k deposit_k·v_k = amount × sample(v), the identity
    /// that makes the total uptake of the cells equal the field's.
    #[test]
    fn deposit_and_sample_are_adjoint() {
        let lat = lattice();
        let v: Vec<f64> = (0..lat.nx * lat.ny).map(|k| ((k * 7919) % 101) as f64 / 101.0).collect();
        let mut field = vec![0.0; lat.nx * lat.ny];
        deposit(&lat, &mut field, 2.0, 0.4, 0.3, 1.1, 0.9);
        let lhs: f64 = field.iter().zip(&v).map(|(a, b)| a * b).sum();
        let rhs = 2.0 * sample(&lat, &v, 0.4, 0.3, 1.1, 0.9);
        assert!((lhs - rhs).abs() < 1e-14, "{lhs} {rhs}");
    }
}
