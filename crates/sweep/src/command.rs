//! The sweep commands (`colony sweep plan|run|task|slurm|status|aggregate`) as plain values, and
//! their dispatcher. The `colony` binary parses its arguments into [`SweepCommand`].

use crate::aggregate::run_aggregate;
use crate::error::SweepError;
use crate::fsutil::{create_dir_all, write_atomic};
use crate::manifest::{Manifest, Preset};
use crate::plan::{expand, format_table, task};
use crate::pool::run_pool;
use crate::signals::{install, interrupted_exit_code};
use crate::slurm::{squeue_alive, submit, write_scripts};
use crate::status::status;
use crate::task::{run_task, Context, TaskOutcome};
use std::path::{Path, PathBuf};

/// Which sweep: a manifest file or a built-in preset (one of the two).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepSource {
    /// The sweep manifest (TOML: [base], [axes], out, optional [slurm], analyze).
    pub manifest: Option<PathBuf>,
    /// A built-in manifest instead of a file.
    pub preset: Option<Preset>,
    /// Output root, overriding the manifest's `out` (relative to the current directory).
    pub out: Option<PathBuf>,
}

impl SweepSource {
    /// Loads and validates the manifest.
    pub fn load(&self) -> Result<Manifest, SweepError> {
        match (&self.manifest, self.preset) {
            (Some(p), _) => Manifest::load(p, self.out.as_deref()),
            (None, Some(p)) => Manifest::preset(p, self.out.as_deref()),
            (None, None) => Err(SweepError::invalid("manifest", "give a manifest file or --preset")),
        }
    }
}

/// `colony sweep` subcommands.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SweepCommand {
    /// Print the task table (index, axis values, directory) without running anything.
    Plan {
        source: SweepSource,
        /// Also write the resolved manifest (absolute `out`) to this file, e.g. to edit a preset.
        write: Option<PathBuf>,
    },
    /// Run the sweep on this machine, skipping complete tasks.
    Run {
        source: SweepSource,
        /// Number of colonies run at once (default: the number of CPUs).
        jobs: Option<usize>,
    },
    /// Run one task (what each SLURM array task does).
    Task {
        source: SweepSource,
        /// Task number (0-based; the SLURM array index).
        index: usize,
    },
    /// Write the SLURM job-array and aggregation scripts under <out>/slurm/, optionally submit them.
    Slurm {
        source: SweepSource,
        /// Submit with `sbatch --parsable` (array, then aggregation with --dependency=afterok).
        submit: bool,
        /// Do not write or submit the aggregation job.
        no_aggregate: bool,
    },
    /// Report done / running / failed / missing tasks (exit code 0 only when all are done).
    Status {
        source: SweepSource,
        /// Print the report as JSON.
        json: bool,
        /// Do not ask squeue.
        no_squeue: bool,
    },
    /// Analyse finished tasks lacking a summary, then write the across-run tables to <out>/aggregate/.
    Aggregate {
        source: SweepSource,
        /// Do not run `colony analyze` for finished tasks without summary.json (leave them out).
        no_analyze: bool,
        /// Do not draw the aspect-ratio figures (`colony figures <out>` into <out>/aggregate/figures).
        no_figures: bool,
    },
}

/// Runs a sweep command with the `colony` binary at `colony_exe`, assuming the sweep is mounted as
/// `colony sweep` in that binary (which is what generated SLURM scripts call back).
///
/// Returns the process exit code: 0 on success, 1 if a task failed (or, for `status`, if the sweep is not
/// complete), 128+signal if interrupted. Problems with the sweep itself are `Err`.
pub fn execute(cmd: SweepCommand, colony_exe: &Path) -> Result<i32, SweepError> {
    execute_with(cmd, &Context::new(colony_exe))
}

/// [`execute`] with an explicit [`Context`] (another driver command line, another SIGTERM grace period).
pub fn execute_with(cmd: SweepCommand, ctx: &Context) -> Result<i32, SweepError> {
    match cmd {
        SweepCommand::Plan { source, write } => {
            let m = source.load()?;
            let tasks = expand(&m)?;
            print!("{}", format_table(&m, &tasks));
            println!("{} tasks; output root {}", tasks.len(), m.root.display());
            if let Some(p) = write {
                write_atomic(&p, m.to_toml_string().as_bytes())?;
            }
            Ok(0)
        }
        SweepCommand::Run { source, jobs } => {
            let m = source.load()?;
            check_exe(ctx)?;
            install();
            let tasks = expand(&m)?;
            freeze(&m)?;
            let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
            // Share the cores among the parallel colonies.
            let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
            let mut ctx = ctx.clone();
            ctx.threads_per_task = ctx.threads_per_task.or(Some((cores / jobs.max(1)).max(1)));
            let report = run_pool(&ctx, &m, &tasks, jobs);
            let (already, now, failed, busy, _) = report.counts();
            eprintln!(
                "sweep {}: {} tasks: {now} run now, {already} already done, {failed} failed, {busy} held elsewhere{}",
                m.name,
                tasks.len(),
                if report.interrupted {
                    "; INTERRUPTED (unfinished tasks are not marked done; re-run to resume)"
                } else {
                    ""
                }
            );
            for f in report.failed() {
                eprintln!("  task {} failed at {} ({}): {}", f.index, f.stage, f.reason, f.log.display());
            }
            Ok(report.exit_code())
        }
        SweepCommand::Task { source, index } => {
            let m = source.load()?;
            let t = task(&m, index)?;
            check_exe(ctx)?;
            install();
            // Under SLURM, use the CPUs the job was given.
            let mut ctx = ctx.clone();
            let slurm_cpus = std::env::var("SLURM_CPUS_PER_TASK").ok().and_then(|v| v.parse().ok());
            ctx.threads_per_task = ctx.threads_per_task.or(slurm_cpus);
            let outcome = run_task(&ctx, &m, &t, &squeue_alive)?;
            Ok(match outcome {
                TaskOutcome::AlreadyDone => {
                    eprintln!("task {index}: already done");
                    0
                }
                TaskOutcome::Done { seconds } => {
                    eprintln!("task {index}: done in {seconds:.1} s");
                    0
                }
                TaskOutcome::Failed(f) => {
                    eprintln!("task {index}: FAILED at {} ({}); log: {}", f.stage, f.reason, f.log.display());
                    1
                }
                TaskOutcome::Busy(info) => {
                    eprintln!("task {index}: held by pid {} on {}; not run", info.pid, info.host);
                    1
                }
                TaskOutcome::Interrupted => {
                    eprintln!("task {index}: interrupted, not marked done");
                    interrupted_exit_code()
                }
            })
        }
        SweepCommand::Slurm { source, submit: do_submit, no_aggregate } => {
            let m = source.load()?;
            let scripts = write_scripts(ctx, &m, !no_aggregate)?;
            println!("array script:       {}", scripts.array.display());
            if let Some(a) = &scripts.aggregate {
                println!("aggregation script: {}", a.display());
            }
            if do_submit {
                let sub = submit(&m, &scripts)?;
                println!("submitted array job {} ({} tasks)", sub.array_job, sub.n_tasks);
                if let Some(a) = &sub.aggregate_job {
                    println!("submitted aggregation job {a} (afterok:{})", sub.array_job);
                }
            } else {
                println!("submit with:        {}", scripts.submit.display());
            }
            Ok(0)
        }
        SweepCommand::Status { source, json, no_squeue } => {
            let m = source.load()?;
            let r = status(&m, !no_squeue)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&r).expect("serializes"));
            } else {
                print!("{}", r.render());
            }
            Ok(r.exit_code())
        }
        SweepCommand::Aggregate { source, no_analyze, no_figures } => {
            let m = source.load()?;
            if !no_analyze {
                check_exe(ctx)?;
            }
            install();
            let r = run_aggregate(ctx, &m, !no_analyze)?;
            if r.interrupted {
                eprintln!("aggregation interrupted; no tables written");
                return Ok(interrupted_exit_code());
            }
            for (i, why) in &r.analysis_failures {
                eprintln!("task {i}: left out: {why}");
            }
            let t = &r.table;
            println!("aggregated {} runs into {} groups ({} measures)", t.n_runs, t.groups.len(), t.measures.len());
            if !t.missing_tasks.is_empty() {
                println!("not included (not done): tasks {}", crate::status::ranges(&t.missing_tasks));
            }
            for f in &r.files {
                println!("wrote {}", f.display());
            }
            if !no_figures {
                aggregate_figures(ctx, &m);
            }
            Ok(i32::from(!r.analysis_failures.is_empty()))
        }
    }
}

/// The across-run figures (g_N, τ̄ and H0 versus aspect ratio, …) drawn by `colony figures` on the
/// sweep root. A failure here is reported but does not fail the aggregation: the tables are the
/// result, the figures a view of them.
fn aggregate_figures(ctx: &Context, m: &Manifest) {
    let out = crate::aggregate::aggregate_dir(m).join(colony_format::layout::FIGURES_DIR);
    let status = std::process::Command::new(&ctx.colony_exe)
        .arg("figures")
        .arg(&m.root)
        .arg("--out")
        .arg(&out)
        .stdin(std::process::Stdio::null())
        .status();
    match status {
        Ok(s) if s.success() => println!("wrote figures into {}", out.display()),
        Ok(s) => eprintln!(
            "warning: `{} figures {}` failed ({s}); tables are complete",
            ctx.colony_exe.display(),
            m.root.display()
        ),
        Err(e) => eprintln!("warning: cannot run `{} figures`: {e}; tables are complete", ctx.colony_exe.display()),
    }
}

fn check_exe(ctx: &Context) -> Result<(), SweepError> {
    if ctx.colony_exe.is_file() {
        Ok(())
    } else {
        Err(SweepError::Spawn {
            program: ctx.colony_exe.display().to_string(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such executable"),
        })
    }
}

/// Writes the frozen manifest copy into the output root (for status/aggregate/array tasks).
fn freeze(m: &Manifest) -> Result<(), SweepError> {
    create_dir_all(&m.root)?;
    write_atomic(&m.frozen_path(), m.to_toml_string().as_bytes())
}
