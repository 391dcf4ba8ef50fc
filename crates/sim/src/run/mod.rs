//! A run on disk: frames, lineage, checkpoints, run.json, and resuming.
//!
//! Loop: advance to the next frame time t_k = k·frame_interval (or to
//! max_time, or until the colony reaches max_cells), rebuild the neighbour
//! list, check the state, commit the frame, and every `checkpoint_every`
//! frames write the lineage, a checkpoint and run.json (each atomically).
//! The last frame always holds the final state. Killing the process at any
//! moment leaves a valid trajectory (GSD frames are committed in the spec's
//! safe order), a valid lineage and a checkpoint to resume from.
//!
//! One writer per directory: a run holds the directory's [`RunLock`] while it
//! writes ([`start`] takes it from the caller, who needs it before clearing the
//! directory; [`resume`] takes it itself). A resumed run ends with the same
//! bytes in trajectory.gsd and lineage.csv, and the same counters in run.json,
//! as one never interrupted (docs/OUTPUT.md).

pub mod checkpoint;
pub mod extend;
pub mod fresh;
pub mod output;

pub use extend::{extend, ExtendError, Limits};
pub use fresh::{prepare_fresh, FreshDirError};

use crate::colony::State;
use crate::initial::InitialError;
use crate::params::Params;
use crate::simulation::{SimError, Simulation};
use checkpoint::{Checkpoint, CheckpointError};
use colony_format::fsutil::write_atomic;
use colony_format::layout::{CHECKPOINT, FAILURE_GSD, LINEAGE, RUN_JSON, TRAJECTORY};
use colony_format::lock::{LockError, RunLock};
use colony_format::run_json::{self, rfc3339, Extension, RunJson, RunStatus, RUN_JSON_FORMAT};
use colony_format::trajectory;
use colony_gsd::{GsdError, GsdReader, GsdWriter};
use std::path::{Path, PathBuf};
use std::time::{Instant, SystemTime};

/// What can stop a run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error(transparent)]
    Gsd(#[from] GsdError),
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    #[error(transparent)]
    Initial(#[from] InitialError),
    #[error(transparent)]
    Locked(#[from] LockError),
    #[error(
        "numerical failure: {0} (the trajectory ends with the last good frame; the failing state is in failure.gsd)"
    )]
    Sim(#[from] SimError),
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |e| RunError::Io { path: path.display().to_string(), source: e }
}

/// Progress, reported about twice a second and at every frame.
#[derive(Clone, Debug)]
pub struct Progress {
    pub cells: usize,
    pub max_cells: u64,
    pub time: f64,
    pub max_time: f64,
    pub steps: u64,
    pub frames: u64,
    /// steps per wall second in this session
    pub steps_per_second: f64,
    pub last_dt: f64,
    /// with `[active_set]`: the cells awake (not asleep) now; `None` without an active set
    pub awake: Option<usize>,
}

/// The end of a run, as written to run.json (colony-format's typed run.json).
pub type RunSummary = RunJson<Params>;

struct Driver<'p> {
    sim: Simulation,
    out: PathBuf,
    gsd: GsdWriter,
    frames_written: u64,
    frame_index: u64,
    wall_before: f64,
    session: Instant,
    session_steps0: u64,
    start_time: String,
    /// the run's earlier extensions ([`extend`]), carried into every run.json
    extensions: Vec<Extension>,
    progress: &'p mut (dyn FnMut(&Progress) + Send),
}

/// Start a fresh run in the directory of `lock` (which must hold no run) from
/// `state` (see [`crate::initial::initial_state`]; building it first lets a
/// caller reject a bad initial condition before anything is written). The
/// caller holds the directory's lock, taken before it cleared the directory.
pub fn start(
    params: Params,
    state: State,
    lock: &RunLock,
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<RunSummary, RunError> {
    let out = lock.dir();
    let gsd_path = out.join(TRAJECTORY);
    let gsd = trajectory::create(&gsd_path, &format!("colony {}", env!("CARGO_PKG_VERSION")))?;
    let sim = Simulation::new(params, state);
    let d = Driver {
        sim,
        out: out.to_path_buf(),
        gsd,
        frames_written: 0,
        frame_index: 0,
        wall_before: 0.0,
        session: Instant::now(),
        session_steps0: 0,
        start_time: rfc3339(SystemTime::now()),
        extensions: Vec::new(),
        progress,
    };
    d.run(true)
}

/// Continue the run in `out` from its checkpoint. A complete run is left as it
/// is: nothing is written, and no lock is taken. Otherwise the directory's lock
/// is taken (a second writer fails with [`RunError::Locked`]) before anything
/// is written, and the checkpoint is read again under it.
pub fn resume(out: &Path, progress: &mut (dyn FnMut(&Progress) + Send)) -> Result<RunSummary, RunError> {
    if let Some(done) = already_complete(&inspect(out)?) {
        return Ok(done);
    }
    let _lock = RunLock::acquire(out)?;
    // another writer may have moved the run on (or finished it) before we held the lock
    let found = inspect(out)?;
    if let Some(done) = already_complete(&found) {
        return Ok(done);
    }
    let (ck, recorded) = found;
    check_trajectory(out, &ck)?;
    let extensions = recorded.map(|r| r.extensions).unwrap_or_default();
    let d = reopen(out, &ck, extensions, progress)?;
    if ck.complete && d.done().is_some() {
        // killed between the final checkpoint and its run.json
        let s = d.summary(RunStatus::Complete, d.done().unwrap_or_default(), None);
        d.write_run_json(&s)?;
        return Ok(s);
    }
    d.run(false)
}

/// The trajectory must hold the checkpoint's frames and be this run's: its frame at the
/// checkpoint is the checkpoint's state. Reads only.
fn check_trajectory(out: &Path, ck: &Checkpoint) -> Result<(), RunError> {
    let ck_path = out.join(CHECKPOINT);
    let gsd_path = out.join(TRAJECTORY);
    let reader = GsdReader::open(&gsd_path)?;
    let have = reader.frame_count();
    if have < ck.frames_written {
        return Err(CheckpointError::Mismatch {
            path: ck_path.display().to_string(),
            what: format!(
                "it was taken after frame {} but {} holds {have} frames",
                ck.frames_written,
                gsd_path.display()
            ),
        }
        .into());
    }
    if ck.frames_written > 0 && !same_frame(&reader, ck.frames_written - 1, ck)? {
        return Err(CheckpointError::Mismatch {
            path: ck_path.display().to_string(),
            what: format!(
                "frame {} of {} is not the checkpoint's state (a trajectory from another run?)",
                ck.frames_written - 1,
                gsd_path.display()
            ),
        }
        .into());
    }
    Ok(())
}

/// The writer of a checked run continued from its checkpoint `ck` (with `ck.params`, which
/// an extension has given new limits): the trajectory and the nutrient frames cut back to the
/// checkpoint, as the uninterrupted writer had them, and the simulation as that frame left it.
fn reopen<'p>(
    out: &Path,
    ck: &Checkpoint,
    extensions: Vec<Extension>,
    progress: &'p mut (dyn FnMut(&Progress) + Send),
) -> Result<Driver<'p>, RunError> {
    let gsd = GsdWriter::open_truncated(out.join(TRAJECTORY), ck.frames_written)?;
    // the nutrient frames likewise: none from after the checkpoint, no interrupted temporaries
    let run_dir = colony_format::RunDir::new(out.to_path_buf());
    colony_format::nutrient::clean_after(&run_dir, ck.frames_written).map_err(io_err(&run_dir.nutrient_dir()))?;
    let mut sim = Simulation::new(ck.params.clone(), ck.state.clone());
    // the list and forces as the checkpointed frame left them (`Driver::frame`), and the
    // counters as they were then: the rebuild and force evaluation of this restart are not
    // the run's (the uninterrupted run made neither), so run.json counts the same
    sim.rebuild_neighbors();
    sim.refresh()?;
    sim.stats = ck.stats();
    let steps0 = sim.stats.steps;
    Ok(Driver {
        sim,
        out: out.to_path_buf(),
        gsd,
        frames_written: ck.frames_written,
        frame_index: ck.frame_index,
        wall_before: ck.wall_time,
        session: Instant::now(),
        session_steps0: steps0,
        start_time: ck.start_time.clone(),
        extensions,
        progress,
    })
}

/// Whether frame `k` of the trajectory is the frame of the checkpoint's state, as the run wrote
/// it (the checkpoint is taken right after that frame is committed).
fn same_frame(reader: &GsdReader, k: u64, ck: &Checkpoint) -> Result<bool, RunError> {
    let sorted = |mut f: colony_gsd::hoomd::HoomdFrame| {
        f.log_particles.sort_by(|a, b| a.0.cmp(&b.0));
        f.log_scalars.sort_by(|a, b| a.0.cmp(&b.0));
        f
    };
    let stored = sorted(colony_gsd::hoomd::read_frame(reader, k)?);
    let expected = sorted(colony_format::codec::encode(&output::cell_frame(&ck.state, &ck.params)));
    Ok(stored == expected)
}

/// The checkpoint of the run in `out` (verified, and checked to hold run.json's parameters)
/// and its run.json, if readable. An extension whose run.json was written but no checkpoint
/// since ([`extend`]: run.json's parameters are the checkpoint's with other limits, and its
/// last extension names them) is taken up: the checkpoint is returned with run.json's limits.
fn inspect(out: &Path) -> Result<(Checkpoint, Option<RunSummary>), RunError> {
    let ck_path = out.join(CHECKPOINT);
    let mut ck = checkpoint::load(&ck_path)?;
    let recorded = run_json::read::<Params>(&out.join(RUN_JSON)).ok();
    if let Some(r) = &recorded {
        let hash = checkpoint::params_hash(&ck.params);
        if r.params_hash.as_ref().is_some_and(|h| *h != hash) {
            if !extend::is_pending(&ck.params, r) {
                return Err(CheckpointError::Mismatch {
                    path: ck_path.display().to_string(),
                    what: format!(
                        "its parameters are not those of {RUN_JSON} in the same directory (copied from another run?)"
                    ),
                }
                .into());
            }
            ck.params = r.params.clone();
        }
    }
    Ok((ck, recorded))
}

/// When the checkpoint and run.json both say the run is complete: its run.json with the stop
/// reason "already complete"; `None` when there is work to do.
fn already_complete((ck, recorded): &(Checkpoint, Option<RunSummary>)) -> Option<RunSummary> {
    recorded
        .as_ref()
        .filter(|r| ck.complete && r.status == RunStatus::Complete)
        .map(|r| RunSummary { stop_reason: "already complete".into(), ..r.clone() })
}

/// Why a run with `p` stops at `state`, or `None` while it goes on.
fn stop_reason(p: &Params, state: &State) -> Option<String> {
    let cells = state.colony.len();
    if cells == 0 {
        // every cell died or flowed out (only a run that removes cells gets here)
        Some("no live cells left".into())
    } else if cells as u64 >= p.max_cells {
        Some(format!("reached max_cells = {}", p.max_cells))
    } else if state.time >= p.max_time {
        Some(format!("reached max_time = {}", p.max_time))
    } else {
        None
    }
}

impl Driver<'_> {
    fn done(&self) -> Option<String> {
        stop_reason(&self.sim.params, &self.sim.state)
    }

    fn wall(&self) -> f64 {
        self.wall_before + self.session.elapsed().as_secs_f64()
    }

    fn report(&mut self) {
        let secs = self.session.elapsed().as_secs_f64().max(1e-9);
        let awake = self.sim.params.active_set.map(|a| crate::active_set::awake_count(&self.sim.state.colony, &a));
        let p = Progress {
            cells: self.sim.num_cells(),
            max_cells: self.sim.params.max_cells,
            time: self.sim.state.time,
            max_time: self.sim.params.max_time,
            steps: self.sim.stats.steps,
            frames: self.frames_written,
            steps_per_second: (self.sim.stats.steps - self.session_steps0) as f64 / secs,
            last_dt: self.sim.stats.last_dt,
            awake,
        };
        (self.progress)(&p);
    }

    /// The loop runs on a worker thread of the current rayon pool, so parallel
    /// loops that do not split (small colonies) run inline instead of waking a
    /// worker and parking the caller on every call.
    fn run(self, fresh: bool) -> Result<RunSummary, RunError> {
        let mut slot = Some(self);
        let mut out = None;
        rayon::scope(|_| out = Some(slot.take().unwrap().run_loop(fresh)));
        out.unwrap()
    }

    fn run_loop(mut self, fresh: bool) -> Result<RunSummary, RunError> {
        match self.run_frames(fresh) {
            Err(e @ (RunError::Io { .. } | RunError::Gsd(_))) => {
                // a write failed (a full disk, a file-size limit): run.json says so, as far as it
                // still can be written — it is small, and may fit where a frame did not
                let s = self.summary(RunStatus::Failed, "write failure".into(), Some(e.to_string()));
                let _ = self.write_run_json(&s);
                Err(e)
            }
            other => other,
        }
    }

    fn run_frames(&mut self, fresh: bool) -> Result<RunSummary, RunError> {
        if fresh {
            self.frame()?;
            self.nutrient_frame(false)?;
            self.checkpoint(false)?;
        }
        let mut last_report = Instant::now();
        while self.done().is_none() {
            let p = &self.sim.params;
            let t_frame = (self.frame_index + 1) as f64 * p.frame_interval;
            let t_next = t_frame.min(p.max_time);
            let max_cells = p.max_cells as usize;
            while self.sim.state.time < t_next && self.sim.num_cells() < max_cells && self.sim.num_cells() > 0 {
                if let Err(e) = self.sim.step_toward(t_next) {
                    return Err(self.fail(e));
                }
                if self.sim.stats.steps.is_multiple_of(64) && last_report.elapsed().as_secs_f64() > 0.5 {
                    self.report();
                    last_report = Instant::now();
                }
            }
            if self.sim.state.time == t_frame {
                self.frame_index += 1;
            }
            self.frame()?;
            let finished = self.done().is_some();
            self.nutrient_frame(finished)?;
            if finished || self.frames_written.is_multiple_of(self.sim.params.checkpoint_every) {
                self.checkpoint(finished)?;
            }
            self.report();
        }
        let reason = self.done().unwrap_or_default();
        Ok(self.summary(RunStatus::Complete, reason, None))
    }

    /// Rebuild the list (canonical memory order), check the state, commit a frame.
    fn frame(&mut self) -> Result<(), RunError> {
        self.sim.rebuild_neighbors();
        if let Err(e) = self.sim.refresh() {
            return Err(self.fail(e));
        }
        let f = output::cell_frame(&self.sim.state, &self.sim.params);
        trajectory::write_frame(&mut self.gsd, &f, self.frames_written == 0)?;
        self.frames_written += 1;
        Ok(())
    }

    /// With a nutrient field, write it for the frame just committed: every `output_every`-th
    /// frame and the last (docs/OUTPUT.md, "nutrient/").
    fn nutrient_frame(&self, last: bool) -> Result<(), RunError> {
        let (Some(n), Some(f)) = (&self.sim.params.nutrient, &self.sim.state.nutrient) else { return Ok(()) };
        let frame = self.frames_written - 1;
        if n.output_every == 0 || !(frame.is_multiple_of(n.output_every) || last) {
            return Ok(());
        }
        let grid = output::nutrient_grid(f, n, frame, self.sim.state.time);
        let run = colony_format::RunDir::new(self.out.clone());
        colony_format::nutrient::write_frame(&run, &grid, &f.c).map_err(io_err(&run.nutrient_dir()))
    }

    fn checkpoint(&mut self, complete: bool) -> Result<(), RunError> {
        let lin = self.out.join(LINEAGE);
        let strain_column = output::has_strain_table(&self.sim.params);
        let removal_columns = self.sim.params.removes_cells();
        write_atomic(&lin, |w| self.sim.state.lineage.write_csv_with_removal(w, strain_column, removal_columns))
            .map_err(io_err(&lin))?;
        let st = &self.sim.stats;
        let ck = Checkpoint {
            params: self.sim.params.clone(),
            state: self.sim.state.clone(),
            frames_written: self.frames_written,
            frame_index: self.frame_index,
            steps: st.steps,
            rebuilds: st.rebuilds,
            divisions: st.divisions,
            pair_evaluations: st.pair_evaluations,
            wall_time: self.wall(),
            start_time: self.start_time.clone(),
            complete,
        };
        let ckp = self.out.join(CHECKPOINT);
        checkpoint::save(&ckp, &ck).map_err(io_err(&ckp))?;
        let (status, reason) = if complete {
            (RunStatus::Complete, self.done().unwrap_or_default())
        } else {
            (RunStatus::Running, String::new())
        };
        self.write_run_json(&self.summary(status, reason, None))
    }

    fn write_run_json(&self, s: &RunSummary) -> Result<(), RunError> {
        let p = self.out.join(RUN_JSON);
        run_json::write(&p, s).map_err(io_err(&p))
    }

    /// Record a numerical failure: failure.gsd holds the failing state, run.json the error.
    fn fail(&mut self, e: SimError) -> RunError {
        let fpath = self.out.join(FAILURE_GSD);
        if let Ok(mut w) = trajectory::create(&fpath, "colony failure dump") {
            let _ = trajectory::write_frame(&mut w, &output::cell_frame(&self.sim.state, &self.sim.params), true);
        }
        let s = self.summary(RunStatus::Failed, "numerical failure".into(), Some(e.to_string()));
        let _ = self.write_run_json(&s);
        RunError::Sim(e)
    }

    fn summary(&self, status: RunStatus, stop_reason: String, error: Option<String>) -> RunSummary {
        let st = &self.sim.stats;
        let (deaths, outflows) = crate::removal::counts(&self.sim.state);
        let removes = self.sim.params.removes_cells();
        RunSummary {
            format_version: RUN_JSON_FORMAT,
            colony_version: env!("CARGO_PKG_VERSION").into(),
            status,
            stop_reason,
            params: self.sim.params.clone(),
            params_hash: Some(checkpoint::params_hash(&self.sim.params)),
            seed: self.sim.params.seed,
            integrator: match self.sim.params.integrator {
                crate::params::IntegratorKind::Explicit => "explicit",
                crate::params::IntegratorKind::Implicit => "implicit",
            }
            .into(),
            threads: rayon::current_num_threads(),
            start_time: self.start_time.clone(),
            end_time: rfc3339(SystemTime::now()),
            wall_time_s: self.wall(),
            steps: st.steps,
            cells: self.sim.num_cells(),
            cells_ever: self.sim.state.lineage.next_id(),
            time: self.sim.state.time,
            frames: self.frames_written,
            divisions: st.divisions,
            neighbor_rebuilds: st.rebuilds,
            pair_evaluations: st.pair_evaluations,
            error,
            geometry: (!self.sim.params.walls.is_empty()).then(|| crate::walls::geometry_json(&self.sim.params.walls)),
            deaths: removes.then_some(deaths),
            outflows: removes.then_some(outflows),
            extensions: self.extensions.clone(),
        }
    }
}
