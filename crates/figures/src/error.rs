//! The one error type of the figure commands, split into what the user got wrong and what
//! failed while working ([`FiguresError::is_bad_input`]; the `colony` binary maps them to
//! exit codes 2 and 1).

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
    /// A malformed analysis table (names the file, line and column).
    #[error(transparent)]
    Table(#[from] colony_format::csv::TableError),
    /// The runs lack what a panel needs (a run known only by its analysis tables has no
    /// per-cell data for the maps): the panel is skipped, not failed.
    #[error("{0}")]
    Unavailable(String),
    #[error(transparent)]
    Render(#[from] colony_render::RenderError),
    /// An analysis step failed (fields, defects, τ, H0) on a frame.
    #[error("{what}: {message}")]
    Analysis { what: String, message: String },
    #[error("movie encoder: {0}")]
    Encode(String),
}

impl FiguresError {
    /// True for bad input (unreadable or malformed run files count as bad input: the user
    /// pointed us at them), false for a failure while working.
    pub fn is_bad_input(&self) -> bool {
        match self {
            FiguresError::Usage(_)
            | FiguresError::Input { .. }
            | FiguresError::Table(_)
            | FiguresError::Unavailable(_) => true,
            FiguresError::Io { .. }
            | FiguresError::Render(_)
            | FiguresError::Analysis { .. }
            | FiguresError::Encode(_) => false,
        }
    }
    pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> FiguresError + '_ {
        move |source| FiguresError::Io { path: path.display().to_string(), source }
    }
    pub(crate) fn analysis(what: impl Into<String>, e: impl std::fmt::Display) -> FiguresError {
        FiguresError::Analysis { what: what.into(), message: e.to_string() }
    }
}
