//! Typed errors of the GSD layer. Every variant names the file it concerns.

use std::path::PathBuf;

use crate::types::GsdType;

/// Errors from reading or writing GSD files.
#[derive(Debug, thiserror::Error)]
pub enum GsdError {
    /// An operating-system I/O error; `op` says what we were doing.
    #[error("{}: I/O error while {op}: {source}", path.display())]
    Io {
        path: PathBuf,
        op: &'static str,
        #[source]
        source: std::io::Error,
    },
    /// The first 8 bytes are not the GSD magic number (or the file is shorter than the header).
    #[error("{}: not a GSD file: {what} (expected magic 0x65df65df65df65df at offset 0)", path.display())]
    BadMagic { path: PathBuf, what: String },
    /// The file layer version is one this crate cannot read (or append to).
    #[error("{}: unsupported GSD file layer version {major}.{minor} ({expected})", path.display())]
    UnsupportedVersion { path: PathBuf, major: u16, minor: u16, expected: &'static str },
    /// The file's structure is invalid: `what` says which field and why.
    #[error("{}: corrupt GSD file: {what}", path.display())]
    Corrupt { path: PathBuf, what: String },
    /// A chunk has another element type than the one requested.
    #[error("{}: chunk '{name}' has type {found}, expected {expected}", path.display())]
    TypeMismatch { path: PathBuf, name: String, expected: GsdType, found: GsdType },
    /// Data does not have the shape its chunk declares or the schema requires.
    #[error("{}: chunk '{name}': {what}", path.display())]
    ShapeMismatch { path: PathBuf, name: String, what: String },
    /// A frame index past the end of the file.
    #[error("{}: frame {frame} does not exist (file has {count} frames)", path.display())]
    FrameOutOfRange { path: PathBuf, frame: u64, count: u64 },
    /// The same chunk name written twice in one frame.
    #[error("{}: chunk '{name}' written twice in frame {frame}", path.display())]
    DuplicateChunk { path: PathBuf, name: String, frame: u64 },
    /// An argument the file layer cannot store (empty name, NUL in a name, M = 0, ...).
    #[error("{}: invalid argument: {what}", path.display())]
    InvalidArgument { path: PathBuf, what: String },
    /// The namelist already holds the maximum of 65,535 names.
    #[error("{}: namelist full (65535 names); cannot add '{name}'", path.display())]
    NamelistFull { path: PathBuf, name: String },
    /// A HOOMD-schema rule is violated (e.g. a log chunk absent from frame 0).
    #[error("{}: hoomd schema: {what}", path.display())]
    Schema { path: PathBuf, what: String },
    /// An earlier write failed; the writer's view of the file is no longer trustworthy.
    #[error("{}: writer unusable after an earlier failed write; reopen with GsdWriter::open_append", path.display())]
    Poisoned { path: PathBuf },
}

/// Result alias for this crate.
pub type Result<T> = std::result::Result<T, GsdError>;

/// Helper: wrap an `std::io::Error` with the file and operation.
pub(crate) fn io_err(path: &std::path::Path, op: &'static str) -> impl FnOnce(std::io::Error) -> GsdError {
    let path = path.to_path_buf();
    move |source| GsdError::Io { path, op, source }
}

/// Helper: a `Corrupt` error.
pub(crate) fn corrupt(path: &std::path::Path, what: impl Into<String>) -> GsdError {
    GsdError::Corrupt { path: path.to_path_buf(), what: what.into() }
}
