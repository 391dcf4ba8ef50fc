//! The one error type of the figure commands, split into what the user got wrong (exit
//! code 2) and what failed while working (exit code 1).

/// Why a figure, report or movie could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FiguresError {
    /// Bad input: a missing run directory, an unknown panel name, a bad option value.
    #[error("{0}")]
    Usage(String),
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: {message}")]
    Input { path: String, message: String },
    #[error(transparent)]
    Gsd(#[from] colony_gsd::GsdError),
    #[error(transparent)]
    Render(#[from] colony_render::RenderError),
    /// An analysis step failed (fields, defects, τ, H0) on a frame.
    #[error("{what}: {message}")]
    Analysis { what: String, message: String },
    #[error("movie encoder: {0}")]
    Encode(String),
}

impl FiguresError {
    /// Process exit code: 2 for bad input (unreadable or malformed run files count as
    /// bad input: the user pointed us at them), 1 for a failure while working.
    pub fn exit_code(&self) -> u8 {
        match self {
            FiguresError::Usage(_) | FiguresError::Input { .. } | FiguresError::Gsd(_) => 2,
            _ => 1,
        }
    }
    pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> FiguresError + '_ {
        move |source| FiguresError::Io { path: path.display().to_string(), source }
    }
    pub(crate) fn analysis(what: impl Into<String>, e: impl std::fmt::Display) -> FiguresError {
        FiguresError::Analysis { what: what.into(), message: e.to_string() }
    }
}
