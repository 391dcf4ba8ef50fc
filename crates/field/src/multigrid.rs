//! A geometric multigrid V-cycle, the preconditioner of the field's conjugate-gradient solve.
//!
//! Levels: the node grid and every grid of every other node below it, while both dimensions stay odd and ≥ 5
//! (a grid of 2^k + 1 nodes coarsens to 3 × 3). Each level carries the same finite-volume operator as the finest
//! — the conductance D·w of every link (w = 1, or 1/2 along the grid's edge: independent of the spacing in 2D) plus
//! the uptake's diagonal, restricted from the level above — and the reservoir nodes, a coarse node being a
//! reservoir where the fine node it sits on is one. Transfer: bilinear prolongation P, restriction Pᵀ (the coarse
//! equations are sums of fine ones). Smoothing: one forward Gauss–Seidel sweep before the coarse correction, one
//! backward after, so the cycle is a symmetric operator and CG may use it; the coarsest level gets 20 symmetric
//! sweeps. Reservoir nodes take no correction.

/// One level of the hierarchy.
pub(crate) struct Level {
    nx: usize,
    ny: usize,
    /// per node: conductance to the east, west, north and south neighbour (0 where there is none)
    g: Vec<[f64; 4]>,
    fixed: Vec<bool>,
    /// the uptake's diagonal V·q·f'(c) on this level
    uptake: Vec<f64>,
}

impl Level {
    fn new(nx: usize, ny: usize, diffusion: f64, fixed: Vec<bool>) -> Level {
        let w = |edge: bool| if edge { 0.5 } else { 1.0 };
        let g = (0..nx * ny)
            .map(|k| {
                let (i, j) = (k % nx, k / nx);
                let along_x = diffusion * w(j == 0 || j == ny - 1);
                let along_y = diffusion * w(i == 0 || i == nx - 1);
                [
                    if i + 1 < nx { along_x } else { 0.0 },
                    if i > 0 { along_x } else { 0.0 },
                    if j + 1 < ny { along_y } else { 0.0 },
                    if j > 0 { along_y } else { 0.0 },
                ]
            })
            .collect();
        Level { nx, ny, g, fixed, uptake: vec![0.0; nx * ny] }
    }

    fn neighbours(&self, k: usize) -> [usize; 4] {
        [k + 1, k.wrapping_sub(1), k + self.nx, k.wrapping_sub(self.nx)]
    }

    /// y = A·x on the free nodes (0 on reservoir nodes).
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        for k in 0..x.len() {
            if self.fixed[k] {
                y[k] = 0.0;
                continue;
            }
            let mut s = self.uptake[k] * x[k];
            for (d, &n) in self.neighbours(k).iter().enumerate() {
                let g = self.g[k][d];
                if g > 0.0 {
                    let xn = if self.fixed[n] { 0.0 } else { x[n] };
                    s += g * (x[k] - xn);
                }
            }
            y[k] = s;
        }
    }

    fn relax(&self, k: usize, x: &mut [f64], b: &[f64]) {
        if self.fixed[k] {
            x[k] = 0.0;
            return;
        }
        let (mut off, mut diag) = (0.0, self.uptake[k]);
        for (d, &n) in self.neighbours(k).iter().enumerate() {
            let g = self.g[k][d];
            if g > 0.0 {
                diag += g;
                if !self.fixed[n] {
                    off += g * x[n];
                }
            }
        }
        x[k] = (b[k] + off) / diag;
    }

    fn sweep(&self, x: &mut [f64], b: &[f64], forward: bool) {
        let n = x.len();
        for t in 0..n {
            self.relax(if forward { t } else { n - 1 - t }, x, b);
        }
    }

    fn coarsens(&self) -> bool {
        !self.nx.is_multiple_of(2) && !self.ny.is_multiple_of(2) && self.nx >= 5 && self.ny >= 5
    }

    /// The bilinear weights of fine node k on the coarse nodes of the level below: up to four (coarse index,
    /// weight), the unused ones of weight 0.
    #[inline]
    fn parents(&self, k: usize) -> [(usize, f64); 4] {
        let (i, j) = (k % self.nx, k / self.nx);
        let ncx = self.nx.div_ceil(2);
        let (xs, ys) = (Self::axis(i), Self::axis(j));
        let at = |a: (usize, f64), b: (usize, f64)| (a.0 + ncx * b.0, a.1 * b.1);
        [at(xs[0], ys[0]), at(xs[1], ys[0]), at(xs[0], ys[1]), at(xs[1], ys[1])]
    }

    /// Along one axis: an even fine index sits on coarse index i/2; an odd one halfway between i/2 and i/2 + 1.
    #[inline]
    fn axis(i: usize) -> [(usize, f64); 2] {
        if i.is_multiple_of(2) {
            [(i / 2, 1.0), (i / 2, 0.0)]
        } else {
            [(i / 2, 0.5), (i / 2 + 1, 0.5)]
        }
    }
}

/// The hierarchy of a problem: `fixed` and `diffusion` as the finest level's.
pub(crate) struct Multigrid {
    levels: Vec<Level>,
    work: Vec<[Vec<f64>; 3]>,
}

impl Multigrid {
    /// None when the grid does not coarsen at all (an even dimension, or fewer than 5 nodes).
    pub(crate) fn new(nx: usize, ny: usize, diffusion: f64, fixed: &[bool]) -> Option<Multigrid> {
        let mut levels = vec![Level::new(nx, ny, diffusion, fixed.to_vec())];
        while levels.last().expect("one level").coarsens() {
            let f = levels.last().expect("one level");
            let (cx, cy) = (f.nx.div_ceil(2), f.ny.div_ceil(2));
            let cfixed = (0..cx * cy).map(|k| f.fixed[2 * (k % cx) + f.nx * 2 * (k / cx)]).collect();
            levels.push(Level::new(cx, cy, diffusion, cfixed));
        }
        if levels.len() < 2 {
            return None;
        }
        let work =
            levels.iter().map(|l| [vec![0.0; l.nx * l.ny], vec![0.0; l.nx * l.ny], vec![0.0; l.nx * l.ny]]).collect();
        Some(Multigrid { levels, work })
    }

    /// Set the uptake's diagonal of the finest level and restrict it to the coarse ones (Pᵀ, which keeps its sum).
    pub(crate) fn set_uptake(&mut self, uptake: &[f64]) {
        self.levels[0].uptake.copy_from_slice(uptake);
        for l in 1..self.levels.len() {
            let (fine, coarse) = self.levels.split_at_mut(l);
            let (f, c) = (&fine[l - 1], &mut coarse[0]);
            c.uptake.iter_mut().for_each(|v| *v = 0.0);
            for k in 0..f.nx * f.ny {
                for (p, w) in f.parents(k) {
                    if w != 0.0 {
                        c.uptake[p] += w * f.uptake[k];
                    }
                }
            }
        }
    }

    /// z = M⁻¹·r: one V-cycle from zero.
    pub(crate) fn precondition(&mut self, r: &[f64], z: &mut [f64]) {
        self.work[0][0].copy_from_slice(r);
        self.cycle(0);
        z.copy_from_slice(&self.work[0][1]);
    }

    fn cycle(&mut self, l: usize) {
        let last = l + 1 == self.levels.len();
        let [b, x, res] = &mut self.work[l];
        let lev = &self.levels[l];
        x.iter_mut().for_each(|v| *v = 0.0);
        if last {
            for _ in 0..20 {
                lev.sweep(x, b, true);
                lev.sweep(x, b, false);
            }
            return;
        }
        lev.sweep(x, b, true);
        lev.apply(x, res);
        for k in 0..res.len() {
            res[k] = if lev.fixed[k] { 0.0 } else { b[k] - res[k] };
        }
        let (upper, lower) = self.work.split_at_mut(l + 1);
        let cb = &mut lower[0][0];
        cb.iter_mut().for_each(|v| *v = 0.0);
        for k in 0..upper[l][2].len() {
            for (p, w) in lev.parents(k) {
                if w != 0.0 {
                    cb[p] += w * upper[l][2][k];
                }
            }
        }
        self.cycle(l + 1);
        let (upper, lower) = self.work.split_at_mut(l + 1);
        let (cx, lev) = (&lower[0][1], &self.levels[l]);
        let [b, x, _] = &mut upper[l];
        for k in 0..x.len() {
            if !lev.fixed[k] {
                x[k] += lev.parents(k).iter().map(|&(p, w)| w * cx[p]).sum::<f64>();
            }
        }
        lev.sweep(x, b, false);
    }
}
