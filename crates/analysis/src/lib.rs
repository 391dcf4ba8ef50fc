//! Analysis of rod colonies: continuum fields, defects, tracking, order,
//! flow chaos and genetic mixing. One module per physics topic (freud style):
//! a compute type takes its parameters up front and returns a result struct.
//!
//! Module owners (parallel development, keep to your files):
//! - `snapshot` (shared input types) — do not change existing fields without need.
//! - `fields`, `defects`, `tracking`, `msd`, `defect_pipeline`, `ftle`, `braid` — continuum fields and defect dynamics.
//! - `table`, `order`, `lineage`, `phylo`, `alleles`, `interface`, `neighbors` — input tables, order and genetics.
//! - `strains`, `strain_ensemble` — strain counts, fixation and extinction, across runs (issue 19).
//! - `strain_labels`, `strain_h0`, `strain_tau`, `sectors`, `ring_heterozygosity`, `clone_shape`, `segregation`,
//!   `nearest_rod`, `colony_edge`, `strain_front`, `strain_space` — strains in space: H0 per strain pair, τ by
//!   strain, sectors and heterozygosity on rings, clone shape, radial segregation, the strains at the colony's edge.
//! - `analyze_error`, `run_dir`, `input`, `pipeline`, `outputs`, `timings`, `progress`, `command`, `braid_command`,
//!   `strains_command` — the `colony analyze` command.

pub mod snapshot;

pub mod braid;
pub mod defect_pipeline;
pub mod defects;
pub mod fields;
pub mod ftle;
pub mod grid;
pub mod msd;
pub mod npy;
pub mod tracking;

pub mod alleles;
pub mod clone_shape;
pub mod colony_edge;
pub mod interface;
pub mod lineage;
pub mod nearest_rod;
pub mod neighbors;
pub mod order;
pub mod phylo;
pub mod ring_heterozygosity;
pub mod sectors;
pub mod segregation;
pub mod strain_ensemble;
pub mod strain_front;
pub mod strain_h0;
pub mod strain_labels;
pub mod strain_space;
pub mod strain_tau;
pub mod strains;
pub mod table;

// `colony analyze`: reading runs, the pipeline of all measures, outputs, the command.
pub mod analyze_error;
pub mod braid_command;
pub mod command;
pub mod input;
pub mod outputs;
pub mod pipeline;
pub mod progress;
pub mod run_dir;
pub mod strains_command;
pub mod timings;

pub use analyze_error::AnalyzeError;
pub use command::{
    run_analyze, run_analyze_with, AnalyzeCommand, AnalyzeOptions, BraidOptions, CommonOptions, Measure,
    MeasureOptions, StrainsOptions,
};
pub use snapshot::{Rod, Snapshot};
