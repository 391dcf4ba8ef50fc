//! Running one task: `colony run` (then optionally `colony analyze`), log, lock, and the completion marker.
//!
//! Task directory layout:
//! ```text
//! tasks/0007/config.toml        the colony config (base + axis values)
//! tasks/0007/log.txt            stdout+stderr of every attempt, appended
//! tasks/0007/run/               colony run --out: run.json, trajectory.gsd, lineage.csv
//! tasks/0007/run/.colony.lock   colony run's own lock: held by the process writing the run (colony-format)
//! tasks/0007/run/analysis/      colony analyze --out: summary.json (when the manifest asks for analysis)
//! tasks/0007/lock               present while a process works on the task
//! tasks/0007/started.json       the config hash the run in run/ was started from (an interrupted run of
//!                               the same config is resumed from its checkpoint, not started again)
//! tasks/0007/done.json          completion marker (atomic; only after every stage succeeded)
//! tasks/0007/failed.json        why the last attempt failed
//! ```

use crate::error::SweepError;
use crate::fsutil::{create_dir_all, fnv1a_hex, write_atomic};
use crate::lock::{self, Acquire, Liveness, LockInfo};
use crate::manifest::Manifest;
use crate::plan::Task;
use crate::procs::{describe, supervise, ChildEnd};
use crate::signals::stop_requested;
use serde::{Deserialize, Serialize};
use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use colony_format::layout;
/// Config file of a task.
pub const CONFIG_FILE: &str = layout::TASK_CONFIG;
/// Log file of a task.
pub const LOG_FILE: &str = layout::TASK_LOG;
/// Completion marker.
pub const DONE_FILE: &str = layout::TASK_DONE;
/// Failure marker.
pub const FAILED_FILE: &str = layout::TASK_FAILED;
/// Start marker: the config hash of the run in progress.
pub const STARTED_FILE: &str = layout::TASK_STARTED;
/// `colony run --out` directory, relative to the task directory.
pub const RUN_DIR: &str = layout::TASK_RUN;
/// Files `colony run` must have produced for the task to count as complete.
pub const RUN_OUTPUTS: [&str; 3] = layout::RUN_OUTPUTS;
/// The run directory of the task in `task_dir` (its analysis and summary.json inside).
pub fn task_run(task_dir: &Path) -> layout::RunDir {
    layout::RunDir::new(task_dir.join(RUN_DIR))
}

/// How tasks are executed: which `colony` binary runs colonies, and which command line re-enters the
/// sweep (used in generated SLURM scripts as `<driver...> task MANIFEST --index I`).
#[derive(Debug, Clone)]
pub struct Context {
    /// The `colony` executable (`run` and `analyze` subcommands).
    pub colony_exe: PathBuf,
    /// Program and leading arguments that reach the sweep subcommands, e.g. `[colony, "sweep"]`.
    pub driver: Vec<OsString>,
    /// How long an interrupted child gets between SIGTERM and SIGKILL.
    pub grace: Duration,
    /// Threads per colony, exported to children as `RAYON_NUM_THREADS` unless that is already set
    /// (so N parallel colonies do not each start one thread per core). `None`: leave it to the child.
    pub threads_per_task: Option<usize>,
}

impl Context {
    /// The usual setup: the sweep is mounted as `colony sweep` in the same binary.
    pub fn new(colony_exe: &Path) -> Context {
        Context {
            colony_exe: colony_exe.to_path_buf(),
            driver: vec![colony_exe.as_os_str().to_owned(), "sweep".into()],
            grace: Duration::from_secs(5),
            threads_per_task: None,
        }
    }
}

/// The completion marker's content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DoneMarker {
    /// Task number.
    pub index: usize,
    /// FNV-1a hash of the config text the outputs were produced from.
    pub config_hash: String,
    /// Whether `colony analyze` ran too.
    pub analyzed: bool,
    /// Axis values (for humans and for aggregation without the manifest).
    pub params: serde_json::Map<String, serde_json::Value>,
    /// Wall time of the attempt that completed the task, seconds.
    pub seconds: f64,
}

/// The failure marker's content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedMarker {
    /// Task number.
    pub index: usize,
    /// `run` or `analyze` (or `outputs`, when `colony run` succeeded but files are missing).
    pub stage: String,
    /// Exit status or what is missing.
    pub reason: String,
    /// The task's log.
    pub log: PathBuf,
}

/// What a task's directory says about it.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskState {
    /// Complete for the current config (and analysed, if the manifest asks for it).
    Done,
    /// Colony complete for the current config, analysis still to run.
    NeedsAnalysis,
    /// A live process holds the lock (or one on another host that cannot be checked).
    Running(LockInfo),
    /// No live sweep process holds the task, but a `colony run` (this `LockInfo`, on this host) still
    /// writes its run directory: the child of a sweep that died without taking it along, or a run
    /// started by hand. A re-run skips the task until it ends.
    Orphaned(LockInfo),
    /// The last attempt failed.
    Failed(FailedMarker),
    /// Interrupted: its run of the current config stopped at a checkpoint, and the next attempt
    /// resumes it ([`resumable`]). Holds the run's progress at its last checkpoint.
    Resumable(RunProgress),
    /// Never run, interrupted before a checkpoint, or run for a different config (a stale marker).
    Missing,
}

/// How far an interrupted run got: its run.json at the last checkpoint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunProgress {
    /// Cells alive.
    pub cells: u64,
    /// Simulated time, l0/g.
    pub time: f64,
}

/// The progress recorded in the task's run.json, if it can be read.
fn run_progress(task: &Task) -> Option<RunProgress> {
    let text = std::fs::read_to_string(task_run(&task.dir).run_json()).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(RunProgress { cells: v.get("cells")?.as_u64()?, time: v.get("time")?.as_f64()? })
}

/// What [`run_task`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskOutcome {
    /// Nothing to do: the task was already complete.
    AlreadyDone,
    /// Ran and completed now.
    Done {
        /// Wall time, seconds.
        seconds: f64,
    },
    /// Ran and failed; the marker and log say why.
    Failed(FailedMarker),
    /// Someone else is working on it.
    Busy(LockInfo),
    /// A stop was requested: children were killed, no marker was written.
    Interrupted,
}

/// The hash that ties a marker to a config.
pub fn config_hash(task: &Task) -> String {
    fnv1a_hex(task.config_text().as_bytes())
}

/// The start marker's content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartedMarker {
    /// FNV-1a hash of the config text the run in `run/` was started from.
    pub config_hash: String,
}

/// Whether the task's run directory holds an interrupted run of the task's current config: a
/// start marker with its config hash and a checkpoint to resume from.
pub fn resumable(task: &Task) -> bool {
    let marker = std::fs::read_to_string(task.dir.join(STARTED_FILE))
        .ok()
        .and_then(|t| serde_json::from_str::<StartedMarker>(&t).ok());
    marker.is_some_and(|m| m.config_hash == config_hash(task)) && task_run(&task.dir).checkpoint().is_file()
}

/// Reads a task's completion marker if it is valid for the task's current config.
pub fn read_done(task: &Task) -> Option<DoneMarker> {
    let text = std::fs::read_to_string(task.dir.join(DONE_FILE)).ok()?;
    let m: DoneMarker = serde_json::from_str(&text).ok()?;
    (m.index == task.index && m.config_hash == config_hash(task)).then_some(m)
}

/// The state of a task as seen from its directory. `slurm_live` decides locks held on other hosts.
pub fn state(m: &Manifest, task: &Task, slurm_live: &dyn Fn(&str) -> Option<bool>) -> TaskState {
    if let Some(done) = read_done(task) {
        if done.analyzed || !m.analyze {
            return TaskState::Done;
        }
    }
    if let Some(Some(info)) = lock::read(&task.dir) {
        if lock::liveness(&info, slurm_live) != Liveness::Dead {
            return TaskState::Running(info);
        }
    }
    if let Some(info) = run_writer(&task.dir) {
        return TaskState::Orphaned(info);
    }
    if read_done(task).is_some() {
        return TaskState::NeedsAnalysis;
    }
    if let Ok(text) = std::fs::read_to_string(task.dir.join(FAILED_FILE)) {
        if let Ok(f) = serde_json::from_str::<FailedMarker>(&text) {
            return TaskState::Failed(f);
        }
    }
    if resumable(task) {
        if let Some(p) = run_progress(task) {
            return TaskState::Resumable(p);
        }
    }
    TaskState::Missing
}

/// The live process writing the run directory of the task in `task_dir`, if any: the holder recorded
/// in the run's `.colony.lock` (colony-format's `RunLock`), when it runs on this host with the same pid
/// and start time and the lock is held. (A holder on another host cannot be checked and is not reported.)
pub fn run_writer(task_dir: &Path) -> Option<LockInfo> {
    let run = task_run(task_dir);
    let h = colony_format::lock::holder(run.path())?;
    let info = LockInfo { host: h.host, pid: h.pid, start_time: h.start_time, slurm_job: None };
    // a `colony run` holds its lock for as long as it lives; the probe confirms it (and is made only
    // when the recorded holder still runs, so it never stands in the way of a run starting)
    let alive = lock::liveness(&info, &|_| None) == Liveness::Alive;
    (alive && colony_format::lock::is_held(run.path()) != Some(false)).then_some(info)
}

/// Converts a TOML value to JSON (datetimes become strings).
pub fn toml_to_json(v: &toml::Value) -> serde_json::Value {
    use serde_json::Value as J;
    match v {
        toml::Value::String(s) => J::String(s.clone()),
        toml::Value::Integer(i) => J::from(*i),
        toml::Value::Float(f) => serde_json::Number::from_f64(*f).map(J::Number).unwrap_or(J::Null),
        toml::Value::Boolean(b) => J::Bool(*b),
        toml::Value::Datetime(d) => J::String(d.to_string()),
        toml::Value::Array(a) => J::Array(a.iter().map(toml_to_json).collect()),
        toml::Value::Table(t) => J::Object(t.iter().map(|(k, v)| (k.clone(), toml_to_json(v))).collect()),
    }
}

/// Runs one task unless it is complete or held by another process.
///
/// Behaviour: writes `config.toml`, takes the lock, returns [`TaskOutcome::Busy`] if a `colony run` still
/// writes the task's run directory ([`run_writer`]: one that outlived its sweep) rather than start a
/// second one there, runs
/// `colony run --config <dir>/config.toml --out <dir>/run --force` after writing `started.json` (its config
/// hash) — or, when the run there is an interrupted one of the same config ([`resumable`]),
/// `colony run --resume <dir>/run`, falling back to a fresh start if the resume fails — (and, if the
/// manifest says `analyze = true`,
/// `colony analyze <dir>/run --out <dir>/run/analysis`) with output appended to `log.txt`, checks that the
/// run's files exist, and only then writes `done.json` atomically. A failing stage writes `failed.json` and
/// returns [`TaskOutcome::Failed`]. If a stop is requested at any point during the attempt, the children
/// are killed and reaped and no marker is written, so the task re-runs next time.
pub fn run_task(
    ctx: &Context,
    m: &Manifest,
    task: &Task,
    slurm_live: &dyn Fn(&str) -> Option<bool>,
) -> Result<TaskOutcome, SweepError> {
    let existing = read_done(task);
    if matches!(&existing, Some(d) if d.analyzed || !m.analyze) {
        return Ok(TaskOutcome::AlreadyDone);
    }
    if stop_requested() {
        return Ok(TaskOutcome::Interrupted);
    }
    create_dir_all(&task.dir)?;
    let _lock = match lock::acquire(&task.dir, slurm_live)? {
        Acquire::Held(l) => l,
        Acquire::Busy(info) => return Ok(TaskOutcome::Busy(info)),
    };
    // Re-check under the lock: another process may have finished it while we were deciding.
    let existing = read_done(task);
    if matches!(&existing, Some(d) if d.analyzed || !m.analyze) {
        return Ok(TaskOutcome::AlreadyDone);
    }
    // A `colony run` that outlived its sweep may still write the run directory: never start a second
    // writer there (it would be refused anyway, by the run directory's own lock).
    if let Some(info) = run_writer(&task.dir) {
        return Ok(TaskOutcome::Busy(info));
    }
    let started = Instant::now();
    let _ = std::fs::remove_file(task.dir.join(FAILED_FILE));
    let config_path = task.dir.join(CONFIG_FILE);
    write_atomic(&config_path, task.config_text().as_bytes())?;
    let log_path = task.dir.join(LOG_FILE);
    let run_dir = task.dir.join(RUN_DIR);
    let fail = |stage: &str, reason: String| -> Result<TaskOutcome, SweepError> {
        let f = FailedMarker { index: task.index, stage: stage.into(), reason, log: log_path.clone() };
        write_atomic(&task.dir.join(FAILED_FILE), serde_json::to_string_pretty(&f).expect("serializes").as_bytes())?;
        Ok(TaskOutcome::Failed(f))
    };

    if existing.is_none() {
        // A stale marker (other config) must not survive a partial re-run.
        let _ = std::fs::remove_file(task.dir.join(DONE_FILE));
        let mut resume = resumable(task);
        loop {
            let args: Vec<OsString> = if resume {
                vec!["run".into(), "--resume".into(), run_dir.clone().into()]
            } else {
                let started = StartedMarker { config_hash: config_hash(task) };
                let text = serde_json::to_string_pretty(&started).expect("serializes");
                write_atomic(&task.dir.join(STARTED_FILE), text.as_bytes())?;
                vec![
                    "run".into(),
                    "--config".into(),
                    config_path.clone().into(),
                    "--out".into(),
                    run_dir.clone().into(),
                    "--force".into(),
                ]
            };
            match stage(ctx, &log_path, &args)? {
                ChildEnd::Stopped => return Ok(TaskOutcome::Interrupted),
                ChildEnd::Exited(s) if !s.success() => {
                    // refused because another `colony run` took the run directory first: it is running, not failed
                    if let Some(info) = run_writer(&task.dir) {
                        return Ok(TaskOutcome::Busy(info));
                    }
                    if resume {
                        // a checkpoint that cannot be resumed: start the run again (the log says why)
                        resume = false;
                        continue;
                    }
                    return fail("run", describe(&s));
                }
                ChildEnd::Exited(_) => break,
            }
        }
        let missing: Vec<&str> = RUN_OUTPUTS.iter().copied().filter(|f| !run_dir.join(f).is_file()).collect();
        if !missing.is_empty() {
            return fail(
                "outputs",
                format!("colony run exited 0 but {} missing in {}", missing.join(", "), run_dir.display()),
            );
        }
    }
    if m.analyze {
        match run_analysis(ctx, task)? {
            StageEnd::Ok => {}
            StageEnd::Stopped => return Ok(TaskOutcome::Interrupted),
            StageEnd::Failed { stage, reason } => return fail(&stage, reason),
        }
    }
    // A stop that arrived while the last stage was finishing: leave the task unmarked (it re-runs).
    if stop_requested() {
        return Ok(TaskOutcome::Interrupted);
    }
    let seconds = started.elapsed().as_secs_f64() + existing.map(|e| e.seconds).unwrap_or(0.0);
    let marker = DoneMarker {
        index: task.index,
        config_hash: config_hash(task),
        analyzed: m.analyze,
        params: task.params.iter().map(|(k, v)| (k.clone(), toml_to_json(v))).collect(),
        seconds,
    };
    write_atomic(&task.dir.join(DONE_FILE), serde_json::to_string_pretty(&marker).expect("serializes").as_bytes())?;
    Ok(TaskOutcome::Done { seconds })
}

/// How a stage (`colony analyze`) ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StageEnd {
    /// Succeeded and produced its files.
    Ok,
    /// Failed: which stage and why.
    Failed {
        /// `analyze` or `outputs`.
        stage: String,
        /// Exit status or the missing file.
        reason: String,
    },
    /// A stop was requested; the child was killed.
    Stopped,
}

/// Runs `colony analyze <dir>/run --out <dir>/run/analysis` (into a fresh analysis directory), appending to
/// the task's log, and checks that `summary.json` exists.
pub fn run_analysis(ctx: &Context, task: &Task) -> Result<StageEnd, SweepError> {
    let run_dir = task.dir.join(RUN_DIR);
    let analysis = task_run(&task.dir).analysis();
    let _ = std::fs::remove_dir_all(&analysis);
    let args: Vec<OsString> = vec!["analyze".into(), run_dir.into(), "--out".into(), analysis.into()];
    Ok(match stage(ctx, &task.dir.join(LOG_FILE), &args)? {
        ChildEnd::Stopped => StageEnd::Stopped,
        ChildEnd::Exited(s) if !s.success() => StageEnd::Failed { stage: "analyze".into(), reason: describe(&s) },
        ChildEnd::Exited(_) if !task_run(&task.dir).summary().is_file() => StageEnd::Failed {
            stage: "outputs".into(),
            reason: format!("colony analyze exited 0 but {} is missing", task_run(&task.dir).summary().display()),
        },
        ChildEnd::Exited(_) => StageEnd::Ok,
    })
}

/// Runs `colony_exe args...` with stdout and stderr appended to the log, under supervision.
fn stage(ctx: &Context, log_path: &Path, args: &[OsString]) -> Result<ChildEnd, SweepError> {
    let mut log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(log_path)
        .map_err(|e| SweepError::io("opening log", log_path, e))?;
    let shown: Vec<String> = args.iter().map(|a| a.to_string_lossy().into_owned()).collect();
    let when = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    writeln!(log, "=== [unix {when}] {} {}", ctx.colony_exe.display(), shown.join(" "))
        .map_err(|e| SweepError::io("writing log", log_path, e))?;
    let out = log.try_clone().map_err(|e| SweepError::io("opening log", log_path, e))?;
    let mut cmd = Command::new(&ctx.colony_exe);
    cmd.args(args).stdin(Stdio::null()).stdout(out).stderr(log);
    if let Some(n) = ctx.threads_per_task {
        if std::env::var_os("RAYON_NUM_THREADS").is_none() {
            cmd.env("RAYON_NUM_THREADS", n.max(1).to_string());
        }
    }
    supervise(cmd, &ctx.colony_exe.display().to_string(), ctx.grace)
}
