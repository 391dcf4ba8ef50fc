use crate::error::{check, FieldError};

/// A regular grid of nx × ny nodes, spacing h, node (i, j) at origin + (i·h, j·h); node index i + nx·j.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub nx: usize,
    pub ny: usize,
    pub h: f64,
    pub origin: [f64; 2],
}

impl Grid {
    pub fn new(nx: usize, ny: usize, h: f64, origin: [f64; 2]) -> Result<Grid, FieldError> {
        check(nx >= 2, "nx", "at least 2 nodes", nx)?;
        check(ny >= 2, "ny", "at least 2 nodes", ny)?;
        check(h.is_finite() && h > 0.0, "h", "a positive spacing", h)?;
        check(origin.iter().all(|v| v.is_finite()), "origin", "finite coordinates", format!("{origin:?}"))?;
        Ok(Grid { nx, ny, h, origin })
    }

    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn position(&self, k: usize) -> [f64; 2] {
        let (i, j) = (k % self.nx, k / self.nx);
        [self.origin[0] + i as f64 * self.h, self.origin[1] + j as f64 * self.h]
    }

    /// The area of node k's control volume: h² inside, h²/2 on an edge, h²/4 at a corner.
    pub fn volume(&self, k: usize) -> f64 {
        let (i, j) = (k % self.nx, k / self.nx);
        let wx = if i == 0 || i == self.nx - 1 { 0.5 } else { 1.0 };
        let wy = if j == 0 || j == self.ny - 1 { 0.5 } else { 1.0 };
        wx * wy * self.h * self.h
    }

    /// The links (k, k', weight) between neighbouring nodes, each once: weight 1 for an interior face, 1/2 for a
    /// link along the grid's edge (its control-volume face is half as long). The flux through a link is
    /// D·weight·(c_k' − c_k) (face length × gradient: (weight·h)·(Δc/h)).
    pub(crate) fn links(&self) -> Vec<(usize, usize, f64)> {
        let (nx, ny) = (self.nx, self.ny);
        let mut out = Vec::with_capacity(2 * nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let k = i + nx * j;
                if i + 1 < nx {
                    out.push((k, k + 1, if j == 0 || j == ny - 1 { 0.5 } else { 1.0 }));
                }
                if j + 1 < ny {
                    out.push((k, k + nx, if i == 0 || i == nx - 1 { 0.5 } else { 1.0 }));
                }
            }
        }
        out
    }
}
