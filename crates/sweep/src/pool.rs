//! `colony sweep run --jobs N`: a pool of N worker threads, each supervising one `colony` process at a time.

use crate::error::SweepError;
use crate::manifest::Manifest;
use crate::plan::Task;
use crate::signals::{interrupted_exit_code, stop_requested};
use crate::slurm::squeue_alive;
use crate::task::{run_task, Context, FailedMarker, TaskOutcome, LOG_FILE};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// What a local sweep did, task by task.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// `(task index, outcome)`, sorted by index, for every task that a worker picked up.
    pub outcomes: Vec<(usize, TaskOutcome)>,
    /// Whether the sweep was stopped by a signal before the end.
    pub interrupted: bool,
}

impl RunReport {
    /// Tasks that failed.
    pub fn failed(&self) -> Vec<&FailedMarker> {
        self.outcomes
            .iter()
            .filter_map(|(_, o)| match o {
                TaskOutcome::Failed(f) => Some(f),
                _ => None,
            })
            .collect()
    }

    /// Exit code: 128+signal if interrupted, 1 if any task failed, else 0.
    pub fn exit_code(&self) -> i32 {
        if self.interrupted {
            interrupted_exit_code()
        } else if self.failed().is_empty() {
            0
        } else {
            1
        }
    }

    /// Count of outcomes of each kind: (already done, done now, failed, busy, interrupted).
    pub fn counts(&self) -> (usize, usize, usize, usize, usize) {
        let mut c = (0, 0, 0, 0, 0);
        for (_, o) in &self.outcomes {
            match o {
                TaskOutcome::AlreadyDone => c.0 += 1,
                TaskOutcome::Done { .. } => c.1 += 1,
                TaskOutcome::Failed(_) => c.2 += 1,
                TaskOutcome::Busy(_) => c.3 += 1,
                TaskOutcome::Interrupted => c.4 += 1,
            }
        }
        c
    }
}

/// Runs `tasks` with `jobs` workers (at least 1). A failing task is reported (with its log path) and the
/// others go on; a stop request (SIGINT/SIGTERM) makes every worker kill its child and stop taking tasks.
///
/// Sweep-level errors inside a task (e.g. an unwritable task directory) count as that task's failure.
pub fn run_pool(ctx: &Context, m: &Manifest, tasks: &[Task], jobs: usize) -> RunReport {
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let outcomes = Mutex::new(Vec::with_capacity(tasks.len()));
    let total = tasks.len();
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, total.max(1)) {
            s.spawn(|| loop {
                if stop_requested() {
                    break;
                }
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(task) = tasks.get(i) else { break };
                let outcome = run_task(ctx, m, task, &squeue_alive).unwrap_or_else(|e: SweepError| {
                    TaskOutcome::Failed(FailedMarker {
                        index: task.index,
                        stage: "sweep".into(),
                        reason: e.to_string(),
                        log: task.dir.join(LOG_FILE),
                    })
                });
                let k = finished.fetch_add(1, Ordering::SeqCst) + 1;
                report(k, total, task, &outcome);
                outcomes.lock().unwrap_or_else(|p| p.into_inner()).push((task.index, outcome));
            });
        }
    });
    let mut outcomes = outcomes.into_inner().unwrap_or_else(|p| p.into_inner());
    outcomes.sort_by_key(|(i, _)| *i);
    RunReport { outcomes, interrupted: stop_requested() }
}

fn report(k: usize, total: usize, task: &Task, outcome: &TaskOutcome) {
    let what = match outcome {
        TaskOutcome::AlreadyDone => "already done".to_string(),
        TaskOutcome::Done { seconds } => format!("done in {seconds:.1} s"),
        TaskOutcome::Failed(f) => format!("FAILED at {} ({}); log: {}", f.stage, f.reason, f.log.display()),
        TaskOutcome::Busy(info) => format!("skipped: already running (pid {} on {})", info.pid, info.host),
        TaskOutcome::Interrupted => "interrupted (not marked done)".to_string(),
    };
    eprintln!("[{k}/{total}] task {}: {what}", task.index);
}
