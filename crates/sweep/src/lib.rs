//! colony-sweep: the study as a sweep of colony runs (aspect ratios × seeds, or any config axes),
//! run locally with a resumable worker pool or on a cluster as SLURM job arrays, then aggregated.
//!
//! The `colony` binary parses `colony sweep ...` into a [`SweepCommand`] and calls [`execute`] with its own
//! path (`std::env::current_exe()`): tasks run `colony run` / `colony analyze` as child processes, and
//! generated SLURM scripts call back `colony sweep task`. (The `colony-sweep` driver of crates/cli calls
//! [`execute_with`] instead, with any program standing in for `colony`.)
//!
//! ```no_run
//! # fn main() -> Result<(), colony_sweep::SweepError> {
//! use colony_sweep::{SweepCommand, SweepSource};
//! let source = SweepSource { manifest: Some("sweep.toml".into()), preset: None, out: None };
//! let exe = std::env::current_exe().expect("own path");
//! std::process::exit(colony_sweep::execute(SweepCommand::Status { source, json: false, no_squeue: true }, &exe)?);
//! # }
//! ```
//!
//! See docs/SWEEP.md for the manifest format, the output tree and the presets.

pub mod aggregate;
pub mod command;
pub mod error;
pub mod fsutil;
pub mod lock;
pub mod manifest;
pub mod plan;
pub mod pool;
pub mod procs;
pub mod signals;
pub mod slurm;
pub mod status;
pub mod task;

pub use aggregate::{flatten_numeric, AggregateTable, Group, RunRow, Stat};
pub use command::{execute, execute_with, SweepCommand, SweepSource};
pub use error::SweepError;
pub use fsutil::fnv1a_hex;
pub use manifest::{Axis, Manifest, Preset, SlurmOptions};
pub use plan::Task;
pub use task::Context;
