//! Reading a trajectory frame by frame (a 25,000-rod run with hundreds of frames is never
//! all in memory), and the writer's side of the codec.

use crate::codec;
use crate::error::FrameError;
use crate::frame::CellFrame;
use crate::layout::TRAJECTORY;
use colony_gsd::hoomd;
use colony_gsd::{GsdReader, GsdWriter};
use std::path::{Path, PathBuf};

/// A trajectory opened for reading.
pub struct TrajectoryReader {
    reader: GsdReader,
    path: PathBuf,
}

impl TrajectoryReader {
    /// Opens `path`: a run directory (its `trajectory.gsd`) or a `.gsd` file. A file without
    /// frames is an error.
    pub fn open(path: &Path) -> Result<Self, FrameError> {
        let file = if path.is_dir() { path.join(TRAJECTORY) } else { path.to_path_buf() };
        if !file.is_file() {
            return Err(FrameError::NotFound { path: file });
        }
        let reader = GsdReader::open(&file)?;
        if reader.frame_count() == 0 {
            return Err(FrameError::NoFrames { path: file });
        }
        Ok(TrajectoryReader { reader, path: file })
    }

    /// Path of the trajectory file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn frame_count(&self) -> usize {
        self.reader.frame_count() as usize
    }

    /// Number of rods in frame `k` (reads only `particles/N`, with the schema's fallback to
    /// frame 0).
    pub fn particles(&self, k: usize) -> Result<usize, FrameError> {
        let f = if self.reader.find_chunk(k as u64, "particles/N").is_some() { k as u64 } else { 0 };
        let n = self.reader.read_chunk::<u32>(f, "particles/N")?.and_then(|v| v.first().copied()).unwrap_or(0);
        Ok(n as usize)
    }

    /// The time of frame `k` (reads only `log/time`); `None` when the frame has none.
    pub fn time(&self, k: usize) -> Result<Option<f64>, FrameError> {
        Ok(self.reader.read_chunk::<f64>(k as u64, "log/time")?.and_then(|v| v.first().copied()))
    }

    /// Frame `k`, decoded and checked.
    pub fn read(&self, k: usize) -> Result<CellFrame, FrameError> {
        let f = hoomd::read_frame(&self.reader, k as u64)?;
        codec::decode(&f, &self.path, k as u64)
    }
}

/// Appends `f` to a trajectory (`first` for the file's first frame, which carries the
/// schema's defaults).
pub fn write_frame(w: &mut GsdWriter, f: &CellFrame, first: bool) -> Result<(), colony_gsd::GsdError> {
    hoomd::write_frame(w, &codec::encode(f), first)
}

/// A new trajectory file for `application` (e.g. "colony 0.1.0"), hoomd schema.
pub fn create(path: &Path, application: &str) -> Result<GsdWriter, colony_gsd::GsdError> {
    GsdWriter::create(path, application, hoomd::SCHEMA, hoomd::SCHEMA_VERSION)
}
