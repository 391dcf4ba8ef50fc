//! Dropping frames by rebuilding the file: `GsdWriter::open_truncated` and `truncate_frames`
//! (docs/GSD.md, "Resuming").

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::error::{io_err, GsdError, Result};
use crate::io::read_at;
use crate::layout::{field_text, split_version, IndexEntry};
use crate::reader::{parse, Parsed};
use crate::types::GsdType;
use crate::writer::GsdWriter;

impl GsdWriter {
    /// Keep the first `keep` frames of the GSD 2.x file at `path` and continue writing after them.
    ///
    /// The file is rebuilt: its first `keep` frames are replayed, chunk by chunk in the order they
    /// were written, through a fresh writer into a temporary file next to `path`
    /// (`.NAME.rebuild`), which is synced and renamed over `path`. The writer's layout is a
    /// function of the sequence of writes alone, so the result is byte for byte the file a writer
    /// that wrote only those frames would have left (for files this crate created), and the
    /// writer returned is in the state that writer was in: a run resumed from a checkpoint ends
    /// with the same bytes as one never interrupted. Nothing of a dropped frame, nor anything a
    /// killed writer left uncommitted, remains. Until the rename `path` is untouched; a process
    /// killed during the rebuild leaves at most the temporary file, which the next rebuild
    /// overwrites. See [`crate::truncate_frames`] for an example.
    pub fn open_truncated(path: impl AsRef<Path>, keep: u64) -> Result<GsdWriter> {
        rebuild(path.as_ref(), keep)
    }
}

/// Keep frames `< keep` of the GSD 2.x file at `path` and cut the file so that no byte of a
/// dropped frame (nor anything a killed writer left uncommitted) remains. Returns the number of
/// frames left, `min(keep, frame_count)`.
///
/// Used when a killed run resumes from a checkpoint taken after frame `keep - 1`: frames the
/// old run wrote after its checkpoint are dropped. The file is rebuilt as
/// [`crate::GsdWriter::open_truncated`] does (which also returns the writer to continue with):
/// for a file this crate wrote, the result is byte for byte the file its writer had after frame
/// `keep - 1`.
///
/// # Example
/// ```
/// use colony_gsd::{truncate_frames, GsdReader, GsdWriter};
/// let dir = tempfile::tempdir().unwrap();
/// let (path, whole) = (dir.path().join("t.gsd"), dir.path().join("whole.gsd"));
/// let frame = |w: &mut GsdWriter, step: u64| {
///     w.write_chunk("configuration/step", 1, 1, &[step]).unwrap();
///     w.end_frame().unwrap();
/// };
/// let mut w = GsdWriter::create(&path, "doc", "hoomd", (1, 4)).unwrap();
/// (0..5).for_each(|s| frame(&mut w, s));
/// drop(w);
/// assert_eq!(truncate_frames(&path, 2).unwrap(), 2);
/// let r = GsdReader::open(&path).unwrap();
/// assert_eq!(r.frame_count(), 2);
/// assert_eq!(r.read_chunk::<u64>(1, "configuration/step").unwrap(), Some(vec![1]));
/// // the same bytes as a file that never held more than two frames
/// let mut w = GsdWriter::create(&whole, "doc", "hoomd", (1, 4)).unwrap();
/// (0..2).for_each(|s| frame(&mut w, s));
/// drop(w);
/// assert_eq!(std::fs::read(&path).unwrap(), std::fs::read(&whole).unwrap());
/// ```
pub fn truncate_frames(path: impl AsRef<Path>, keep: u64) -> Result<u64> {
    Ok(rebuild(path.as_ref(), keep)?.frame_count())
}

/// The temporary file a rebuild of `path` writes: `.NAME.rebuild` in the same directory.
fn rebuild_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.rebuild"))
}

/// [`crate::GsdWriter::open_truncated`]: replay frames `< keep` through a fresh writer into
/// a temporary file, sync it, rename it over `path`.
fn rebuild(path: &Path, keep: u64) -> Result<GsdWriter> {
    let src = File::open(path).map_err(io_err(path, "opening for truncation"))?;
    let p = parse(&src, path)?;
    if p.v1 {
        let (major, minor) = split_version(p.header.gsd_version);
        return Err(GsdError::UnsupportedVersion {
            path: path.to_path_buf(),
            major,
            minor,
            expected: "appending and truncating need file layer 2.x",
        });
    }
    let tmp = rebuild_path(path);
    let result = (|| {
        let (major, minor) = split_version(p.header.schema_version);
        let app = field_text(&p.header.application);
        let mut w = GsdWriter::create(&tmp, &app, &field_text(&p.header.schema), (major, minor))?;
        // nobody sees the temporary file before the one sync below
        w.raw_mut().defer_sync = true;
        let kept: Vec<IndexEntry> = p.entries.iter().copied().filter(|e| e.frame < keep).collect();
        for frame in kept.chunk_by(|a, b| a.frame == b.frame) {
            // the order of writing: by location (a chunk of no bytes sits where the next one starts,
            // and was written before it); among chunks of no bytes at one place, first use of a
            // name gives the lower id
            let mut order = frame.to_vec();
            order.sort_by_key(|e| (e.location, Parsed::data_end(e) > e.location as u64, e.id));
            for e in &order {
                let mut bytes = vec![0u8; (Parsed::data_end(e) - e.location as u64) as usize];
                read_at(&src, path, &mut bytes, e.location as u64)?;
                let ty = GsdType::from_id(e.type_id).expect("validated type");
                w.write_raw(&p.names[e.id as usize], ty, e.n, e.m, bytes)?;
            }
            w.end_frame()?;
        }
        let raw = w.raw_mut();
        raw.file.sync_all().map_err(io_err(&tmp, "syncing"))?;
        if let Ok(meta) = src.metadata() {
            let _ = std::fs::set_permissions(&tmp, meta.permissions());
        }
        std::fs::rename(&tmp, path).map_err(io_err(path, "replacing"))?;
        raw.path = path.to_path_buf();
        raw.defer_sync = false;
        Ok(w)
    })();
    match result {
        Ok(w) => {
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                if let Ok(d) = File::open(dir) {
                    let _ = d.sync_all();
                }
            }
            Ok(w)
        }
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}
