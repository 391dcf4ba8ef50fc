//! Typed errors of the sweep library; the binary prints them with `Display`.

use std::path::PathBuf;

/// Everything that can go wrong while planning, running, submitting or aggregating a sweep.
///
/// Task failures (a `colony run` exiting non-zero) are *not* errors: they are reported per task and turn
/// into a non-zero exit code of [`crate::execute`]. Errors are problems with the sweep itself.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A file or directory operation failed.
    #[error("{action} {}: {source}", path.display())]
    Io {
        /// What was being done ("reading", "creating directory", ...).
        action: &'static str,
        /// The path it was done to.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The manifest is not valid TOML or does not match the schema (message carries line/column).
    #[error("manifest {}: {message}", path.display())]
    ManifestParse {
        /// The manifest file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// The manifest parses but a field has an unusable value.
    #[error("manifest field `{field}`: {message}")]
    Invalid {
        /// Dotted name of the offending field, e.g. `axes.seed` or `slurm.throttle`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// A task index outside `0..n_tasks`.
    #[error("task index {index} out of range: the sweep has {n_tasks} tasks (0..={})", n_tasks.saturating_sub(1))]
    IndexOutOfRange {
        /// The index asked for.
        index: usize,
        /// How many tasks the sweep has.
        n_tasks: usize,
    },
    /// A program (colony, sbatch, squeue) could not be started.
    #[error("cannot run `{program}`: {source}")]
    Spawn {
        /// The program.
        program: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// `sbatch` ran but refused or printed something unexpected.
    #[error("sbatch {script}: {message}")]
    Submit {
        /// The script that was submitted.
        script: String,
        /// sbatch's complaint (its stderr) or what was wrong with its output.
        message: String,
    },
    /// A JSON file (summary.json, a marker) could not be read or parsed.
    #[error("JSON {}: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// Aggregation needs finished tasks and there are none.
    #[error("nothing to aggregate: no task of the sweep in {} is done", root.display())]
    NothingToAggregate {
        /// The sweep's output root.
        root: PathBuf,
    },
}

impl SweepError {
    /// True for every sweep error: each is a problem with the sweep itself (its manifest, its
    /// output tree, the programs it starts), which the user has to fix — unlike a task failure,
    /// which is an outcome of [`crate::execute`], not an error. The `colony` binary exits 2.
    pub fn is_bad_input(&self) -> bool {
        match self {
            SweepError::Io { .. }
            | SweepError::ManifestParse { .. }
            | SweepError::Invalid { .. }
            | SweepError::IndexOutOfRange { .. }
            | SweepError::Spawn { .. }
            | SweepError::Submit { .. }
            | SweepError::Json { .. }
            | SweepError::NothingToAggregate { .. } => true,
        }
    }

    /// Shorthand for [`SweepError::Io`].
    pub(crate) fn io(action: &'static str, path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        SweepError::Io { action, path: path.into(), source }
    }

    /// Shorthand for [`SweepError::Invalid`].
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        SweepError::Invalid { field: field.into(), message: message.into() }
    }
}
