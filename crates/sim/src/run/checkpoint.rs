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

const MAGIC: &[u8; 8] = b"COLONYCK";
/// 2: State gained `step_scale` (the implicit step control).
const FORMAT: u32 = 2;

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
            pair_evaluations: self.pair_evaluations,
            last_dt: 0.0,
        }
    }
}

/// A checkpoint that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("cannot read checkpoint {path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path} is not a colony checkpoint (or was written by an incompatible version): {what}")]
    Format { path: String, what: String },
}

/// Write atomically (temporary file, sync, rename).
pub fn save(path: &Path, ck: &Checkpoint) -> std::io::Result<()> {
    let body = bincode::serialize(ck).map_err(|e| std::io::Error::other(e.to_string()))?;
    super::output::write_atomic(path, |w| {
        use std::io::Write;
        w.write_all(MAGIC)?;
        w.write_all(&FORMAT.to_le_bytes())?;
        w.write_all(&(body.len() as u64).to_le_bytes())?;
        w.write_all(&body)
    })
}

pub fn load(path: &Path) -> Result<Checkpoint, CheckpointError> {
    let ps = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| CheckpointError::Io { path: ps.clone(), source: e })?;
    let fmt = |what: &str| CheckpointError::Format { path: ps.clone(), what: what.to_string() };
    if bytes.len() < 20 || &bytes[..8] != MAGIC {
        return Err(fmt("bad magic"));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    if version != FORMAT {
        return Err(fmt(&format!("format {version}, expected {FORMAT}")));
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().unwrap()) as usize;
    if bytes.len() != 20 + len {
        return Err(fmt("truncated"));
    }
    bincode::deserialize(&bytes[20..]).map_err(|e| fmt(&e.to_string()))
}
