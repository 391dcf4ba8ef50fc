//! `colony sweep status`: done / running / failed / missing, from the output tree and from `squeue`.

use crate::error::SweepError;
use crate::lock::LockInfo;
use crate::manifest::Manifest;
use crate::plan::expand;
use crate::slurm::{array_states, job_state, squeue_alive, submissions};
use crate::task::{state, FailedMarker, RunProgress, TaskState};
use serde::Serialize;
use std::collections::BTreeMap;

/// The state of every task of a sweep.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct StatusReport {
    /// Number of tasks.
    pub n_tasks: usize,
    /// Complete.
    pub done: Vec<usize>,
    /// Colony complete, analysis still to run (the manifest asks for it).
    pub needs_analysis: Vec<usize>,
    /// Held by a live process.
    pub running: Vec<(usize, LockInfo)>,
    /// No live sweep holds the task, but its `colony run` still runs (it outlived its sweep).
    pub orphaned: Vec<(usize, LockInfo)>,
    /// Last attempt failed.
    pub failed: Vec<(usize, FailedMarker)>,
    /// Interrupted at a checkpoint; the next attempt resumes the run from there.
    pub resumable: Vec<(usize, RunProgress)>,
    /// Nothing usable yet.
    pub missing: Vec<usize>,
    /// SLURM's view of the latest submission's array tasks (index → state), when `squeue` answers.
    pub queue: BTreeMap<usize, String>,
    /// The latest submission's aggregation job and its queue state, when known.
    pub aggregate_job: Option<(String, Option<String>)>,
}

impl StatusReport {
    /// 0 when every task is done, 1 otherwise (so scripts can poll it).
    pub fn exit_code(&self) -> i32 {
        i32::from(self.done.len() != self.n_tasks)
    }

    /// The human-readable report.
    pub fn render(&self) -> String {
        let mut s = format!(
            "{} tasks: {} done, {} running, {} failed, {} missing{}{}{}\n",
            self.n_tasks,
            self.done.len(),
            self.running.len(),
            self.failed.len(),
            self.missing.len(),
            if self.needs_analysis.is_empty() {
                String::new()
            } else {
                format!(", {} awaiting analysis", self.needs_analysis.len())
            },
            if self.orphaned.is_empty() { String::new() } else { format!(", {} orphaned", self.orphaned.len()) },
            if self.resumable.is_empty() { String::new() } else { format!(", {} resumable", self.resumable.len()) }
        );
        for (i, info) in &self.running {
            let job = info.slurm_job.as_deref().map(|j| format!(", SLURM job {j}")).unwrap_or_default();
            s.push_str(&format!("  running  task {i}: pid {} on {}{job}\n", info.pid, info.host));
        }
        for (i, info) in &self.orphaned {
            s.push_str(&format!(
                "  orphaned task {i}: colony run pid {} on {} outlived its sweep; re-runs skip the task until it ends\n",
                info.pid, info.host
            ));
        }
        for (i, f) in &self.failed {
            s.push_str(&format!("  failed   task {i}: {} ({}); log: {}\n", f.stage, f.reason, f.log.display()));
        }
        for (i, p) in &self.resumable {
            s.push_str(&format!(
                "  resumable task {i}: stopped at t = {:.4} l0/g with {} cells; the next run resumes it there\n",
                p.time, p.cells
            ));
        }
        if !self.missing.is_empty() {
            s.push_str(&format!("  missing  tasks {}\n", ranges(&self.missing)));
        }
        if !self.queue.is_empty() {
            let mut by_state: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
            for (i, st) in &self.queue {
                by_state.entry(st).or_default().push(*i);
            }
            for (st, idx) in by_state {
                s.push_str(&format!("  squeue   {st}: tasks {}\n", ranges(&idx)));
            }
        }
        if let Some((job, st)) = &self.aggregate_job {
            s.push_str(&format!(
                "  aggregation job {job}: {}\n",
                st.as_deref().unwrap_or("not in queue (finished or cancelled)")
            ));
        }
        s
    }
}

/// Compact list of indices: `0-3,7,9-10`.
pub fn ranges(xs: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < xs.len() {
        let mut j = i;
        while j + 1 < xs.len() && xs[j + 1] == xs[j] + 1 {
            j += 1;
        }
        out.push(if i == j { xs[i].to_string() } else { format!("{}-{}", xs[i], xs[j]) });
        i = j + 1;
    }
    out.join(",")
}

/// Reads the state of every task (and, with `use_squeue`, the latest SLURM submission's queue).
pub fn status(m: &Manifest, use_squeue: bool) -> Result<StatusReport, SweepError> {
    let none = |_: &str| None;
    let live: &dyn Fn(&str) -> Option<bool> = if use_squeue { &squeue_alive } else { &none };
    let tasks = expand(m)?;
    let mut r = StatusReport { n_tasks: tasks.len(), ..Default::default() };
    for t in &tasks {
        match state(m, t, live) {
            TaskState::Done => r.done.push(t.index),
            TaskState::NeedsAnalysis => r.needs_analysis.push(t.index),
            TaskState::Running(info) => r.running.push((t.index, info)),
            TaskState::Orphaned(info) => r.orphaned.push((t.index, info)),
            TaskState::Failed(f) => r.failed.push((t.index, f)),
            TaskState::Resumable(p) => r.resumable.push((t.index, p)),
            TaskState::Missing => r.missing.push(t.index),
        }
    }
    if use_squeue {
        if let Some(sub) = submissions(m).pop() {
            r.queue = array_states(&sub.array_job).unwrap_or_default();
            r.aggregate_job = sub.aggregate_job.map(|j| {
                let st = job_state(&j);
                (j, st)
            });
        }
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_compress_runs() {
        assert_eq!(ranges(&[0, 1, 2, 3, 7, 9, 10]), "0-3,7,9-10");
        assert_eq!(ranges(&[]), "");
    }
}
