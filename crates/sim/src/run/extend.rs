//! Extending a run: new stopping limits (`max_cells`, `max_time`) for a run on disk, so that a
//! complete colony grows on from its last state instead of being grown again from one rod.
//!
//! The run continues from its last checkpoint (for a complete run: the final state, taken
//! right after its last frame) with the new limits; nothing else of the parameters changes.
//! The frames already written stay byte for byte, and the continuation is deterministic (the
//! same extension of the same run writes the same bytes, resumable like any run). It is not
//! the run that had the larger limit from the start: that one wrote no frame where the old
//! limit stopped this one, and a frame rebuilds the neighbour list into canonical order, which
//! changes the order of later sums (docs/OUTPUT.md, "Extending a run").
//!
//! The commit point is run.json: written with the new limits and the extension's record before
//! any step, atomically. Killed before it, the run is as it was; after it, `--resume` continues
//! the extension ([`is_pending`] recognises a checkpoint not yet rewritten with the new limits).

use super::checkpoint::Checkpoint;
use super::{check_trajectory, inspect, reopen, stop_reason, Progress, RunError, RunSummary};
use crate::params::{Params, ParamsError};
use colony_format::lock::RunLock;
use colony_format::run_json::{rfc3339, Extension, RunStatus};
use std::path::Path;
use std::time::SystemTime;

/// The new limits; at least one is given.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits {
    pub max_cells: Option<u64>,
    pub max_time: Option<f64>,
}

/// Why a run cannot be extended as asked.
#[derive(Debug, thiserror::Error)]
pub enum ExtendError {
    #[error("no new limit: give max_cells or max_time (or both)")]
    NoLimit,
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error("max_cells = {asked}: the colony already has {cells} cells; expected more than {cells}")]
    CellsNotBeyond { asked: u64, cells: usize },
    #[error("max_time = {asked}: the run is already at t = {time:.4} l0/g; expected a later time")]
    TimeNotBeyond { asked: f64, time: f64 },
    #[error("the run would stop at once with these limits: {0}")]
    StillStopped(String),
    #[error(transparent)]
    Run(#[from] RunError),
}

impl ExtendError {
    /// Whether the caller's input is at fault (the limits, or the run directory named), rather
    /// than the machine (a write failure, a lock held by another writer).
    pub fn is_bad_input(&self) -> bool {
        match self {
            ExtendError::Run(RunError::Checkpoint(_)) => true,
            ExtendError::Run(_) => false,
            _ => true,
        }
    }
}

/// Raise the limits of the run in `out` and continue it (see the module documentation). Every
/// check comes before anything is written, and before the directory's lock is taken: a refused
/// extension leaves the directory as it was, its lock file included.
pub fn extend(
    out: &Path,
    limits: &Limits,
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<RunSummary, ExtendError> {
    plan(out, limits)?;
    let _lock = RunLock::acquire(out).map_err(RunError::from)?;
    // read again under the lock: another writer may have moved the run on
    let (mut ck, recorded, params) = plan(out, limits)?;
    let mut extensions = recorded.map(|r| r.extensions).unwrap_or_default();
    extensions.push(Extension {
        frames: ck.frames_written,
        time: ck.state.time,
        cells: ck.state.colony.len(),
        from_max_cells: ck.params.max_cells,
        from_max_time: ck.params.max_time,
        max_cells: params.max_cells,
        max_time: params.max_time,
        date: rfc3339(SystemTime::now()),
    });
    ck.params = params;
    ck.complete = false;
    let d = reopen(out, &ck, extensions, progress)?;
    d.write_run_json(&d.summary(RunStatus::Running, String::new(), None)).map_err(ExtendError::Run)?;
    Ok(d.run(false)?)
}

/// The run's checkpoint and run.json, and its parameters with the new limits, once every check
/// has passed: the limits are valid, beyond where the run stands, and let it go on; the
/// trajectory holds the checkpoint's frames. Reads only.
fn plan(out: &Path, limits: &Limits) -> Result<(Checkpoint, Option<RunSummary>, Params), ExtendError> {
    if limits.max_cells.is_none() && limits.max_time.is_none() {
        return Err(ExtendError::NoLimit);
    }
    let (ck, recorded) = inspect(out)?;
    let mut params = ck.params.clone();
    if let Some(n) = limits.max_cells {
        params.max_cells = n;
    }
    if let Some(t) = limits.max_time {
        params.max_time = t;
    }
    params.validate()?;
    let cells = ck.state.colony.len();
    if let Some(asked) = limits.max_cells.filter(|&n| n <= cells as u64) {
        return Err(ExtendError::CellsNotBeyond { asked, cells });
    }
    if let Some(asked) = limits.max_time.filter(|&t| t <= ck.state.time) {
        return Err(ExtendError::TimeNotBeyond { asked, time: ck.state.time });
    }
    if let Some(reason) = stop_reason(&params, &ck.state) {
        return Err(ExtendError::StillStopped(reason));
    }
    check_trajectory(out, &ck)?;
    Ok((ck, recorded, params))
}

/// Whether run.json `r` records an extension that its checkpoint, with parameters `ck`, does not
/// hold yet: the two tables differ only in the limits, and run.json's are its last extension's.
pub(super) fn is_pending(ck: &Params, r: &RunSummary) -> bool {
    let Some(last) = r.extensions.last() else { return false };
    let limits_match = r.params.max_cells == last.max_cells && r.params.max_time == last.max_time;
    let with_limits = Params { max_cells: r.params.max_cells, max_time: r.params.max_time, ..ck.clone() };
    limits_match && r.status == RunStatus::Running && with_limits == r.params
}
