//! The error of `colony analyze`: bad input versus failure (the `colony` binary maps them to
//! exit codes 2 and 1).

use crate::run_dir::RunDirError;
use crate::table::TableError;
use std::path::PathBuf;

/// Why `colony analyze` stopped.
///
/// Bad input — a malformed CSV (missing column, non-numeric value, NaN, empty table), a
/// missing or corrupt run directory, a frame selection or flag that does not fit the input,
/// data a measure cannot use — is the user's to fix ([`AnalyzeError::is_bad_input`]); the
/// rest is a failure while computing or writing the results. Messages name the file and,
/// where there is one, the line and column (tables) or the frame, chunk and particle
/// (trajectories).
#[derive(Debug, thiserror::Error)]
pub enum AnalyzeError {
    #[error(transparent)]
    Table(#[from] TableError),
    #[error(transparent)]
    Run(#[from] RunDirError),
    /// Input a measure or flag cannot use; the message names the source.
    #[error("{0}")]
    Input(String),
    /// Writing an output failed.
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Any other failure.
    #[error("{0}")]
    Failure(String),
}

impl AnalyzeError {
    /// True when the error is the user's input (a malformed or missing input, a flag that does
    /// not fit it), false for a failure while computing or writing the results.
    pub fn is_bad_input(&self) -> bool {
        match self {
            AnalyzeError::Table(_) | AnalyzeError::Run(_) | AnalyzeError::Input(_) => true,
            AnalyzeError::Write { .. } | AnalyzeError::Failure(_) => false,
        }
    }
    pub(crate) fn write(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> AnalyzeError {
        let path = path.into();
        move |source| AnalyzeError::Write { path, source }
    }
}
