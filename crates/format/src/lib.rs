//! `colony-format`: the run directory, owned in one place.
//!
//! A `colony run` directory is the interface between the engine, the analysis, the figures
//! and the sweeps (docs/OUTPUT.md). This crate defines every file of it and is the only code
//! that encodes or decodes them; it depends on the GSD layer and serde, not on the engine, so
//! readers stay independent of the simulation.
//!
//! | what | where |
//! |---|---|
//! | file names, sweep task layout, run discovery | [`layout`] |
//! | rods of one frame ⇄ hoomd GSD frame (validating on read) | [`frame`], [`codec`], [`trajectory`] |
//! | `run.json` (typed, versioned) | [`run_json`] |
//! | `lineage.csv` writer and reader | [`lineage`] (on the CSV tokenizer of [`csv`]) |
//! | `checkpoint.bin` envelope (version, parameter hash, checksum) | [`checkpoint`] |
//! | atomic file replacement; removing what a failed command wrote (`NewOutputs`) | [`fsutil`] |
//! | one writer per run directory (`.colony.lock`) | [`lock`] |
//! | the nutrient field per frame (`nutrient/NNNNNN.npy` + grid JSON) | [`nutrient`] |
//!
//! Adding a per-cell quantity means one field in [`frame::CellFrame`] with its line in
//! [`codec::encode`] and [`codec::decode`] (ARCHITECTURE.md, "How to add a per-cell quantity").

pub mod checkpoint;
pub mod codec;
pub mod csv;
pub mod error;
pub mod frame;
pub mod fsutil;
pub mod layout;
pub mod lineage;
pub mod lock;
pub mod nutrient;
pub mod run_json;
pub mod trajectory;

pub use checkpoint::{CheckpointEnvelope, CheckpointError};
pub use error::FrameError;
pub use frame::CellFrame;
pub use layout::RunDir;
pub use lineage::{LineageRow, RemovalReason};
pub use lock::{LockError, LockHolder, RunLock};
pub use run_json::{RunJson, RunJsonError, RUN_JSON_FORMAT};
pub use trajectory::TrajectoryReader;
