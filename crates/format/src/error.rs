//! Why a trajectory could not be read. Every error names the file, and where it applies the
//! frame, the chunk and the particle.

use colony_gsd::GsdError;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum FrameError {
    #[error("{}: not found (expected a `colony run` output directory with {}, or a .gsd file)", path.display(), crate::layout::TRAJECTORY)]
    NotFound { path: PathBuf },
    #[error(transparent)]
    Gsd(#[from] GsdError),
    #[error("{}: the trajectory has no frames", path.display())]
    NoFrames { path: PathBuf },
    #[error("{}: frame {frame}: chunk `{chunk}` is missing", path.display())]
    MissingChunk { path: PathBuf, frame: u64, chunk: &'static str },
    #[error("{}: frame {frame}: chunk `{chunk}`: {what}", path.display())]
    BadChunk { path: PathBuf, frame: u64, chunk: &'static str, what: String },
    #[error("{}: frame {frame}: chunk `{chunk}`, particle {particle}: {what}", path.display())]
    BadValue { path: PathBuf, frame: u64, chunk: &'static str, particle: usize, what: String },
}
