//! colony-gsd: the project's own GSD file layer (HOOMD-blue's trajectory format), written from
//! the public specification (glotzerlab/gsd `doc/file-layer.rst`, `doc/schema-hoomd.rst`) with
//! no dependencies beyond `std` and `thiserror`. docs/GSD.md describes exactly what is written.
//!
//! - [`GsdWriter`]: kill-safe frame appends (`write_chunk`… `end_frame`), `open_append` to resume.
//! - [`GsdReader`]: validating reader (`find_chunk`, `read_chunk`, strings).
//! - [`truncate_frames`]: drop frames `>= keep` when a run resumes from a checkpoint.
//! - [`hoomd`]: the "hoomd" schema frame (`HoomdFrame`, `write_frame`, `read_frame`).

mod error;
pub mod hoomd;
mod io;
mod layout;
mod reader;
mod rebuild;
mod repair;
mod types;
mod writer;

#[cfg(test)]
mod fault_tests;

pub use error::{GsdError, Result};
pub use reader::{ChunkInfo, GsdReader};
pub use rebuild::truncate_frames;
pub use types::{GsdScalar, GsdType};
pub use writer::GsdWriter;
