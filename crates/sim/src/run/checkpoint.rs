//! Checkpoints: the whole state, bit for bit, written atomically.
//!
//! A checkpoint is taken right after a frame is committed to the trajectory,
//! so it records how many frames the trajectory must hold. Resuming truncates
//! the trajectory to that count (dropping a frame written after the
//! checkpoint, if the run was killed between the two) and continues from the
//! state, which reproduces the uninterrupted run exactly (see
//! `Simulation::rebuild_neighbors` for why the order of sums also matches).

use crate::colony::State;
use crate::params::Params;
use crate::simulation::Stats;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Everything a resumed run needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    pub params: Params,
    pub state: State,
    /// frames committed to the trajectory at the time of the checkpoint
    pub frames_written: u64,
    /// index k of the last frame time t_k = k·frame_interval that was written
    pub frame_index: u64,
    pub steps: u64,
    pub rebuilds: u64,
    pub divisions: u64,
    pub pair_evaluations: u64,
    /// wall time spent before this checkpoint, over all sessions (s)
    pub wall_time: f64,
    pub start_time: String,
    /// the run reached its end (the final frame is written)
    pub complete: bool,
}

impl Checkpoint {
    pub fn stats(&self) -> Stats {
        // refreshes are a diagnostic of the session only (not in the checkpoint)
        Stats {
            steps: self.steps,
            rebuilds: self.rebuilds,
            refreshes: 0,
            divisions: self.divisions,
            removals: 0,
            pair_evaluations: self.pair_evaluations,
            last_dt: 0.0,
            nutrient_seconds: 0.0,
            nutrient_parts: Default::default(),
        }
    }
}

/// A checkpoint that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error(transparent)]
    Envelope(#[from] colony_format::CheckpointError),
    #[error("{path}: the checkpoint's state cannot be decoded: {what}")]
    Body { path: String, what: String },
    #[error("{path}: {what}")]
    Mismatch { path: String, what: String },
}

/// Write atomically (temporary file, sync, rename), in colony-format's envelope.
pub fn save(path: &Path, ck: &Checkpoint) -> std::io::Result<()> {
    let body = bincode::serialize(ck).map_err(|e| std::io::Error::other(e.to_string()))?;
    colony_format::checkpoint::save(path, &params_hash(&ck.params), &body)
}

/// Read and verify: the envelope (format, length, checksum), then that the state's parameter
/// table is the one the envelope names.
pub fn load(path: &Path) -> Result<Checkpoint, CheckpointError> {
    let env = colony_format::checkpoint::load(path)?;
    let ps = path.display().to_string();
    let ck: Checkpoint =
        bincode::deserialize(&env.body).map_err(|e| CheckpointError::Body { path: ps.clone(), what: e.to_string() })?;
    if params_hash(&ck.params) != env.params_hash {
        return Err(CheckpointError::Mismatch {
            path: ps,
            what: "the state's parameters do not match the checkpoint's parameter hash".into(),
        });
    }
    Ok(ck)
}

/// The parameter hash of run.json and the checkpoint envelope.
pub fn params_hash(p: &Params) -> String {
    colony_format::run_json::params_hash(p)
}
