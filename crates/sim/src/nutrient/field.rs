//! The nutrient field's state, carried in [`crate::colony::State`] (and so in the checkpoint):
//! the grid's place on the lattice of spacing h, the solution, the reservoir circle of the last
//! solve and the run's nutrient budget.

use serde::{Deserialize, Serialize};

/// The field on nodes (i, j), i < nx, j < ny, at ((i0 + i)·h, (j0 + j)·h): every grid of a run
/// lies on the one lattice of spacing h through the origin, so a re-grid carries the solution
/// over node for node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldState {
    pub i0: i64,
    pub j0: i64,
    pub nx: usize,
    pub ny: usize,
    /// the concentration at every node, index i + nx·j (the last solve's; the next one's warm start)
    pub c: Vec<f64>,
    /// the reservoir circle of the last solve: every node at distance ≥ radius from centre is held at c∞
    pub centre: [f64; 2],
    pub radius: f64,
    /// the cells' total uptake rate Σ U_i and the diffusive flux out of the reservoir at the last solve
    pub uptake_rate: f64,
    pub reservoir_flux: f64,
    /// ∫ Σ U_i dt over the run: the nutrient the cells took up
    pub consumed: f64,
    /// ∫ reservoir flux dt over the run: the nutrient that left the reservoir
    pub supplied: f64,
    /// solves, Newton and CG iterations, re-grids over the run (diagnostics)
    pub solves: u64,
    pub newton_iterations: u64,
    pub cg_iterations: u64,
    pub regrids: u64,
}

impl FieldState {
    /// The position of node k with spacing h.
    pub fn node(&self, k: usize, h: f64) -> [f64; 2] {
        [(self.i0 + (k % self.nx) as i64) as f64 * h, (self.j0 + (k / self.nx) as i64) as f64 * h]
    }

    /// The grid's first node.
    pub fn origin(&self, h: f64) -> [f64; 2] {
        [self.i0 as f64 * h, self.j0 as f64 * h]
    }
}
