//! Dropping frames and cleaning up after a killed writer (docs/GSD.md, "Resuming").

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::error::{io_err, GsdError, Result};
use crate::io::{read_at, RawFile};
use crate::layout::{encode_names, field_text, split_version, IndexEntry, ENTRY_SIZE, HEADER_SIZE, NAME_UNIT};
use crate::reader::{parse, Parsed};
use crate::types::GsdType;
use crate::writer::GsdWriter;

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
pub(crate) fn rebuild(path: &Path, keep: u64) -> Result<GsdWriter> {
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

/// One relocatable block (index or namelist) and its new content.
struct Block {
    is_index: bool,
    cur: u64,
    content: Vec<u8>,
}

impl Block {
    fn len(&self) -> u64 {
        self.content.len() as u64
    }
}

fn overlaps(a: u64, alen: u64, b: u64, blen: u64) -> bool {
    a < b + blen && b < a + alen
}

/// Write `content` at `at` unless the file already holds exactly those bytes there.
fn write_if_changed(raw: &mut RawFile, at: u64, content: &[u8], file_size: u64) -> Result<bool> {
    if at + content.len() as u64 <= file_size {
        let mut cur = vec![0u8; content.len()];
        raw.pread(at, &mut cur)?;
        if cur == content {
            return Ok(false);
        }
    }
    raw.pwrite(at, content)?;
    Ok(true)
}

/// Keep frames `< keep`; rewrite index and namelist; move them down to the end of the kept data
/// if they lie beyond it; truncate. Each step leaves a valid file (see docs/GSD.md).
pub(crate) fn repair(raw: &mut RawFile, keep: u64) -> Result<()> {
    let p: Parsed = parse(&raw.file, &raw.path)?;
    if p.v1 {
        let (major, minor) = split_version(p.header.gsd_version);
        return Err(GsdError::UnsupportedVersion {
            path: raw.path.clone(),
            major,
            minor,
            expected: "appending and truncating need file layer 2.x",
        });
    }
    let kept: Vec<_> = p.entries.iter().copied().filter(|e| e.frame < keep).collect();
    let n_names = kept.iter().map(|e| e.id as usize + 1).max().unwrap_or(0);
    let data_end = kept.iter().map(Parsed::data_end).max().unwrap_or(0).max(HEADER_SIZE);

    let mut index = vec![0u8; (p.header.index_allocated_entries * ENTRY_SIZE) as usize];
    for (slot, e) in index.chunks_exact_mut(ENTRY_SIZE as usize).zip(&kept) {
        slot.copy_from_slice(&e.encode());
    }
    let mut names = encode_names(&p.names[..n_names]);
    names.resize((p.header.namelist_allocated_entries * NAME_UNIT) as usize, 0);
    let mut blocks = [
        Block { is_index: true, cur: p.header.index_location, content: index },
        Block { is_index: false, cur: p.header.namelist_location, content: names },
    ];

    // Commit point of the truncation: the live index loses the dropped entries in place.
    let mut changed = false;
    for b in &blocks {
        changed |= write_if_changed(raw, b.cur, &b.content, p.file_size)?;
    }
    if changed {
        raw.sync()?;
    }

    // Blocks ending after the kept data move down to it, in their current order.
    let mut high: Vec<usize> = (0..2).filter(|&i| blocks[i].cur + blocks[i].len() > data_end).collect();
    high.sort_by_key(|&i| blocks[i].cur);
    let mut targets = [0u64; 2];
    let mut end = data_end;
    for &i in &high {
        targets[i] = end;
        end += blocks[i].len();
    }
    let mut header = p.header.clone();
    let set_loc = |header: &mut crate::layout::Header, b: &Block, at: u64| {
        if b.is_index {
            header.index_location = at;
        } else {
            header.namelist_location = at;
        }
    };
    if high.iter().any(|&i| targets[i] != blocks[i].cur) {
        let clash = high.iter().any(|&a| {
            high.iter().any(|&b| {
                !(a == b && targets[a] == blocks[a].cur)
                    && overlaps(targets[a], blocks[a].len(), blocks[b].cur, blocks[b].len())
            })
        });
        if clash {
            // Stage copies past everything so the final copies cannot overwrite live blocks.
            let mut at = p.file_size.max(end);
            for &i in &high {
                raw.pwrite(at, &blocks[i].content)?;
                set_loc(&mut header, &blocks[i], at);
                blocks[i].cur = at;
                at += blocks[i].len();
            }
            raw.sync()?;
            raw.pwrite(0, &header.encode())?;
            raw.sync()?;
        }
        for &i in &high {
            raw.pwrite(targets[i], &blocks[i].content)?;
            set_loc(&mut header, &blocks[i], targets[i]);
        }
        raw.sync()?;
        raw.pwrite(0, &header.encode())?;
        raw.sync()?;
    }
    if raw.len()? != end {
        raw.set_len(end)?;
        raw.sync()?;
    }
    // Stale copies of moved blocks below the cut may still hold entries or names of dropped
    // frames: zero every byte that nothing references any more.
    let mut used: Vec<(u64, u64)> = kept.iter().map(|e| (e.location as u64, Parsed::data_end(e))).collect();
    used.push((0, HEADER_SIZE));
    used.push((header.index_location, header.index_location + header.index_allocated_entries * ENTRY_SIZE));
    used.push((header.namelist_location, header.namelist_location + header.namelist_allocated_entries * NAME_UNIT));
    used.sort_unstable();
    let mut pos = 0;
    let mut zeroed = false;
    for (start, stop) in used.into_iter().chain([(end, end)]) {
        if start > pos {
            let mut gap = vec![0u8; (start - pos) as usize];
            raw.pread(pos, &mut gap)?;
            if gap.iter().any(|&c| c != 0) {
                gap.fill(0);
                raw.pwrite(pos, &gap)?;
                zeroed = true;
            }
        }
        pos = pos.max(stop);
    }
    if zeroed {
        raw.sync()?;
    }
    Ok(())
}
