//! The nutrient field of a run's frame and what the nutrient panels compute from it
//! (docs/FIGURES.md, "Nutrient panels"): the field as written (`RUN/nutrient/NNNNNN.npy` + its
//! sidecar, colony-format's `nutrient`), the colony's edge (the farthest rod point per angular
//! bin), every cell's depth below that edge and its Monod factor, the profile binned by depth,
//! and the reaction–diffusion layer width of docs/MODEL.md for comparison.

use crate::error::FiguresError;
use colony_analysis::colony_edge::{edge_bins, Edge, Rods};
use colony_format::nutrient::{parse_npy, NutrientGrid};
use colony_format::{CellFrame, RunDir};
use std::fmt::Write as _;
use std::path::Path;

fn input(path: &Path, message: impl Into<String>) -> FiguresError {
    FiguresError::Input { path: path.display().to_string(), message: message.into() }
}

/// The trajectory frames of `run` that have a nutrient field (both `.npy` and `.json`), in order.
pub fn field_frames(run: &Path) -> Vec<u64> {
    let dir = RunDir::new(run);
    let Ok(rd) = std::fs::read_dir(dir.nutrient_dir()) else { return Vec::new() };
    let mut out: Vec<u64> = rd
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let stem = name.strip_suffix(".npy")?;
            if stem.len() == 6 {
                stem.parse::<u64>().ok()
            } else {
                None
            }
        })
        .filter(|&k| dir.nutrient_json(k).is_file())
        .collect();
    out.sort_unstable();
    out
}

/// The latest field frame at or before trajectory frame `frame`; the panels are skipped, saying
/// why, for a run without any (no `[nutrient]`, or `output_every = 0`).
pub fn field_frame_for(run: &Path, frame: usize) -> Result<u64, FiguresError> {
    let frames = field_frames(run);
    if frames.is_empty() {
        return Err(FiguresError::Unavailable(format!(
            "{} has no nutrient field (no nutrient/NNNNNN.npy: a run without [nutrient], or with output_every = 0)",
            run.display()
        )));
    }
    frames.iter().rev().find(|&&k| k <= frame as u64).copied().ok_or_else(|| {
        FiguresError::Unavailable(format!(
            "{}: no nutrient field at or before frame {frame} (the first is frame {})",
            run.display(),
            frames[0]
        ))
    })
}

/// One frame's field: c on the nodes (i, j) at origin + (i, j)·spacing, index i + nx·j.
#[derive(Clone, Debug, PartialEq)]
pub struct NutrientField {
    pub grid: NutrientGrid,
    pub c: Vec<f64>,
}

impl NutrientField {
    /// Read frame `frame` of `run`'s field; a file that is not as colony writes it is bad input
    /// naming the file.
    pub fn read(run: &Path, frame: u64) -> Result<NutrientField, FiguresError> {
        let dir = RunDir::new(run);
        let (npy, json) = (dir.nutrient_npy(frame), dir.nutrient_json(frame));
        let text = std::fs::read(&json).map_err(FiguresError::io(&json))?;
        let grid: NutrientGrid = serde_json::from_slice(&text).map_err(|e| input(&json, e.to_string()))?;
        let bytes = std::fs::read(&npy).map_err(FiguresError::io(&npy))?;
        let ((ny, nx), v) = parse_npy(&bytes).map_err(|e| input(&npy, e))?;
        if (nx, ny) != (grid.nx, grid.ny) || nx < 2 || ny < 2 {
            return Err(input(&npy, format!("shape ({ny}, {nx}), but its sidecar says ({}, {})", grid.ny, grid.nx)));
        }
        if !(grid.spacing.is_finite() && grid.spacing > 0.0 && grid.c_inf > 0.0 && grid.half_saturation > 0.0) {
            return Err(input(&json, "spacing, c_inf and half_saturation must be positive numbers"));
        }
        Ok(NutrientField { grid, c: v.into_iter().map(f64::from).collect() })
    }

    /// Bilinear interpolation at (x, y) (clamped to the grid: outside it, the nearest edge square).
    pub fn at(&self, x: f64, y: f64) -> f64 {
        self.weights(x, y).iter().map(|&(k, w)| w * self.c[k]).sum()
    }

    fn weights(&self, x: f64, y: f64) -> [(usize, f64); 4] {
        let g = &self.grid;
        let fx = ((x - g.origin[0]) / g.spacing).clamp(0.0, (g.nx - 1) as f64);
        let fy = ((y - g.origin[1]) / g.spacing).clamp(0.0, (g.ny - 1) as f64);
        let i = (fx.floor() as usize).min(g.nx - 2);
        let j = (fy.floor() as usize).min(g.ny - 2);
        let (tx, ty) = (fx - i as f64, fy - j as f64);
        let k = i + g.nx * j;
        [(k, (1.0 - tx) * (1.0 - ty)), (k + 1, tx * (1.0 - ty)), (k + g.nx, (1.0 - tx) * ty), (k + g.nx + 1, tx * ty)]
    }

    /// The Monod factor of a rod as the engine samples it (docs/MODEL.md, "One kernel"): the average
    /// of c/(K + c) at the midpoints of ⌈l/h⌉ equal pieces of its axis, each interpolated bilinearly
    /// (f of the nodes, not of the interpolated c).
    pub fn monod(&self, x: f64, y: f64, theta: f64, length: f64) -> f64 {
        let k = self.grid.half_saturation;
        let n = ((length / self.grid.spacing).ceil() as usize).clamp(1, 64);
        let (s, co) = theta.sin_cos();
        let mut m = 0.0;
        for p in 0..n {
            let t = length * ((p as f64 + 0.5) / n as f64 - 0.5);
            for (node, w) in self.weights(x + t * co, y + t * s) {
                let c = self.c[node];
                m += w * c / (k + c);
            }
        }
        m / n as f64
    }
}

/// Width of the depth bins of the profile (l0).
pub const DEPTH_BIN: f64 = 0.5;

/// One depth bin of the profile: cells whose depth is in [lo, hi).
#[derive(Clone, Debug, PartialEq)]
pub struct DepthBin {
    pub lo: f64,
    pub hi: f64,
    pub cells: usize,
    /// mean and sample standard deviation of the cells' Monod factor (NaN where undefined)
    pub monod_mean: f64,
    pub monod_sd: f64,
    /// the mean over the bin's cells of c/c∞ interpolated at their centres
    pub c_mean: f64,
}

/// One cell of the profile.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileCell {
    pub id: Option<u64>,
    pub x: f64,
    pub y: f64,
    pub depth: f64,
    pub monod: f64,
    /// g_i·m_i: the rate at which the cell grows (its own rate g_i from the frame; NaN without it)
    pub growth_rate: f64,
}

/// The reaction–diffusion layer of docs/MODEL.md ("The growth layer") for this colony.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerEstimate {
    /// ρ: cells per area inside the edge (l0⁻²); g: the cells' mean own growth rate
    pub density: f64,
    pub growth_rate: f64,
    /// c at the edge: the field at the edge points, averaged over the bins
    pub c_edge: f64,
    /// ℓ = √(D·Y·K/(g·ρ)) and ℓ_eff = ℓ·√(2F(c_e)/K), F(c) = c − K ln(1 + c/K); None without D and Y
    pub ell: Option<f64>,
    pub ell_eff: Option<f64>,
    /// ∫ m d(depth) over the binned profile: the measured layer width
    pub ell_measured: f64,
}

/// The profile of one frame: growth (Monod factor) against depth below the edge.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    pub frame: u64,
    pub time: f64,
    pub edge: Edge,
    pub cells: Vec<ProfileCell>,
    pub bins: Vec<DepthBin>,
    pub layer: LayerEstimate,
}

/// The profile of the rods of `frame` in `field`; `diffusion` and `growth_yield` from run.json
/// (`None`: ℓ is not estimated).
pub fn profile(frame: &CellFrame, field: &NutrientField, diffusion: Option<f64>, growth_yield: Option<f64>) -> Profile {
    let rods = Rods { x: &frame.x, y: &frame.y, theta: &frame.theta, length: &frame.length, diameter: frame.diameter };
    let probe = Edge::of(&rods, 1);
    let edge = Edge::of(&rods, edge_bins(probe.radius[0]));
    let c_inf = field.grid.c_inf;
    let mut cells = Vec::with_capacity(rods.len());
    for i in 0..rods.len() {
        let m = field.monod(rods.x[i], rods.y[i], rods.theta[i], rods.length[i]);
        let g = frame.growth_rate.as_ref().map_or(f64::NAN, |g| g[i]);
        cells.push(ProfileCell {
            id: frame.cell_id.as_ref().map(|v| v[i]),
            x: rods.x[i],
            y: rods.y[i],
            depth: edge.depth(rods.x[i], rods.y[i]),
            monod: m,
            growth_rate: g * m,
        });
    }
    let deepest = cells.iter().map(|c| c.depth).fold(0.0, f64::max);
    let nbins = ((deepest / DEPTH_BIN).floor() as usize + 1).max(1);
    let mut bins: Vec<DepthBin> = (0..nbins)
        .map(|b| DepthBin {
            lo: b as f64 * DEPTH_BIN,
            hi: (b + 1) as f64 * DEPTH_BIN,
            cells: 0,
            monod_mean: f64::NAN,
            monod_sd: f64::NAN,
            c_mean: f64::NAN,
        })
        .collect();
    let mut members: Vec<Vec<(f64, f64)>> = vec![Vec::new(); nbins];
    for c in &cells {
        let b = ((c.depth / DEPTH_BIN).floor().max(0.0) as usize).min(nbins - 1);
        members[b].push((c.monod, field.at(c.x, c.y) / c_inf));
    }
    for (bin, m) in bins.iter_mut().zip(&members) {
        bin.cells = m.len();
        if m.is_empty() {
            continue;
        }
        let n = m.len() as f64;
        bin.monod_mean = m.iter().map(|v| v.0).sum::<f64>() / n;
        bin.c_mean = m.iter().map(|v| v.1).sum::<f64>() / n;
        if m.len() > 1 {
            bin.monod_sd = (m.iter().map(|v| (v.0 - bin.monod_mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        }
    }
    let ell_measured = bins.iter().filter(|b| b.cells > 0).map(|b| b.monod_mean * (b.hi - b.lo)).sum();
    let layer = layer_estimate(&edge, &cells, frame, field, diffusion, growth_yield, ell_measured);
    Profile { frame: field.grid.frame, time: field.grid.time, edge, cells, bins, layer }
}

fn layer_estimate(
    edge: &Edge,
    cells: &[ProfileCell],
    frame: &CellFrame,
    field: &NutrientField,
    diffusion: Option<f64>,
    growth_yield: Option<f64>,
    ell_measured: f64,
) -> LayerEstimate {
    let density = cells.len() as f64 / edge.area();
    let growth_rate = match &frame.growth_rate {
        Some(g) if !g.is_empty() => g.iter().sum::<f64>() / g.len() as f64,
        _ => 1.0,
    };
    let n = edge.radius.len() as f64;
    let at_edge: Vec<f64> = (0..edge.radius.len())
        .filter(|&b| edge.radius[b].is_finite())
        .map(|b| {
            let phi = (b as f64 + 0.5) / n * std::f64::consts::TAU;
            field.at(edge.centre.0 + edge.radius[b] * phi.cos(), edge.centre.1 + edge.radius[b] * phi.sin())
        })
        .collect();
    let c_edge = at_edge.iter().sum::<f64>() / at_edge.len().max(1) as f64;
    let k = field.grid.half_saturation;
    let (ell, ell_eff) = match (diffusion, growth_yield) {
        (Some(d), Some(y)) => {
            let ell = (d * y * k / (growth_rate * density)).sqrt();
            let big_f = c_edge - k * (1.0 + c_edge / k).ln();
            (Some(ell), Some(ell * (2.0 * big_f / k).sqrt()))
        }
        _ => (None, None),
    };
    LayerEstimate { density, growth_rate, c_edge, ell, ell_eff, ell_measured }
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

impl Profile {
    /// The binned profile: `depth_lo,depth_hi,cells,monod_mean,monod_sd,c_over_c_inf` (empty: undefined).
    pub fn bins_csv(&self) -> String {
        let mut s = String::from("depth_lo,depth_hi,cells,monod_mean,monod_sd,c_over_c_inf\n");
        for b in &self.bins {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{}",
                b.lo,
                b.hi,
                b.cells,
                num(b.monod_mean),
                num(b.monod_sd),
                num(b.c_mean)
            );
        }
        s
    }

    /// One row per cell: `cell_id,x,y,depth,monod,growth_rate`.
    pub fn cells_csv(&self) -> String {
        let mut s = String::from("cell_id,x,y,depth,monod,growth_rate\n");
        for c in &self.cells {
            let id = c.id.map(|v| v.to_string()).unwrap_or_default();
            let _ = writeln!(s, "{id},{},{},{},{},{}", c.x, c.y, num(c.depth), num(c.monod), num(c.growth_rate));
        }
        s
    }

    /// The named numbers: `quantity,value`.
    pub fn summary_csv(&self) -> String {
        let l = &self.layer;
        let opt = |v: Option<f64>| v.map(num).unwrap_or_default();
        let rows = [
            ("frame", self.frame.to_string()),
            ("time", num(self.time)),
            ("cells", self.cells.len().to_string()),
            ("edge_centre_x", num(self.edge.centre.0)),
            ("edge_centre_y", num(self.edge.centre.1)),
            ("edge_bins", self.edge.radius.len().to_string()),
            ("edge_area", num(self.edge.area())),
            ("density", num(l.density)),
            ("growth_rate_mean", num(l.growth_rate)),
            ("c_edge", num(l.c_edge)),
            ("ell", opt(l.ell)),
            ("ell_eff", opt(l.ell_eff)),
            ("ell_measured", num(l.ell_measured)),
        ];
        let mut s = String::from("quantity,value\n");
        for (k, v) in rows {
            let _ = writeln!(s, "{k},{v}");
        }
        s
    }

    /// The edge per angular bin: `bin,phi_lo,phi_hi,radius` (empty radius: no rod reaches the bin).
    pub fn edge_csv(&self) -> String {
        let n = self.edge.radius.len() as f64;
        let mut s = String::from("bin,phi_lo,phi_hi,radius\n");
        for (b, r) in self.edge.radius.iter().enumerate() {
            let t = std::f64::consts::TAU / n;
            let _ = writeln!(s, "{b},{},{},{}", b as f64 * t, (b + 1) as f64 * t, num(*r));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(nx: usize, ny: usize, h: f64, origin: [f64; 2], k: f64, value: impl Fn(f64, f64) -> f64) -> NutrientField {
        let c = (0..nx * ny).map(|n| value(origin[0] + (n % nx) as f64 * h, origin[1] + (n / nx) as f64 * h)).collect();
        let grid = NutrientGrid {
            frame: 3,
            time: 1.0,
            nx,
            ny,
            spacing: h,
            origin,
            centre: [0.0, 0.0],
            radius: 1.0,
            c_inf: 1.0,
            half_saturation: k,
            consumed: 0.0,
            supplied: 0.0,
        };
        NutrientField { grid, c }
    }

    /// Bilinear interpolation reproduces a field linear in x and y exactly.
    #[test]
    fn interpolation_is_exact_for_a_linear_field() {
        let f = field(11, 9, 0.5, [-2.0, -1.5], 1.0, |x, y| 1.0 + 0.3 * x - 0.2 * y);
        for (x, y) in [(0.1, 0.2), (-1.9, 2.4), (2.9, -1.4), (0.0, 0.0)] {
            assert!((f.at(x, y) - (1.0 + 0.3 * x - 0.2 * y)).abs() < 1e-13, "{x} {y}");
        }
    }

    /// Nodes holding c = K·u/(1 − u) with u linear make f(c) = c/(K + c) = u at every node, so the
    /// kernel's average of f over a rod is u at the rod's centre (its points are symmetric about it).
    #[test]
    fn monod_factor_is_the_kernels_average_of_f() {
        let k = 0.7;
        let u = |x: f64, y: f64| 0.4 + 0.05 * x + 0.03 * y;
        let f = field(41, 41, 0.25, [-5.0, -5.0], k, |x, y| k * u(x, y) / (1.0 - u(x, y)));
        for (x, y, th, l) in [(0.3, -0.2, 0.4, 1.0), (1.7, 2.2, 2.0, 2.3), (-3.0, 0.5, -1.0, 0.1)] {
            let m = f.monod(x, y, th, l);
            assert!((m - u(x, y)).abs() < 1e-12, "{m} {}", u(x, y));
        }
        // a uniform field: c0/(K + c0) whatever the rod
        let f = field(9, 9, 0.5, [-2.0, -2.0], k, |_, _| 0.2);
        assert!((f.monod(0.1, 0.3, 1.0, 1.7) - 0.2 / 0.9).abs() < 1e-15);
    }

    /// A field file whose array does not match its sidecar is bad input naming the file.
    #[test]
    fn a_field_that_does_not_match_its_sidecar_is_bad_input() {
        let tmp = tempfile::tempdir().unwrap();
        let run = RunDir::new(tmp.path());
        let f = field(4, 3, 0.5, [0.0, 0.0], 1.0, |x, _| x);
        colony_format::nutrient::write_frame(&run, &f.grid, &f.c).unwrap();
        let back = NutrientField::read(tmp.path(), 3).unwrap();
        assert_eq!(back.c, f.c.iter().map(|&v| v as f32 as f64).collect::<Vec<_>>());
        assert_eq!(field_frames(tmp.path()), vec![3]);
        assert_eq!(field_frame_for(tmp.path(), 7).unwrap(), 3);
        assert!(matches!(field_frame_for(tmp.path(), 2), Err(FiguresError::Unavailable(_))));
        std::fs::write(run.nutrient_npy(3), colony_format::nutrient::npy_bytes(3, 4, &[0.0; 12])).unwrap();
        let e = NutrientField::read(tmp.path(), 3).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("000003.npy"), "{e}");
    }
}
