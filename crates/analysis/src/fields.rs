//! Continuum fields from rods: the tanh smoothing kernel of the seed's Eq. 4,
//! the nematic tensor Q (Eq. 5), the velocity field (Eq. 6), their
//! density-normalised forms, scalar order S, director angle, vorticity and a
//! colony mask, all on a regular [`GridSpec`].
//!
//! Source: Schwarzendahl & Beller (2022), "Mapping to continuum fields",
//! following Dell'Arciprete et al. (2018). For rod i with centre r_i, axis
//! e_i = (cos θ_i, sin θ_i), length l_i and diameter d0, with Δr = r − r_i,
//! u = e_i·Δr and w = e_i⊥·Δr:
//!
//! h_i(r) = ¼ [tanh((u + l_i/2)/σ) − tanh((u − l_i/2)/σ)] · [tanh((w + d0/2)/σ) − tanh((w − d0/2)/σ)]
//!
//! Q_μν = Σ_i h_i (2 e_iμ e_iν − δ_μν), so Q_xx = Σ h_i cos 2θ_i, Q_xy = Σ h_i sin 2θ_i;
//! v = Σ_i h_i v_i. The density ρ = Σ_i h_i is the local area fraction
//! (each h_i integrates to exactly l_i·d0, for any σ).

use rayon::prelude::*;

use crate::grid::{Grid, GridError, GridSpec};
use crate::snapshot::Snapshot;

/// Parameters of [`compute_fields`]. `Default` gives the documented defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FieldParams {
    /// Smoothing length σ as a multiple of d0 (seed: σ = 2·d0). Default 2.
    pub sigma_over_d0: f64,
    /// Grid spacing as a multiple of d0. Default 1 (= σ/2): resolves the
    /// kernel's width σ with two points and a defect core with a few.
    pub spacing_over_d0: f64,
    /// Each rod contributes only to grid points with |u| ≤ l/2 + c and
    /// |w| ≤ d0/2 + c, c = `cutoff_sigmas`·σ. Default 4: the neglected tail is
    /// below 2·e^{-8} ≈ 7e-4 of the kernel's plateau value.
    pub cutoff_sigmas: f64,
    /// Colony mask: points with ρ = Σ h_i ≥ this area fraction. Default 0.5,
    /// half of a fully packed layer, i.e. the mid-height of the smoothed edge.
    pub mask_threshold: f64,
    /// Normalised fields (Q/ρ, v/ρ, S, angle, vorticity) are NaN where
    /// ρ < this (no rod nearby). Default 1e-3.
    pub min_density: f64,
}

impl Default for FieldParams {
    fn default() -> Self {
        FieldParams {
            sigma_over_d0: 2.0,
            spacing_over_d0: 1.0,
            cutoff_sigmas: 4.0,
            mask_threshold: 0.5,
            min_density: 1e-3,
        }
    }
}

/// Errors from [`compute_fields`].
#[derive(Debug, thiserror::Error)]
pub enum FieldsError {
    #[error("snapshot has no rods")]
    Empty,
    #[error("rod diameter must be finite and > 0, got {0}")]
    Diameter(f64),
    #[error("parameter {name} must be finite and > 0, got {value}")]
    Param { name: &'static str, value: f64 },
    #[error("rod {index}: {field} is not finite or negative ({value})")]
    Rod { index: usize, field: &'static str, value: f64 },
    #[error(transparent)]
    Grid(#[from] GridError),
}

/// All fields of one frame on one grid. Every `Vec` is row-major on `spec`.
#[derive(Clone, Debug)]
pub struct Fields {
    pub spec: GridSpec,
    /// σ used (absolute length).
    pub sigma: f64,
    /// Parameters used.
    pub params: FieldParams,
    /// ρ = Σ h_i (local area fraction).
    pub density: Vec<f64>,
    /// Raw sums of Eq. 5 and Eq. 6: Σ h cos2θ, Σ h sin2θ, Σ h vx, Σ h vy.
    pub qxx_raw: Vec<f64>,
    pub qxy_raw: Vec<f64>,
    pub vx_raw: Vec<f64>,
    pub vy_raw: Vec<f64>,
    /// Density-normalised Q_xx, Q_xy (= −Q_yy), vx, vy (NaN where ρ < min_density).
    pub qxx: Vec<f64>,
    pub qxy: Vec<f64>,
    pub vx: Vec<f64>,
    pub vy: Vec<f64>,
    /// Scalar order S = √(q_xx² + q_xy²) ∈ [0, 1] (eigenvalue of the normalised Q).
    pub s: Vec<f64>,
    /// Director angle ½·atan2(q_xy, q_xx) ∈ (−π/2, π/2].
    pub angle: Vec<f64>,
    /// ω = ∂x vy − ∂y vx of the normalised velocity (see [`vorticity`]).
    pub vorticity: Vec<f64>,
    /// ρ ≥ mask_threshold.
    pub mask: Vec<bool>,
}

/// Names accepted by [`Fields::grid`], in output order.
pub const FIELD_NAMES: [&str; 14] = [
    "density",
    "Qxx_raw",
    "Qxy_raw",
    "vx_raw",
    "vy_raw",
    "Qxx",
    "Qxy",
    "vx",
    "vy",
    "S",
    "angle",
    "vorticity",
    "mask",
    "speed",
];

impl Fields {
    /// One field as a [`Grid`] (mask as 0/1, speed = |v|). `None` for an unknown name.
    pub fn grid(&self, name: &str) -> Option<Grid> {
        let data: Vec<f64> = match name {
            "density" => self.density.clone(),
            "Qxx_raw" => self.qxx_raw.clone(),
            "Qxy_raw" => self.qxy_raw.clone(),
            "vx_raw" => self.vx_raw.clone(),
            "vy_raw" => self.vy_raw.clone(),
            "Qxx" => self.qxx.clone(),
            "Qxy" => self.qxy.clone(),
            "vx" => self.vx.clone(),
            "vy" => self.vy.clone(),
            "S" => self.s.clone(),
            "angle" => self.angle.clone(),
            "vorticity" => self.vorticity.clone(),
            "mask" => self.mask.iter().map(|&m| m as u8 as f64).collect(),
            "speed" => self.vx.iter().zip(&self.vy).map(|(a, b)| a.hypot(*b)).collect(),
            _ => return None,
        };
        Some(Grid { spec: self.spec, data })
    }
    /// Write every field in [`FIELD_NAMES`] as `dir/<prefix><name>.npy` plus its JSON sidecar.
    pub fn write_npy(&self, dir: &std::path::Path, prefix: &str) -> Result<(), GridError> {
        for name in FIELD_NAMES {
            let g = self.grid(name).expect("known name");
            g.write_npy(&dir.join(format!("{prefix}{name}.npy")), name)?;
        }
        Ok(())
    }
    /// Colony area from the mask: (number of mask points)·spacing².
    pub fn mask_area(&self) -> f64 {
        self.mask.iter().filter(|&&m| m).count() as f64 * self.spec.spacing * self.spec.spacing
    }
    /// Normalised velocity interpolated bilinearly at (x, y); `None` outside the data.
    pub fn velocity_at(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        Some((self.spec.bilinear(&self.vx, x, y)?, self.spec.bilinear(&self.vy, x, y)?))
    }
}

/// tanh(( u + a)/σ) − tanh((u − a)/σ), written as 2/(e^{2(|u|−a)/σ}+1) − 2/(e^{2(|u|+a)/σ}+1)
/// (from tanh z = 1 − 2/(e^{2z}+1); the factor is even in u). Exponent
/// overflow gives inf and a term of exactly 0, never NaN.
#[inline]
fn slab(u: f64, a: f64, inv_sigma: f64) -> f64 {
    let u = u.abs();
    2.0 / ((2.0 * (u - a) * inv_sigma).exp() + 1.0) - 2.0 / ((2.0 * (u + a) * inv_sigma).exp() + 1.0)
}

/// The smoothing kernel h_i(r) of the seed's Eq. 4 at (x, y), evaluated
/// directly with `tanh` (reference implementation; the grid sums use an
/// equivalent exp form with a cutoff).
///
/// # Example
/// ```
/// use colony_analysis::{fields::kernel, Rod};
/// let rod = Rod::new(0.0, 0.0, 0.0, 1.0);
/// // Deep inside a long, wide rod the kernel is ≈ 1 (σ ≪ l, d).
/// assert!((kernel(&rod, 1.0, 0.01, 0.0, 0.0) - 1.0).abs() < 1e-9);
/// ```
pub fn kernel(rod: &crate::Rod, d0: f64, sigma: f64, x: f64, y: f64) -> f64 {
    let (c, s) = rod.axis();
    let (dx, dy) = (x - rod.x, y - rod.y);
    let u = c * dx + s * dy;
    let w = -s * dx + c * dy;
    let hl = rod.length / 2.0;
    let hd = d0 / 2.0;
    0.25 * (((u + hl) / sigma).tanh() - ((u - hl) / sigma).tanh())
        * (((w + hd) / sigma).tanh() - ((w - hd) / sigma).tanh())
}

/// Rows of the grid handled by one parallel task; fixed so results do not
/// depend on the number of threads (each point sums its rods in rod order).
const BAND_ROWS: usize = 8;

/// Per-rod precomputed geometry.
struct RodGeom {
    x: f64,
    y: f64,
    c: f64,
    s: f64,
    /// Half length and half diameter of the rod.
    hl: f64,
    hd: f64,
    /// Cutoff half extents along and across the axis.
    au: f64,
    aw: f64,
    /// Weights: cos2θ, sin2θ, vx, vy.
    w: [f64; 4],
    /// Exponential-recurrence path usable (no over/underflow possible).
    fast: bool,
    /// K = e^{4a/σ} and K − 1 for the axis (u) and cross (w) factors.
    ku: f64,
    ku1: f64,
    kw: f64,
    kw1: f64,
    /// Growth of E_u, E_w per grid step in +x: e^{2hc/σ}, e^{−2hs/σ}.
    step_u: f64,
    step_w: f64,
}

/// Interval of x offsets (x − x_i) satisfying |c·dx + s·dy| ≤ a, intersected with `iv`.
fn strip(c: f64, k: f64, a: f64, iv: (f64, f64)) -> (f64, f64) {
    // Condition |c·dx + k| ≤ a.
    if c.abs() < 1e-12 {
        return if k.abs() <= a { iv } else { (1.0, -1.0) };
    }
    let (p, q) = ((-a - k) / c, (a - k) / c);
    let (lo, hi) = if p < q { (p, q) } else { (q, p) };
    (iv.0.max(lo), iv.1.min(hi))
}

/// Compute all fields of `snap` with `params` on a grid covering the rods
/// (aligned to multiples of the spacing, so frames share grid points).
///
/// Cost: each rod touches only the points of its cutoff rectangle
/// (≈ (l + 2c)(d0 + 2c)/spacing² points), in parallel over bands of rows.
pub fn compute_fields(snap: &Snapshot, params: &FieldParams) -> Result<Fields, FieldsError> {
    let d0 = snap.diameter;
    if !(d0.is_finite() && d0 > 0.0) {
        return Err(FieldsError::Diameter(d0));
    }
    for (name, value) in [
        ("sigma_over_d0", params.sigma_over_d0),
        ("spacing_over_d0", params.spacing_over_d0),
        ("cutoff_sigmas", params.cutoff_sigmas),
        ("mask_threshold", params.mask_threshold),
        ("min_density", params.min_density),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(FieldsError::Param { name, value });
        }
    }
    if snap.rods.is_empty() {
        return Err(FieldsError::Empty);
    }
    let sigma = params.sigma_over_d0 * d0;
    let h = params.spacing_over_d0 * d0;
    let cut = params.cutoff_sigmas * sigma;
    let mut geoms = Vec::with_capacity(snap.rods.len());
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for (index, r) in snap.rods.iter().enumerate() {
        for (field, value) in [("x", r.x), ("y", r.y), ("theta", r.theta), ("vx", r.vx), ("vy", r.vy)] {
            if !value.is_finite() {
                return Err(FieldsError::Rod { index, field, value });
            }
        }
        if !(r.length.is_finite() && r.length >= 0.0) {
            return Err(FieldsError::Rod { index, field: "length", value: r.length });
        }
        let (c, s) = r.axis();
        let g = RodGeom {
            x: r.x,
            y: r.y,
            c,
            s,
            hl: r.length / 2.0,
            hd: d0 / 2.0,
            au: r.length / 2.0 + cut,
            aw: d0 / 2.0 + cut,
            w: [(2.0 * r.theta).cos(), (2.0 * r.theta).sin(), r.vx, r.vy],
            // The product of the four denominators stays below e^{2(l+d0)/σ + 8·cut/σ}.
            fast: 2.0 * (r.length + d0 + 4.0 * cut) / sigma < 600.0,
            ku: (2.0 * r.length / sigma).exp(),
            ku1: (2.0 * r.length / sigma).exp_m1(),
            kw: (2.0 * d0 / sigma).exp(),
            kw1: (2.0 * d0 / sigma).exp_m1(),
            step_u: (2.0 * h * c / sigma).exp(),
            step_w: (-2.0 * h * s / sigma).exp(),
        };
        let ex = c.abs() * g.au + s.abs() * g.aw;
        let ey = s.abs() * g.au + c.abs() * g.aw;
        xmin = xmin.min(r.x - ex);
        xmax = xmax.max(r.x + ex);
        ymin = ymin.min(r.y - ey);
        ymax = ymax.max(r.y + ey);
        geoms.push(g);
    }
    let spec = GridSpec::covering(xmin, xmax, ymin, ymax, h)?;
    let (nx, ny) = (spec.nx, spec.ny);
    let nbands = ny.div_ceil(BAND_ROWS);
    // Bucket rods by the bands their y-extent touches.
    let mut bands: Vec<Vec<u32>> = vec![Vec::new(); nbands];
    for (k, g) in geoms.iter().enumerate() {
        let ey = g.s.abs() * g.au + g.c.abs() * g.aw;
        let j0 = (((g.y - ey - spec.origin[1]) / h).floor().max(0.0) as usize).min(ny - 1);
        let j1 = (((g.y + ey - spec.origin[1]) / h).ceil().max(0.0) as usize).min(ny - 1);
        for band in &mut bands[j0 / BAND_ROWS..=j1 / BAND_ROWS] {
            band.push(k as u32);
        }
    }
    let inv_sigma = 1.0 / sigma;
    let mut acc = vec![[0.0f64; 5]; nx * ny];
    acc.par_chunks_mut(BAND_ROWS * nx).enumerate().for_each(|(b, chunk)| {
        let jb = b * BAND_ROWS;
        let rows = chunk.len() / nx;
        for &k in &bands[b] {
            let g = &geoms[k as usize];
            for jr in 0..rows {
                let dy = spec.y(jb + jr) - g.y;
                // x-range where both |u| ≤ au and |w| ≤ aw (u = c dx + s dy, w = −s dx + c dy).
                let iv = strip(g.c, g.s * dy, g.au, (f64::NEG_INFINITY, f64::INFINITY));
                let iv = strip(-g.s, g.c * dy, g.aw, iv);
                if iv.0.is_nan() || iv.1.is_nan() || iv.0 > iv.1 {
                    continue;
                }
                let i0 = ((g.x + iv.0 - spec.origin[0]) / h).ceil().max(0.0) as usize;
                let i1f = ((g.x + iv.1 - spec.origin[0]) / h).floor();
                if i1f < 0.0 {
                    continue;
                }
                let i1 = (i1f as usize).min(nx - 1);
                let row = &mut chunk[jr * nx..(jr + 1) * nx];
                if g.fast {
                    // h = ¼ f_u f_w with f(z) = 2/(E+1) − 2/(E·K+1), E = e^{2(z−a)/σ}, K = e^{4a/σ}
                    // (the tanh identity of `slab` without |z|), combined over one division:
                    // h = E_u(K_u−1)·E_w(K_w−1) / ((E_u+1)(E_u K_u+1)(E_w+1)(E_w K_w+1)).
                    // Along a row u and w are linear in i, so E_u and E_w are updated by
                    // constant factors instead of new exponentials.
                    let dx0 = spec.x(i0) - g.x;
                    let mut eu = (2.0 * (g.c * dx0 + g.s * dy - g.hl) * inv_sigma).exp();
                    let mut ew = (2.0 * (-g.s * dx0 + g.c * dy - g.hd) * inv_sigma).exp();
                    for cell in row.iter_mut().take(i1 + 1).skip(i0) {
                        let hv = (eu * g.ku1) * (ew * g.kw1)
                            / ((eu + 1.0) * (eu * g.ku + 1.0) * (ew + 1.0) * (ew * g.kw + 1.0));
                        cell[0] += hv;
                        cell[1] += hv * g.w[0];
                        cell[2] += hv * g.w[1];
                        cell[3] += hv * g.w[2];
                        cell[4] += hv * g.w[3];
                        eu *= g.step_u;
                        ew *= g.step_w;
                    }
                } else {
                    for (i, cell) in row.iter_mut().enumerate().take(i1 + 1).skip(i0) {
                        let dx = spec.x(i) - g.x;
                        let u = g.c * dx + g.s * dy;
                        let w = -g.s * dx + g.c * dy;
                        let hv = 0.25 * slab(u, g.hl, inv_sigma) * slab(w, g.hd, inv_sigma);
                        cell[0] += hv;
                        cell[1] += hv * g.w[0];
                        cell[2] += hv * g.w[1];
                        cell[3] += hv * g.w[2];
                        cell[4] += hv * g.w[3];
                    }
                }
            }
        }
    });
    let n = nx * ny;
    let col = |k: usize| -> Vec<f64> { acc.iter().map(|a| a[k]).collect() };
    let density = col(0);
    let (qxx_raw, qxy_raw, vx_raw, vy_raw) = (col(1), col(2), col(3), col(4));
    let norm = |raw: &[f64]| -> Vec<f64> {
        raw.iter().zip(&density).map(|(v, r)| if *r >= params.min_density { v / r } else { f64::NAN }).collect()
    };
    let (qxx, qxy, vx, vy) = (norm(&qxx_raw), norm(&qxy_raw), norm(&vx_raw), norm(&vy_raw));
    let s: Vec<f64> = (0..n).map(|k| qxx[k].hypot(qxy[k])).collect();
    let angle: Vec<f64> = (0..n).map(|k| 0.5 * qxy[k].atan2(qxx[k])).collect();
    let vorticity = vorticity(&spec, &vx, &vy);
    let mask = density.iter().map(|&r| r >= params.mask_threshold).collect();
    Ok(Fields {
        spec,
        sigma,
        params: params.clone(),
        density,
        qxx_raw,
        qxy_raw,
        vx_raw,
        vy_raw,
        qxx,
        qxy,
        vx,
        vy,
        s,
        angle,
        vorticity,
        mask,
    })
}

/// Grid derivatives (∂f/∂x, ∂f/∂y): centred differences (f[i+1] − f[i−1])/(2h)
/// inside, one-sided first differences on the grid's outer rows/columns
/// (exact for linear f). NaN values propagate to their neighbours' derivatives.
pub fn gradient(spec: &GridSpec, f: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (nx, ny, h) = (spec.nx, spec.ny, spec.spacing);
    let mut dx = vec![f64::NAN; nx * ny];
    let mut dy = vec![f64::NAN; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            let k = spec.index(i, j);
            if nx >= 2 {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(nx - 1));
                dx[k] = (f[spec.index(b, j)] - f[spec.index(a, j)]) / ((b - a) as f64 * h);
            }
            if ny >= 2 {
                let (a, b) = (j.saturating_sub(1), (j + 1).min(ny - 1));
                dy[k] = (f[spec.index(i, b)] - f[spec.index(i, a)]) / ((b - a) as f64 * h);
            }
        }
    }
    (dx, dy)
}

/// Vorticity ω = ∂x vy − ∂y vx with the derivatives of [`gradient`].
pub fn vorticity(spec: &GridSpec, vx: &[f64], vy: &[f64]) -> Vec<f64> {
    let (dvy_dx, _) = gradient(spec, vy);
    let (_, dvx_dy) = gradient(spec, vx);
    dvy_dx.iter().zip(&dvx_dy).map(|(a, b)| a - b).collect()
}

/// Divergence of the (traceless, symmetric) Q tensor, (∂ν Q_xν, ∂ν Q_yν) =
/// (∂x Q_xx + ∂y Q_xy, ∂x Q_xy − ∂y Q_xx), using Q_yy = −Q_xx.
pub fn divergence_q(spec: &GridSpec, qxx: &[f64], qxy: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (dxx_dx, dxx_dy) = gradient(spec, qxx);
    let (dxy_dx, dxy_dy) = gradient(spec, qxy);
    let px = dxx_dx.iter().zip(&dxy_dy).map(|(a, b)| a + b).collect();
    let py = dxy_dx.iter().zip(&dxx_dy).map(|(a, b)| a - b).collect();
    (px, py)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_matches_tanh_form() {
        for &(u, a, s) in
            &[(0.0f64, 0.5f64, 0.2f64), (0.3, 0.05, 0.2), (-1.7, 0.5, 0.2), (400.0, 300.0, 0.1), (-0.01, 1e-3, 0.5)]
        {
            let want = ((u + a) / s).tanh() - ((u - a) / s).tanh();
            assert!((slab(u, a, 1.0 / s) - want).abs() < 1e-13, "u={u} a={a} s={s}");
        }
    }

    #[test]
    fn gradient_exact_on_linear_and_strip_intervals() {
        let spec = GridSpec { origin: [0.0, 0.0], spacing: 0.5, nx: 4, ny: 3 };
        let f: Vec<f64> = (0..12).map(|k| 2.0 * spec.x(k % 4) - 3.0 * spec.y(k / 4)).collect();
        let (gx, gy) = gradient(&spec, &f);
        assert!(gx.iter().all(|v| (v - 2.0).abs() < 1e-12) && gy.iter().all(|v| (v + 3.0).abs() < 1e-12));
        // |1·dx + 0.5| ≤ 1  ⇒  dx ∈ [−1.5, 0.5]
        assert_eq!(strip(1.0, 0.5, 1.0, (f64::NEG_INFINITY, f64::INFINITY)), (-1.5, 0.5));
        assert_eq!(strip(-2.0, 0.0, 1.0, (0.0, 9.0)), (0.0, 0.5));
        assert!(strip(0.0, 2.0, 1.0, (0.0, 1.0)).0 > 0.5);
    }

    #[test]
    fn rejects_bad_input() {
        let ok = Snapshot::new(vec![crate::Rod::new(0.0, 0.0, 0.0, 1.0)], 0.1, 0.0);
        assert!(compute_fields(&ok, &FieldParams::default()).is_ok());
        assert!(matches!(
            compute_fields(&Snapshot::new(vec![], 0.1, 0.0), &FieldParams::default()),
            Err(FieldsError::Empty)
        ));
        let mut bad = ok.clone();
        bad.diameter = 0.0;
        assert!(matches!(compute_fields(&bad, &FieldParams::default()), Err(FieldsError::Diameter(_))));
        let mut bad = ok.clone();
        bad.rods[0].theta = f64::NAN;
        let e = compute_fields(&bad, &FieldParams::default()).unwrap_err();
        assert!(e.to_string().contains("theta"), "{e}");
        let p = FieldParams { spacing_over_d0: -1.0, ..FieldParams::default() };
        assert!(matches!(compute_fields(&ok, &p), Err(FieldsError::Param { name: "spacing_over_d0", .. })));
    }
}
