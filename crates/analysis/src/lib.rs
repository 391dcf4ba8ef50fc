//! Analysis of rod colonies: continuum fields, defects, tracking, order,
//! flow chaos and genetic mixing. One module per physics topic (freud style):
//! a compute type takes its parameters up front and returns a result struct.
//!
//! Module owners (parallel development, keep to your files):
//! - `snapshot` (shared input types) — do not change existing fields without need.
//! - `fields`, `defects`, `tracking`, `msd`, `ftle` — continuum fields and defect dynamics.
//! - `table`, `order`, `lineage`, `phylo`, `alleles`, `interface`, `neighbors` — input tables, order and genetics.

pub mod snapshot;

pub mod grid;
pub mod npy;
pub mod fields;
pub mod defects;
pub mod tracking;
pub mod msd;
pub mod ftle;

pub mod table;
pub mod neighbors;
pub mod order;
pub mod lineage;
pub mod phylo;
pub mod alleles;
pub mod interface;

pub use snapshot::{Rod, Snapshot};
