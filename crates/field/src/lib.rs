//! `colony-field`: the nutrient field of a colony — the quasi-static balance of diffusion and uptake,
//!
//!   D ∇²c = u(c, x)  where the cells are,   c = c∞ on the reservoir nodes,   zero flux through the grid's edges,
//!
//! on a regular grid of nodes (issue 20; docs/MODEL.md will carry the coupling to the cells once it exists).
//! Discretised by finite volumes on the nodes (the 5-point Laplacian in the interior; half and quarter control
//! volumes on the grid's edges and corners, which keeps the matrix symmetric), so the total uptake equals the
//! diffusive flux out of the reservoir exactly at the discrete solution ([`Solution::reservoir_flux`]). Solved by
//! Newton's method on the uptake law with a conjugate-gradient solve per step, preconditioned by a geometric
//! multigrid V-cycle where the grid coarsens (odd dimensions: 2^k + 1 nodes coarsen all the way), by Jacobi
//! otherwise, warm-started from the given field. Validated against the analytic steady states of a slab and a disk with linear uptake
//! (tests/analytic.rs).

mod error;
mod grid;
mod multigrid;
mod solve;
mod uptake;

pub use error::FieldError;
pub use grid::Grid;
pub use solve::{solve, Problem, Solution, SolveOptions};
pub use uptake::Uptake;
