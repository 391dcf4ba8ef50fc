//! A regular 2D grid of `f64` values (row-major), with bilinear interpolation
//! and an `.npy` + JSON sidecar writer.
//!
//! Grid point `(i, j)` sits at `x = origin[0] + i·spacing`, `y = origin[1] + j·spacing`
//! and is stored at `data[j·nx + i]`, so the `.npy` array has shape `(ny, nx)`
//! and `array[j, i]` is the value at `(x_i, y_j)` (rows are y, columns are x,
//! as for `matplotlib.imshow(..., origin="lower")`).

use std::path::Path;

use crate::npy::{self, NpyError};

/// Errors from building or writing grids.
#[derive(Debug, thiserror::Error)]
pub enum GridError {
    #[error("grid spacing must be finite and > 0, got {0}")]
    Spacing(f64),
    #[error("grid extent is not finite: x in [{0}, {1}], y in [{2}, {3}]")]
    Extent(f64, f64, f64, f64),
    #[error(
        "a grid of {nx:.0} x {ny:.0} points (spacing {spacing}, covering x in [{xmin}, {xmax}], y in [{ymin}, {ymax}]) \
         is larger than the limit of {limit} points: a rod far from the others, or too fine a spacing"
    )]
    TooLarge { nx: f64, ny: f64, spacing: f64, xmin: f64, xmax: f64, ymin: f64, ymax: f64, limit: usize },
    #[error("grid data length {len} does not match nx*ny = {nx}*{ny}")]
    Shape { len: usize, nx: usize, ny: usize },
    #[error("writing {path}: {source}")]
    Write { path: String, source: NpyError },
    #[error("writing {path}: {source}")]
    Io { path: String, source: std::io::Error },
}

/// Largest grid [`GridSpec::covering`] will build (guards against unit mistakes and far-flung
/// rods: the continuum fields hold ~14 values per point, so at most ~6 GB).
pub const MAX_POINTS: usize = 50_000_000;

/// Geometry of a regular grid (no data).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GridSpec {
    /// Position of point (0, 0).
    pub origin: [f64; 2],
    /// Distance between neighbouring points (same in x and y).
    pub spacing: f64,
    /// Number of points along x (columns).
    pub nx: usize,
    /// Number of points along y (rows).
    pub ny: usize,
}

impl GridSpec {
    /// The smallest grid with points on integer multiples of `spacing` that
    /// covers `[xmin, xmax] × [ymin, ymax]`. Aligning to multiples of the
    /// spacing makes grids of different frames share their points.
    pub fn covering(xmin: f64, xmax: f64, ymin: f64, ymax: f64, spacing: f64) -> Result<Self, GridError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(GridError::Spacing(spacing));
        }
        if ![xmin, xmax, ymin, ymax].iter().all(|v| v.is_finite()) || xmax < xmin || ymax < ymin {
            return Err(GridError::Extent(xmin, xmax, ymin, ymax));
        }
        let i0 = (xmin / spacing).floor();
        let j0 = (ymin / spacing).floor();
        let nxf = (xmax / spacing).ceil() - i0 + 1.0;
        let nyf = (ymax / spacing).ceil() - j0 + 1.0;
        if nxf * nyf > MAX_POINTS as f64 {
            return Err(GridError::TooLarge { nx: nxf, ny: nyf, spacing, xmin, xmax, ymin, ymax, limit: MAX_POINTS });
        }
        Ok(GridSpec { origin: [i0 * spacing, j0 * spacing], spacing, nx: nxf as usize, ny: nyf as usize })
    }
    /// x coordinate of column `i`.
    #[inline]
    pub fn x(&self, i: usize) -> f64 {
        self.origin[0] + i as f64 * self.spacing
    }
    /// y coordinate of row `j`.
    #[inline]
    pub fn y(&self, j: usize) -> f64 {
        self.origin[1] + j as f64 * self.spacing
    }
    /// Flat index of point `(i, j)`.
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        j * self.nx + i
    }
    /// Number of points.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }
    /// True when the grid has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Bilinear interpolation of `data` (laid out on this grid) at `(x, y)`.
    /// Returns `None` outside the grid or when a corner value is not finite.
    pub fn bilinear(&self, data: &[f64], x: f64, y: f64) -> Option<f64> {
        let (k, tx, ty) = self.cell(x, y)?;
        let nx = self.nx;
        let (v00, v10, v01, v11) = (data[k], data[k + 1], data[k + nx], data[k + nx + 1]);
        let v = (1.0 - ty) * ((1.0 - tx) * v00 + tx * v10) + ty * ((1.0 - tx) * v01 + tx * v11);
        v.is_finite().then_some(v)
    }
    /// [`GridSpec::bilinear`] of two fields stored as pairs (e.g. the velocity), each component
    /// the same to the bit as on its own; `None` when either would be.
    #[inline]
    pub fn bilinear_pair(&self, data: &[[f64; 2]], x: f64, y: f64) -> Option<[f64; 2]> {
        let (k, tx, ty) = self.cell(x, y)?;
        let nx = self.nx;
        let (v00, v10, v01, v11) = (data[k], data[k + 1], data[k + nx], data[k + nx + 1]);
        let c = |n: usize| (1.0 - ty) * ((1.0 - tx) * v00[n] + tx * v10[n]) + ty * ((1.0 - tx) * v01[n] + tx * v11[n]);
        let v = [c(0), c(1)];
        (v[0].is_finite() && v[1].is_finite()).then_some(v)
    }
    /// The cell of `(x, y)`: flat index of its lower-left point and the fractions (tx, ty)
    /// across it; `None` outside the grid (the last row and column belong to the cells
    /// below and left of them).
    #[inline]
    fn cell(&self, x: f64, y: f64) -> Option<(usize, f64, f64)> {
        let fx = (x - self.origin[0]) / self.spacing;
        let fy = (y - self.origin[1]) / self.spacing;
        if !(fx >= 0.0 && fy >= 0.0) || self.nx < 2 || self.ny < 2 {
            return None;
        }
        // fx, fy ≥ 0: truncation is the floor (and saturates like it).
        let (mut i, mut j) = (fx as usize, fy as usize);
        if i == self.nx - 1 && fx <= (self.nx - 1) as f64 {
            i -= 1;
        }
        if j == self.ny - 1 && fy <= (self.ny - 1) as f64 {
            j -= 1;
        }
        if i >= self.nx - 1 || j >= self.ny - 1 {
            return None;
        }
        Some((self.index(i, j), fx - i as f64, fy - j as f64))
    }
}

/// A scalar field on a [`GridSpec`].
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub spec: GridSpec,
    /// Row-major values, `data[j·nx + i]` at `(x_i, y_j)`.
    pub data: Vec<f64>,
}

/// The JSON sidecar written next to each `.npy` grid.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Sidecar<'a> {
    /// Name of the field (e.g. "S", "vorticity").
    pub field: &'a str,
    /// `[x, y]` of `array[0, 0]`.
    pub origin: [f64; 2],
    pub spacing: f64,
    /// `[ny, nx]`, the `.npy` shape.
    pub shape: [usize; 2],
    /// How to read the array.
    pub layout: &'static str,
}

impl Grid {
    /// A grid of zeros.
    pub fn zeros(spec: GridSpec) -> Self {
        Grid { spec, data: vec![0.0; spec.len()] }
    }
    /// Wrap existing row-major data.
    pub fn from_data(spec: GridSpec, data: Vec<f64>) -> Result<Self, GridError> {
        if data.len() != spec.len() {
            return Err(GridError::Shape { len: data.len(), nx: spec.nx, ny: spec.ny });
        }
        Ok(Grid { spec, data })
    }
    /// Value at point `(i, j)`.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[self.spec.index(i, j)]
    }
    /// Bilinear interpolation at `(x, y)`; see [`GridSpec::bilinear`].
    pub fn at(&self, x: f64, y: f64) -> Option<f64> {
        self.spec.bilinear(&self.data, x, y)
    }
    /// Write `path` as `.npy` (v1.0, `<f8`, C order, shape `(ny, nx)`) and a
    /// sidecar `path` with extension `.json` holding `{field, origin, spacing, shape, layout}`.
    pub fn write_npy(&self, path: &Path, field: &str) -> Result<(), GridError> {
        let name = path.display().to_string();
        let file = std::fs::File::create(path).map_err(|e| GridError::Io { path: name.clone(), source: e })?;
        let w = std::io::BufWriter::new(file);
        npy::write_f64(w, &[self.spec.ny, self.spec.nx], &self.data)
            .map_err(|e| GridError::Write { path: name.clone(), source: e })?;
        let side = Sidecar {
            field,
            origin: self.spec.origin,
            spacing: self.spec.spacing,
            shape: [self.spec.ny, self.spec.nx],
            layout: "row-major; array[j, i] is the value at x = origin[0] + i*spacing, y = origin[1] + j*spacing; NaN = undefined",
        };
        let jpath = path.with_extension("json");
        let text = serde_json::to_string_pretty(&side).expect("sidecar serialises");
        std::fs::write(&jpath, text).map_err(|e| GridError::Io { path: jpath.display().to_string(), source: e })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covering_is_aligned_and_contains_extent() {
        let s = GridSpec::covering(-1.03, 2.0, 0.26, 0.5, 0.1).unwrap();
        assert!((s.origin[0] + 1.1).abs() < 1e-12 && (s.origin[1] - 0.2).abs() < 1e-12);
        assert!(s.x(s.nx - 1) >= 2.0 - 1e-12 && s.y(s.ny - 1) >= 0.5 - 1e-12);
        assert!(GridSpec::covering(0.0, 1.0, 0.0, 1.0, 0.0).is_err());
        assert!(GridSpec::covering(0.0, f64::NAN, 0.0, 1.0, 0.1).is_err());
        assert!(matches!(GridSpec::covering(0.0, 1e6, 0.0, 1e6, 1e-3), Err(GridError::TooLarge { .. })));
    }

    #[test]
    fn bilinear_reproduces_linear_functions() {
        let spec = GridSpec { origin: [-1.0, 2.0], spacing: 0.5, nx: 7, ny: 5 };
        let f = |x: f64, y: f64| 3.0 * x - 2.0 * y + 0.7;
        let mut g = Grid::zeros(spec);
        for j in 0..spec.ny {
            for i in 0..spec.nx {
                g.data[spec.index(i, j)] = f(spec.x(i), spec.y(j));
            }
        }
        for &(x, y) in &[(-1.0, 2.0), (0.13, 3.37), (2.0, 4.0), (1.99, 2.01)] {
            assert!((g.at(x, y).unwrap() - f(x, y)).abs() < 1e-12, "at ({x},{y})");
        }
        assert_eq!(g.at(-1.01, 3.0), None);
        assert_eq!(g.at(0.0, 4.01), None);
        g.data[0] = f64::NAN;
        assert_eq!(g.at(-0.9, 2.1), None);
    }

    #[test]
    fn bilinear_pair_is_two_bilinears_to_the_bit() {
        let spec = GridSpec { origin: [-0.3, 1.1], spacing: 0.07, nx: 9, ny: 6 };
        let a: Vec<f64> = (0..spec.len()).map(|k| ((k * 37 % 11) as f64).sin() * 1.3).collect();
        let mut b: Vec<f64> = (0..spec.len()).map(|k| ((k * 13 % 7) as f64).cos() - 0.2).collect();
        b[20] = f64::NAN;
        let pairs: Vec<[f64; 2]> = a.iter().zip(&b).map(|(x, y)| [*x, *y]).collect();
        let mut checked = [0usize; 2];
        for n in 0..4000 {
            // points inside, on the edges and last row/column, and outside
            let x = -0.35 + 0.65 * ((n * 7919 % 4001) as f64 / 4000.0);
            let y = 1.05 + 0.45 * ((n * 104_729 % 3989) as f64 / 3988.0);
            let want = match (spec.bilinear(&a, x, y), spec.bilinear(&b, x, y)) {
                (Some(u), Some(v)) => Some([u.to_bits(), v.to_bits()]),
                _ => None,
            };
            let got = spec.bilinear_pair(&pairs, x, y).map(|v| v.map(f64::to_bits));
            assert_eq!(got, want, "at ({x}, {y})");
            checked[want.is_some() as usize] += 1;
        }
        assert!(checked[0] > 100 && checked[1] > 1000, "{checked:?}");
        for (x, y) in [(spec.x(8), spec.y(5)), (spec.x(8), 1.2), (0.0, spec.y(5))] {
            assert_eq!(spec.bilinear_pair(&pairs, x, y).map(|v| v[0]), spec.bilinear(&a, x, y));
        }
    }

    #[test]
    fn writes_npy_and_sidecar() {
        let dir = std::env::temp_dir().join(format!("colony-grid-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let spec = GridSpec { origin: [0.5, -0.25], spacing: 0.25, nx: 3, ny: 2 };
        let g = Grid::from_data(spec, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        let p = dir.join("S.npy");
        g.write_npy(&p, "S").unwrap();
        let (shape, data) = npy::read_f64(std::fs::File::open(&p).unwrap()).unwrap();
        assert_eq!(shape, vec![2, 3]);
        assert_eq!(data, g.data);
        let side: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("S.json")).unwrap()).unwrap();
        assert_eq!(side["shape"], serde_json::json!([2, 3]));
        assert_eq!(side["origin"], serde_json::json!([0.5, -0.25]));
        assert_eq!(side["field"], "S");
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(Grid::from_data(spec, vec![0.0; 5]).is_err());
    }
}
