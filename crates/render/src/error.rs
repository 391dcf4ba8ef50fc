//! Typed errors of the rendering layer.

/// Everything that can go wrong while building or writing a figure.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// A size or resolution is zero, negative, not finite or too large.
    #[error("invalid {field}: {value} (must be positive, finite and at most the maximum side)")]
    InvalidSize { field: &'static str, value: f64 },
    /// Two inputs that must have the same length do not.
    #[error("length mismatch in {what}: expected {expected}, got {got}")]
    LengthMismatch { what: &'static str, expected: usize, got: usize },
    /// A numeric argument is outside its domain.
    #[error("invalid {what}: {why}")]
    InvalidArgument { what: &'static str, why: String },
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
    /// Writing an output file failed.
    #[error("cannot write {path}: {source}")]
    Io { path: String, source: std::io::Error },
    /// The output file name has no known extension.
    #[error("unknown output format for {path}: use .png or .svg")]
    UnknownFormat { path: String },
}
