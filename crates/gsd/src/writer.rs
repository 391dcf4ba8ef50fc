//! Kill-safe GSD writer (file layer 2.1). See docs/GSD.md for the commit order.

use std::collections::{HashMap, HashSet};
use std::fs::OpenOptions;
use std::path::Path;

use crate::error::{io_err, GsdError, Result};
use crate::io::RawFile;
use crate::layout::{
    encode_names, make_version, name_field, split_version, Header, IndexEntry, ENTRY_SIZE, GSD_VERSION_WRITTEN,
    HEADER_SIZE, INITIAL_INDEX_ENTRIES, INITIAL_NAMELIST_BYTES, MAX_NAMES, NAME_UNIT,
};
use crate::reader::parse;
use crate::repair::repair;
use crate::types::{encode_slice, GsdScalar, GsdType};

/// Buffered chunk data is written out once it exceeds this many bytes.
const DATA_BUFFER_BYTES: usize = 8 << 20;

/// Appends frames to a GSD file.
///
/// Chunks written with `write_chunk` become visible only when `end_frame` returns: if the process
/// dies before, readers see exactly the frames committed earlier. After any I/O error the writer
/// refuses further writes (`GsdError::Poisoned`); reopen the file with [`GsdWriter::open_append`].
///
/// # Example
/// ```
/// use colony_gsd::{GsdReader, GsdWriter};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("t.gsd");
/// let mut w = GsdWriter::create(&path, "doc", "hoomd", (1, 4)).unwrap();
/// for step in 0..3u64 {
///     w.write_chunk("configuration/step", 1, 1, &[step]).unwrap();
///     w.write_chunk("particles/position", 2, 3, &[0.0f32; 6]).unwrap();
///     w.end_frame().unwrap();
/// }
/// w.write_chunk("configuration/step", 1, 1, &[99u64]).unwrap();
/// drop(w); // killed before end_frame: frame 3 never existed
/// assert_eq!(GsdReader::open(&path).unwrap().frame_count(), 3);
/// let mut w = GsdWriter::open_append(&path).unwrap();
/// assert_eq!(w.frame_count(), 3);
/// ```
#[derive(Debug)]
pub struct GsdWriter {
    raw: RawFile,
    header: Header,
    /// Committed names followed by names first used in the pending frame.
    names: Vec<String>,
    ids: HashMap<String, u16>,
    committed_names: usize,
    /// Bytes of the namelist block holding committed names.
    namelist_used: u64,
    /// Committed index entries.
    count: u64,
    /// Committed frames = number of the frame being written.
    frame: u64,
    pending: Vec<IndexEntry>,
    pending_data: Vec<u8>,
    /// Bytes on disk (pending data goes after this).
    file_end: u64,
    frame0_ids: HashSet<u16>,
    poisoned: bool,
}

impl GsdWriter {
    /// Create (or truncate) `path` as an empty GSD 2.1 file, laid out as the reference does:
    /// header, 128 zero index entries, a 1,024-byte zero namelist.
    pub fn create(
        path: impl AsRef<Path>,
        application: &str,
        schema: &str,
        schema_version: (u16, u16),
    ) -> Result<GsdWriter> {
        Self::create_with_layout(
            path.as_ref(),
            application,
            schema,
            schema_version,
            INITIAL_INDEX_ENTRIES,
            INITIAL_NAMELIST_BYTES,
        )
    }

    /// `create` with a chosen initial index capacity and namelist size (tests use small ones to
    /// exercise growth; any positive values give a valid file).
    pub(crate) fn create_with_layout(
        path: &Path,
        application: &str,
        schema: &str,
        (major, minor): (u16, u16),
        index_entries: u64,
        namelist_bytes: u64,
    ) -> Result<GsdWriter> {
        assert!(index_entries > 0 && namelist_bytes > 0 && (namelist_bytes / NAME_UNIT) * NAME_UNIT == namelist_bytes);
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(path)
            .map_err(io_err(path, "creating"))?;
        let mut raw = RawFile::new(file, path);
        let header = Header {
            index_location: HEADER_SIZE,
            index_allocated_entries: index_entries,
            namelist_location: HEADER_SIZE + index_entries * ENTRY_SIZE,
            namelist_allocated_entries: namelist_bytes / NAME_UNIT,
            schema_version: make_version(major, minor),
            gsd_version: GSD_VERSION_WRITTEN,
            application: name_field(application),
            schema: name_field(schema),
        };
        let file_end = header.namelist_location + namelist_bytes;
        let mut init = vec![0u8; file_end as usize];
        init[..256].copy_from_slice(&header.encode());
        raw.pwrite(0, &init)?;
        raw.sync()?;
        Ok(GsdWriter {
            raw,
            header,
            names: Vec::new(),
            ids: HashMap::new(),
            committed_names: 0,
            namelist_used: 0,
            count: 0,
            frame: 0,
            pending: Vec::new(),
            pending_data: Vec::new(),
            file_end,
            frame0_ids: HashSet::new(),
            poisoned: false,
        })
    }

    /// Continue writing an existing GSD 2.x file after its last committed frame.
    ///
    /// First removes whatever a killed writer left behind, in place (uncommitted data, stale
    /// slots, unused names; stale copies of moved blocks are zeroed), then upgrades a 2.0 header
    /// to 2.1 as the reference does. The zeroing makes the file differ from the one the writer
    /// that wrote it had; to continue a file so that it ends byte for byte as if never
    /// interrupted, use [`GsdWriter::open_truncated`].
    pub fn open_append(path: impl AsRef<Path>) -> Result<GsdWriter> {
        let path = path.as_ref();
        let file = OpenOptions::new().read(true).write(true).open(path).map_err(io_err(path, "opening for append"))?;
        let mut raw = RawFile::new(file, path);
        Self::from_raw(&mut raw)?;
        Self::finish_open(raw)
    }

    /// Repair step of `open_append` (separate so tests can inject crashes into it).
    fn from_raw(raw: &mut RawFile) -> Result<()> {
        repair(raw, u64::MAX)
    }

    fn finish_open(mut raw: RawFile) -> Result<GsdWriter> {
        let p = parse(&raw.file, &raw.path)?;
        let mut header = p.header.clone();
        if header.gsd_version < GSD_VERSION_WRITTEN {
            header.gsd_version = GSD_VERSION_WRITTEN;
            raw.pwrite(0, &header.encode())?;
            raw.sync()?;
        } else if header.gsd_version > GSD_VERSION_WRITTEN {
            let (major, minor) = split_version(header.gsd_version);
            return Err(GsdError::UnsupportedVersion {
                path: raw.path.clone(),
                major,
                minor,
                expected: "this writer appends to file layer 2.0 and 2.1",
            });
        }
        let ids = p.names.iter().enumerate().map(|(i, n)| (n.clone(), i as u16)).collect();
        let frame0_ids = p.entries.iter().filter(|e| e.frame == 0).map(|e| e.id).collect();
        Ok(GsdWriter {
            namelist_used: encode_names(&p.names).len() as u64,
            committed_names: p.names.len(),
            names: p.names.clone(),
            ids,
            count: p.entries.len() as u64,
            frame: p.frame_count(),
            pending: Vec::new(),
            pending_data: Vec::new(),
            file_end: p.file_size,
            frame0_ids,
            poisoned: false,
            header,
            raw,
        })
    }

    /// Number of committed frames (the frame now being written has this number).
    pub fn frame_count(&self) -> u64 {
        self.frame
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.raw.path
    }

    /// True when frame 0 (committed) has a chunk called `name`.
    pub fn frame0_has(&self, name: &str) -> bool {
        self.ids.get(name).is_some_and(|id| self.frame0_ids.contains(id))
    }

    /// True when the frame being written already has a chunk called `name`.
    pub fn pending_has(&self, name: &str) -> bool {
        self.ids.get(name).is_some_and(|&id| self.pending.iter().any(|e| e.id == id))
    }

    fn invalid(&self, what: String) -> GsdError {
        GsdError::InvalidArgument { path: self.raw.path.clone(), what }
    }

    /// Add an `n×m` chunk of scalars (row-major, `data.len() == n·m`) to the current frame.
    pub fn write_chunk<T: GsdScalar>(&mut self, name: &str, n: u64, m: u32, data: &[T]) -> Result<()> {
        if n.checked_mul(m as u64) != Some(data.len() as u64) {
            return Err(GsdError::ShapeMismatch {
                path: self.raw.path.clone(),
                name: name.to_string(),
                what: format!("{} values given for a {n}x{m} chunk", data.len()),
            });
        }
        self.write_raw(name, T::TYPE, n, m, encode_slice(data))
    }

    /// Add a UTF-8 text chunk (type `char`, N = bytes, M = 1, no NUL: as gsd.fl writes a `str`).
    pub fn write_chars(&mut self, name: &str, text: &str) -> Result<()> {
        let bytes = text.as_bytes().to_vec();
        self.write_raw(name, GsdType::Char, bytes.len() as u64, 1, bytes)
    }

    /// Add a list of strings as an `NT×M` i8 matrix of NUL-padded rows, M = longest + 1
    /// (the `particles/types` layout of the hoomd schema, as gsd.hoomd writes it).
    pub fn write_strings<S: AsRef<str>>(&mut self, name: &str, strings: &[S]) -> Result<()> {
        if let Some(s) = strings.iter().find(|s| s.as_ref().contains('\0')) {
            return Err(self.invalid(format!("string {:?} for chunk '{name}' contains NUL", s.as_ref())));
        }
        let m = strings.iter().map(|s| s.as_ref().len()).max().unwrap_or(0) + 1;
        let mut bytes = vec![0u8; m * strings.len()];
        for (row, s) in bytes.chunks_exact_mut(m).zip(strings) {
            row[..s.as_ref().len()].copy_from_slice(s.as_ref().as_bytes());
        }
        self.write_raw(name, GsdType::I8, strings.len() as u64, m as u32, bytes)
    }

    pub(crate) fn write_raw(&mut self, name: &str, ty: GsdType, n: u64, m: u32, bytes: Vec<u8>) -> Result<()> {
        if self.poisoned {
            return Err(GsdError::Poisoned { path: self.raw.path.clone() });
        }
        if name.is_empty() || name.contains('\0') {
            return Err(self.invalid(format!("chunk name {name:?} must be non-empty without NUL")));
        }
        if m == 0 {
            return Err(self.invalid(format!("chunk '{name}': M must be at least 1")));
        }
        if self.pending_has(name) {
            return Err(GsdError::DuplicateChunk {
                path: self.raw.path.clone(),
                name: name.to_string(),
                frame: self.frame,
            });
        }
        let id = match self.ids.get(name) {
            Some(&id) => id,
            None => {
                if self.names.len() >= MAX_NAMES {
                    return Err(GsdError::NamelistFull { path: self.raw.path.clone(), name: name.to_string() });
                }
                let id = self.names.len() as u16;
                self.names.push(name.to_string());
                self.ids.insert(name.to_string(), id);
                id
            }
        };
        let location = self.file_end + self.pending_data.len() as u64;
        self.pending.push(IndexEntry {
            frame: self.frame,
            n,
            location: location as i64,
            m,
            id,
            type_id: ty.id(),
            flags: 0,
        });
        self.pending_data.extend_from_slice(&bytes);
        if self.pending_data.len() >= DATA_BUFFER_BYTES {
            self.guard(|w| w.flush_data())?;
        }
        Ok(())
    }

    fn guard(&mut self, f: impl FnOnce(&mut Self) -> Result<()>) -> Result<()> {
        let r = f(self);
        if r.is_err() {
            self.poisoned = true;
        }
        r
    }

    fn flush_data(&mut self) -> Result<()> {
        if !self.pending_data.is_empty() {
            self.raw.pwrite(self.file_end, &self.pending_data)?;
            self.file_end += self.pending_data.len() as u64;
            self.pending_data.clear();
        }
        Ok(())
    }

    fn write_header(&mut self) -> Result<()> {
        self.raw.pwrite(0, &self.header.encode())?;
        self.raw.sync()
    }

    /// Commit the current frame: data → sync → namelist → index growth → entries, with the 8-byte
    /// `location` of the frame's first entry as the commit point (docs/GSD.md).
    pub fn end_frame(&mut self) -> Result<()> {
        if self.poisoned {
            return Err(GsdError::Poisoned { path: self.raw.path.clone() });
        }
        if self.pending.is_empty() {
            return Err(self.invalid(format!(
                "end_frame on frame {} with no chunks: an empty last frame would not be counted",
                self.frame
            )));
        }
        self.guard(|w| w.commit())
    }

    fn commit(&mut self) -> Result<()> {
        // 1. data
        self.flush_data()?;
        self.raw.sync()?;
        // 2. names
        if self.names.len() > self.committed_names {
            let new = encode_names(&self.names[self.committed_names..]);
            let reserved = self.header.namelist_allocated_entries * NAME_UNIT;
            let used = self.namelist_used + new.len() as u64;
            if used < reserved {
                self.raw.pwrite(self.header.namelist_location + self.namelist_used, &new)?;
                self.raw.sync()?;
            } else {
                let mut size = (reserved * 2).max(NAME_UNIT);
                while used >= size {
                    size *= 2;
                }
                let mut block = encode_names(&self.names);
                block.resize(size as usize, 0);
                let loc = self.file_end;
                self.raw.pwrite(loc, &block)?;
                self.file_end += size;
                self.raw.sync()?;
                self.header.namelist_location = loc;
                self.header.namelist_allocated_entries = size / NAME_UNIT;
                self.write_header()?;
            }
            self.namelist_used = used;
            self.committed_names = self.names.len();
        }
        // 3. index growth by doubling
        let k = self.pending.len() as u64;
        let cap = self.header.index_allocated_entries;
        if self.count + k > cap {
            let mut new_cap = cap * 2;
            while new_cap < self.count + k {
                new_cap *= 2;
            }
            let mut block = vec![0u8; (new_cap * ENTRY_SIZE) as usize];
            let old = (self.count * ENTRY_SIZE) as usize;
            self.raw.pread(self.header.index_location, &mut block[..old])?;
            let loc = self.file_end;
            self.raw.pwrite(loc, &block)?;
            self.file_end += block.len() as u64;
            self.raw.sync()?;
            self.header.index_location = loc;
            self.header.index_allocated_entries = new_cap;
            self.write_header()?;
        }
        // 4. entries: tail first, then the head entry with its location last (commit point)
        self.pending.sort_by_key(|e| e.id);
        let base = self.header.index_location + self.count * ENTRY_SIZE;
        if k > 1 {
            let tail: Vec<u8> = self.pending[1..].iter().flat_map(|e| e.encode()).collect();
            self.raw.pwrite(base + ENTRY_SIZE, &tail)?;
            self.raw.sync()?;
        }
        let head = self.pending[0].encode();
        self.raw.pwrite(base, &head[..16])?;
        self.raw.pwrite(base + 24, &head[24..])?;
        self.raw.pwrite(base + 16, &head[16..24])?;
        self.raw.sync()?;
        if self.frame == 0 {
            self.frame0_ids = self.pending.iter().map(|e| e.id).collect();
        }
        self.count += k;
        self.frame += 1;
        self.pending.clear();
        Ok(())
    }
}

impl GsdWriter {
    pub(crate) fn raw_mut(&mut self) -> &mut RawFile {
        &mut self.raw
    }
}

#[cfg(test)]
impl GsdWriter {
    /// `open_append` with a crash injected after `fault.ops_left` operations.
    pub(crate) fn open_append_with_fault(path: &Path, fault: crate::io::Fault) -> Result<GsdWriter> {
        let file = OpenOptions::new().read(true).write(true).open(path).map_err(io_err(path, "opening"))?;
        let mut raw = RawFile::new(file, path);
        raw.skip_sync = true;
        raw.fault = Some(fault);
        Self::from_raw(&mut raw)?;
        Self::finish_open(raw)
    }
}
