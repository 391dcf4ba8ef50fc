//! colony-sweep: the study as a sweep of colony runs (aspect ratios × seeds, or any config axes),
//! run locally with a resumable worker pool or on a cluster as SLURM job arrays, then aggregated.
//!
//! Mount [`SweepCommand`] as the `sweep` subcommand of the `colony` binary and call [`execute`] with the path
//! of that binary (`std::env::current_exe()`): tasks run `colony run` / `colony analyze` as child processes,
//! and generated SLURM scripts call back `colony sweep task`.
//!
//! ```no_run
//! # fn main() -> Result<(), colony_sweep::SweepError> {
//! use clap::Parser;
//! #[derive(Parser)]
//! enum Cli { #[command(subcommand)] Sweep(colony_sweep::SweepCommand) }
//! let Cli::Sweep(cmd) = Cli::parse();
//! let exe = std::env::current_exe().expect("own path");
//! std::process::exit(colony_sweep::execute(cmd, &exe)?);
//! # }
//! ```
//!
//! See docs/SWEEP.md for the manifest format, the output tree and the presets.

pub mod aggregate;
pub mod cli;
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
pub use cli::{execute, execute_with, SweepCommand, SweepSource};
pub use error::SweepError;
pub use fsutil::fnv1a_hex;
pub use manifest::{Axis, Manifest, Preset, SlurmOptions};
pub use plan::Task;
pub use task::Context;
